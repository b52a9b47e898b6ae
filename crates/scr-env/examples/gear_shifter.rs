//! What the automatic gearbox's shift points leave of the car: full throttle from the
//! grid along e-track-2's start straight, and a lap of each thesis track by a fixed
//! hand-written controller and by the reference bot, with each gearbox.
//! Run: `cargo run --release -p scr-env --example gear_shifter`.
use scr_env::{ActionMapping, EnvConfig, GearShifter, RacingEnv, SimLink, Starts};
use scr_proto::SensorFrame;
use scr_sim::bot::Bot;
use scr_sim::{
    track::Track,
    world::{SimConfig, Simulation},
};

/// Distances (m from the grid) at which the launch's speed is reported.
const MARKS_M: [f64; 4] = [100.0, 200.0, 400.0, 600.0];
const TRACKS: [&str; 4] = ["e-track-2", "e-track-5", "alpine-1", "forza"];

fn env(track: &str, gears: &GearShifter) -> Result<RacingEnv<SimLink>, Box<dyn std::error::Error>> {
    let link = SimLink::new(
        Track::builtin(track)?,
        SimConfig::default(),
        Starts::Configured,
    );
    let mut config = EnvConfig::evaluation_lap();
    config.action = ActionMapping {
        gears: gears.clone(),
    };
    Ok(RacingEnv::new(link, config)?)
}

/// Speeds at [`MARKS_M`] and the seconds from 100 to 200 km/h, at full throttle.
fn launch(gears: &GearShifter) -> Result<(Vec<f64>, Option<f64>), Box<dyn std::error::Error>> {
    let mut env = env("e-track-2", gears)?;
    let mut obs = env.reset(0)?;
    let (mut speeds, mut t100, mut t200) = (Vec::new(), None, None);
    while speeds.len() < MARKS_M.len() {
        // Hold the axis (the straight is straight); full throttle.
        let step = env.step([obs[0] * 10.0 - obs[8] * 0.3, 1.0])?;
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
    Ok((speeds, t100.zip(t200).map(|(a, b)| b - a)))
}

/// The lap time of scr-env's `hand_driver` rule (follow the axis, a target speed from
/// the range finder straight ahead), or why it did not finish.
fn hand_lap(track: &str, gears: &GearShifter) -> Result<String, Box<dyn std::error::Error>> {
    let mut env = env(track, gears)?;
    let mut obs = env.reset(0)?;
    loop {
        let target = 60.0 + 190.0 * obs[4];
        let steer = obs[0] * 10.0 - obs[8] * 0.3;
        let step = env.step([steer, ((target - obs[9] * 300.0) / 20.0).clamp(-1.0, 1.0)])?;
        if let Some(stats) = step.info.episode {
            return Ok(match stats.lap_times.first() {
                Some(t) => format!("{t:.2} s"),
                None => format!("DNF ({:?})", stats.end_reason),
            });
        }
        obs = step.observation;
    }
}

/// The reference bot's lap from the grid of `track`, its gears chosen by `gears`
/// instead of its own shift rule when `gears` is given.
fn bot_lap(track: &str, gears: Option<&GearShifter>) -> Result<String, Box<dyn std::error::Error>> {
    let track = Track::builtin(track)?;
    let config = SimConfig {
        laps: Some(1),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    let mut bot = Bot::new(&track);
    let mut frame = SensorFrame::default();
    while !sim.is_race_over() && sim.time() < 400.0 {
        sim.sensors_into(&mut frame);
        let mut action = bot.drive(&frame);
        if let Some(gears) = gears {
            action.gear = gears.gear(frame.gear, frame.rpm);
        }
        sim.step(&action);
    }
    Ok(sim
        .lap_times()
        .first()
        .map_or("DNF".into(), |t| format!("{t:.2} s")))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let shifters = [
        ("championship SimpleDriver", GearShifter::championship()),
        ("at the limiter", GearShifter::at_the_limiter()),
    ];
    println!("Full throttle from the grid of e-track-2:\n");
    println!("| gearbox | km/h at 100 m | 200 m | 400 m | 600 m | s from 100 to 200 km/h |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (name, gears) in &shifters {
        let (speeds, t) = launch(gears)?;
        let cells: Vec<String> = speeds.iter().map(|v| format!("{v:.1}")).collect();
        let t = t.map_or("–".into(), |t| format!("{t:.2}"));
        println!("| {name} | {} | {t} |", cells.join(" | "));
    }
    println!("\nA lap from the grid by the hand-written controller of `hand_driver`:\n");
    println!("| gearbox | {} |", TRACKS.join(" | "));
    println!("| --- |{}", " --- |".repeat(TRACKS.len()));
    for (name, gears) in &shifters {
        let laps: Vec<String> = TRACKS
            .iter()
            .map(|t| hand_lap(t, gears))
            .collect::<Result<_, _>>()?;
        println!("| {name} | {} |", laps.join(" | "));
    }
    println!("\nThe reference bot's lap from the grid:\n");
    println!("| gearbox | {} |", TRACKS.join(" | "));
    println!("| --- |{}", " --- |".repeat(TRACKS.len()));
    let gearboxes = [
        ("its own (up at 9500, down to under 8800)", None),
        (
            "championship SimpleDriver",
            Some(GearShifter::championship()),
        ),
        ("at the limiter", Some(GearShifter::at_the_limiter())),
    ];
    for (name, gears) in &gearboxes {
        let laps: Vec<String> = TRACKS
            .iter()
            .map(|t| bot_lap(t, gears.as_ref()))
            .collect::<Result<_, _>>()?;
        println!("| {name} | {} |", laps.join(" | "));
    }
    Ok(())
}
