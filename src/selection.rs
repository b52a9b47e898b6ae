//! Model selection, as stable-baselines3's `EvalCallback` does it: at every checkpoint the
//! learner drives one lap from the grid of its training track without exploration; the
//! fastest finished lap so far names the run's best agent, which evaluation then uses.
//!
//! DDPG and ERL are unstable (thesis §5.2, §5.4.1: a 90 % drop late in training), so the
//! last agent of a run is often not its best. The lap only reads the agent, so a run trains
//! exactly as it would without it. Every lap is a row of `evaluations.csv`; the best is
//! recorded in `best.toml`, next to the learner's own best file (`best.ddpg`,
//! `best-trained-genome.json`).

use std::path::Path;

use anyhow::{Context, Result};
use scr_env::EnvConfig;
use scr_sim::track::Track;
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::evaluate::evaluation_lap;
use crate::laptimes::{LapResult, dnf_spelling, round_cs, round_ms};
use crate::policy::Policy;
use crate::run_dir::RunDir;

// Every selection lap: episode, lap time (empty when not finished), wall contacts, time
// off the track, why the lap was not finished; the best so far in `best.toml`.
use crate::run_dir::files::{BEST_LAP as BEST, EVALUATIONS};

/// The fastest finished selection lap of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BestLap {
    /// Training episodes done when the agent drove it.
    pub episode: u64,
    /// Its lap time in seconds.
    pub lap_time_s: f64,
}

/// The run's best selection lap, if any lap has been finished.
pub fn best_lap(dir: &Path) -> Result<Option<BestLap>> {
    let path = dir.join(BEST);
    match std::fs::read_to_string(&path) {
        Ok(text) => toml::from_str(&text)
            .map(Some)
            .with_context(|| format!("{} is not a best-lap record", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", path.display())),
    }
}

/// One row of `evaluations.csv`. Lap time and time off the track are rounded as in
/// `laptimes.csv`; the DNF reason has its one spelling ([`crate::laptimes::dnf_spelling`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionLap {
    /// Training episodes done when the agent drove it.
    pub episode: u64,
    /// Lap time in seconds; `None` when the lap was not finished.
    pub lap_time_s: Option<f64>,
    /// Wall contacts during the lap.
    pub wall_contacts: u32,
    /// Simulated seconds off the track.
    pub off_track_s: f64,
    /// Why the lap was not finished, if it was not.
    pub dnf_reason: Option<String>,
}

/// Every selection lap of the run in `dir`, in order; empty when it has no
/// `evaluations.csv`. Reads the files of every version (older ones wrote `;` for `,` in
/// the reasons; the reasons come back in their one spelling).
pub fn selection_laps(dir: &Path) -> Result<Vec<SelectionLap>> {
    let path = dir.join(EVALUATIONS);
    let mut reader = match csv::Reader::from_path(&path) {
        Ok(reader) => reader,
        Err(e) => {
            if let csv::ErrorKind::Io(io) = e.kind()
                && io.kind() == std::io::ErrorKind::NotFound
            {
                return Ok(Vec::new());
            }
            return Err(e).with_context(|| format!("cannot read {}", path.display()));
        }
    };
    reader
        .deserialize::<SelectionLap>()
        .map(|row| {
            let mut row =
                row.with_context(|| format!("{} is not a list of selection laps", path.display()))?;
            row.dnf_reason = row.dnf_reason.map(|r| dnf_spelling(&r).to_owned());
            Ok(row)
        })
        .collect()
}

/// The finished selection laps of the run in `dir`: (episodes done, lap time in seconds).
/// Empty when the run has no `evaluations.csv`.
pub fn finished_laps(dir: &Path) -> Result<Vec<(u64, f64)>> {
    Ok(selection_laps(dir)?
        .into_iter()
        .filter_map(|lap| Some((lap.episode, lap.lap_time_s?)))
        .collect())
}

/// Drives `policy` for one lap from the grid of `track` as it drives in training
/// (`trained`: its held actions and gearbox, [`evaluation_lap`]), logs the lap as done
/// after `episode` training episodes, and returns whether it is the fastest finished
/// lap of the run so far. Then `save_agent` saves the agent that drove it, before the
/// lap is recorded as the best: `best.toml` never names a lap whose agent is not on disk.
pub fn selection_lap(
    dir: &RunDir,
    track: &Track,
    episode: u64,
    policy: &mut dyn Policy,
    trained: &EnvConfig,
    save_agent: impl FnOnce() -> Result<()>,
) -> Result<bool> {
    let lap = evaluation_lap("selection", track, trained, policy)?;
    crate::fault::before_foreign_write();
    append(dir, episode, &lap)?;
    let Some(lap_time_s) = lap.lap_time_s else {
        return Ok(false);
    };
    let best = best_lap(dir.path())?;
    if best.is_some_and(|b| b.lap_time_s <= lap_time_s) {
        return Ok(false);
    }
    save_agent()?;
    let record = BestLap {
        episode,
        lap_time_s,
    };
    write_atomic(&dir.file(BEST), toml::to_string(&record)?.as_bytes())?;
    Ok(true)
}

fn append(dir: &RunDir, episode: u64, lap: &LapResult) -> Result<()> {
    let path = dir.file(EVALUATIONS);
    let fresh = !path.exists();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    let mut writer = csv::WriterBuilder::new()
        .has_headers(fresh)
        .from_writer(file);
    let row = SelectionLap {
        episode,
        lap_time_s: lap.lap_time_s.map(round_ms),
        wall_contacts: lap.wall_contacts,
        off_track_s: round_cs(lap.off_track_s),
        dnf_reason: lap
            .dnf_reason
            .as_deref()
            .map(|r| dnf_spelling(r).to_owned()),
    };
    writer
        .serialize(&row)
        .and_then(|()| writer.flush().map_err(csv::Error::from))
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-written controller of `evaluate`'s tests, its target speeds scaled by `speed`.
    fn driver(speed: f32) -> impl FnMut(&[f32]) -> [f32; 2] {
        move |obs: &[f32]| {
            let target = speed * (60.0 + 190.0 * obs[4]);
            [
                obs[0] * 10.0 - obs[8] * 0.3,
                ((target - obs[9] * 300.0) / 20.0).clamp(-1.0, 1.0),
            ]
        }
    }

    #[test]
    fn the_fastest_finished_lap_is_the_best_and_every_lap_is_logged() {
        let tmp = tempfile::tempdir().unwrap();
        let config = toml::Table::new();
        let (dir, _) = RunDir::open(tmp.path().join("run"), "ddpg", 1, config, false).unwrap();
        let track = Track::builtin("e-track-5").unwrap();
        assert_eq!(best_lap(dir.path()).unwrap(), None);

        assert!(
            selection_lap(
                &dir,
                &track,
                50,
                &mut driver(0.6),
                &EnvConfig::thesis(),
                || Ok(())
            )
            .unwrap()
        );
        let first = best_lap(dir.path()).unwrap().unwrap();
        assert_eq!(first.episode, 50);
        // Parked: no lap, never the best.
        let mut parked = |_: &[f32]| [0.0_f32, -1.0];
        assert!(
            !selection_lap(&dir, &track, 100, &mut parked, &EnvConfig::thesis(), || Ok(
                ()
            ))
            .unwrap()
        );
        // Faster: the new best.
        assert!(
            selection_lap(
                &dir,
                &track,
                150,
                &mut driver(1.0),
                &EnvConfig::thesis(),
                || Ok(())
            )
            .unwrap()
        );
        let best = best_lap(dir.path()).unwrap().unwrap();
        assert_eq!(best.episode, 150);
        assert!(best.lap_time_s < first.lap_time_s, "{best:?} vs {first:?}");
        // Slower again: the best stays.
        assert!(
            !selection_lap(
                &dir,
                &track,
                200,
                &mut driver(0.6),
                &EnvConfig::thesis(),
                || Ok(())
            )
            .unwrap()
        );
        assert_eq!(best_lap(dir.path()).unwrap(), Some(best));

        let finished = finished_laps(dir.path()).unwrap();
        assert_eq!(finished.len(), 3);
        assert_eq!(finished[1], (150, best.lap_time_s));

        let log = std::fs::read_to_string(dir.file(EVALUATIONS)).unwrap();
        let rows: Vec<&str> = log.lines().collect();
        assert_eq!(rows.len(), 5, "{log}");
        assert_eq!(
            rows[0],
            "episode,lap_time_s,wall_contacts,off_track_s,dnf_reason"
        );
        assert!(rows[2].starts_with("100,,") && rows[2].len() > "100,,0,0,".len());
        assert!(rows[3].starts_with(&format!("150,{}", best.lap_time_s)));
        let laps = selection_laps(dir.path()).unwrap();
        assert_eq!(laps.len(), 4);
        assert_eq!(laps[1].lap_time_s, None);
        assert!(laps[1].dnf_reason.is_some());
    }

    /// Every committed run's `evaluations.csv` reads back, with the elimination spelt one
    /// way although the files spell it two ways (quoted with `,`, and with `;`).
    #[test]
    fn committed_evaluation_logs_read_back() {
        let runs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results/runs");
        let mut reasons = std::collections::BTreeSet::new();
        let mut files = 0;
        for entry in std::fs::read_dir(&runs).unwrap() {
            let dir = entry.unwrap().path();
            if !dir.join(EVALUATIONS).exists() {
                continue;
            }
            files += 1;
            let laps = selection_laps(&dir).unwrap();
            assert!(!laps.is_empty(), "{dir:?}");
            reasons.extend(laps.into_iter().filter_map(|l| l.dnf_reason));
        }
        assert!(files >= 10, "{files} run directories with selection laps");
        let eliminated: Vec<&String> = reasons
            .iter()
            .filter(|r| r.contains("eliminated"))
            .collect();
        assert_eq!(eliminated, [crate::laptimes::ELIMINATED], "{reasons:?}");
    }

    #[test]
    fn a_broken_evaluation_log_names_its_file() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(
            tmp.path().join(EVALUATIONS),
            "episode,lap_time_s,wall_contacts,off_track_s,dnf_reason\nfifty,,0,0,\n",
        )
        .unwrap();
        let err = format!("{:#}", finished_laps(tmp.path()).unwrap_err());
        assert!(err.contains("evaluations.csv"), "{err}");
    }
}
