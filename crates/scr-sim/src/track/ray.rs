//! Range finders (SCR `track` and `focus`): exact ray casting against the
//! asphalt edges, walking the piece chain from the car's piece.
//!
//! In each piece the ray either leaves through an asphalt edge (the answer),
//! or through the end or start line into the next or previous piece. Lines
//! are intersected analytically: rectangles for straights, annular sectors
//! for turns. Borders, sides and barriers are ignored, as in scr_server.

use super::piece::{Piece, PieceKind, wrap_pi};

enum Exit {
    /// Leaves through an asphalt edge after this distance.
    Edge(f64),
    /// Crosses the end line into the next piece.
    Next(f64),
    /// Crosses the start line into the previous piece.
    Prev(f64),
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn exit_straight(p: &Piece, o: [f64; 2], d: [f64; 2]) -> Exit {
    let rel = [o[0] - p.start_right[0], o[1] - p.start_right[1]];
    let s0 = dot(rel, p.dir);
    let t0 = cross(p.dir, rel);
    let ds = dot(d, p.dir);
    let dt = cross(p.dir, d);
    let edge = if dt > 0.0 {
        ((p.width - t0) / dt).max(0.0)
    } else if dt < 0.0 {
        (-t0 / dt).max(0.0)
    } else {
        f64::INFINITY
    };
    let line = if ds > 0.0 {
        Some(Exit::Next(((p.length - s0) / ds).max(0.0)))
    } else if ds < 0.0 {
        Some(Exit::Prev((-s0 / ds).max(0.0)))
    } else {
        None
    };
    match line {
        Some(Exit::Next(l)) if l < edge => Exit::Next(l),
        Some(Exit::Prev(l)) if l < edge => Exit::Prev(l),
        _ => Exit::Edge(edge),
    }
}

fn exit_turn(p: &Piece, o: [f64; 2], d: [f64; 2]) -> Exit {
    let q = [o[0] - p.center[0], o[1] - p.center[1]];
    let (r_in, r_out) = if p.radius_left < p.radius_right {
        (p.radius_left, p.radius_right)
    } else {
        (p.radius_right, p.radius_left)
    };
    let b = dot(q, d);
    let qq = dot(q, q);
    // Outer circle: we are inside it, so take the far root.
    let disc = b * b - (qq - r_out * r_out);
    let mut edge = if disc > 0.0 {
        (-b + disc.sqrt()).max(0.0)
    } else {
        0.0
    };
    // Inner circle: entered only when approaching it.
    let disc_in = b * b - (qq - r_in * r_in);
    if disc_in > 0.0 {
        let l = -b - disc_in.sqrt();
        if qq <= r_in * r_in {
            edge = 0.0;
        } else if l >= 0.0 && l < edge {
            edge = l;
        }
    }
    // Radial lines. Along the track the polar angle grows in left turns and
    // shrinks in right turns; a crossing counts only when moving outwards.
    let forward = if p.kind == PieceKind::Left { 1.0 } else { -1.0 };
    let mut best = Exit::Edge(edge);
    let mut best_l = edge;
    for (u, is_end) in [(p.radial[2], true), (p.radial[0], false)] {
        let ud = cross(u, d);
        let outward = if is_end {
            ud * forward > 0.0
        } else {
            ud * forward < 0.0
        };
        if !outward {
            continue;
        }
        let l = -cross(u, q) / ud;
        if !(0.0..best_l).contains(&l) {
            continue;
        }
        let hit = [q[0] + l * d[0], q[1] + l * d[1]];
        if dot(u, hit) <= 0.0 {
            continue;
        }
        best_l = l;
        best = if is_end { Exit::Next(l) } else { Exit::Prev(l) };
    }
    best
}

/// Merge consecutive pieces of one segment that share one shape (the pieces
/// of a straight, or of a constant-radius turn) into single pieces: the same
/// edges, far fewer line crossings per ray. Returns the runs and, for each
/// piece, the index of its run.
pub fn merge_runs(pieces: &[Piece]) -> (Vec<Piece>, Vec<usize>) {
    let mut runs: Vec<Piece> = Vec::new();
    let mut run_of = Vec::with_capacity(pieces.len());
    for p in pieces {
        let same = runs.last().is_some_and(|r: &Piece| {
            r.segment == p.segment && r.kind == p.kind && r.radius == p.radius
        });
        if same {
            let r = runs.last_mut().expect("checked above");
            r.length += p.length;
            r.arc += p.arc;
            r.finish();
        } else {
            runs.push(p.clone());
        }
        run_of.push(runs.len() - 1);
    }
    (runs, run_of)
}

/// Distance from `origin` (inside piece `start`) along world direction
/// `heading` to the first asphalt edge, capped at `max`.
///
/// Like scr_server, a ray that crosses into the next (or previous) piece
/// carries over its lateral position and its angle to the track tangent, so
/// tiny construction gaps between pieces (the lap closure) do not bend it.
pub fn cast(pieces: &[Piece], start: usize, origin: [f64; 2], heading: f64, max: f64) -> f64 {
    let n = pieces.len();
    let mut d = [heading.cos(), heading.sin()];
    let mut i = start;
    let mut o = origin;
    let mut travelled = 0.0;
    // A 200 m ray crosses a few dozen pieces; the bound only guards loops.
    for _ in 0..(4 * n + 8) {
        let p = &pieces[i];
        let exit = match p.kind {
            PieceKind::Straight => exit_straight(p, o, d),
            _ => exit_turn(p, o, d),
        };
        let (l, forward) = match exit {
            Exit::Edge(l) => return (travelled + l).min(max),
            Exit::Next(l) => (l, true),
            Exit::Prev(l) => (l, false),
        };
        travelled += l;
        if travelled >= max {
            return max;
        }
        let hit = [o[0] + l * d[0], o[1] + l * d[1]];
        let to_right = p.lateral(hit[0], hit[1]);
        let (next, turn) = if forward {
            let q = &pieces[(i + 1) % n];
            ((i + 1) % n, wrap_pi(q.heading - p.end_heading()))
        } else {
            let q = &pieces[(i + n - 1) % n];
            ((i + n - 1) % n, wrap_pi(q.end_heading() - p.heading))
        };
        i = next;
        let q = &pieces[i];
        let ts = if forward { 0.0 } else { q.extent() };
        o = match q.kind {
            PieceKind::Straight => q.global(ts, to_right),
            _ => {
                let u = if forward { q.radial[0] } else { q.radial[2] };
                let r = if q.kind == PieceKind::Left {
                    q.radius_right - to_right
                } else {
                    q.radius_right + to_right
                };
                [q.center[0] + r * u[0], q.center[1] + r * u[1]]
            }
        };
        // Pieces join with the same heading except at the lap closure;
        // rotate the ray only when they really differ.
        if turn.abs() > 1e-12 {
            let (s, c) = turn.sin_cos();
            d = [c * d[0] - s * d[1], s * d[0] + c * d[1]];
        }
    }
    max
}
