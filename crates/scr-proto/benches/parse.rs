//! Hot-path costs: parsing a full captured sensor message into a kept frame,
//! encoding an action and a frame into a reused buffer. Baseline: the usual
//! client approach (split into a map of owned names and `Vec<f64>`).
//!
//! cargo bench -p scr-proto --bench parse -- --warm-up-time 1 --measurement-time 3

use std::collections::HashMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use scr_proto::{Action, SensorFrame, Strictness, parse_server_message};

/// Line 100 of `sensors-first-200.txt` (car moving, 621 bytes), verbatim,
/// with the server's trailing NUL put back.
const CAPTURED: &[u8] = include_bytes!("captured-line-100.txt");

/// The typical allocation-heavy way: names and values into a map.
fn parse_with_split(text: &str) -> HashMap<String, Vec<f64>> {
    text.trim_end_matches('\0')
        .split(')')
        .filter_map(|group| {
            let mut words = group.trim_start_matches('(').split(' ');
            let name = words.next().filter(|n| !n.is_empty())?;
            Some((
                name.to_owned(),
                words.filter_map(|w| w.parse().ok()).collect(),
            ))
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let mut frame = SensorFrame::default();
    c.bench_function("sensor message: parse_into (strict)", |b| {
        b.iter(|| {
            frame
                .parse_into(black_box(CAPTURED), Strictness::Strict)
                .unwrap()
        })
    });
    c.bench_function("sensor message: parse_server_message (lenient)", |b| {
        b.iter(|| {
            parse_server_message(black_box(CAPTURED), &mut frame, Strictness::Lenient).unwrap()
        })
    });
    let text = std::str::from_utf8(CAPTURED).unwrap();
    c.bench_function(
        "sensor message: baseline split into HashMap<String, Vec<f64>>",
        |b| b.iter(|| parse_with_split(black_box(text))),
    );

    frame.parse_into(CAPTURED, Strictness::Strict).unwrap();
    let mut out = Vec::with_capacity(1024);
    c.bench_function("sensor message: encode_into reused Vec", |b| {
        b.iter(|| {
            out.clear();
            black_box(&frame).encode_into(&mut out);
        })
    });

    let action = Action {
        accel: 1.0,
        gear: 2,
        steer: 0.0172833,
        ..Action::default()
    };
    c.bench_function("action: encode_into reused Vec", |b| {
        b.iter(|| {
            out.clear();
            black_box(&action).encode_into(&mut out);
        })
    });
    let mut buf = [0u8; 128];
    c.bench_function("action: encode_to_slice [u8; 128]", |b| {
        b.iter(|| black_box(&action).encode_to_slice(&mut buf))
    });
    let wire = b"(accel 1)(brake 0)(gear 2)(steer 0.0172833)(clutch 0)(focus 0)(meta 0)";
    c.bench_function("action: parse (server semantics)", |b| {
        b.iter(|| Action::parse(black_box(wire)))
    });
    c.bench_function("action: parse_strict", |b| {
        b.iter(|| Action::parse_strict(black_box(wire)))
    });
}

criterion_group!(parse, benches);
criterion_main!(parse);
