//! Per-message cost of the hot paths in on-CPU time, which stays meaningful
//! on a machine shared with other jobs (criterion measures wall time).
//! Linux only for the CPU column (`/proc/thread-self/schedstat`).
//!
//! ```text
//! cargo run --release -p scr-proto --example cpu_time
//! ```

use std::hint::black_box;
use std::time::Instant;

use scr_proto::{Action, SensorFrame, Strictness};

/// Line 100 of `sensors-first-200.txt`, as in the criterion bench.
const CAPTURED: &[u8] = include_bytes!("../benches/captured-line-100.txt");

/// Nanoseconds this thread has run on a CPU, if the kernel says.
fn cpu_ns() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    stat.split_whitespace().next()?.parse().ok()
}

fn measure(name: &str, iterations: u32, mut op: impl FnMut()) {
    for _ in 0..iterations / 10 {
        op();
    }
    let (cpu0, wall0) = (cpu_ns(), Instant::now());
    for _ in 0..iterations {
        op();
    }
    let wall = wall0.elapsed().as_nanos() as f64 / f64::from(iterations);
    let cpu = cpu0
        .zip(cpu_ns())
        .map(|(a, b)| (b - a) as f64 / f64::from(iterations));
    let cpu = cpu.map_or("n/a".to_owned(), |c| format!("{c:.0}"));
    println!("| {name} | {cpu} | {wall:.0} |");
}

const USAGE: &str = "\
Per-message on-CPU cost of the parse and encode hot paths (Linux only for the CPU
column, from /proc/thread-self/schedstat).

usage: cargo run --release -p scr-proto --example cpu_time";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let mut frame = SensorFrame::default();
    frame.parse_into(CAPTURED, Strictness::Strict).unwrap();
    let mut out = Vec::with_capacity(1024);
    let action = Action {
        accel: 1.0,
        gear: 2,
        steer: 0.0172833,
        ..Action::default()
    };
    println!("| operation | CPU ns/op | wall ns/op |");
    println!("| --- | --- | --- |");
    measure("sensor message: parse_into (strict)", 1_000_000, || {
        frame
            .parse_into(black_box(CAPTURED), Strictness::Strict)
            .unwrap();
    });
    measure("sensor message: encode_into reused Vec", 500_000, || {
        out.clear();
        black_box(&frame).encode_into(&mut out);
    });
    measure("action: encode_into reused Vec", 2_000_000, || {
        out.clear();
        black_box(&action).encode_into(&mut out);
    });
    measure("action: parse (server semantics)", 2_000_000, || {
        black_box(Action::parse(black_box(
            b"(accel 1)(brake 0)(gear 2)(steer 0.0172833)(clutch 0)(focus 0)(meta 0)",
        )));
    });
}
