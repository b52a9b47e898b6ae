//! The built-in bot and the simple documented SCR driver on every built-in
//! track, lap times against TORCS as a Markdown table: the bot against
//! berniw's best lap, the simple driver against its own TORCS flying lap.
//!
//! `cargo run -p scr-sim --release --example bot_laps -- [track names or TORCS .xml files]`

use scr_proto::SensorFrame;
use scr_sim::bot::{Bot, SimpleDriver};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// berniw's best lap in TORCS 1.3.7 (torcs-reference/robots-laptimes.md), s.
fn berniw(track: &str) -> Option<f64> {
    match track {
        "e-track-2" => Some(119.544),
        "e-track-5" => Some(31.364),
        "alpine-1" => Some(132.372),
        "forza" => Some(90.762),
        _ => None,
    }
}

/// The simple driver's flying lap in TORCS (torcs-reference/README.md), s.
fn simple_torcs(track: &str) -> Option<f64> {
    match track {
        "e-track-2" => Some(149.754),
        "e-track-5" => Some(41.630),
        _ => None,
    }
}

/// CPU time of this process in seconds (Linux `/proc/self/stat` user +
/// system ticks at 100 Hz); wall clock is unreliable on a shared machine.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// What a 3-lap race gave.
struct Outcome {
    /// Best timed lap (the first includes the grid run).
    best: Option<f64>,
    damage: f64,
    wall_contacts: u64,
    /// Process CPU time per control tick (sensors, driver and physics), µs.
    cpu_per_tick: Option<f64>,
}

/// A 3-lap race from the grid with `drive` as the client.
fn race(
    track: &Track,
    mut drive: impl FnMut(&SensorFrame) -> scr_proto::Action,
    angles: Option<[f64; 19]>,
) -> Outcome {
    let config = SimConfig {
        laps: Some(3),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    if let Some(a) = angles {
        sim.set_angles(a);
    }
    let mut frame = SensorFrame::default();
    let mut ticks = 0u32;
    let cpu0 = cpu_seconds();
    while !sim.is_race_over() && sim.laps_completed() < 3 && sim.time() < 900.0 {
        sim.sensors_into(&mut frame);
        sim.step(&drive(&frame));
        ticks += 1;
    }
    let cpu_per_tick = match (cpu0, cpu_seconds()) {
        (Some(a), Some(b)) => Some((b - a) / f64::from(ticks.max(1)) * 1e6),
        _ => None,
    };
    Outcome {
        best: sim.best_lap_time(),
        damage: sim.car().damage(),
        wall_contacts: sim.wall_contacts(),
        cpu_per_tick,
    }
}

fn cell(ours: Option<f64>, torcs: Option<f64>) -> String {
    match (ours, torcs) {
        (Some(o), Some(t)) => format!("{o:.2} | {t:.2} | {:.3}", o / t),
        (Some(o), None) => format!("{o:.2} | – | –"),
        (None, Some(t)) => format!("no lap | {t:.2} | –"),
        (None, None) => "no lap | – | –".to_owned(),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    if names.is_empty() {
        names = Track::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    println!(
        "| track | driver | best lap ours (s) | TORCS (s) | ratio | damage | wall contacts | CPU µs/tick |"
    );
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    let row = |tname: &str, who: &str, o: &Outcome, torcs: Option<f64>| {
        let cpu = o.cpu_per_tick.map_or("–".to_owned(), |c| format!("{c:.1}"));
        println!(
            "| {tname} | {who} | {} | {} | {} | {cpu} |",
            cell(o.best, torcs),
            o.damage,
            o.wall_contacts
        );
    };
    for name in names {
        let track = if name.ends_with(".xml") {
            Track::from_torcs_xml(&name)?
        } else {
            Track::builtin(&name)?
        };
        let tname = track.name().to_owned();
        let mut bot = Bot::new(&track);
        let o = race(&track, |f| bot.drive(f), None);
        row(&tname, "bot vs berniw", &o, berniw(&tname));
        let mut simple = SimpleDriver::new();
        let o = race(&track, |f| simple.drive(f), Some(SimpleDriver::ANGLES));
        row(&tname, "simple driver vs TORCS", &o, simple_torcs(&tname));
    }
    Ok(())
}
