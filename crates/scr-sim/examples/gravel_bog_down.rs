//! e-track-2's gravel (µ 0.6, rolling resistance 0.3, roughness 0.03 at
//! 4 m) and the public SCR client that showed the off-road gap (snakeoil's
//! `drive_example`, target 100 km/h). First on a flat straight strip of
//! that gravel, entering at 40 km/h with its spin-watching throttle
//! (`snakeoil::SpinWatchingThrottle`): the speed it settles at, smooth and
//! rough. Then the whole client racing e-track-2 from the grid into turn
//! 12b, the 20 m hairpin whose outside is a gravel trap, where TORCS's car
//! sinks to about 10 km/h: how long it stays below 15 km/h there with the
//! throttle at 0.7 or more, as the track is and with its roughness removed.
//!
//! `cargo run -p scr-sim --release --example gravel_bog_down`

use scr_proto::SensorFrame;
use scr_sim::bot::snakeoil::{SnakeoilExample, SpinWatchingThrottle};
use scr_sim::car::fidelity::E_TRACK_2_ASPHALT;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::{Ground, RoughGround, Roughness, Surface};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// 12 m of e-track-2 asphalt along +x, then gravel.
struct Strip(RoughGround);

impl Ground for Strip {
    fn surface_at(&self, x: f64, y: f64) -> Surface {
        if x < 12.0 {
            E_TRACK_2_ASPHALT
        } else {
            self.0.surface_at(x - 12.0, y)
        }
    }
}

/// 30 s on the strip: (lowest speed after 25 m of gravel, mean speed over
/// the last 10 s).
fn run(roughness: f64) -> (f64, f64) {
    let gravel = Surface {
        friction: 0.6,
        rolling_resistance: 0.3,
        height: 0.0,
        roughness: 0.0,
    };
    let ground = Strip(RoughGround {
        surface: gravel,
        roughness: Roughness::from_file(roughness, 4.0),
    });
    let mut car = Car::new(CarParams::trb1(), 0.0, 2.3, 0.0);
    let mut client = SpinWatchingThrottle {
        target: 100.0,
        accel: 0.0,
    };
    let (mut lowest, mut sum, mut n) = (f64::INFINITY, 0.0, 0);
    for k in 0..1500 {
        let s = *car.state();
        let frame = SensorFrame {
            speed_x: car.speed_x_kmh(),
            wheel_spin_vel: car.wheel_spin_vel(),
            ..SensorFrame::default()
        };
        let (accel, gear) = client.update(&frame);
        // Hold the heading and the line (the probe's steering law).
        let steer = -10.0 * s.yaw / std::f64::consts::PI - 0.05 * (s.y - 2.3);
        let controls = Controls {
            accel,
            gear,
            steer,
            ..Controls::default()
        };
        car.step_control(&controls, &ground, 0.020);
        if s.x > 37.0 {
            lowest = lowest.min(frame.speed_x);
        }
        if k >= 1000 {
            sum += frame.speed_x;
            n += 1;
        }
    }
    (lowest, sum / n as f64)
}

/// The client's race into turn 12b: (seconds in turn 12b below 15 km/h at
/// throttle ≥ 0.7, their mean speed, throttle and SCR rpm, the lowest
/// speed among them, whether all were in 1st gear on the gravel).
fn turn_12b(track: Track) -> (f64, f64, f64, f64, f64, bool) {
    let mut sim = Simulation::new(track, SimConfig::default());
    let mut client = SnakeoilExample::default();
    let mut frame = SensorFrame::default();
    let (mut seconds, mut speed, mut accel, mut rpm, mut n) = (0.0, 0.0, 0.0, 0.0, 0);
    let (mut lowest, mut first_on_gravel) = (f64::INFINITY, true);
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
            accel += action.accel;
            rpm += frame.rpm;
            n += 1;
            lowest = lowest.min(frame.speed_x);
            first_on_gravel &= frame.gear == 1 && under.rolling_resistance == 0.3;
        }
    }
    let n = f64::from(n.max(1));
    (
        seconds,
        speed / n,
        accel / n,
        rpm / n,
        lowest,
        first_on_gravel,
    )
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--help") {
        println!("usage: gravel_bog_down (prints two Markdown tables)");
        return;
    }
    println!("| gravel | lowest speed (km/h) | mean speed, last 10 s (km/h) |");
    println!("| --- | ---: | ---: |");
    for (name, r) in [("smooth (roughness 0)", 0.0), ("rough (0.03 at 4 m)", 0.03)] {
        let (lowest, mean) = run(r);
        println!("| {name} | {lowest:.1} | {mean:.1} |");
    }
    println!();
    println!(
        "| e-track-2, turn 12b | s below 15 km/h at throttle ≥ 0.7 | mean speed (km/h) | mean throttle | mean SCR rpm | lowest (km/h) | all in 1st on gravel |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | --- |");
    let track = Track::builtin("e-track-2").expect("a built-in track");
    let mut no_gravel_roughness = track.data().clone();
    let mut smooth = track.data().clone();
    for (name, m) in no_gravel_roughness.surfaces.iter_mut() {
        if name.contains("gravel") {
            m.roughness = 0.0;
        }
    }
    for m in smooth.surfaces.values_mut() {
        m.roughness = 0.0;
    }
    for (name, t) in [
        ("as the track is", track.clone()),
        (
            "gravel smooth",
            Track::from_data(no_gravel_roughness).expect("valid"),
        ),
        (
            "every surface smooth",
            Track::from_data(smooth).expect("valid"),
        ),
    ] {
        let (s, v, a, rpm, lowest, first) = turn_12b(t);
        println!("| {name} | {s:.1} | {v:.1} | {a:.2} | {rpm:.0} | {lowest:.1} | {first} |");
    }
}
