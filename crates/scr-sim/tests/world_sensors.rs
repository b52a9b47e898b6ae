//! The simulation's SCR sensors and race rules against TORCS's scr_server:
//! the first message of a recorded session, the countdown, focus gating,
//! off-track readings, restarts and determinism.

use std::path::PathBuf;

use scr_proto::{Action, SensorFrame, Strictness};
use scr_sim::bot::SimpleDriver;
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation, Start};

fn shared(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/")).join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipping: {} not found", p.display());
        None
    }
}

fn sim(track: &str, config: SimConfig) -> Simulation {
    Simulation::new(Track::builtin(track).unwrap(), config)
}

fn frame(sim: &Simulation) -> SensorFrame {
    let mut f = SensorFrame::default();
    sim.sensors_into(&mut f);
    f
}

fn throttle() -> Action {
    Action {
        accel: 1.0,
        gear: 1,
        ..Action::default()
    }
}

#[test]
fn the_grid_message_matches_the_recorded_first_message() {
    let Some(path) = shared("scr-captures/sensors-first-200.txt") else {
        return;
    };
    let text = std::fs::read_to_string(path).unwrap();
    let torcs =
        SensorFrame::parse(text.lines().next().unwrap().as_bytes(), Strictness::Lenient).unwrap();
    let mut s = sim("e-track-2", SimConfig::default());
    s.set_angles(SimpleDriver::ANGLES);
    let ours = frame(&s);

    assert!(
        (ours.cur_lap_time - torcs.cur_lap_time).abs() < 1e-9,
        "{}",
        ours.cur_lap_time
    );
    assert!(
        (ours.angle - torcs.angle).abs() < 0.005,
        "angle {}",
        ours.angle
    );
    assert!(
        (ours.dist_from_start - torcs.dist_from_start).abs() < 0.1,
        "{}",
        ours.dist_from_start
    );
    assert!(
        (ours.track_pos - torcs.track_pos).abs() < 1e-3,
        "{}",
        ours.track_pos
    );
    assert!((ours.rpm - torcs.rpm).abs() < 0.01, "{}", ours.rpm);
    assert!((ours.z - torcs.z).abs() < 0.01, "{}", ours.z);
    assert!(ours.speed_x.abs() < 0.01 && ours.speed_y.abs() < 0.01);
    assert_eq!(
        (
            ours.damage,
            ours.dist_raced,
            ours.fuel,
            ours.gear,
            ours.last_lap_time,
            ours.race_pos
        ),
        (0.0, 0.0, 94.0, 0, 0.0, 1)
    );
    assert_eq!(ours.opponents, [200.0; 36]);
    assert_eq!(ours.focus, [-1.0; 5]);
    // TORCS's car sits yawed 0.163° after settling; ours is straight, so long
    // oblique rays differ by a few per cent.
    for (k, (o, t)) in ours.track.iter().zip(torcs.track).enumerate() {
        assert!((o - t).abs() <= 0.05 * t, "track[{k}]: ours {o}, TORCS {t}");
    }
    assert!((ours.track[0] - 4.0).abs() < 1e-3 && (ours.track[18] - 8.0).abs() < 1e-3);
}

#[test]
fn the_countdown_holds_the_car_for_49_ticks_in_neutral() {
    let mut s = sim("e-track-5", SimConfig::default());
    for k in 0..49 {
        let f = frame(&s);
        assert!(f.cur_lap_time < 0.0, "tick {k}: {}", f.cur_lap_time);
        assert_eq!(f.gear, 0);
        assert!(f.speed_x.abs() < 1e-6);
        s.step(&throttle());
    }
    let f = frame(&s);
    assert!((f.cur_lap_time - 0.018).abs() < 1e-9, "{}", f.cur_lap_time);
    let mut long_ticks = 0;
    for _ in 0..100 {
        let dt = s.step(&throttle()).dt;
        assert!(
            (dt - 0.020).abs() < 1e-12 || (dt - 0.022).abs() < 1e-12,
            "{dt}"
        );
        long_ticks += usize::from(dt > 0.021);
    }
    assert!(
        long_ticks > 0 && long_ticks < 100,
        "{long_ticks} ticks of 22 ms"
    );
    let f = frame(&s);
    assert_eq!(f.gear, 1);
    assert!(f.speed_x > 10.0, "{}", f.speed_x);
    assert!(f.dist_raced > 3.0, "{}", f.dist_raced);
}

#[test]
fn the_engine_revs_freely_in_neutral_during_the_countdown() {
    // TORCS: 942.478, 1100.33, 1263.95 … and the limiter within about 0.6 s.
    let mut s = sim("e-track-2", SimConfig::default());
    s.step(&throttle());
    let f = frame(&s);
    assert!(f.rpm > 1000.0 && f.rpm < 1300.0, "{}", f.rpm);
    for _ in 0..35 {
        s.step(&throttle());
    }
    assert!(frame(&s).rpm > 9000.0, "{}", frame(&s).rpm);
}

#[test]
fn focus_readings_come_at_most_once_per_simulated_second() {
    let mut s = sim(
        "e-track-2",
        SimConfig {
            countdown: false,
            ..SimConfig::default()
        },
    );
    let act = Action {
        focus: 30.0,
        ..throttle()
    };
    let mut times = Vec::new();
    for _ in 0..300 {
        s.step(&act);
        let f = frame(&s);
        if f.focus[0] >= 0.0 {
            assert!(
                f.focus.iter().all(|&v| v > 0.0 && v <= 200.0),
                "{:?}",
                f.focus
            );
            times.push(s.time());
        } else {
            assert_eq!(f.focus, [-1.0; 5]);
        }
    }
    assert!(times.len() >= 5 && times.len() <= 7, "{times:?}");
    for w in times.windows(2) {
        assert!(w[1] - w[0] >= 1.0 && w[1] - w[0] < 1.03, "{times:?}");
    }
    let outside = Action {
        focus: 120.0,
        ..throttle()
    };
    for _ in 0..100 {
        s.step(&outside);
        assert_eq!(frame(&s).focus, [-1.0; 5]);
    }
}

#[test]
fn off_the_asphalt_every_range_finder_reads_minus_one() {
    let width = Track::builtin("e-track-2").unwrap().width();
    let s = sim(
        "e-track-2",
        SimConfig {
            start: Start::At {
                dist: 300.0,
                offset: width / 2.0 + 1.0,
            },
            ..SimConfig::default()
        },
    );
    let f = frame(&s);
    assert!(f.track_pos > 1.0, "{}", f.track_pos);
    assert_eq!(f.track, [-1.0; 19]);
}

#[test]
fn meta_1_restarts_the_race_from_the_start() {
    let mut s = sim("e-track-2", SimConfig::default());
    for _ in 0..300 {
        s.step(&throttle());
    }
    assert!(frame(&s).dist_raced > 20.0);
    let outcome = s.step(&Action::restart());
    assert!(outcome.restarted);
    let f = frame(&s);
    assert!((f.cur_lap_time + 0.982).abs() < 1e-9, "{}", f.cur_lap_time);
    assert_eq!((f.dist_raced, f.gear), (0.0, 0));
    assert!((f.dist_from_start - 5355.5).abs() < 0.1);
}

#[test]
fn same_seed_same_run_bit_for_bit() {
    let run = |seed: u64| {
        let mut s = sim(
            "alpine-1",
            SimConfig {
                start: Start::Random { seed },
                ..SimConfig::default()
            },
        );
        let mut driver = SimpleDriver::new();
        s.set_angles(SimpleDriver::ANGLES);
        let mut f = SensorFrame::default();
        for _ in 0..600 {
            s.sensors_into(&mut f);
            s.step(&driver.drive(&f));
        }
        s.sensors_into(&mut f);
        f
    };
    let a = run(7);
    assert_eq!(format!("{a:?}"), format!("{:?}", run(7)));
    assert_ne!(a.dist_from_start, run(8).dist_from_start);
}

#[test]
fn random_starts_differ_from_restart_to_restart() {
    let mut s = sim(
        "forza",
        SimConfig {
            start: Start::Random { seed: 3 },
            ..SimConfig::default()
        },
    );
    let first = frame(&s).dist_from_start;
    s.step(&Action::restart());
    let second = frame(&s).dist_from_start;
    assert_ne!(first, second);
    s.reset(Start::Random { seed: 3 });
    assert_eq!(frame(&s).dist_from_start, first);
}

#[test]
fn a_car_driven_into_the_wall_stays_inside_the_barriers_and_takes_damage() {
    let track = Track::builtin("e-track-2").unwrap();
    let mut s = Simulation::new(
        track.clone(),
        SimConfig {
            start: Start::At {
                dist: 200.0,
                offset: 0.0,
            },
            countdown: false,
            ..SimConfig::default()
        },
    );
    let left = Action {
        accel: 1.0,
        steer: 0.3,
        gear: 1,
        ..Action::default()
    };
    let mut contacts = 0;
    for _ in 0..400 {
        contacts += s.step(&left).wall_contacts;
        let (x, y, _) = s.car().pose();
        let barrier = track.nearest_barrier(&track.locate(x, y, 0.0));
        assert!(
            barrier.distance > -0.5,
            "CG {:.2} m through the barrier",
            -barrier.distance
        );
    }
    assert!(contacts > 0);
    assert_eq!(u64::from(contacts), s.wall_contacts());
    assert!(s.car().damage() > 0.0);
}

#[test]
fn standing_still_past_the_lap_time_limit_eliminates_the_car() {
    // e-track-5: 84.5 s + 1621.7 m / 10 = 246.67 s.
    let mut s = sim("e-track-5", SimConfig::default());
    let brake = Action {
        brake: 1.0,
        ..Action::default()
    };
    let mut over_at = None;
    for _ in 0..13_000 {
        let o = s.step(&brake);
        if o.race_over {
            assert!(o.eliminated);
            over_at = Some(o.time);
            break;
        }
    }
    let t = over_at.expect("never eliminated");
    assert!((t - 246.67).abs() < 0.05, "{t}");
}

#[test]
fn rolling_starts_are_under_way_in_gear_below_the_bots_speed_and_seeded() {
    use scr_sim::bot::{Bot, BotConfig, LineKind};
    let track = Track::builtin("e-track-2").unwrap();
    let centre = Bot::with_config(
        &track,
        BotConfig {
            line: LineKind::Centre,
            ..BotConfig::default()
        },
    );
    let mut speeds = Vec::new();
    for seed in 0..20 {
        let mut s = sim(
            "e-track-2",
            SimConfig {
                start: Start::Rolling { seed },
                ..SimConfig::default()
            },
        );
        let f = frame(&s);
        assert!(f.cur_lap_time >= 0.0, "no countdown: {}", f.cur_lap_time);
        let allowed = centre.target_speed(f.dist_from_start) * 3.6;
        assert!(
            f.speed_x <= allowed + 1.0,
            "seed {seed}: {} km/h where the bot's profile allows {allowed}",
            f.speed_x
        );
        if f.speed_x > 60.0 {
            // In gear, the engine turning with the wheels below 80 % of the limiter
            // (9584 in SCR units).
            assert!(
                f.gear >= 1 && f.rpm > 2000.0 && f.rpm <= 0.8 * 9584.0 + 1.0,
                "seed {seed}: gear {} at {} rpm, {} km/h",
                f.gear,
                f.rpm,
                f.speed_x
            );
            // Held straight with the throttle open, the car stays under way.
            let go = Action {
                accel: 1.0,
                gear: f.gear,
                ..Action::default()
            };
            for _ in 0..25 {
                s.step(&go);
            }
            let later = frame(&s).speed_x;
            assert!(
                later > 0.8 * f.speed_x,
                "seed {seed}: {} → {later} km/h",
                f.speed_x
            );
        }
        speeds.push(f.speed_x);
    }
    assert!(
        speeds.iter().filter(|&&v| v > 100.0).count() >= 3,
        "{speeds:?}"
    );
    assert!(
        speeds.iter().filter(|&&v| v < 50.0).count() >= 3,
        "{speeds:?}"
    );
    // The same seed, the same start, speed included.
    let start = |seed| {
        let s = sim(
            "e-track-2",
            SimConfig {
                start: Start::Rolling { seed },
                ..SimConfig::default()
            },
        );
        let f = frame(&s);
        (f.dist_from_start, f.speed_x)
    };
    assert_eq!(start(5), start(5));
    assert_ne!(start(5), start(6));
}
