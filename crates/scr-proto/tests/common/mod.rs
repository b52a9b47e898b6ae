//! Access to the recorded TORCS traffic in `../shared/scr-captures/`.
#![allow(dead_code)]

use std::path::PathBuf;

/// The captures folder, or `None` (with a message) when this checkout has none.
pub fn captures_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/scr-captures"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: no SCR captures at {}", dir.display());
        None
    }
}

/// A capture file's text, or `None` when the folder is absent.
pub fn read_capture(name: &str) -> Option<String> {
    let path = captures_dir()?.join(name);
    Some(std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
}

/// Direction of a recorded datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    ClientToServer,
    ServerToClient,
}

/// One datagram of a timestamped transcript.
#[derive(Debug, Clone)]
pub struct Datagram {
    pub line: usize,
    pub time: f64,
    pub dir: Dir,
    pub bytes: Vec<u8>,
    /// The comment lines (`# ...`) just before this datagram.
    pub comment: String,
}

/// Parses `  1.002834  S>C  [17 bytes]  ***identified***\0` lines; the
/// written `\0` becomes a NUL byte and the stated length is checked.
pub fn datagrams(text: &str) -> Vec<Datagram> {
    let mut out = Vec::new();
    let mut comment = String::new();
    for (n, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if let Some(c) = trimmed.strip_prefix('#') {
            comment.push_str(c.trim());
            comment.push('\n');
            continue;
        }
        let mut parts = trimmed.splitn(2, "  ");
        let (Some(time), Some(rest)) = (parts.next(), parts.next()) else {
            continue;
        };
        let Ok(time) = time.parse::<f64>() else {
            continue;
        };
        let dir = if let Some(r) = rest.strip_prefix("C>S  ") {
            (Dir::ClientToServer, r)
        } else if let Some(r) = rest.strip_prefix("S>C  ") {
            (Dir::ServerToClient, r)
        } else {
            continue; // "....  (nothing received)"
        };
        let (dir, rest) = dir;
        let close = rest
            .find(" bytes]")
            .unwrap_or_else(|| panic!("line {}: no byte count", n + 1));
        let len: usize = rest[1..close].parse().unwrap();
        let payload = &rest[close + " bytes]".len()..];
        let payload = payload.strip_prefix("  ").unwrap_or(payload);
        let bytes = payload.replace("\\0", "\0").into_bytes();
        assert_eq!(
            bytes.len(),
            len,
            "line {}: stated length differs from the text",
            n + 1
        );
        out.push(Datagram {
            line: n + 1,
            time,
            dir,
            bytes,
            comment: std::mem::take(&mut comment),
        });
    }
    out
}
