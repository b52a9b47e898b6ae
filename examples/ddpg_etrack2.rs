//! DDPG on e-track-2 as the thesis ran it (§3.4, Appendix B): 2500 episodes, then one
//! evaluation lap on each of the four tracks.
//!
//! `cargo run --release --example ddpg_etrack2 -- [--episodes N] [--seed S] [--out DIR] [--resume]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, ddpg};

#[derive(Parser)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let trained = ddpg(&Args::parse().run)?;
    println!("{}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}
