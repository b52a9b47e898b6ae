//! NEAT on e-track-2 as the thesis ran it (§3.3, Appendix A): 2500 episodes, then one
//! evaluation lap on each of the four tracks.
//!
//! `cargo run --release --example neat_etrack2 -- [--episodes N] [--seed S] [--out DIR] [--resume]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, train};
use erl_racing::train::neat::NeatExperiment;

#[derive(Parser)]
#[command(
    about = "NEAT on e-track-2 as the thesis ran it (§3.3, Appendix A): 2500 episodes, then one evaluation lap on each of the four thesis tracks. Writes a run directory (default runs/neat-seed<S>) and prints the lap-time table."
)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let trained = train::<NeatExperiment>(&Args::parse().run)?;
    println!("{}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}
