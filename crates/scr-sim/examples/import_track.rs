//! Import a TORCS track XML file into scr-sim's JSON track format.
//!
//! ```text
//! cargo run -p scr-sim --example import_track -- PATH/TO/track.xml [SOURCE-NOTE] > out.json
//! ```
//! Prints the track's name, length and piece count to stderr, and the JSON
//! to stdout. The optional second argument fills the `source` field.

use std::process::ExitCode;

use scr_sim::track::{Track, import_file};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: import_track PATH/TO/track.xml [SOURCE-NOTE] > out.json");
        return ExitCode::FAILURE;
    };
    let mut data = match import_file(path.as_ref()) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    data.source = args
        .next()
        .unwrap_or_else(|| format!("TORCS track file {path}"));
    let json = data.to_json();
    match Track::from_data(data) {
        Ok(t) => eprintln!(
            "{}: length {:.2} m, width {} m, {} segments, {} pieces",
            t.name(),
            t.length(),
            t.width(),
            t.data().segments.len(),
            t.pieces().len()
        ),
        Err(e) => {
            eprintln!("error: imported, but the track does not build: {e}");
            return ExitCode::FAILURE;
        }
    }
    print!("{json}");
    ExitCode::SUCCESS
}
