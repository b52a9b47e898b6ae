//! The thesis's whole evaluation, and one step past it: NEAT, DDPG, sequential ERL and
//! iterative ERL trained side by side on e-track-2 (2500 episodes each), the reference
//! bot, one lap per agent on each of the four tracks (thesis Table 5), and the learning
//! curves on one chart (Figure 23).
//!
//! `cargo run --release --example compare -- [--episodes N] [--seed S] [--out DIR] [--resume]`

use clap::Parser;
use erl_racing::laptimes::markdown_table;
use erl_racing::run::{RunArgs, compare};

#[derive(Parser)]
#[command(
    about = "The thesis's whole comparison: NEAT, DDPG, sequential ERL and iterative ERL trained side by side on e-track-2, the reference bot, one lap per agent on each of the four thesis tracks (Table 5) and the learning curves on one chart (Figure 23). Writes runs/compare-seed<S> (or --out) and prints the lap-time table."
)]
struct Args {
    #[command(flatten)]
    run: RunArgs,
}

fn main() -> anyhow::Result<()> {
    let laps = compare(&Args::parse().run)?;
    print!("{}", markdown_table(&laps));
    Ok(())
}
