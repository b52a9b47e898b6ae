//! Sequential ERL on e-track-2 as the thesis ran it (§3.5): NEAT with Appendix C for 30
//! generations of 30 genomes, the best genome converted exactly into a layered actor with
//! proxy nodes, DDPG with Appendix B for the remaining 1600 episodes; then one
//! evaluation lap on each of the four tracks.
//!
//! `cargo run --release --example erl_etrack2 -- [--episodes N] [--seed S] [--out DIR] [--resume] [--link udp://HOST:PORT]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, train};
use erl_racing::train::erl::ErlExperiment;

#[derive(Parser)]
#[command(
    about = "Sequential ERL on e-track-2 as the thesis ran it (§3.5): NEAT (Appendix C) for 30 generations of 30 genomes, the best genome converted exactly into an actor, DDPG (Appendix B) for the remaining 1600 episodes; then one evaluation lap on each of the four thesis tracks. Writes a run directory (default runs/erl-seed<S>) and prints the lap-time table."
)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let trained = train::<ErlExperiment>(&Args::parse().run)?;
    println!("{}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}
