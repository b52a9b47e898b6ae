//! Built-in track geometry: lengths, closure, local coordinates, grid, laps,
//! surfaces, barriers and elevation.

use scr_sim::surface::Ground;
use scr_sim::track::{LapCrossing, LapZone, PieceKind, Side, Track, Zone};

/// (name, TORCS length, width, TORCS piece count)
const TRACKS: [(&str, f64, f64, usize); 4] = [
    ("e-track-2", 5380.5, 12.0, 1334),
    ("e-track-5", 1621.7, 20.0, 335),
    ("alpine-1", 6355.6, 12.0, 1179),
    ("forza", 5784.1, 11.0, 1509),
];

#[test]
fn builtin_names_load() {
    assert_eq!(
        Track::builtin_names(),
        ["e-track-2", "e-track-5", "alpine-1", "forza"]
    );
    let err = Track::builtin("nowhere").unwrap_err().to_string();
    assert!(
        err.contains("nowhere") && err.contains("e-track-2"),
        "{err}"
    );
}

#[test]
fn lengths_widths_and_pieces_match_torcs() {
    for (name, length, width, pieces) in TRACKS {
        let t = Track::builtin(name).unwrap();
        // TORCS prints one decimal; the brief's bound is 0.2 %.
        assert!((t.length() - length).abs() < 0.06, "{name}: {}", t.length());
        assert!((t.length() - length).abs() / length < 0.002);
        assert_eq!(t.width(), width, "{name}");
        assert_eq!(t.pieces().len(), pieces, "{name}");
    }
}

#[test]
fn spirals_use_the_harmonic_rule_not_the_nominal_length() {
    let t = Track::builtin("e-track-2").unwrap();
    let seg = t
        .data()
        .segments
        .iter()
        .position(|s| s.name == "turn 12c")
        .expect("e-track-2 has turn 12c");
    let len: f64 = t
        .pieces()
        .iter()
        .filter(|p| p.segment == seg)
        .map(|p| p.length)
        .sum();
    // r 100 → 500 m over 70°: nominal 366.5 m, TORCS 301.6 m.
    assert!((len - 301.6).abs() < 0.1, "turn 12c is {len} m");
}

#[test]
fn centre_line_closes() {
    for (name, ..) in TRACKS {
        let t = Track::builtin(name).unwrap();
        let last = t.pieces().last().unwrap();
        let first = &t.pieces()[0];
        let end = last.global(last.extent(), t.width() / 2.0);
        let start = first.global(0.0, t.width() / 2.0);
        let gap = (end[0] - start[0]).hypot(end[1] - start[1]);
        let turned = last.end_heading() - first.heading;
        let turns = turned / std::f64::consts::TAU;
        assert!(gap < 0.5, "{name}: closure gap {gap} m");
        // forza's file arcs add up to −359.984°, so allow 0.02°.
        assert!(
            (turns.abs() - 1.0).abs() < 0.02 / 360.0,
            "{name}: total heading {turns} turns"
        );
        eprintln!(
            "{name}: closure gap {gap:.3} m, heading {:.4}°",
            turned.to_degrees()
        );
    }
}

#[test]
fn local_coordinates_round_trip() {
    for (name, ..) in TRACKS {
        let t = Track::builtin(name).unwrap();
        let mut hint = 0;
        let mut s = 0.25;
        while s < t.length() {
            for lateral in [-0.45 * t.width(), -1.0, 0.0, 2.5, 0.45 * t.width()] {
                let p = t.pose_at(s, lateral);
                let pos = t.locate_from(hint, p.x, p.y, p.yaw);
                hint = pos.piece;
                assert!(
                    (pos.dist_from_start - s).abs() < 1e-6,
                    "{name} s {s}: {}",
                    pos.dist_from_start
                );
                assert!((pos.to_middle - lateral).abs() < 1e-6, "{name} s {s}");
                assert!(pos.angle.abs() < 1e-9, "{name} s {s}: angle {}", pos.angle);
                assert!((pos.track_pos - lateral / (t.width() / 2.0)).abs() < 1e-6);
                let unhinted = t.locate(p.x, p.y, p.yaw);
                assert_eq!(unhinted.piece, pos.piece, "{name} s {s}");
            }
            s += 7.3;
        }
    }
}

#[test]
fn angle_sign_follows_scr() {
    let t = Track::builtin("e-track-2").unwrap();
    let p = t.pose_at(100.0, 0.0);
    // Car yawed 0.1 rad to the left of the track: angle = track − yaw = −0.1.
    let pos = t.locate(p.x, p.y, p.yaw + 0.1);
    assert!((pos.angle + 0.1).abs() < 1e-12);
    // A point left of centre has positive trackPos.
    let left = t.pose_at(100.0, 3.0);
    assert!((t.locate(left.x, left.y, left.yaw).track_pos - 0.5).abs() < 1e-9);
}

#[test]
fn dist_from_start_wraps_at_the_line() {
    let t = Track::builtin("e-track-2").unwrap();
    let before = t.pose_at(t.length() - 0.5, 0.0);
    let after = t.pose_at(t.length() + 3.0, 0.0);
    let b = t.locate(before.x, before.y, before.yaw);
    let a = t.locate_from(b.piece, after.x, after.y, after.yaw);
    assert!((b.dist_from_start - (t.length() - 0.5)).abs() < 1e-6);
    assert!((a.dist_from_start - 3.0).abs() < 1e-6);
    assert_eq!(t.lap_zone(b.piece), LapZone::Last);
    assert_eq!(t.lap_zone(a.piece), LapZone::Start);
    assert_eq!(t.lap_crossing(b.piece, a.piece), LapCrossing::Forward);
    assert_eq!(t.lap_crossing(a.piece, b.piece), LapCrossing::Backward);
    assert_eq!(t.lap_crossing(a.piece, a.piece), LapCrossing::None);
}

#[test]
fn grid_poles_match_torcs() {
    // (track, distFromStart, trackPos) of the pole car in real TORCS runs
    // (scr-captures and torcs-reference CSVs); alpine-1 forces 4 m, pole left.
    let want = [
        ("e-track-2", 5355.5, 1.0 / 3.0),
        ("e-track-5", 1596.73, 1.0 / 3.0),
        ("forza", 5759.1, -1.0 / 3.0),
        ("alpine-1", 6351.64, 1.0 / 3.0),
    ];
    for (name, dist, tp) in want {
        let t = Track::builtin(name).unwrap();
        let g = t.grid_pose(0);
        let pos = t.locate(g.x, g.y, g.yaw);
        assert!(
            (pos.dist_from_start - dist).abs() < 0.05,
            "{name}: {}",
            pos.dist_from_start
        );
        assert!(
            (pos.track_pos - tp).abs() < 1e-6,
            "{name}: {}",
            pos.track_pos
        );
        assert!(pos.angle.abs() < 1e-9);
    }
    // Second car: same row, other column, 10 m further back.
    let t = Track::builtin("e-track-2").unwrap();
    let g = t.grid_pose(1);
    let pos = t.locate(g.x, g.y, g.yaw);
    assert!((pos.dist_from_start - 5345.5).abs() < 0.05);
    assert!((pos.track_pos + 1.0 / 3.0).abs() < 1e-6);
}

#[test]
fn surfaces_under_asphalt_border_and_side() {
    let t = Track::builtin("e-track-2").unwrap();
    // 100 m into "start lane": right border 2 m grass-border-e2, then grass-e2.
    let at = |lateral: f64| {
        let p = t.pose_at(100.0, lateral);
        let pos = t.locate(p.x, p.y, p.yaw);
        let (zone, s) = t.zone_at(&pos);
        (zone, t.surface_name(s).to_string(), t.surface_at(p.x, p.y))
    };
    let (zone, name, s) = at(0.0);
    assert_eq!((zone, name.as_str()), (Zone::Asphalt, "asphalt-e2-1"));
    assert_eq!((s.friction, s.rolling_resistance), (1.04, 0.021));
    let (zone, name, s) = at(-7.0);
    assert_eq!(
        (zone, name.as_str()),
        (Zone::Border(Side::Right), "grass-border-e2")
    );
    assert_eq!((s.friction, s.rolling_resistance), (0.4, 0.05));
    let (zone, name, s) = at(-10.0);
    assert_eq!((zone, name.as_str()), (Zone::Side(Side::Right), "grass-e2"));
    assert_eq!((s.friction, s.rolling_resistance), (0.4, 0.06));
}

#[test]
fn barrier_distance_and_normal() {
    let t = Track::builtin("e-track-2").unwrap();
    let p = t.pose_at(100.0, -3.0);
    let pos = t.locate(p.x, p.y, p.yaw);
    let b = t.nearest_barrier(&pos);
    // Right: 3 m of asphalt + 2 m border + 8 m side (Main Track defaults).
    assert_eq!(b.side, Side::Right);
    assert!((b.distance - 13.0).abs() < 1e-9, "{}", b.distance);
    // Normal points into the track: to the left of the heading.
    let left = [-p.yaw.sin(), p.yaw.cos()];
    assert!((b.normal[0] * left[0] + b.normal[1] * left[1] - 1.0).abs() < 1e-9);
    // Beyond the barrier the distance is negative.
    let out = t.pose_at(100.0, -6.0 - 2.0 - 8.0 - 0.5);
    let b = t.nearest_barrier_from(pos.piece, out.x, out.y);
    assert!((b.distance + 0.5).abs() < 1e-9);
    assert_eq!(b.material.friction, 0.05); // wall-2-e2 carried over from "start"
}

#[test]
fn banked_oval_turn_is_higher_outside() {
    let t = Track::builtin("e-track-5").unwrap();
    // End of t1-1 (100 m + 66.25° of r = 100 m): z end −1 m, banking −5°.
    let d = 100.0 + 100.0 * 66.25f64.to_radians();
    let z = |lateral: f64| {
        let p = t.pose_at(d - 1e-6, lateral);
        t.surface_at(p.x, p.y).height
    };
    assert!((z(0.0) + 1.0).abs() < 0.01, "centre {}", z(0.0));
    let rise = z(-10.0) - z(10.0);
    assert!(
        (rise - 20.0 * 5f64.to_radians().tan()).abs() < 0.01,
        "outside rise {rise}"
    );
    // The start straight is flat at 0.
    let p = t.pose_at(50.0, 0.0);
    assert!(t.surface_at(p.x, p.y).height.abs() < 1e-9);
}

#[test]
fn first_turn_kinds() {
    let t = Track::builtin("forza").unwrap();
    let first = t
        .pieces()
        .iter()
        .find(|p| p.kind != PieceKind::Straight)
        .unwrap();
    assert_eq!(first.kind, PieceKind::Right);
}

#[test]
fn outlines_and_start_line() {
    use scr_sim::track::Outline;
    let t = Track::builtin("e-track-2").unwrap();
    let [r, l] = t.start_line();
    assert!(((l[0] - r[0]).hypot(l[1] - r[1]) - 12.0).abs() < 1e-9);
    let centre = t.outline(Outline::Centre);
    assert_eq!(centre.len(), t.pieces().len() + 1);
    // Polyline length of the centre line is close to the lap length (chords are shorter).
    let len: f64 = centre
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    assert!(len < t.length() && len > t.length() - 1.0, "{len}");
    // Every right barrier point is 6 m + border + side from the centre line, on the right.
    for (k, p) in t
        .outline(Outline::Barrier(Side::Right))
        .iter()
        .enumerate()
        .take(t.pieces().len())
    {
        let pos = t.locate_from(k, p[0], p[1], 0.0);
        let g = &t.pieces()[k].sides[0];
        assert!(
            (pos.to_right + g.barrier_offset(0.0)).abs() < 1e-6,
            "piece {k}"
        );
    }
}

#[test]
fn version_3_oval_has_four_metre_grass_and_a_stopping_barrier() {
    let t = Track::builtin("e-track-5").unwrap();
    let p = t.pose_at(50.0, 0.0);
    let pos = t.locate(p.x, p.y, p.yaw);
    let b = t.nearest_barrier(&pos);
    assert!((b.distance - 14.0).abs() < 1e-9, "{}", b.distance);
    // TORCS v3 default barrier: friction 0, rebound 1.0 (v4 would be 0.5).
    assert_eq!((b.material.friction, b.material.rebound), (0.0, 1.0));
    let grass = t.pose_at(50.0, -12.0);
    let s = t.surface_at(grass.x, grass.y);
    assert_eq!((s.friction, s.rolling_resistance), (0.4, 0.01));
    // Level sides on a banked turn stay at the edge height.
    let d = 100.0 + 100.0 * 66.25f64.to_radians() - 1e-6;
    let edge = t.pose_at(d, -10.0);
    let out = t.pose_at(d, -13.0);
    let (ze, zo) = (
        t.surface_at(edge.x, edge.y).height,
        t.surface_at(out.x, out.y).height,
    );
    assert!((ze - zo).abs() < 1e-9, "{ze} vs {zo}");
}
