//! Lap times of the reference drivers against TORCS. Targets, not tolerances
//! to loosen: the built-in bot within 10 % of berniw's best lap, the simple
//! documented driver within ±10 % of its own TORCS flying lap, both without
//! leaving the track.

use scr_proto::{Action, SensorFrame};
use scr_sim::bot::{Bot, SimpleDriver};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// What a race of `laps` laps from the grid gave.
struct Race {
    laps: Vec<f64>,
    max_track_pos: f64,
    damage: f64,
}

fn race(
    track: &Track,
    laps: u32,
    angles: [f64; 19],
    mut drive: impl FnMut(&SensorFrame) -> Action,
) -> Race {
    let config = SimConfig {
        laps: Some(laps),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    sim.set_angles(angles);
    let mut f = SensorFrame::default();
    let mut max_track_pos = 0.0f64;
    let limit = 150.0 + 200.0 * f64::from(laps);
    while sim.laps_completed() < laps && sim.time() < limit {
        sim.sensors_into(&mut f);
        max_track_pos = max_track_pos.max(f.track_pos.abs());
        sim.step(&drive(&f));
    }
    Race {
        laps: sim.lap_times().to_vec(),
        max_track_pos,
        damage: sim.car().damage(),
    }
}

fn bot_best_lap(name: &str, berniw: f64) {
    let track = Track::builtin(name).unwrap();
    let mut bot = Bot::new(&track);
    let r = race(&track, 2, scr_proto::SERVER_DEFAULT_ANGLES, |f| {
        bot.drive(f)
    });
    assert_eq!(r.laps.len(), 2, "{name}: laps {:?}", r.laps);
    let flying = r.laps[1];
    assert!(
        flying <= 1.10 * berniw,
        "{name}: bot {flying:.2} s vs berniw {berniw} s"
    );
    assert!(
        flying >= 0.85 * berniw,
        "{name}: bot {flying:.2} s is implausibly fast"
    );
    assert!(
        r.max_track_pos < 1.2,
        "{name}: |trackPos| reached {}",
        r.max_track_pos
    );
    assert_eq!(r.damage, 0.0, "{name}: the bot hit a barrier");
}

#[test]
fn bot_e_track_2_within_10_percent_of_berniw() {
    bot_best_lap("e-track-2", 119.544);
}

#[test]
fn bot_e_track_5_within_10_percent_of_berniw() {
    bot_best_lap("e-track-5", 31.364);
}

#[test]
fn bot_alpine_1_within_10_percent_of_berniw() {
    bot_best_lap("alpine-1", 132.372);
}

#[test]
fn bot_forza_within_10_percent_of_berniw() {
    bot_best_lap("forza", 90.762);
}

fn simple_driver_flying_lap(name: &str, torcs: f64) {
    let track = Track::builtin(name).unwrap();
    let mut driver = SimpleDriver::new();
    let r = race(&track, 2, SimpleDriver::ANGLES, |f| driver.drive(f));
    assert_eq!(r.laps.len(), 2, "{name}: laps {:?}", r.laps);
    let flying = r.laps[1];
    assert!(
        (flying / torcs - 1.0).abs() <= 0.10,
        "{name}: ours {flying:.3} s vs TORCS {torcs} s"
    );
    assert!(
        r.max_track_pos < 1.0,
        "{name}: left the track (|trackPos| {})",
        r.max_track_pos
    );
    assert_eq!(r.damage, 0.0, "{name}");
}

#[test]
fn simple_driver_e_track_2_flying_lap_within_10_percent_of_torcs() {
    simple_driver_flying_lap("e-track-2", 149.754);
}

#[test]
fn simple_driver_e_track_5_flying_lap_within_10_percent_of_torcs() {
    simple_driver_flying_lap("e-track-5", 41.630);
}

#[test]
fn the_lap_time_in_the_sensors_is_the_lap_the_world_timed() {
    let track = Track::builtin("e-track-5").unwrap();
    let mut driver = SimpleDriver::new();
    let config = SimConfig {
        laps: Some(2),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(track.clone(), config);
    sim.set_angles(SimpleDriver::ANGLES);
    let mut f = SensorFrame::default();
    let mut crossing = None;
    while sim.laps_completed() < 1 && sim.time() < 200.0 {
        sim.sensors_into(&mut f);
        let o = sim.step(&driver.drive(&f));
        if let Some(t) = o.lap_time {
            crossing = Some(t);
        }
    }
    let lap = crossing.expect("no lap");
    sim.sensors_into(&mut f);
    assert_eq!(f.last_lap_time, lap);
    // The lap start is a float, as in TORCS: about 1e-5 s of jitter.
    assert!(
        f.cur_lap_time > -1e-4 && f.cur_lap_time < 0.03,
        "{}",
        f.cur_lap_time
    );
    // The first timed lap runs from the grid, 25 m before the line.
    assert!(
        (f.dist_raced - (track.length() + 25.0)).abs() < 3.0,
        "{}",
        f.dist_raced
    );
}
