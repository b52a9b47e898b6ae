//! The lap-time table (thesis Table 5): one no-reset lap per agent and track.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

/// How one agent's evaluation lap on one track went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LapResult {
    /// The agent: `NEAT`, `DDPG`, `ERL`, `Bot`, …
    pub agent: String,
    /// The track's name, e.g. `e-track-2`.
    pub track: String,
    /// Lap time in seconds; `None` when the lap was not finished.
    pub lap_time_s: Option<f64>,
    /// Wall contacts during the lap.
    pub wall_contacts: u32,
    /// Simulated seconds off the track.
    pub off_track_s: f64,
    /// Why the lap was not finished (DNF), if it was not.
    pub dnf_reason: Option<String>,
}

/// `m:ss.s`, as lap times are read.
pub fn format_lap_time(seconds: f64) -> String {
    let tenths = (seconds * 10.0).round() as u64;
    format!("{}:{:02}.{}", tenths / 600, (tenths / 10) % 60, tenths % 10)
}

/// The Markdown table: a row per track, a column per agent, `*` for wall contact, like Table 5.
pub fn markdown_table(results: &[LapResult]) -> String {
    let agents = unique(results.iter().map(|r| r.agent.as_str()));
    let tracks = unique(results.iter().map(|r| r.track.as_str()));
    let mut out = String::new();
    let _ = writeln!(out, "| Track | {} |", agents.join(" | "));
    let _ = writeln!(out, "| --- |{}", " --- |".repeat(agents.len()));
    for track in &tracks {
        let cells: Vec<String> = agents
            .iter()
            .map(|agent| {
                match results
                    .iter()
                    .find(|r| &r.agent == agent && &r.track == track)
                {
                    None => "–".to_owned(),
                    Some(r) => match r.lap_time_s {
                        Some(t) => format!(
                            "{}{}",
                            format_lap_time(t),
                            if r.wall_contacts > 0 { "*" } else { "" }
                        ),
                        None => format!("DNF ({})", r.dnf_reason.as_deref().unwrap_or("unknown")),
                    },
                }
            })
            .collect();
        let _ = writeln!(out, "| {track} | {} |", cells.join(" | "));
    }
    out.push_str("\n\\* the car touched a wall during the lap.\n");
    out
}

/// Writes `laptimes.md` and `laptimes.csv` into `dir`, atomically.
pub fn write(dir: &Path, results: &[LapResult]) -> std::io::Result<()> {
    crate::atomic::write_atomic(&dir.join("laptimes.md"), markdown_table(results).as_bytes())?;
    let mut writer = csv::Writer::from_writer(Vec::new());
    for r in results {
        writer.serialize(r).map_err(std::io::Error::other)?;
    }
    let bytes = writer.into_inner().map_err(|e| e.into_error())?;
    crate::atomic::write_atomic(&dir.join("laptimes.csv"), &bytes)
}

fn unique<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen = Vec::new();
    for name in names {
        if !seen.contains(&name) {
            seen.push(name);
        }
    }
    seen
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(agent: &str, track: &str, lap: Option<f64>, walls: u32) -> LapResult {
        LapResult {
            agent: agent.into(),
            track: track.into(),
            lap_time_s: lap,
            wall_contacts: walls,
            off_track_s: 0.0,
            dnf_reason: lap.is_none().then(|| "stuck against a wall".into()),
        }
    }

    #[test]
    fn lap_times_read_as_minutes_seconds_tenths() {
        assert_eq!(format_lap_time(103.04), "1:43.0");
        assert_eq!(format_lap_time(59.96), "1:00.0");
        assert_eq!(format_lap_time(7.25), "0:07.3");
    }

    #[test]
    fn table_has_a_row_per_track_and_marks_walls_and_dnf() {
        let table = markdown_table(&[
            result("ERL", "e-track-2", Some(103.0), 0),
            result("Bot", "e-track-2", Some(117.0), 1),
            result("ERL", "forza", None, 3),
        ]);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[0], "| Track | ERL | Bot |");
        assert_eq!(lines[2], "| e-track-2 | 1:43.0 | 1:57.0* |");
        assert_eq!(lines[3], "| forza | DNF (stuck against a wall) | – |");
    }

    #[test]
    fn csv_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![
            result("NEAT", "alpine-1", Some(255.5), 0),
            result("DDPG", "forza", None, 2),
        ];
        write(dir.path(), &rows).unwrap();
        let back: Vec<LapResult> = csv::Reader::from_path(dir.path().join("laptimes.csv"))
            .unwrap()
            .deserialize()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(back, rows);
    }
}
