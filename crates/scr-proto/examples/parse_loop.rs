//! A fixed parse loop for instruction counting, which stays repeatable on a
//! loaded machine (wall and even CPU time do not). Divide the `parse_into`
//! inclusive count by the iterations.
//!
//! ```text
//! cargo build --release -p scr-proto --example parse_loop
//! valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.out \
//!     target/release/examples/parse_loop 20000
//! callgrind_annotate --inclusive=yes /tmp/cg.out | grep parse_into
//! ```

use std::hint::black_box;

use scr_proto::{SensorFrame, Strictness};

/// Line 100 of `sensors-first-200.txt`, as in the criterion bench.
const CAPTURED: &[u8] = include_bytes!("../benches/captured-line-100.txt");

const USAGE: &str = "\
A fixed loop of sensor-message parses, for counting instructions (callgrind): divide the
parse_into inclusive count by the iterations.

usage: target/release/examples/parse_loop [iterations]";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let iterations: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20_000);
    let mut frame = SensorFrame::default();
    for _ in 0..iterations {
        frame
            .parse_into(black_box(CAPTURED), Strictness::Strict)
            .unwrap();
    }
    black_box(&frame);
    println!("{iterations} parses, rpm {}", frame.rpm);
}
