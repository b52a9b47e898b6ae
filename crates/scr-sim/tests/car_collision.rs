//! The car-side barrier response of simuv2 (torcs-semantics §3.11).

use scr_sim::car::{BarrierContact, BarrierSurface, Car, CarParams, Controls};
use scr_sim::surface::FlatGround;

/// e-track-2's barrier-1: kFriction 0.1, kRebound 0.5, kDammage 10.
const BARRIER_E2: BarrierSurface = BarrierSurface {
    friction: 0.1,
    rebound: 0.5,
    damage: 10.0,
};
/// A tyre wall: kFriction 1.0, kRebound 0.1, kDammage 1.
const TYRE_WALL: BarrierSurface = BarrierSurface {
    friction: 1.0,
    rebound: 0.1,
    damage: 1.0,
};

/// A car heading +y at 20 m/s towards a wall whose normal points −y.
fn car_into_wall() -> Car {
    let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, std::f64::consts::FRAC_PI_2);
    let ground = FlatGround(scr_sim::car::fidelity::FORZA_ROAD);
    // Get it rolling along +y, then read off the velocity.
    let launch = Controls {
        accel: 1.0,
        gear: 1,
        ..Controls::default()
    };
    while car.speed_x_kmh() < 72.0 {
        let gear = if car.rpm() > 9400.0 {
            2
        } else {
            car.gear().max(1)
        };
        car.step_control(&Controls { gear, ..launch }, &ground, 0.020);
    }
    car
}

/// The contact of the centre of the car's front edge with the wall.
fn front_contact(car: &Car, penetration: f64) -> BarrierContact {
    let [fr, fl, _, _] = car.corners_world();
    BarrierContact {
        point: (0.5 * (fr.0 + fl.0), 0.5 * (fr.1 + fl.1)),
        normal: (0.0, -1.0),
        penetration,
    }
}

#[test]
fn a_square_hit_keeps_forty_percent_of_the_normal_speed_on_barrier_one() {
    let mut car = car_into_wall();
    let (vx0, vy0) = car.velocity_world();
    let (x0, y0, _) = car.pose();
    car.collide(&front_contact(&car, 0.05), &BARRIER_E2);
    let (vx1, vy1) = car.velocity_world();
    let (x1, y1, _) = car.pose();
    assert!((vy1 - 0.4 * vy0).abs() < 1e-9, "vy {vy0} → {vy1}");
    assert!((vx1 - vx0).abs() < 1e-12, "tangential speed untouched");
    assert!(
        (y1 - (y0 - 0.05)).abs() < 1e-12 && x1 == x0,
        "pushed back along the normal"
    );
    assert!(
        (car.speed_x_kmh() / 3.6 - vy1).abs() < 0.05,
        "body velocity follows the world velocity"
    );
}

#[test]
fn a_20_m_s_square_hit_costs_about_1600_damage_per_corner() {
    let mut car = car_into_wall();
    let v = car.velocity_world().1;
    let added = car.collide(&front_contact(&car, 0.01), &BARRIER_E2);
    // kDammage·½v²·0.8 (+ the small |1 − cos α| term), truncated.
    let expected = 10.0 * (0.5 * v * v + 0.005 * 2.0 * v) * 0.8;
    assert_eq!(added, expected.trunc());
    assert_eq!(car.damage(), added);
    // torcs-semantics: "a 20 m/s perpendicular hit on kDammage 10 gives about 1600".
    assert!((v - 20.0).abs() < 0.3, "v {v}");
    assert!(
        (added - 1600.0 * (v / 20.0).powi(2)).abs() < 5.0,
        "v {v}, damage {added}"
    );
}

#[test]
fn a_tyre_wall_bounces_the_car_back_and_moving_away_costs_nothing() {
    let mut car = car_into_wall();
    let v0 = car.velocity_world().1;
    car.collide(&front_contact(&car, 0.01), &TYRE_WALL);
    let v1 = car.velocity_world().1;
    assert!((v1 + 0.1 * v0).abs() < 1e-9, "bounce: {v0} → {v1}");
    let damage = car.damage();
    let again = car.collide(&front_contact(&car, 0.01), &TYRE_WALL);
    assert_eq!(again, 0.0);
    assert_eq!(car.damage(), damage);
}

#[test]
fn an_off_centre_hit_kicks_the_yaw_rate_within_six_rad_per_s() {
    let mut car = car_into_wall();
    let [fr, _, _, _] = car.corners_world();
    let contact = BarrierContact {
        point: fr,
        normal: (0.0, -1.0),
        penetration: 0.01,
    };
    let r0 = car.state().yaw_rate;
    car.collide(&contact, &TYRE_WALL);
    let r1 = car.state().yaw_rate;
    assert!(r1 != r0, "yaw kick");
    assert!(r1.abs() <= 6.0);
}
