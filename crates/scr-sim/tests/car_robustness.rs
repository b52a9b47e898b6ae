//! The car stays finite and within TORCS's limits under abusive driving, on
//! grip and on grass, and feels the slope of the ground.

use scr_sim::car::fidelity::FORZA_ROAD;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::{FlatGround, Ground, Surface};

/// e-track-2's grass: µ 0.4, rolling resistance 0.06.
const GRASS: Surface = Surface {
    friction: 0.4,
    rolling_resistance: 0.06,
    height: 0.0,
    roughness: 0.0,
};

/// A deterministic, jumpy control sequence: full-lock steering reversals,
/// brake and throttle together, gear requests across the whole range
/// (reverse at speed included) and clutch stabs.
fn abusive(k: usize, seed: u64) -> Controls {
    let h = |salt: u64| {
        let x = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ seed.wrapping_mul(0xBF58_476D_1CE4_E5B9)
            ^ salt;
        let x = (x ^ (x >> 31)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((x ^ (x >> 29)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let phase = (k / 40) as u64;
    Controls {
        accel: if phase.is_multiple_of(3) { 1.0 } else { h(1) },
        brake: if phase % 5 == 4 { 1.0 } else { 0.2 * h(2) },
        steer: if phase.is_multiple_of(2) { 1.0 } else { -1.0 } * h(3).sqrt(),
        gear: (h(4) * 9.0) as i32 - 2,
        clutch: if h(5) < 0.1 { 1.0 } else { 0.0 },
    }
}

fn assert_sane(car: &Car, context: &str) {
    let s = car.state();
    let values = [
        s.x,
        s.y,
        s.yaw,
        s.vx,
        s.vy,
        s.vz,
        s.yaw_rate,
        s.engine_omega,
        s.fuel,
        s.z,
    ];
    assert!(
        values.iter().all(|v| v.is_finite()),
        "{context}: non-finite state {s:?}"
    );
    assert!(
        s.wheel_spin.iter().all(|w| w.is_finite()),
        "{context}: wheel spin {s:?}"
    );
    assert!(
        s.yaw_rate.abs() <= 9.0,
        "{context}: yaw rate {}",
        s.yaw_rate
    );
    assert!(car.rpm() <= 10_472.0 + 1e-6, "{context}: rpm {}", car.rpm());
    assert!(
        car.speed_x_kmh().abs() < 400.0,
        "{context}: speed {}",
        car.speed_x_kmh()
    );
    assert!(
        s.wheel_load.iter().all(|f| *f >= 0.0),
        "{context}: loads {:?}",
        s.wheel_load
    );
    assert!((-1.0..=6.0).contains(&f64::from(s.gear)));
}

#[test]
fn abusive_driving_stays_finite_and_within_limits() {
    for (name, surface) in [("asphalt", FORZA_ROAD), ("grass", GRASS)] {
        for seed in 0..4 {
            let ground = FlatGround(surface);
            let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
            for k in 0..1500 {
                car.step_control(&abusive(k, seed), &ground, 0.020);
                assert_sane(&car, &format!("{name}, seed {seed}, tick {k}"));
            }
        }
    }
}

#[test]
fn grass_gives_less_grip_and_more_drag_than_asphalt() {
    let launch = |surface: Surface| {
        let ground = FlatGround(surface);
        let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
        for _ in 0..150 {
            let c = Controls {
                accel: 1.0,
                gear: 1,
                ..Controls::default()
            };
            car.step_control(&c, &ground, 0.020);
        }
        car.speed_x_kmh()
    };
    assert!(launch(GRASS) < 0.8 * launch(FORZA_ROAD));
}

/// A plane rising along +x with grade `grade`.
struct Incline {
    grade: f64,
}

impl Ground for Incline {
    fn surface_at(&self, x: f64, _y: f64) -> Surface {
        Surface {
            height: self.grade * x,
            ..FORZA_ROAD
        }
    }
}

#[test]
fn an_uphill_grade_slows_a_coasting_car_by_about_g_times_the_grade() {
    let coast = |ground: &dyn Fn(&mut Car)| {
        let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
        // Give the car speed instantly through a short launch on the flat.
        let flat = FlatGround(FORZA_ROAD);
        while car.speed_x_kmh() < 100.0 {
            let gear = if car.rpm() >= 9500.0 {
                car.gear() + 1
            } else {
                car.gear().max(1)
            };
            car.step_control(
                &Controls {
                    accel: 1.0,
                    gear,
                    ..Controls::default()
                },
                &flat,
                0.020,
            );
        }
        let v0 = car.speed_x_kmh() / 3.6;
        ground(&mut car);
        v0 - car.speed_x_kmh() / 3.6
    };
    let neutral = Controls {
        gear: 0,
        ..Controls::default()
    };
    let seconds = 2.0;
    let steps = (seconds / 0.020) as usize;
    let flat_loss = coast(&|car| {
        for _ in 0..steps {
            car.step_control(&neutral, &FlatGround(FORZA_ROAD), 0.020);
        }
    });
    let hill_loss = coast(&|car| {
        for _ in 0..steps {
            car.step_control(&neutral, &Incline { grade: 0.05 }, 0.020);
        }
    });
    let extra = (hill_loss - flat_loss) / seconds;
    let expected = 9.80665 * 0.05;
    assert!(
        (extra - expected).abs() < 0.1 * expected,
        "extra deceleration {extra}, want {expected}"
    );
}
