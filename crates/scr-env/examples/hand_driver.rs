//! Drives one timed lap from the grid with a hand-written controller.
//! Run: `cargo run -p scr-env --example hand_driver [e-track-2|e-track-5|alpine-1|forza]`.
use scr_env::{EnvConfig, RacingEnv, SimLink, Starts};
use scr_sim::{track::Track, world::SimConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or("e-track-2".into());
    let track = Track::builtin(&name)?;
    let link = SimLink::new(track, SimConfig::default(), Starts::Configured);
    let mut env = RacingEnv::new(link, EnvConfig::evaluation_lap())?;
    let mut obs = env.reset(0)?;
    loop {
        // obs: [angle/π, 7 range finders/200 m (−90°…90°), trackPos, speedX/300, …]
        let (angle, front, track_pos, speed) = (obs[0], obs[4], obs[8], obs[9] * 300.0);
        let steer = angle * 10.0 - track_pos * 0.3; // along the axis, back to it
        let target = 60.0 + 190.0 * front; // km/h: faster when the road ahead is free
        let pedal = ((target - speed) / 20.0).clamp(-1.0, 1.0);
        let step = env.step([steer, pedal])?;
        if let Some(stats) = step.info.episode {
            println!("{name}: {:?} after {} steps", stats.end_reason, stats.steps);
            println!(
                "lap times {:?} s, {} wall contacts",
                stats.lap_times, stats.wall_contacts
            );
            return Ok(());
        }
        obs = step.observation;
    }
}
