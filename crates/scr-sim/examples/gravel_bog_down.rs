//! e-track-2's gravel (µ 0.6, rolling resistance 0.3, roughness 0.03 at
//! 4 m) driven by the spin-watching throttle of the public SCR client that
//! showed the off-road gap (`offroad_probe::SpinWatchingThrottle`, target
//! 100 km/h), entering at 40 km/h: the speed it settles at, smooth and
//! rough.
//!
//! `cargo run -p scr-sim --release --example gravel_bog_down`

use scr_proto::SensorFrame;
use scr_sim::bot::offroad_probe::SpinWatchingThrottle;
use scr_sim::car::fidelity::E_TRACK_2_ASPHALT;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::{Ground, RoughGround, Roughness, Surface};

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

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--help") {
        println!("usage: gravel_bog_down (prints a Markdown table)");
        return;
    }
    println!("| gravel | lowest speed (km/h) | mean speed, last 10 s (km/h) |");
    println!("| --- | ---: | ---: |");
    for (name, r) in [("smooth (roughness 0)", 0.0), ("rough (0.03 at 4 m)", 0.03)] {
        let (lowest, mean) = run(r);
        println!("| {name} | {lowest:.1} | {mean:.1} |");
    }
}
