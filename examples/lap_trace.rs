//! Every step of a saved agent's lap from the grid, as CSV: where it was, how fast, how it
//! sat on the road and what it did, to see where and why a lap ends.
//!
//! `cargo run --release --example lap_trace -- RUN [TRACK] [--last]` (TRACK: e-track-2)

use anyhow::{Context, Result};
use erl_racing::saved_agent::{Pick, SavedAgent};
use scr_env::{EnvConfig, RacingEnv, SimLink, Starts};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let run = args
        .first()
        .context("usage: lap_trace RUN [TRACK] [--last]")?;
    let pick = if args.iter().any(|a| a == "--last") {
        Pick::Last
    } else {
        Pick::Best
    };
    let track = args
        .iter()
        .skip(1)
        .find(|a| *a != "--last")
        .map_or("e-track-2", |s| s);
    let mut policy = SavedAgent::open_pick(run.as_ref(), pick)?.policy()?;
    let link = SimLink::new(
        Track::builtin(track)?,
        SimConfig::default(),
        Starts::Configured,
    );
    let mut env = RacingEnv::new(link, EnvConfig::evaluation_lap())?;
    let mut obs = env.reset(0)?;
    println!("lap_time_s,dist_from_start_m,speed_x_kmh,angle_rad,track_pos,steer,throttle_brake");
    loop {
        let action = policy.act(&obs);
        let step = env.step(action)?;
        let f = &step.info.frame;
        println!(
            "{:.2},{:.1},{:.1},{:.3},{:.3},{:.2},{:.2}",
            f.cur_lap_time,
            f.dist_from_start,
            f.speed_x,
            f.angle,
            f.track_pos,
            action[0],
            action[1]
        );
        if let Some(stats) = step.info.episode {
            eprintln!("ended: {:?} after {} steps", stats.end_reason, stats.steps);
            return Ok(());
        }
        obs = step.observation;
    }
}
