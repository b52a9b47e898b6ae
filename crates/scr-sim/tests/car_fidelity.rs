//! The car against real TORCS runs of car1-trb1 (torcs-reference/README.md):
//! launch, braking, coast-down and steady cornering, each metric within
//! ±10 % on flat ground with the surface of the recording track.

use scr_sim::car::fidelity::{self, E_TRACK_5_ASPHALT, FORZA_ROAD, reference as torcs};

/// Asserts `ours` is within ±10 % of TORCS's `theirs`.
fn within_10_percent(metric: &str, ours: f64, theirs: f64) {
    let ratio = ours / theirs;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "{metric}: ours {ours:.3}, TORCS {theirs:.3}, ratio {ratio:.3}"
    );
}

#[test]
fn full_throttle_launch_matches_torcs() {
    let r = fidelity::launch(FORZA_ROAD);
    within_10_percent("0-100 km/h (s)", r.t_100, torcs::LAUNCH_0_100_S);
    within_10_percent("0-200 km/h (s)", r.t_200, torcs::LAUNCH_0_200_S);
    within_10_percent("speed after 400 m (km/h)", r.v_400, torcs::LAUNCH_V400_KMH);
    within_10_percent(
        "speed after 1000 m (km/h)",
        r.v_1000,
        torcs::LAUNCH_V1000_KMH,
    );
    // Five upshifts at the limiter, as recorded (47.3 … 274.3 km/h); the
    // fifth comes just before 1000 m, so at least four are in the run.
    let recorded = [47.3, 125.9, 174.0, 223.2];
    assert!(r.shift_kmh.len() >= 4, "shifts {:?}", r.shift_kmh);
    for (ours, theirs) in r.shift_kmh.iter().zip(recorded) {
        within_10_percent("upshift speed (km/h)", *ours, theirs);
    }
    // TORCS burnt 0.78 kg of fuel by 1000 m (94 → 93.22).
    within_10_percent(
        "fuel burnt by 1000 m (kg)",
        94.0 - r.fuel_1000,
        94.0 - 93.2157,
    );
}

#[test]
fn full_braking_from_200_locks_the_wheels_and_stops_like_torcs() {
    let r = fidelity::braking(FORZA_ROAD, 200.0);
    within_10_percent(
        "200→0 stopping distance (m)",
        r.distance,
        torcs::BRAKE_200_M,
    );
    within_10_percent("200→0 stopping time (s)", r.time, 2.20);
    assert!(r.front_lock < r.rear_lock, "fronts lock first: {r:?}");
    assert!(r.rear_lock < r.time, "rears lock before the stop: {r:?}");
}

#[test]
fn full_braking_from_100_stops_like_torcs() {
    let r = fidelity::braking(FORZA_ROAD, 100.0);
    within_10_percent(
        "100→0 stopping distance (m)",
        r.distance,
        torcs::BRAKE_100_M,
    );
    within_10_percent("100→0 stopping time (s)", r.time, 1.25);
    assert!(
        r.front_lock.is_finite() && r.rear_lock.is_finite(),
        "wheels lock: {r:?}"
    );
}

#[test]
fn coastdown_in_sixth_and_in_neutral_matches_torcs() {
    let sixth = fidelity::coastdown(FORZA_ROAD, 6);
    let neutral = fidelity::coastdown(FORZA_ROAD, 0);
    for k in 0..4 {
        within_10_percent(
            &format!("6th, speed after {} s", 5 * (k + 1)),
            sixth[k],
            torcs::COAST_6TH_KMH[k],
        );
        within_10_percent(
            &format!("neutral, speed after {} s", 5 * (k + 1)),
            neutral[k],
            torcs::COAST_NEUTRAL_KMH[k],
        );
        assert!(
            sixth[k] < neutral[k] - 3.0,
            "engine braking in 6th: {sixth:?} vs {neutral:?}"
        );
    }
}

#[test]
fn steady_cornering_at_the_recorded_target_matches_torcs_t4() {
    let r = fidelity::circle(E_TRACK_5_ASPHALT, 100.0, torcs::CORNER_TARGET_KMH);
    assert!(
        r.held,
        "the simple driver keeps the car on the circle: {r:?}"
    );
    within_10_percent(
        "mean speed at target 184 (km/h)",
        r.mean_kmh,
        torcs::CORNER_MEAN_KMH,
    );
    within_10_percent(
        "lateral acceleration (g)",
        r.lateral_g,
        torcs::CORNER_LATERAL_G,
    );
    // The car runs with its nose in (speedY about −7 km/h in TORCS).
    assert!(
        (-10.0..=-4.0).contains(&r.mean_speed_y_kmh),
        "speedY {}",
        r.mean_speed_y_kmh
    );
}

#[test]
fn highest_steady_speed_on_a_100_m_circle_is_torcs_like() {
    let r = fidelity::max_circle_speed(E_TRACK_5_ASPHALT, 100.0, 120.0, 300.0);
    within_10_percent(
        "highest steady speed on r = 100 m (km/h)",
        r.mean_kmh,
        torcs::CORNER_TARGET_KMH,
    );
    assert!(
        r.lateral_g > 2.3 && r.lateral_g < 3.3,
        "lateral g {}",
        r.lateral_g
    );
}
