//! What a resumed run checks and repairs before it goes on, at the level of the run
//! directory (each checkpoint file checks its own bytes in its crate):
//!
//! - a torn last row of `episodes.csv` or `evaluations.csv` (a power cut mid-write) is
//!   dropped, with a note on stderr; that episode or lap runs again;
//! - the rows must cover what the stage's progress file says is done, numbered
//!   0, 1, 2, …; rows after it are dropped (they run again);
//! - the selection laps of `evaluations.csv` up to that point must be the ones the stage
//!   drove, and `best.toml` must name one of them and its agent file must exist.
//!
//! When files disagree the run is refused, naming the file: resuming would silently give
//! another run than the one started.

use std::io::Write as _;
use std::path::Path;

use crate::atomic::write_atomic;
use crate::episode_log::{EpisodeLog, EpisodeRecord};
use crate::run_dir::{RunDir, RunDirError, files};

fn disagree(path: &Path, problem: impl Into<String>) -> RunDirError {
    RunDirError::Disagree {
        path: path.to_owned(),
        problem: problem.into(),
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RunDirError + '_ {
    move |source| RunDirError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Drops a last line without its newline (a row cut off mid-write) from the CSV file at
/// `path`, if there is one, and says so on stderr. Returns whether it did.
pub fn repair_torn_row(path: &Path) -> Result<bool, RunDirError> {
    let bytes = match std::fs::read(path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(io(path)(e)),
    };
    if bytes.is_empty() || bytes.ends_with(b"\n") {
        return Ok(false);
    }
    let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    write_atomic(path, &bytes[..keep]).map_err(io(path))?;
    let _ = writeln!(
        std::io::stderr(),
        "note: {}: dropped a torn last row ({:?}, cut off when the run was stopped); it runs again",
        path.display(),
        String::from_utf8_lossy(&bytes[keep..])
    );
    Ok(true)
}

/// The rows of `episodes.csv` (a torn last row repaired), checked to be numbered from 0.
pub fn logged_rows(dir: &RunDir) -> Result<Vec<EpisodeRecord>, RunDirError> {
    let path = dir.file(files::EPISODES);
    repair_torn_row(&path)?;
    if !path.exists() {
        return Ok(Vec::new());
    }
    let rows = EpisodeLog::read(&path)?;
    if let Some((i, row)) = rows
        .iter()
        .enumerate()
        .find(|(i, r)| r.episode != *i as u64)
    {
        return Err(disagree(
            &path,
            format!("row {} is episode {}, not {i}", i + 1, row.episode),
        ));
    }
    Ok(rows)
}

/// Checks that `episodes.csv` holds the `done` episodes `progress` (a progress file's name)
/// counts; when `drop_after`, drops the rows after them, which run again. Returns the rows
/// kept.
pub fn check_episodes(
    dir: &RunDir,
    done: u64,
    progress: &str,
    drop_after: bool,
) -> Result<Vec<EpisodeRecord>, RunDirError> {
    let path = dir.file(files::EPISODES);
    let mut rows = logged_rows(dir)?;
    if (rows.len() as u64) < done {
        return Err(disagree(
            &path,
            format!(
                "holds {} episodes, but {progress} says {done} are done",
                rows.len()
            ),
        ));
    }
    if drop_after && rows.len() as u64 > done {
        EpisodeLog::truncate(&path, done as usize)?;
        rows.truncate(done as usize);
    }
    Ok(rows)
}

/// The episode of each row of `evaluations.csv`, a torn last row repaired.
fn lap_episodes(path: &Path) -> Result<Vec<u64>, RunDirError> {
    repair_torn_row(path)?;
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(path)(e)),
    };
    text.lines()
        .skip(1)
        .enumerate()
        .map(|(i, line)| {
            line.split(',')
                .next()
                .and_then(|f| f.parse().ok())
                .ok_or_else(|| disagree(path, format!("line {} is not a selection lap", i + 2)))
        })
        .collect()
}

/// Checks the selection laps against a stage that began after episode `after` of the run,
/// has run to episode `done` and driven `laps` selection laps in between, and whose best
/// agent is saved as `best_agent`. Laps up to `after` belong to an earlier stage (ERL's
/// NEAT stage under the `laps` task). The laps after `done` are dropped (driven after the
/// last checkpoint, they are driven again), unless `later_stage` says a finished stage is
/// followed by another whose laps they are.
pub fn check_laps(
    dir: &RunDir,
    after: u64,
    done: u64,
    laps: u64,
    best_agent: &str,
    later_stage: bool,
) -> Result<(), RunDirError> {
    let path = dir.file(files::EVALUATIONS);
    let episodes = lap_episodes(&path)?;
    if episodes.windows(2).any(|w| w[1] <= w[0]) {
        return Err(disagree(&path, "the laps' episodes do not increase"));
    }
    let kept = episodes.iter().filter(|&&e| e <= done).count();
    let stage = episodes.iter().filter(|&&e| e > after && e <= done).count();
    if stage as u64 != laps {
        return Err(disagree(
            &path,
            format!(
                "holds {stage} selection laps after episode {after} up to episode {done}, but the run drove {laps}"
            ),
        ));
    }
    let best_path = dir.file(files::BEST_LAP);
    if let Some(best) = best_lap_episode(&best_path)? {
        if !episodes.contains(&best) {
            return Err(disagree(
                &best_path,
                format!(
                    "names the lap after episode {best}, which {} does not hold",
                    files::EVALUATIONS
                ),
            ));
        }
        // The lap of another stage has that stage's agent file.
        if best > after && best <= done && !dir.file(best_agent).exists() {
            return Err(disagree(
                &dir.file(best_agent),
                format!("is missing, but {} names its lap", files::BEST_LAP),
            ));
        }
    }
    if kept < episodes.len() && !later_stage {
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let keep: String = text.split_inclusive('\n').take(1 + kept).collect();
        write_atomic(&path, keep.as_bytes()).map_err(io(&path))?;
    }
    Ok(())
}

/// The episode `best.toml` names, if the file exists.
fn best_lap_episode(path: &Path) -> Result<Option<u64>, RunDirError> {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(path)(e)),
    };
    let table: toml::Table = toml::from_str(&text)
        .map_err(|e| disagree(path, format!("is not a best-lap record: {e}")))?;
    match table.get("episode").and_then(toml::Value::as_integer) {
        Some(episode) if episode >= 0 => Ok(Some(episode as u64)),
        _ => Err(disagree(path, "has no episode")),
    }
}

/// Makes the appended rows of `episodes.csv` and `evaluations.csv` durable: called before
/// a checkpoint, which must never count rows a power cut could still take away.
pub fn sync_logs(dir: &RunDir) -> Result<(), RunDirError> {
    for name in [files::EPISODES, files::EVALUATIONS] {
        let path = dir.file(name);
        match std::fs::File::open(&path) {
            Ok(file) => file.sync_data().map_err(io(&path))?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&path)(e)),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_row_is_dropped_and_a_whole_file_kept() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("evaluations.csv");
        std::fs::write(&path, "episode,lap\n30,101.5\n60,9").unwrap();
        assert!(repair_torn_row(&path).unwrap());
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "episode,lap\n30,101.5\n"
        );
        assert!(!repair_torn_row(&path).unwrap());
        assert!(!repair_torn_row(&tmp.path().join("absent.csv")).unwrap());
    }
}
