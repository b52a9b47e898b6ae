//! DDPG on e-track-2 as the thesis ran it (§3.4, Appendix B): 2500 episodes, then one
//! evaluation lap on each of the four tracks.
//!
//! `cargo run --release --example ddpg_etrack2 -- [--episodes N] [--seed S] [--out DIR] [--resume]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, train};
use erl_racing::train::ddpg::DdpgExperiment;

#[derive(Parser)]
#[command(
    about = "DDPG on e-track-2 as the thesis ran it (§3.4, Appendix B): 2500 episodes, then one evaluation lap on each of the four thesis tracks, without exploration. Writes a run directory (default runs/ddpg-seed<S>) and prints the lap-time table."
)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let trained = train::<DdpgExperiment>(&Args::parse().run)?;
    println!("{}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}
