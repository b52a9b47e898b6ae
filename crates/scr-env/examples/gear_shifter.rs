//! Full throttle from the grid along e-track-2's start straight with each automatic
//! gearbox: how much of the car's acceleration the shift points leave.
//! Run: `cargo run --release -p scr-env --example gear_shifter`.
use scr_env::{ActionMapping, EnvConfig, GearShifter, RacingEnv, SimLink, Starts};
use scr_sim::{track::Track, world::SimConfig};

/// Distances (m from the grid) at which the speed is reported.
const MARKS_M: [f64; 4] = [100.0, 200.0, 400.0, 600.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let shifters = [
        ("championship SimpleDriver", GearShifter::championship()),
        ("at the limiter", GearShifter::at_the_limiter()),
    ];
    println!("| gearbox | km/h at 100 m | 200 m | 400 m | 600 m | s from 100 to 200 km/h |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (name, gears) in shifters {
        let track = Track::builtin("e-track-2")?;
        let link = SimLink::new(track, SimConfig::default(), Starts::Configured);
        let mut config = EnvConfig::evaluation_lap();
        config.action = ActionMapping { gears };
        let mut env = RacingEnv::new(link, config)?;
        let mut obs = env.reset(0)?;
        let (mut speeds, mut t100, mut t200) = (Vec::new(), None, None);
        while speeds.len() < MARKS_M.len() {
            // Hold the axis (the straight is straight); full throttle.
            let steer = obs[0] * 10.0 - obs[8] * 0.3;
            let step = env.step([steer, 1.0])?;
            let f = &step.info.frame;
            if t100.is_none() && f.speed_x >= 100.0 {
                t100 = Some(f.cur_lap_time);
            }
            if t200.is_none() && f.speed_x >= 200.0 {
                t200 = Some(f.cur_lap_time);
            }
            if f.dist_raced >= MARKS_M[speeds.len()] {
                speeds.push(f.speed_x);
            }
            if step.info.end_reason.is_some() {
                break;
            }
            obs = step.observation;
        }
        let cells: Vec<String> = speeds.iter().map(|v| format!("{v:.1}")).collect();
        let t = match (t100, t200) {
            (Some(a), Some(b)) => format!("{:.2}", b - a),
            _ => "–".into(),
        };
        println!("| {name} | {} | {t} |", cells.join(" | "));
    }
    Ok(())
}
