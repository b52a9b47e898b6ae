//! The lap-time table (thesis Table 5): one no-reset lap per agent and track.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::run_dir::files;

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
    /// Which of the run's agents drove, e.g. `best lap, episode 1,558` (as `saved_agent::driver` names it);
    /// `None` where it was not recorded (files written before the column existed).
    #[serde(default)]
    pub driver: Option<String>,
}

impl LapResult {
    /// The same lap, naming the agent that drove it.
    pub fn driven_by(mut self, driver: impl Into<String>) -> Self {
        self.driver = Some(driver.into());
        self
    }
}

/// The one spelling of each reason a lap was not finished: the bot's races and older
/// run directories wrote the elimination in other words (and with `;` for `,`).
pub fn dnf_spelling(reason: &str) -> &str {
    match reason {
        "eliminated: too slow for the lap-time limit, or damaged"
        | "eliminated: too slow for the lap-time limit; or damaged"
        | "eliminated (lap-time limit or damage)" => ELIMINATED,
        other => other,
    }
}

/// How a lap ended when the server eliminated the car.
pub const ELIMINATED: &str = "eliminated (lap-time limit or damage)";

/// Seconds rounded to the millisecond, as lap times are timed (the files' precision).
pub fn round_ms(seconds: f64) -> f64 {
    (seconds * 1000.0).round() / 1000.0
}

/// Seconds rounded to the hundredth, for time spent off the track.
pub fn round_cs(seconds: f64) -> f64 {
    (seconds * 100.0).round() / 100.0
}

/// The row as written: times rounded, the DNF reason in its one spelling.
fn tidy(r: &LapResult) -> LapResult {
    LapResult {
        lap_time_s: r.lap_time_s.map(round_ms),
        off_track_s: round_cs(r.off_track_s),
        dnf_reason: r.dnf_reason.as_deref().map(|d| dnf_spelling(d).to_owned()),
        ..r.clone()
    }
}

/// `m:ss.s`, as lap times are read.
pub fn format_lap_time(seconds: f64) -> String {
    let tenths = (seconds * 10.0).round() as u64;
    format!("{}:{:02}.{}", tenths / 600, (tenths / 10) % 60, tenths % 10)
}

/// The Markdown table: a row per track, a column per agent, `*` for wall contact, like
/// Table 5. When the results name their drivers, the first row says which agent of each
/// run drove (its pick and episode); the footnote on `*` appears when a cell has one.
pub fn markdown_table(results: &[LapResult]) -> String {
    let agents = unique(results.iter().map(|r| r.agent.as_str()));
    let tracks = unique(results.iter().map(|r| r.track.as_str()));
    let mut out = String::new();
    let _ = writeln!(out, "| Track | {} |", agents.join(" | "));
    let _ = writeln!(out, "| --- |{}", " --- |".repeat(agents.len()));
    if results.iter().any(|r| r.driver.is_some()) {
        let drivers: Vec<String> = agents
            .iter()
            .map(|agent| {
                let named = unique(
                    results
                        .iter()
                        .filter(|r| &r.agent == agent)
                        .filter_map(|r| r.driver.as_deref()),
                );
                if named.is_empty() {
                    "–".to_owned()
                } else {
                    named.join("; ")
                }
            })
            .collect();
        let _ = writeln!(out, "| *driver* | {} |", drivers.join(" | "));
    }
    let mut walls = false;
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
                        Some(t) => {
                            walls |= r.wall_contacts > 0;
                            format!(
                                "{}{}",
                                format_lap_time(t),
                                if r.wall_contacts > 0 { "*" } else { "" }
                            )
                        }
                        None => format!(
                            "DNF ({})",
                            dnf_spelling(r.dnf_reason.as_deref().unwrap_or("unknown"))
                        ),
                    },
                }
            })
            .collect();
        let _ = writeln!(out, "| {track} | {} |", cells.join(" | "));
    }
    if walls {
        out.push_str("\n\\* the car touched a wall during the lap.\n");
    }
    out
}

/// Writes `laptimes.md` and `laptimes.csv` into `dir`, atomically. The CSV has lap times
/// to the millisecond and time off the track to the hundredth of a second.
pub fn write(dir: &Path, results: &[LapResult]) -> std::io::Result<()> {
    crate::atomic::write_atomic(
        &dir.join(files::LAPTIMES_MD),
        markdown_table(results).as_bytes(),
    )?;
    let mut writer = csv::Writer::from_writer(Vec::new());
    for r in results {
        writer.serialize(tidy(r)).map_err(std::io::Error::other)?;
    }
    let bytes = writer.into_inner().map_err(|e| e.into_error())?;
    crate::atomic::write_atomic(&dir.join(files::LAPTIMES_CSV), &bytes)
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
            driver: None,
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
        assert_eq!(
            lines.last(),
            Some(&"\\* the car touched a wall during the lap.")
        );
    }

    #[test]
    fn the_wall_footnote_needs_a_star_and_drivers_get_a_row() {
        let mut dnf_with_walls = result("ERL", "forza", None, 3);
        dnf_with_walls.dnf_reason =
            Some("eliminated: too slow for the lap-time limit; or damaged".into());
        let table = markdown_table(&[
            result("ERL", "e-track-2", Some(103.0), 0).driven_by("best lap, episode 1,558"),
            dnf_with_walls.driven_by("best lap, episode 1,558"),
            result("Bot", "e-track-2", Some(117.0), 0).driven_by("reference bot"),
        ]);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(
            lines[2],
            "| *driver* | best lap, episode 1,558 | reference bot |"
        );
        // A DNF's wall contacts get no star, so no footnote; one spelling of the reason.
        assert_eq!(lines[4], format!("| forza | DNF ({ELIMINATED}) | – |"));
        assert!(!table.contains("touched a wall"), "{table}");
    }

    #[test]
    fn csv_rounds_times_and_spells_reasons_one_way() {
        let dir = tempfile::tempdir().unwrap();
        let mut lap = result("DDPG", "e-track-2", Some(188.030_000_000_1), 0);
        lap.off_track_s = 7.458_000_000_000_002;
        let mut dnf = result("Bot", "forza", None, 0);
        dnf.dnf_reason = Some("eliminated (lap-time limit or damage)".into());
        write(dir.path(), &[lap, dnf]).unwrap();
        let text = std::fs::read_to_string(dir.path().join("laptimes.csv")).unwrap();
        let rows: Vec<&str> = text.lines().collect();
        assert_eq!(rows[1], "DDPG,e-track-2,188.03,0,7.46,,");
        assert_eq!(rows[2], format!("Bot,forza,,0,0.0,{ELIMINATED},"));
    }

    #[test]
    fn committed_lap_tables_without_a_driver_column_still_read() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results/runs/ddpg-seed1/laptimes.csv");
        let back: Vec<LapResult> = csv::Reader::from_path(&path)
            .unwrap()
            .deserialize()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(back.len(), 4);
        assert!(back.iter().all(|r| r.driver.is_none()));
        assert_eq!(back[2].lap_time_s, Some(176.122));
    }

    #[test]
    fn csv_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![
            result("NEAT", "alpine-1", Some(255.5), 0).driven_by("last, episode 2,500"),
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
