//! The off-road probe of `torcs-reference/offroad-grass-e-track-2.csv`,
//! driven here with its exact control law on e-track-2, against TORCS's
//! recording (when `../shared/torcs-reference` is present): the mean
//! acceleration on the grass within 3 %, the rear wheels' tick-to-tick spin
//! change and the spread of `z` within 25 %. The same figures come out of
//! `cargo run -p scr-sim --release --example offroad_probe`.

use std::path::PathBuf;

use scr_proto::SensorFrame;
use scr_sim::bot::offroad_probe::{self, PhaseFigures, ProbePhase, ProbeTick};
use scr_sim::bot::snakeoil::{SnakeoilExample, SpinWatchingThrottle};
use scr_sim::car::fidelity::E_TRACK_2_ASPHALT;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::{Ground, RoughGround, Roughness, Surface};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

fn recording() -> Option<Vec<ProbeTick>> {
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/torcs-reference/offroad-grass-e-track-2.csv"
    ));
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("skipping: {} not found", path.display());
        return None;
    };
    Some(offroad_probe::read_recording(&text, &path.display().to_string()).unwrap())
}

fn run(track: Track) -> Vec<ProbeTick> {
    let mut sim = Simulation::new(track, SimConfig::default());
    let mut frame = SensorFrame::default();
    let mut ticks = Vec::new();
    for _ in 0..5000 {
        sim.sensors_into(&mut frame);
        let Some(action) = offroad_probe::drive(&frame) else {
            return ticks;
        };
        ticks.extend(ProbeTick::of(&frame));
        sim.step(&action);
    }
    panic!("the probe never reached distRaced 580 m");
}

fn figures(ticks: &[ProbeTick], phase: ProbePhase) -> PhaseFigures {
    offroad_probe::phase_figures(ticks, phase).expect("the phase has ticks")
}

fn e_track_2() -> Track {
    Track::builtin("e-track-2").unwrap()
}

#[test]
fn the_grass_probe_matches_torcs() {
    let Some(torcs) = recording() else { return };
    let ours = run(e_track_2());
    for phase in [ProbePhase::Coast, ProbePhase::Throttle] {
        let (o, t) = (figures(&ours, phase), figures(&torcs, phase));
        let ratio = o.mean_accel / t.mean_accel;
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "{phase:?} mean accel {o:?} vs {t:?}"
        );
        let ratio = o.z_spread / t.z_spread;
        assert!(
            (ratio - 1.0).abs() < 0.25,
            "{phase:?} z spread {o:?} vs {t:?}"
        );
    }
    // Under drive the load noise shows in the rear wheels' spin.
    let (o, t) = (
        figures(&ours, ProbePhase::Throttle),
        figures(&torcs, ProbePhase::Throttle),
    );
    let ratio = o.rear_spin_step / t.rear_spin_step;
    assert!(
        (ratio - 1.0).abs() < 0.25,
        "rear spin change {o:?} vs {t:?}"
    );
    let ratio = o.spin_difference_spread / t.spin_difference_spread;
    assert!(
        (ratio - 1.0).abs() < 0.25,
        "spin difference spread {o:?} vs {t:?}"
    );
}

#[test]
fn the_control_law_is_the_recorded_one() {
    // TORCS's actions answer its own sensors: the law must give them back.
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/torcs-reference/offroad-grass-e-track-2.csv"
    ));
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("skipping: {} not found", path.display());
        return;
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (d, v, tp, a, acc, gear, steer) = (
        col("distRaced"),
        col("speedX"),
        col("trackPos"),
        col("angle"),
        col("accel"),
        col("gearcmd"),
        col("steer"),
    );
    let mut checked = 0;
    for line in lines {
        let f: Vec<f64> = line
            .split(',')
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        let get = |c: usize| f[c - 1];
        let frame = SensorFrame {
            dist_raced: get(d),
            speed_x: get(v),
            track_pos: get(tp),
            angle: get(a),
            ..SensorFrame::default()
        };
        let Some(action) = offroad_probe::drive(&frame) else {
            continue;
        };
        assert_eq!(action.accel, get(acc), "{line}");
        assert_eq!(action.gear, get(gear) as i32, "{line}");
        assert!((action.steer - get(steer)).abs() < 2e-3, "{line}");
        checked += 1;
    }
    assert!(checked > 1000);
}

#[test]
fn roughness_shakes_the_rear_wheels_and_the_ride_height_deterministically() {
    let mut smooth = e_track_2().data().clone();
    for m in smooth.surfaces.values_mut() {
        m.roughness = 0.0;
    }
    let rough = run(e_track_2());
    let flat = run(Track::from_data(smooth).unwrap());
    let (r, f) = (
        figures(&rough, ProbePhase::Throttle),
        figures(&flat, ProbePhase::Throttle),
    );
    assert!(r.rear_spin_step > 4.0 * f.rear_spin_step, "{r:?} vs {f:?}");
    assert!(r.z_spread > 2.0 * f.z_spread, "{r:?} vs {f:?}");
    // The mean forces stay what they were.
    assert!(
        (r.mean_accel / f.mean_accel - 1.0).abs() < 0.03,
        "{r:?} vs {f:?}"
    );
    assert_eq!(run(e_track_2()), rough, "the same run twice");
}

/// e-track-2's gravel after 12 m of its asphalt, for the gravel test.
struct GravelStrip(RoughGround);

impl Ground for GravelStrip {
    fn surface_at(&self, x: f64, y: f64) -> Surface {
        if x < 12.0 {
            E_TRACK_2_ASPHALT
        } else {
            self.0.surface_at(x - 12.0, y)
        }
    }
}

/// Mean speedX over the last 10 of 30 s with the spin-watching client.
fn gravel_speed(roughness: f64) -> f64 {
    let ground = GravelStrip(RoughGround {
        surface: Surface {
            friction: 0.6,
            rolling_resistance: 0.3,
            height: 0.0,
            roughness: 0.0,
        },
        roughness: Roughness::from_file(roughness, 4.0),
    });
    let mut car = Car::new(CarParams::trb1(), 0.0, 2.3, 0.0);
    let mut client = SpinWatchingThrottle {
        target: 100.0,
        accel: 0.0,
    };
    let mut sum = 0.0;
    for k in 0..1500 {
        let s = *car.state();
        let frame = SensorFrame {
            speed_x: car.speed_x_kmh(),
            wheel_spin_vel: car.wheel_spin_vel(),
            ..SensorFrame::default()
        };
        let (accel, gear) = client.update(&frame);
        let steer = -10.0 * s.yaw / std::f64::consts::PI - 0.05 * (s.y - 2.3);
        let c = Controls {
            accel,
            gear,
            steer,
            ..Controls::default()
        };
        car.step_control(&c, &ground, 0.020);
        if k >= 1000 {
            sum += frame.speed_x;
        }
    }
    sum / 500.0
}

#[test]
fn gravel_roughness_bogs_a_spin_watching_client_down() {
    // The 4 m waves of e-track-2's gravel shake the rear wheels' spin; a
    // client that cuts the throttle on rear spin settles far slower than on
    // smooth gravel of the same friction and rolling resistance.
    let (smooth, rough) = (gravel_speed(0.0), gravel_speed(0.03));
    assert!(smooth > 35.0, "smooth gravel {smooth:.1} km/h");
    assert!(
        rough < 0.85 * smooth,
        "rough {rough:.1} vs smooth {smooth:.1} km/h"
    );
}

/// What snakeoil's example client does in turn 12b of e-track-2, the 20 m
/// hairpin whose outside is a gravel trap: the ticks it spends there below
/// 15 km/h with the throttle at 0.7 or more (TORCS's car sinks to about
/// 10 km/h there at throttle 0.8–1.0 in 1st near SCR rpm 1400).
#[derive(Debug)]
struct BogDown {
    seconds: f64,
    mean_speed: f64,
    mean_rpm: f64,
    all_in_first_on_gravel: bool,
}

fn bog_down_in_turn_12b(track: Track) -> BogDown {
    let mut sim = Simulation::new(track, SimConfig::default());
    let mut client = SnakeoilExample::default();
    let mut frame = SensorFrame::default();
    let (mut seconds, mut speed, mut rpm, mut n) = (0.0, 0.0, 0.0, 0);
    let mut all_in_first_on_gravel = true;
    for _ in 0..9000 {
        sim.sensors_into(&mut frame);
        let action = client.drive(&frame);
        let segment = sim.track().segment_name(sim.location().segment);
        if segment == "turn 12c" {
            break;
        }
        let bogged = segment.starts_with("turn 12b") && frame.speed_x < 15.0 && action.accel >= 0.7;
        let (x, y, _) = sim.car().pose();
        let under = sim.track().surface_at(x, y);
        let dt = sim.step(&action).dt;
        if bogged {
            seconds += dt;
            speed += frame.speed_x;
            rpm += frame.rpm;
            n += 1;
            all_in_first_on_gravel &= frame.gear == 1 && under.rolling_resistance == 0.3;
        }
    }
    let n = f64::from(n.max(1));
    BogDown {
        seconds,
        mean_speed: speed / n,
        mean_rpm: rpm / n,
        all_in_first_on_gravel,
    }
}

#[test]
fn snakeoil_bogs_down_in_turn_12b_gravel_as_in_torcs() {
    // On a straight strip of the same gravel the client holds 30 km/h and
    // more (above); in the hairpin's trap the car crabs through the rough
    // gravel, uphill, steering back to the road, and sinks as TORCS's does.
    let b = bog_down_in_turn_12b(e_track_2());
    assert!(b.seconds >= 3.0, "{b:?}");
    assert!((5.0..15.0).contains(&b.mean_speed), "{b:?}");
    assert!((1000.0..2000.0).contains(&b.mean_rpm), "{b:?}");
    assert!(b.all_in_first_on_gravel, "{b:?}");
    // The roughness is part of it: with smooth gravel the spin rule trips
    // far less and the car leaves the trap above 15 km/h.
    let mut smooth_gravel = e_track_2().data().clone();
    for (name, m) in smooth_gravel.surfaces.iter_mut() {
        if name.contains("gravel") {
            m.roughness = 0.0;
        }
    }
    let smooth = bog_down_in_turn_12b(Track::from_data(smooth_gravel).unwrap());
    assert!(smooth.seconds < 0.5 * b.seconds, "{smooth:?} vs {b:?}");
}
