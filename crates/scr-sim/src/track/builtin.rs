//! Built-in tracks, compiled in from `crates/scr-sim/tracks/*.json`.
//!
//! Derived from TORCS 1.3.7 track files by `examples/import_track.rs`;
//! GPL-2.0-or-later, authors named in each file and in `tracks/README.md`.

/// Names of the built-in tracks.
pub const NAMES: &[&str] = &["e-track-2", "e-track-5", "alpine-1", "forza"];

/// The JSON text of a built-in track.
pub fn json(name: &str) -> Option<&'static str> {
    Some(match name {
        "e-track-2" => include_str!("../../tracks/e-track-2.json"),
        "e-track-5" => include_str!("../../tracks/e-track-5.json"),
        "alpine-1" => include_str!("../../tracks/alpine-1.json"),
        "forza" => include_str!("../../tracks/forza.json"),
        _ => return None,
    })
}
