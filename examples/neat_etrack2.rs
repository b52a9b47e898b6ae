//! NEAT on e-track-2 as the thesis ran it (§3.3, Appendix A): 2500 episodes, then one
//! evaluation lap on each of the four tracks.
//!
//! `cargo run --release --example neat_etrack2 -- [--episodes N] [--seed S] [--out DIR] [--resume]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, neat};

#[derive(Parser)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let trained = neat(&Args::parse().run)?;
    println!("{}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}
