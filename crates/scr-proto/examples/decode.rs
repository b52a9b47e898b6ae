//! Reads one raw SCR message per line from stdin and prints one JSON object
//! per line: `{"sensors": {...}}`, `{"control": "Restart"}`,
//! `{"action": {...}}`, `{"identification": {...}}`, or `{"error": "..."}`
//! for a line that is none of these (and carries on).
//!
//! ```text
//! cargo run -p scr-proto --features serde --example decode < ../shared/scr-captures/sensors-first-200.txt
//! ```
//!
//! A written `\0` (as in the capture transcripts) is read as a NUL byte.

use std::io::{BufRead, Write};

use scr_proto::{Action, Control, DEFAULT_ID, Identification, SensorFrame, Strictness};
use serde::Serialize;

/// One output line; serialised as `{"sensors": ...}`, `{"error": ...}` etc.,
/// with the fields in declaration order.
#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
#[allow(clippy::large_enum_variant)] // one value per line, never stored
enum Decoded {
    Control(Control),
    Sensors(SensorFrame),
    Action(Action),
    Identification(Identification),
    Error(String),
}

fn decode(line: &[u8]) -> Decoded {
    if let Some(control) = Control::classify(line) {
        return Decoded::Control(control);
    }
    let sensors = match SensorFrame::parse(line, Strictness::Strict) {
        Ok(frame) => return Decoded::Sensors(frame),
        Err(e) => e,
    };
    if let Ok(action) = Action::parse_strict(line) {
        return Decoded::Action(action);
    }
    // As the server reads it: `SCRfoo(init -45 0 45)` is accepted, with default angles.
    if line.starts_with(DEFAULT_ID.as_bytes())
        && let Ok(ident) = Identification::parse(line)
    {
        return Decoded::Identification(ident);
    }
    // Say why it is not a sensor message, the most common input.
    Decoded::Error(sensors.to_string())
}

const USAGE: &str = "\
Reads one raw SCR message per line from stdin and prints one JSON object per line:
{\"sensors\": ...}, {\"control\": \"Restart\"}, {\"action\": ...}, {\"identification\": ...}, or
{\"error\": \"...\"} for a line that is none of these (and carries on). A written \\0 is read
as a NUL byte.

usage: cargo run -p scr-proto --example decode < messages.txt";

fn main() -> std::io::Result<()> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return Ok(());
    }
    let stdin = std::io::stdin().lock();
    let mut stdout = std::io::stdout().lock();
    for line in stdin.split(b'\n') {
        let mut line = line?;
        if line.last() == Some(&b'\r') {
            line.pop();
        }
        let line = unescape_nul(&line);
        let json = serde_json::to_string(&decode(&line)).map_err(std::io::Error::other)?;
        writeln!(stdout, "{json}")?;
    }
    Ok(())
}

/// Turns the two characters `\0` into a NUL byte.
fn unescape_nul(line: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(line.len());
    let mut i = 0;
    while i < line.len() {
        if line[i..].starts_with(b"\\0") {
            out.push(0);
            i += 2;
        } else {
            out.push(line[i]);
            i += 1;
        }
    }
    out
}
