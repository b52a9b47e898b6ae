//! Track queries the simulator makes every step, on e-track-2: locating a
//! point (hinted and not), the 19 SCR range finders, and the ground under a wheel.
//!
//! `cargo bench -p scr-sim --bench track_queries`

use criterion::{Criterion, criterion_group, criterion_main};
use scr_sim::surface::Ground;
use scr_sim::track::Track;
use std::hint::black_box;

const ANGLES: [f64; 19] = [
    -90., -75., -60., -45., -30., -20., -15., -10., -5., 0., 5., 10., 15., 20., 30., 45., 60., 75.,
    90.,
];

/// A weaving lap of 2000 poses about 2.7 m apart.
fn poses(t: &Track) -> Vec<(f64, f64, f64)> {
    let n = 2000;
    (0..n)
        .map(|k| {
            let s = k as f64 * t.length() / n as f64;
            let p = t.pose_at(s, 3.0 * (s / 40.0).sin());
            (p.x, p.y, p.yaw + 0.05 * (s / 13.0).cos())
        })
        .collect()
}

fn track_queries(c: &mut Criterion) {
    let t = Track::builtin("e-track-2").unwrap();
    let poses = poses(&t);
    c.bench_function("locate_from (hinted), 2000 poses", |b| {
        b.iter(|| {
            let mut hint = 0;
            for &(x, y, yaw) in &poses {
                let p = t.locate_from(hint, x, y, yaw);
                hint = p.piece;
                black_box(p);
            }
        })
    });
    c.bench_function("locate (no hint), 2000 poses", |b| {
        b.iter(|| {
            for &(x, y, yaw) in &poses {
                black_box(t.locate(x, y, yaw));
            }
        })
    });
    c.bench_function("locate_from + 19 range finders, 2000 poses", |b| {
        let mut out = [0.0; 19];
        b.iter(|| {
            let mut hint = 0;
            for &(x, y, yaw) in &poses {
                let p = t.locate_from(hint, x, y, yaw);
                hint = p.piece;
                t.range_finders(&p, &ANGLES, &mut out);
                black_box(&out);
            }
        })
    });
    c.bench_function("surface_from (hinted), 2000 points", |b| {
        b.iter(|| {
            let mut hint = 0;
            for &(x, y, _) in &poses {
                let (s, h) = t.surface_from(hint, x, y);
                hint = h;
                black_box(s);
            }
        })
    });
    c.bench_function("Ground::surface_at (no hint), 2000 points", |b| {
        b.iter(|| {
            for &(x, y, _) in &poses {
                black_box(t.surface_at(x, y));
            }
        })
    });
    c.bench_function("Track::builtin(e-track-2)", |b| {
        b.iter(|| black_box(Track::builtin("e-track-2").unwrap()))
    });
}

criterion_group!(benches, track_queries);
criterion_main!(benches);
