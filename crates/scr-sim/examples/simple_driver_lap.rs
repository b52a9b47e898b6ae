//! The simple documented SCR driver of the TORCS reference runs, as an SCR
//! client of the in-process simulator: a 2-lap race from the grid, printing
//! both lap times next to TORCS's.
//!
//! `cargo run -p scr-sim --release --example simple_driver_lap -- [track name or TORCS .xml]`

use scr_proto::SensorFrame;
use scr_sim::bot::SimpleDriver;
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// TORCS's lap times for this driver (standing lap, flying lap), s.
fn torcs_laps(track: &str) -> Option<(f64, f64)> {
    match track {
        "e-track-2" => Some((172.750, 149.754)),
        "e-track-5" => Some((46.190, 41.630)),
        _ => None,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "e-track-2".to_owned());
    let track = if name.ends_with(".xml") {
        Track::from_torcs_xml(&name)?
    } else {
        Track::builtin(&name)?
    };
    let name = track.name().to_owned();
    let config = SimConfig {
        laps: Some(2),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track, config);
    sim.set_angles(SimpleDriver::ANGLES);
    let mut driver = SimpleDriver::new();
    let mut frame = SensorFrame::default();
    let (mut max_pos, mut vmax) = (0.0f64, 0.0f64);
    loop {
        sim.sensors_into(&mut frame);
        if sim.laps_completed() >= 1 {
            max_pos = max_pos.max(frame.track_pos.abs());
            vmax = vmax.max(frame.speed_x);
        }
        let outcome = sim.step(&driver.drive(&frame));
        if outcome.race_over || sim.laps_completed() >= 2 || sim.time() > 600.0 {
            break;
        }
    }
    let laps = sim.lap_times();
    println!("track {name}: laps {laps:?}");
    println!(
        "lap 2: max |trackPos| {max_pos:.3}, vmax {vmax:.1} km/h, damage {}, wall contacts {}, off track {:.2} s",
        sim.car().damage(),
        sim.wall_contacts(),
        sim.time_off_track()
    );
    if let (Some((l1, l2)), [o1, o2, ..]) = (torcs_laps(&name), laps) {
        println!("| lap | ours (s) | TORCS (s) | ratio |");
        println!("| standing | {o1:.3} | {l1:.3} | {:.3} |", o1 / l1);
        println!("| flying | {o2:.3} | {l2:.3} | {:.3} |", o2 / l2);
    }
    Ok(())
}
