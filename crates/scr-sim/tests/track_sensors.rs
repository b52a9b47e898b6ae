//! Range finders against analytic geometry and against real TORCS readings.

use scr_sim::track::{Track, TrackPosition};

/// Pose from SCR readings (distFromStart, trackPos, angle) on a track.
fn pose_from_scr(t: &Track, dist: f64, track_pos: f64, angle: f64) -> TrackPosition {
    let p = t.pose_at(dist, track_pos * t.width() / 2.0);
    // angle = track heading − yaw
    let yaw = p.yaw - angle;
    let pos = t.locate(p.x, p.y, yaw);
    assert!(
        (pos.dist_from_start - dist).abs() < 1e-6
            || (pos.dist_from_start - dist).abs() > t.length() - 1e-6,
        "relocated {} vs {dist}",
        pos.dist_from_start
    );
    pos
}

fn shared(rel: &str) -> Option<String> {
    let path = format!("{}/../../../shared/{rel}", env!("CARGO_MANIFEST_DIR"));
    match std::fs::read_to_string(&path) {
        Ok(s) => Some(s),
        Err(_) => {
            eprintln!("skipping: {path} not found");
            None
        }
    }
}

#[test]
fn straight_rays_are_edge_distances_over_sine() {
    let t = Track::builtin("e-track-2").unwrap();
    // 100 m into the 224 m start straight, 2 m left of centre, aligned.
    let p = t.pose_at(101.0, 2.0);
    let pos = t.locate(p.x, p.y, p.yaw);
    assert!((t.range_finder_at(&pos, -90.0) - 4.0).abs() < 1e-9);
    assert!((t.range_finder_at(&pos, 90.0) - 8.0).abs() < 1e-9);
    for a in [10.0f64, 20.0, 45.0, 60.0] {
        let right = 8.0 / a.to_radians().sin();
        let left = 4.0 / a.to_radians().sin();
        assert!((t.range_finder_at(&pos, a) - right).abs() < 1e-9, "{a}");
        assert!((t.range_finder_at(&pos, -a) - left).abs() < 1e-9, "{a}");
    }
    assert_eq!(t.range_finder_at(&pos, 0.0), 200.0);
}

#[test]
fn turn_rays_match_circle_intersections() {
    let t = Track::builtin("e-track-5").unwrap();
    // Middle of t1 (r = 100 m left, 132.5°), on the centre line: inner edge
    // at r = 90 m, outer edge at r = 110 m.
    let mid = 100.0 + 100.0 * 132.5f64.to_radians() / 2.0;
    let p = t.pose_at(mid, 0.0);
    let pos = t.locate(p.x, p.y, p.yaw);
    let ahead = (110.0f64 * 110.0 - 100.0 * 100.0).sqrt();
    assert!((t.range_finder_at(&pos, 0.0) - ahead).abs() < 1e-6);
    assert!((t.range_finder_at(&pos, -90.0) - 10.0).abs() < 1e-6);
    assert!((t.range_finder_at(&pos, 90.0) - 10.0).abs() < 1e-6);
    let s = 30f64.to_radians().sin();
    let outward = -100.0 * s + (100.0f64 * 100.0 * s * s + 110.0 * 110.0 - 100.0 * 100.0).sqrt();
    let inward = 100.0 * s - (100.0f64 * 100.0 * s * s - (100.0 * 100.0 - 90.0 * 90.0)).sqrt();
    assert!((t.range_finder_at(&pos, 30.0) - outward).abs() < 1e-6);
    assert!((t.range_finder_at(&pos, -30.0) - inward).abs() < 1e-6);
}

#[test]
fn off_track_reads_minus_one() {
    let t = Track::builtin("e-track-2").unwrap();
    let p = t.pose_at(100.0, 6.5);
    let pos = t.locate(p.x, p.y, p.yaw);
    assert!(!pos.on_track);
    assert_eq!(t.range_finder_at(&pos, 0.0), -1.0);
    assert_eq!(t.focus(&pos, 0.0), [-1.0; 5]);
    // Just inside the left edge the car still reads: 0.1 m to the left edge.
    let q = t.pose_at(100.0, 5.9);
    let on = t.locate_from(pos.piece, q.x, q.y, q.yaw);
    assert!(on.on_track);
    assert!((t.range_finder_at(&on, -90.0) - 0.1).abs() < 1e-9);
}

#[test]
fn focus_is_five_rays_and_rejects_out_of_range() {
    let t = Track::builtin("e-track-2").unwrap();
    let p = t.pose_at(101.0, 0.0);
    let pos = t.locate(p.x, p.y, p.yaw);
    let f = t.focus(&pos, 30.0);
    for (k, v) in f.iter().enumerate() {
        let a = 28.0 + k as f64;
        assert!((v - 6.0 / a.to_radians().sin()).abs() < 1e-9);
    }
    assert_eq!(t.focus(&pos, 120.0), [-1.0; 5]);
}

/// Parse the numbers of `(track ...)` and the scalar fields of one SCR message.
fn field(msg: &str, name: &str) -> Vec<f64> {
    let key = format!("({name} ");
    let start = msg.find(&key).unwrap() + key.len();
    let end = start + msg[start..].find(')').unwrap();
    msg[start..end]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn grid_readings_match_the_capture() {
    let Some(ident) = shared("scr-captures/identification.txt") else {
        return;
    };
    let t = Track::builtin("e-track-2").unwrap();
    let custom = [
        -90.0, -75.0, -60.0, -45.0, -30.0, -20.0, -15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0,
        30.0, 45.0, 60.0, 75.0, 90.0,
    ];
    let default: Vec<f64> = (0..19).map(|k| -90.0 + 10.0 * k as f64).collect();
    // First message of the capture's first recorded connection (custom angles) and of its
    // third (default angles).
    let msgs: Vec<&str> = ident
        .lines()
        .filter(|l| l.contains("S>C") && l.contains("(angle "))
        .collect();
    assert!(msgs.len() >= 2);
    for (msg, angles) in [(msgs[0], &custom[..]), (msgs[1], &default[..])] {
        let dist = field(msg, "distFromStart")[0];
        let tp = field(msg, "trackPos")[0];
        let angle = field(msg, "angle")[0];
        let want = field(msg, "track");
        let pos = pose_from_scr(&t, dist, tp, angle);
        let mut got = [0.0; 19];
        t.range_finders(&pos, angles, &mut got);
        let worst = (0..19)
            .map(|k| (got[k] - want[k]).abs())
            .fold(0.0, f64::max);
        eprintln!("grid capture: worst beam error {worst:.5} m");
        for k in 0..19 {
            // 6 significant digits in the message; a few mm of slack.
            let tol = 0.005 + 1e-4 * want[k];
            assert!(
                (got[k] - want[k]).abs() < tol,
                "beam {} ({}°): ours {} TORCS {}",
                k,
                angles[k],
                got[k],
                want[k]
            );
        }
    }
}

/// Every tick of a recorded lap: rebuild the pose from distFromStart,
/// trackPos and angle, and compare our five beams with TORCS's.
fn check_lap(track: &str, file: &str) {
    let Some(csv) = shared(file) else { return };
    let t = Track::builtin(track).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (cd, ctp, ca) = (col("distFromStart"), col("trackPos"), col("angle"));
    let beams = [
        ("track_m90", -90.0),
        ("track_m5", -5.0),
        ("track_0", 0.0),
        ("track_p5", 5.0),
        ("track_p90", 90.0),
    ];
    let cols: Vec<usize> = beams.iter().map(|(n, _)| col(n)).collect();
    let (mut rows, mut worst_side, mut worst_front) = (0, 0.0f64, 0.0f64);
    let mut bad_front = 0;
    let mut front_errors = Vec::new();
    for line in lines {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        let pos = pose_from_scr(&t, v[cd], v[ctp], v[ca]);
        rows += 1;
        for (k, (_, a)) in beams.iter().enumerate() {
            let want = v[cols[k]];
            let got = t.range_finder_at(&pos, *a);
            let err = (got - want).abs();
            if a.abs() == 90.0 {
                worst_side = worst_side.max(err);
            } else {
                // Grazing beams amplify the 6-digit rounding of angle and
                // distFromStart; allow 1 %, count anything worse.
                let rel = err / want.max(1.0);
                front_errors.push(err);
                worst_front = worst_front.max(rel);
                if rel > 0.01 {
                    if std::env::var_os("TRACK_DEBUG").is_some() {
                        eprintln!(
                            "d {} tp {} a {} beam {a}: ours {got} TORCS {want}",
                            v[cd], v[ctp], v[ca]
                        );
                    }
                    bad_front += 1;
                }
            }
        }
    }
    front_errors.sort_by(f64::total_cmp);
    let median = front_errors[front_errors.len() / 2];
    let p99 = front_errors[front_errors.len() * 99 / 100];
    eprintln!(
        "{track}: {rows} ticks, worst ±90° error {worst_side:.4} m; front beams: median error {median:.4} m, 99th percentile {p99:.4} m, {bad_front} over 1 %"
    );
    assert!(rows > 1000);
    assert!(worst_side < 0.02, "side beams off by {worst_side} m");
    assert!(median < 0.01, "front beams: median error {median} m");
    // Beams that graze an edge near a piece junction flip between ticks; allow 0.2 % of them.
    assert!(
        bad_front * 500 < front_errors.len(),
        "{bad_front} of {} front beams over 1 %",
        front_errors.len()
    );
}

#[test]
fn lap_of_e_track_2_matches_torcs_beams() {
    check_lap("e-track-2", "torcs-reference/lap-e-track-2.csv");
}

#[test]
fn lap_of_e_track_5_matches_torcs_beams() {
    check_lap("e-track-5", "torcs-reference/lap-e-track-5.csv");
}
