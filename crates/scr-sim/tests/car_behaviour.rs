//! The car's behaviour as the SCR sensors show it: the rest state, the start
//! sequence, gears, steering, fuel, and determinism.

use scr_sim::car::fidelity::FORZA_ROAD;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::FlatGround;

const GROUND: FlatGround = FlatGround(FORZA_ROAD);

fn new_car() -> Car {
    Car::new(CarParams::trb1(), 0.0, 0.0, 0.0)
}

fn run(car: &mut Car, controls: Controls, seconds: f64) {
    for _ in 0..(seconds / 0.020).round() as usize {
        car.step_control(&controls, &GROUND, 0.020);
    }
}

const FULL: Controls = Controls {
    accel: 1.0,
    brake: 0.0,
    steer: 0.0,
    gear: 1,
    clutch: 0.0,
};

#[test]
fn a_car_at_rest_reads_like_the_recorded_grid() {
    let mut car = new_car();
    run(
        &mut car,
        Controls {
            brake: 1.0,
            gear: 0,
            ..Controls::default()
        },
        1.0,
    );
    // Recorded at the grid: z 0.345256, rpm 942.478, fuel 94, gear 0.
    assert!((car.z() - 0.3453).abs() < 0.002, "z {}", car.z());
    assert!((car.rpm() - 942.478).abs() < 0.01, "rpm {}", car.rpm());
    assert!(car.speed_x_kmh().abs() < 0.1 && car.speed_y_kmh().abs() < 0.1);
    assert_eq!(car.gear(), 0);
    assert!((car.fuel() - 94.0).abs() < 1e-9);
    assert_eq!(car.damage(), 0.0);
}

#[test]
fn the_engine_revs_to_the_limiter_in_pre_start_and_the_car_stays_put() {
    let mut car = new_car();
    let mut peak: f64 = 0.0;
    for _ in 0..400 {
        car.substep_frozen(&FULL);
        peak = peak.max(car.rpm());
    }
    // TORCS: 942 → 9583.95 within about 0.6 s, gear forced to neutral.
    assert!(car.rpm() > 9000.0, "rpm after 0.8 s {}", car.rpm());
    assert!(peak < 9584.0 * 1.01, "peak {peak}");
    assert_eq!(car.gear(), 0);
    assert_eq!(car.pose(), (0.0, 0.0, 0.0));
}

#[test]
fn gear_one_engages_at_once_but_drives_only_after_the_shift_time() {
    let mut car = new_car();
    // As in TORCS, the first tick still carries the pre-start answer (accel 0).
    car.step_control(&Controls { accel: 0.0, ..FULL }, &GROUND, 0.020);
    assert_eq!(car.gear(), 1);
    assert!(car.is_shifting());
    run(&mut car, FULL, 0.12);
    // TORCS: no motion before 0.198 s.
    assert!(
        car.speed_x_kmh().abs() < 0.1,
        "moving at 0.14 s: {}",
        car.speed_x_kmh()
    );
    run(&mut car, FULL, 0.12);
    assert!(
        car.speed_x_kmh() > 0.5,
        "still at 0.26 s: {}",
        car.speed_x_kmh()
    );
    assert!(!car.is_shifting());
}

#[test]
fn in_gear_the_engine_follows_the_rear_wheels() {
    let mut car = new_car();
    run(&mut car, FULL, 2.0);
    let w = car.wheel_spin_vel();
    let rear = 0.5 * (w[2] + w[3]);
    assert!(
        (car.rpm() / 10.0 - 13.5 * rear).abs() < 1.0,
        "rpm {} rear {rear}",
        car.rpm()
    );
    // Drive slip: the driven rear wheels turn faster than the front ones.
    assert!(w[2] > w[0] && w[3] > w[1], "spins {w:?}");
}

#[test]
fn the_limiter_holds_the_engine_at_about_9584_in_first() {
    let mut car = new_car();
    let (mut peak, mut sum, mut n): (f64, f64, u32) = (0.0, 0.0, 0);
    for k in 0..500 {
        car.step_control(&FULL, &GROUND, 0.020);
        peak = peak.max(car.rpm());
        if k >= 450 {
            sum += car.rpm();
            n += 1;
        }
    }
    // The cut alternates with full torque, so a spinning wheel can carry the
    // engine past the limiter for a step, never past revs max (10 472).
    let mean = sum / f64::from(n);
    assert!(peak <= 10_472.0, "peak rpm {peak}");
    assert!(
        (9000.0..=9800.0).contains(&mean),
        "mean rpm at the limiter {mean}"
    );
    assert!(
        car.speed_x_kmh() < 84.5,
        "1st gear tops out at 83.7 km/h: {}",
        car.speed_x_kmh()
    );
}

#[test]
fn positive_steer_turns_left_and_negative_right() {
    for (steer, sign) in [(0.3, 1.0), (-0.3, -1.0)] {
        let mut car = new_car();
        run(&mut car, FULL, 3.0);
        run(
            &mut car,
            Controls {
                steer,
                accel: 0.3,
                ..FULL
            },
            1.0,
        );
        let (_, y, yaw) = car.pose();
        assert!(
            yaw * sign > 0.1 && y * sign > 0.0,
            "steer {steer}: yaw {yaw} y {y}"
        );
        assert!(car.state().yaw_rate * sign > 0.0);
    }
}

#[test]
fn reverse_gear_drives_backwards() {
    let mut car = new_car();
    run(
        &mut car,
        Controls {
            gear: -1,
            accel: 0.5,
            ..FULL
        },
        2.0,
    );
    assert_eq!(car.gear(), -1);
    assert!(car.speed_x_kmh() < -5.0, "speedX {}", car.speed_x_kmh());
}

#[test]
fn gears_outside_minus_one_to_six_are_ignored() {
    let mut car = new_car();
    run(&mut car, Controls { gear: 7, ..FULL }, 0.2);
    assert_eq!(car.gear(), 0);
    run(&mut car, Controls { gear: -5, ..FULL }, 0.2);
    assert_eq!(car.gear(), 0);
}

#[test]
fn an_empty_tank_stops_the_engine() {
    let params = CarParams {
        initial_fuel: 0.001,
        ..CarParams::trb1()
    };
    let mut car = Car::new(params, 0.0, 0.0, 0.0);
    run(&mut car, FULL, 3.0);
    assert_eq!(car.fuel(), 0.0);
    assert_eq!(car.rpm(), 0.0);
    let v = car.speed_x_kmh();
    run(&mut car, FULL, 1.0);
    assert!(car.speed_x_kmh() <= v, "no drive without fuel");
}

#[test]
fn nan_controls_act_as_zero() {
    let mut a = new_car();
    let mut b = new_car();
    run(
        &mut a,
        Controls {
            accel: f64::NAN,
            brake: f64::NAN,
            steer: f64::NAN,
            clutch: f64::NAN,
            gear: 1,
        },
        1.0,
    );
    run(
        &mut b,
        Controls {
            accel: 0.0,
            brake: 0.0,
            steer: 0.0,
            clutch: 0.0,
            gear: 1,
        },
        1.0,
    );
    assert_eq!(a.state(), b.state());
}

#[test]
fn a_control_step_is_its_physics_substeps() {
    let mut a = new_car();
    let mut b = new_car();
    let c = Controls { steer: 0.2, ..FULL };
    for _ in 0..50 {
        a.step_control(&c, &GROUND, 0.022);
        for _ in 0..11 {
            b.substep(&c, &GROUND);
        }
    }
    assert_eq!(a.state(), b.state());
}

#[test]
fn the_same_controls_give_the_same_run_bit_for_bit() {
    let drive = |car: &mut Car| {
        for k in 0..1500 {
            let t = k as f64 * 0.02;
            let c = Controls {
                accel: 0.5 + 0.5 * (t * 0.7).sin(),
                brake: if (t as i64) % 7 == 6 { 0.8 } else { 0.0 },
                steer: 0.4 * (t * 0.3).sin(),
                gear: 1 + ((t / 4.0) as i32).min(4),
                clutch: 0.0,
            };
            car.step_control(&c, &GROUND, 0.020);
        }
    };
    let mut a = new_car();
    let mut b = new_car();
    drive(&mut a);
    drive(&mut b);
    assert_eq!(a.state(), b.state());
    assert!(a.state().x.abs() > 10.0, "the car went somewhere");
}

#[test]
fn the_corners_surround_the_car_in_fr_fl_rr_rl_order() {
    let car = Car::new(CarParams::trb1(), 10.0, 5.0, std::f64::consts::FRAC_PI_2);
    let [fr, fl, rr, rl] = car.corners_world();
    // Heading +y: the front is at larger y, the right side at larger x.
    assert!(fr.1 > rr.1 && fl.1 > rl.1);
    assert!(fr.0 > fl.0 && rr.0 > rl.0);
    assert!(((fr.0 - fl.0) - 1.94).abs() < 1e-9);
    assert!(((fr.1 - rr.1) - 4.52).abs() < 1e-9);
}
