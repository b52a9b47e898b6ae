//! One lap of a saved agent from the grid, step by step: where it was, how fast, how it
//! sat on the road and what it did, as CSV (stdout, or `--csv FILE`), and with `--png
//! FILE` as a driving picture: the track map with the path coloured by speed, braking and
//! throttle marked, and position across the road, speed and pedal along the lap, beside
//! the reference bot's lap with `--bot`.
//!
//! `cargo run --release --example lap_trace -- docs/results/runs/erl-seed1 e-track-2 --png erl-vs-bot.png --bot`

use std::path::PathBuf;

use anyhow::Result;
use clap::Parser;
use erl_racing::laptimes;
use erl_racing::saved_agent::Pick;
use erl_racing::trace::{draw, record_agent_lap, record_bot_lap, write_csv, write_csv_to};
use scr_sim::track::Track;

/// Records one lap of a trained agent (a run directory) on a built-in track, as CSV and,
/// with --png, as a picture.
#[derive(Parser)]
struct Args {
    /// The run directory whose agent drives (e.g. docs/results/runs/erl-seed1).
    run: PathBuf,
    /// Built-in track to drive.
    #[arg(default_value = "e-track-2")]
    track: String,
    /// Drive the run's last agent instead of its best (fastest selection lap).
    #[arg(long)]
    last: bool,
    /// Write the CSV to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Draw the lap as a PNG into this file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Also record the reference bot's lap and draw it beside the agent's (with --png).
    #[arg(long)]
    bot: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let pick = if args.last { Pick::Last } else { Pick::Best };
    let track = Track::builtin(&args.track)?;
    let trace = record_agent_lap(&args.run, &track, pick)?;
    eprintln!(
        "{}: {} after {} steps",
        trace.driver,
        trace
            .lap_time_s
            .map_or(trace.ended.clone(), laptimes::format_lap_time),
        trace.rows.len()
    );
    match &args.csv {
        Some(path) => write_csv(path, &trace)?,
        None => write_csv_to(std::io::stdout().lock(), &trace)?,
    }
    if let Some(png) = &args.png {
        let mut traces = vec![trace];
        if args.bot {
            traces.push(record_bot_lap(&track));
        }
        draw(png, &track, &traces)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(())
}
