//! Model selection, as stable-baselines3's `EvalCallback` does it: at every checkpoint the
//! learner drives one lap from the grid of its training track without exploration; the
//! fastest finished lap so far names the run's best agent, which evaluation then uses.
//!
//! DDPG and ERL are unstable (thesis §5.2, §5.4.1: a 90 % drop late in training), so the
//! last agent of a run is often not its best. The lap only reads the agent, so a run trains
//! exactly as it would without it. Every lap is a row of `evaluations.csv`; the best is
//! recorded in `best.toml`, next to the learner's own best file (`best.ddpg`,
//! `best-trained-genome.json`).

use std::io::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use scr_sim::track::Track;
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::evaluate::evaluation_lap;
use crate::laptimes::LapResult;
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

/// The finished selection laps of the run in `dir`: (episodes done, lap time in seconds).
/// Empty when the run has no `evaluations.csv`.
pub fn finished_laps(dir: &Path) -> Result<Vec<(u64, f64)>> {
    let path = dir.join(EVALUATIONS);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let mut laps = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let mut fields = line.split(',');
        let bad = || {
            format!(
                "{} line {}: {line:?} is not a selection lap",
                path.display(),
                n + 1
            )
        };
        let episode = fields
            .next()
            .and_then(|f| f.parse().ok())
            .with_context(bad)?;
        match fields.next() {
            Some("") => {}
            Some(t) => laps.push((episode, t.parse().ok().with_context(bad)?)),
            None => anyhow::bail!(bad()),
        }
    }
    Ok(laps)
}

/// Drives `policy` for one lap from the grid of `track`, logs the lap as done after
/// `episode` training episodes, and returns whether it is the fastest finished lap of the
/// run so far. Then `save_agent` saves the agent that drove it, before the lap is recorded
/// as the best: `best.toml` never names a lap whose agent is not on disk.
pub fn selection_lap(
    dir: &RunDir,
    track: &Track,
    episode: u64,
    policy: &mut dyn Policy,
    save_agent: impl FnOnce() -> Result<()>,
) -> Result<bool> {
    let lap = evaluation_lap("selection", track, policy)?;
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
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    if fresh {
        writeln!(
            file,
            "episode,lap_time_s,wall_contacts,off_track_s,dnf_reason"
        )?;
    }
    writeln!(
        file,
        "{episode},{},{},{},{}",
        lap.lap_time_s.map(|t| t.to_string()).unwrap_or_default(),
        lap.wall_contacts,
        lap.off_track_s,
        lap.dnf_reason.as_deref().unwrap_or("").replace(',', ";"),
    )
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

        assert!(selection_lap(&dir, &track, 50, &mut driver(0.6), || Ok(())).unwrap());
        let first = best_lap(dir.path()).unwrap().unwrap();
        assert_eq!(first.episode, 50);
        // Parked: no lap, never the best.
        let mut parked = |_: &[f32]| [0.0_f32, -1.0];
        assert!(!selection_lap(&dir, &track, 100, &mut parked, || Ok(())).unwrap());
        // Faster: the new best.
        assert!(selection_lap(&dir, &track, 150, &mut driver(1.0), || Ok(())).unwrap());
        let best = best_lap(dir.path()).unwrap().unwrap();
        assert_eq!(best.episode, 150);
        assert!(best.lap_time_s < first.lap_time_s, "{best:?} vs {first:?}");
        // Slower again: the best stays.
        assert!(!selection_lap(&dir, &track, 200, &mut driver(0.6), || Ok(())).unwrap());
        assert_eq!(best_lap(dir.path()).unwrap(), Some(best));

        let finished = finished_laps(dir.path()).unwrap();
        assert_eq!(finished.len(), 3);
        assert_eq!(finished[1], (150, best.lap_time_s));

        let log = std::fs::read_to_string(dir.file(EVALUATIONS)).unwrap();
        let rows: Vec<&str> = log.lines().collect();
        assert_eq!(rows.len(), 5, "{log}");
        assert!(rows[2].starts_with("100,,") && rows[2].len() > "100,,0,0,".len());
        assert!(rows[3].starts_with(&format!("150,{}", best.lap_time_s)));
    }
}
