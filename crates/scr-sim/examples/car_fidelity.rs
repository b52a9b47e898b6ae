//! Drives the reference manoeuvres of torcs-reference/README.md with the
//! embedded car and prints them against TORCS as a Markdown table.
//!
//! `cargo run -p scr-sim --release --example car_fidelity`

use scr_sim::car::fidelity::{
    self, E_TRACK_2_ASPHALT, E_TRACK_5_ASPHALT, FORZA_ROAD, reference as torcs,
};
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::FlatGround;

/// CPU time of this process in seconds (Linux `/proc/self/stat` user +
/// system ticks at 100 Hz), `None` elsewhere: on a shared machine it is a
/// fairer cost than wall-clock time.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// speedX of the recorded launch every 2 s, next to ours, when the
/// reference data is present (`../shared/torcs-reference/accel-launch.csv`).
fn launch_trace(ours: &[(f64, f64, f64)]) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/torcs-reference/accel-launch.csv"
    );
    let Ok(text) = std::fs::read_to_string(path) else {
        println!("\n(launch trace skipped: {path} not found)");
        return;
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (Some(tc), Some(vc)) = (col("curLapTime"), col("speedX")) else {
        println!("\n(launch trace skipped: {path} lacks curLapTime/speedX)");
        return;
    };
    let rows: Vec<(f64, f64)> = lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((f.get(tc)?.parse().ok()?, f.get(vc)?.parse().ok()?))
        })
        .collect();
    println!();
    println!("| launch, time (s) | speedX ours (km/h) | speedX TORCS (km/h) | ratio |");
    println!("| ---: | ---: | ---: | ---: |");
    for second in (2..=18).step_by(2) {
        let at = f64::from(second);
        let Some(&(t_torcs, v_torcs)) = rows.iter().find(|(t, _)| *t >= at) else {
            break;
        };
        let Some(&(_, v, _)) = ours.iter().find(|(t, _, _)| *t >= t_torcs - 1e-9) else {
            break;
        };
        println!(
            "| {t_torcs:.2} | {v:.1} | {v_torcs:.1} | {:.3} |",
            v / v_torcs
        );
    }
}

/// Cost of one 20 ms control step while cornering at speed.
fn step_cost() {
    let ground = FlatGround(E_TRACK_5_ASPHALT);
    let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
    for k in 0..300 {
        let c = Controls {
            accel: 1.0,
            gear: 1 + (k / 60).min(3),
            ..Controls::default()
        };
        car.step_control(&c, &ground, 0.020);
    }
    let start = car.clone();
    let cornering = Controls {
        accel: 0.6,
        steer: 0.2,
        gear: 4,
        ..Controls::default()
    };
    let n = 500_000;
    let (cpu0, wall0) = (cpu_seconds(), std::time::Instant::now());
    let mut checksum = 0.0;
    for i in 0..n {
        if i % 2000 == 0 {
            car = start.clone();
        }
        car.step_control(&cornering, &ground, 0.020);
        checksum += car.state().vx;
    }
    let wall = wall0.elapsed().as_secs_f64() / f64::from(n) * 1e6;
    println!();
    println!("| car step_control, 20 ms (10 physics steps), {n} steps | µs per step | steps/s |");
    println!("| --- | ---: | ---: |");
    println!("| wall clock | {wall:.3} | {:.0} |", 1e6 / wall);
    if let (Some(a), Some(b)) = (cpu0, cpu_seconds()) {
        let cpu = (b - a) / f64::from(n) * 1e6;
        println!("| process CPU time | {cpu:.3} | {:.0} |", 1e6 / cpu);
    }
    assert!(checksum.is_finite());
}

fn row(metric: &str, ours: f64, theirs: f64) {
    println!(
        "| {metric} | {ours:.2} | {theirs:.2} | {:.3} |",
        ours / theirs
    );
}

fn main() {
    println!("| metric | ours | TORCS | ratio |");
    println!("| --- | ---: | ---: | ---: |");

    let launch = fidelity::launch(FORZA_ROAD);
    row("launch 0–100 km/h (s)", launch.t_100, torcs::LAUNCH_0_100_S);
    row("launch 0–200 km/h (s)", launch.t_200, torcs::LAUNCH_0_200_S);
    row(
        "speed after 400 m (km/h)",
        launch.v_400,
        torcs::LAUNCH_V400_KMH,
    );
    row(
        "speed after 1000 m (km/h)",
        launch.v_1000,
        torcs::LAUNCH_V1000_KMH,
    );
    let torcs_shifts = [47.3, 125.9, 174.0, 223.2, 274.3];
    for (k, (&ours, &theirs)) in launch.shift_kmh.iter().zip(&torcs_shifts).enumerate() {
        row(
            &format!("upshift {}-{} at (km/h)", k + 1, k + 2),
            ours,
            theirs,
        );
    }

    let b200 = fidelity::braking(FORZA_ROAD, 200.0);
    row(
        &format!("braking {:.1}→0 km/h, 4th (m)", b200.from_kmh),
        b200.distance,
        torcs::BRAKE_200_M,
    );
    row("braking from 200: time (s)", b200.time, 2.20);
    row(
        "braking from 200: fronts locked after (s)",
        b200.front_lock,
        0.18,
    );
    row(
        "braking from 200: rears locked after (s)",
        b200.rear_lock,
        0.72,
    );
    let b100 = fidelity::braking(FORZA_ROAD, 100.0);
    row(
        &format!("braking {:.1}→0 km/h, 2nd (m)", b100.from_kmh),
        b100.distance,
        torcs::BRAKE_100_M,
    );
    row("braking from 100: time (s)", b100.time, 1.25);

    let sixth = fidelity::coastdown(FORZA_ROAD, 6);
    let neutral = fidelity::coastdown(FORZA_ROAD, 0);
    let runs = [
        ("6th", sixth, torcs::COAST_6TH_KMH),
        ("neutral", neutral, torcs::COAST_NEUTRAL_KMH),
    ];
    for (name, ours, theirs) in runs {
        for (k, (v, v_torcs)) in ours.iter().zip(theirs).enumerate() {
            let t = 5 * (k + 1);
            row(
                &format!("coast in {name}, speed after {t} s (km/h)"),
                *v,
                v_torcs,
            );
        }
    }

    let steady = fidelity::circle(E_TRACK_5_ASPHALT, 100.0, torcs::CORNER_TARGET_KMH);
    row(
        "r = 100 m, target 184: mean speed (km/h)",
        steady.mean_kmh,
        torcs::CORNER_MEAN_KMH,
    );
    row(
        "r = 100 m, target 184: lateral acceleration (g)",
        steady.lateral_g,
        torcs::CORNER_LATERAL_G,
    );
    row(
        "r = 100 m, target 184: speedY (km/h)",
        steady.mean_speed_y_kmh,
        torcs::CORNER_SPEED_Y_KMH,
    );
    let top = fidelity::max_circle_speed(E_TRACK_5_ASPHALT, 100.0, 120.0, 300.0);
    row(
        "r = 100 m: highest steady speed (km/h)",
        top.mean_kmh,
        torcs::CORNER_TARGET_KMH,
    );
    row(
        "r = 100 m: highest steady speed vs TORCS t4 saturation top (km/h)",
        top.mean_kmh,
        torcs::CORNER_SATURATION_KMH.1,
    );
    println!(
        "| r = 100 m: lateral acceleration at the highest steady speed (g) | {:.2} | – | – |",
        top.lateral_g
    );

    // The steady state at the recorded target against TORCS's turn t4
    // (torcs-reference/cornering.csv, lap 2, distFromStart 925-1130 m).
    println!();
    println!(
        "| steady state at target 184 km/h | ours (flat r = 100 m circle) | TORCS (e-track-5 t4 mean) |"
    );
    println!("| --- | ---: | ---: |");
    let ch = steady.channels;
    println!("| speedX (km/h) | {:.2} | 180.63 |", steady.mean_kmh);
    println!("| speedY (km/h) | {:.2} | -7.09 |", steady.mean_speed_y_kmh);
    println!("| trackPos | {:.3} | -0.233 |", ch.track_pos);
    println!("| steer | {:.3} | 0.231 |", ch.steer);
    println!("| accel | {:.3} | 0.673 |", ch.accel);
    println!("| rpm | {:.0} | 7700 |", ch.rpm);
    let w = ch.wheel_spin;
    println!(
        "| wheelSpinVel FR / FL / RR / RL (rad/s) | {:.1} / {:.1} / {:.1} / {:.1} | 152.1 / 149.5 / 156.5 / 154.6 |",
        w[0], w[1], w[2], w[3]
    );
    println!("| z (m) | {:.4} | 0.3277 |", ch.z);

    // The same manoeuvres on e-track-2's asphalt, for comparison of surfaces
    // (TORCS recorded them on forza, so there is no reference here).
    println!();
    println!("| metric | forza rroad (µ 1.1, rr 0.001) | e-track-2 asphalt (µ 1.04, rr 0.021) |");
    println!("| --- | ---: | ---: |");
    let e2 = E_TRACK_2_ASPHALT;
    let pair = |metric: &str, a: f64, b: f64| println!("| {metric} | {a:.2} | {b:.2} |");
    let launch_e2 = fidelity::launch(e2);
    pair("launch 0–100 km/h (s)", launch.t_100, launch_e2.t_100);
    pair("launch 0–200 km/h (s)", launch.t_200, launch_e2.t_200);
    pair("speed after 1000 m (km/h)", launch.v_1000, launch_e2.v_1000);
    pair(
        "braking 200→0 (m)",
        b200.distance,
        fidelity::braking(e2, 200.0).distance,
    );
    pair(
        "braking 100→0 (m)",
        b100.distance,
        fidelity::braking(e2, 100.0).distance,
    );
    pair(
        "coast in 6th, speed after 20 s (km/h)",
        sixth[3],
        fidelity::coastdown(e2, 6)[3],
    );
    pair(
        "coast in neutral, speed after 20 s (km/h)",
        neutral[3],
        fidelity::coastdown(e2, 0)[3],
    );

    launch_trace(&launch.trace);
    step_cost();
}
