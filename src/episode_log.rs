//! `episodes.csv`: one row per training episode, flushed as it is written.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// One training episode as the run directory records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// 0-based episode index over the whole run (all phases).
    pub episode: u64,
    /// Which learner produced it: `neat`, `ddpg`, or an ERL phase such as `erl-neat`.
    pub phase: String,
    /// Sum of rewards (NEAT: the genome's fitness).
    #[serde(rename = "return")]
    pub episode_return: f64,
    /// Control steps taken.
    pub steps: u32,
    /// Metres driven.
    pub distance_m: f64,
    /// Laps timed by the server.
    pub laps: u32,
    /// Fastest lap in seconds, if a lap was completed.
    pub best_lap_s: Option<f64>,
    /// Wall contacts (runs of steps in which damage rose).
    pub wall_contacts: u32,
    /// Simulated seconds off the track.
    pub off_track_s: f64,
    /// Why the episode ended.
    pub end_reason: String,
    /// Wall-clock seconds since the run started, when the episode ended.
    pub wall_clock_s: f64,
}

/// Errors of the episode log, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeLogError {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The log file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// A row could not be written or read back.
    #[error("{path}: {source}")]
    Csv {
        /// The log file.
        path: PathBuf,
        /// What went wrong.
        source: csv::Error,
    },
}

/// An append-only CSV log; every row goes to the OS in one write as it is appended, so an
/// interrupted run keeps it ([`EpisodeLog::sync`] makes the rows durable).
#[derive(Debug)]
pub struct EpisodeLog {
    path: PathBuf,
    file: File,
    /// Whether the next row is the file's first and carries the header.
    header: bool,
    rows: u64,
}

impl EpisodeLog {
    /// Opens `path` for appending, creating it (with a header) if absent; counts the rows it has.
    pub fn open(path: impl Into<PathBuf>) -> Result<Self, EpisodeLogError> {
        let path = path.into();
        let rows = if path.exists() {
            Self::read(&path)?.len() as u64
        } else {
            0
        };
        let io = |source| EpisodeLogError::Io {
            path: path.clone(),
            source,
        };
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io)?;
        let header = rows == 0 && file.metadata().map_err(io)?.len() == 0;
        Ok(Self {
            path,
            file,
            header,
            rows,
        })
    }

    /// Appends one row (with the header, if it is the file's first) in one write.
    pub fn append(&mut self, record: &EpisodeRecord) -> Result<(), EpisodeLogError> {
        let csv = |source| EpisodeLogError::Csv {
            path: self.path.clone(),
            source,
        };
        let mut row = csv::WriterBuilder::new()
            .has_headers(self.header)
            .from_writer(Vec::new());
        row.serialize(record).map_err(csv)?;
        let io = |source| EpisodeLogError::Io {
            path: self.path.clone(),
            source,
        };
        let bytes = row.into_inner().map_err(|e| io(e.into_error()))?;
        crate::fault::append_row(&mut self.file, &bytes).map_err(io)?;
        self.header = false;
        self.rows += 1;
        Ok(())
    }

    /// Makes the rows appended so far durable (before a checkpoint that counts them).
    pub fn sync(&self) -> Result<(), EpisodeLogError> {
        self.file.sync_data().map_err(|source| EpisodeLogError::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Rows in the file, including those written before this process opened it.
    pub fn len(&self) -> u64 {
        self.rows
    }

    /// True when no episode has been logged.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Reads every row of an episode log.
    pub fn read(path: &Path) -> Result<Vec<EpisodeRecord>, EpisodeLogError> {
        let mut reader = csv::Reader::from_path(path).map_err(|source| EpisodeLogError::Csv {
            path: path.to_owned(),
            source,
        })?;
        reader
            .deserialize()
            .collect::<Result<_, _>>()
            .map_err(|source| EpisodeLogError::Csv {
                path: path.to_owned(),
                source,
            })
    }

    /// Keeps the first `rows` rows of the log at `path` (a resumed run drops the episodes
    /// after its last checkpoint, which it will run again), rewriting it atomically.
    pub fn truncate(path: &Path, rows: usize) -> Result<(), EpisodeLogError> {
        let records = Self::read(path)?;
        let mut writer = csv::Writer::from_writer(Vec::new());
        for record in records.iter().take(rows) {
            writer
                .serialize(record)
                .map_err(|source| EpisodeLogError::Csv {
                    path: path.to_owned(),
                    source,
                })?;
        }
        let bytes = writer.into_inner().map_err(|e| EpisodeLogError::Io {
            path: path.to_owned(),
            source: e.into_error(),
        })?;
        crate::atomic::write_atomic(path, &bytes).map_err(|source| EpisodeLogError::Io {
            path: path.to_owned(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(episode: u64, best_lap_s: Option<f64>) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            phase: "ddpg".into(),
            episode_return: 12.5 * episode as f64,
            steps: 1000,
            distance_m: 812.0,
            laps: best_lap_s.is_some() as u32,
            best_lap_s,
            wall_contacts: 2,
            off_track_s: 0.4,
            end_reason: "truncated".into(),
            wall_clock_s: 1.5,
        }
    }

    #[test]
    fn reopened_log_appends_after_existing_rows_with_one_header() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("episodes.csv");
        let mut log = EpisodeLog::open(&path).unwrap();
        log.append(&record(0, None)).unwrap();
        log.append(&record(1, Some(121.25))).unwrap();
        drop(log);
        let mut log = EpisodeLog::open(&path).unwrap();
        assert_eq!(log.len(), 2);
        log.append(&record(2, None)).unwrap();
        let rows = EpisodeLog::read(&path).unwrap();
        assert_eq!(
            rows,
            vec![record(0, None), record(1, Some(121.25)), record(2, None)]
        );
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.matches("episode,phase,return").count(), 1);
    }

    #[test]
    fn truncate_keeps_the_first_rows() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("episodes.csv");
        let mut log = EpisodeLog::open(&path).unwrap();
        for i in 0..5 {
            log.append(&record(i, None)).unwrap();
        }
        drop(log);
        EpisodeLog::truncate(&path, 3).unwrap();
        let rows = EpisodeLog::read(&path).unwrap();
        assert_eq!(
            rows.iter().map(|r| r.episode).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
    }
}
