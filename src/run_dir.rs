//! A run directory: everything one training run writes, so a person can open it and a
//! resumed run can pick it up. [`files`] names every file (`docs/reproducing.md` lists
//! them with what they hold).

pub mod files;
pub mod resume;

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use crate::atomic::{remove_leftovers, write_atomic};
use crate::episode_log::{EpisodeLog, EpisodeLogError};

/// Errors of the run directory, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// A TOML file could not be read.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        message: String,
    },
    /// The episode log failed.
    #[error(transparent)]
    Log(#[from] EpisodeLogError),
    /// The directory holds a run already and `--resume` was not given.
    #[error("{0} already holds a run; pass --resume to continue it or choose another --out")]
    Exists(PathBuf),
    /// Files of the run disagree: resuming would give another run than the one started.
    #[error("{path}: {problem}; the run cannot resume as it was")]
    Disagree {
        /// The file that disagrees.
        path: PathBuf,
        /// With what.
        problem: String,
    },
    /// `--resume` was given (or a run was to be read) but there is no run there.
    #[error("{0} holds no run (no manifest.toml)")]
    NothingToResume(PathBuf),
}

/// Who ran what, where and when.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The experiment, e.g. `neat`, `ddpg`, `erl`.
    pub algorithm: String,
    /// The master seed.
    pub seed: u64,
    /// The commit the binary that started the run was built from (`git rev-parse HEAD`
    /// at build time, `-dirty` if its sources had uncommitted changes), or `unknown`
    /// for sources without git. Runs written before 2026-12-22 name the checkout's HEAD
    /// when they started instead.
    pub git_revision: String,
    /// Start of the first session, UTC.
    pub started: String,
    /// End of the last session, UTC, once it has ended.
    pub finished: Option<String>,
    /// Sessions (1 + number of resumes).
    pub sessions: u32,
    /// Host name and core count.
    pub machine: String,
    /// burn's kernels in the build that trained the run: `portable` (the default build:
    /// the same sums on every x86-64 with AVX2) or `fast` (feature `fast-kernels`: SIMD,
    /// AVX-512 where the CPU has it, so another run on such a CPU).
    #[serde(default = "unrecorded")]
    pub kernels: String,
    /// The command line of the first session.
    pub command: String,
}

/// An open run directory.
#[derive(Debug)]
pub struct RunDir {
    path: PathBuf,
    manifest: Manifest,
}

impl RunDir {
    /// Creates the run directory `path` (it must not hold a run unless `resume`), writes the
    /// resolved `config` and the manifest. On resume, the stored config is kept and returned
    /// unchanged so the run continues as it started.
    pub fn open<C: Serialize + for<'de> Deserialize<'de>>(
        path: impl Into<PathBuf>,
        algorithm: &str,
        seed: u64,
        config: C,
        resume: bool,
    ) -> Result<(Self, C), RunDirError> {
        let path = path.into();
        let manifest_path = path.join(files::MANIFEST);
        let config_path = path.join(files::CONFIG);
        if resume {
            if !manifest_path.exists() {
                return Err(RunDirError::NothingToResume(path));
            }
            remove_leftovers(&path).map_err(|source| RunDirError::Io {
                path: path.clone(),
                source,
            })?;
            // Before anything reads the logs (the progress bar counts the rows).
            for log in [files::EPISODES, files::EVALUATIONS] {
                resume::repair_torn_row(&path.join(log))?;
            }
            let mut manifest: Manifest = read_toml(&manifest_path)?;
            manifest.sessions += 1;
            manifest.finished = None;
            let config: C = read_toml(&config_path)?;
            let dir = Self { path, manifest };
            dir.write_manifest()?;
            return Ok((dir, config));
        }
        if manifest_path.exists() {
            return Err(RunDirError::Exists(path));
        }
        std::fs::create_dir_all(&path).map_err(|source| RunDirError::Io {
            path: path.clone(),
            source,
        })?;
        let manifest = Manifest {
            algorithm: algorithm.to_owned(),
            seed,
            git_revision: git_revision().to_owned(),
            started: utc_now(),
            finished: None,
            sessions: 1,
            machine: machine(),
            kernels: kernels().to_owned(),
            command: std::env::args().collect::<Vec<_>>().join(" "),
        };
        write_toml(&config_path, &config)?;
        let dir = Self { path, manifest };
        dir.write_manifest()?;
        Ok((dir, config))
    }

    /// Reads the manifest and the stored config of the run in `path`, without opening it.
    pub fn read<C: for<'de> Deserialize<'de>>(path: &Path) -> Result<(Manifest, C), RunDirError> {
        let manifest_path = path.join(files::MANIFEST);
        if !manifest_path.exists() {
            return Err(RunDirError::NothingToResume(path.to_owned()));
        }
        Ok((
            read_toml(&manifest_path)?,
            read_toml(&path.join(files::CONFIG))?,
        ))
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A file inside the directory.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// The manifest as written.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The episode log, opened for appending.
    pub fn episode_log(&self) -> Result<EpisodeLog, RunDirError> {
        Ok(EpisodeLog::open(self.file(files::EPISODES))?)
    }

    /// Records the end of this invocation (a run and each of its resumes) in the manifest.
    pub fn finish(&mut self) -> Result<(), RunDirError> {
        self.manifest.finished = Some(utc_now());
        self.write_manifest()
    }

    fn write_manifest(&self) -> Result<(), RunDirError> {
        write_toml(&self.path.join(files::MANIFEST), &self.manifest)
    }
}

fn write_toml<T: Serialize>(path: &Path, value: &T) -> Result<(), RunDirError> {
    let text = toml::to_string_pretty(value).map_err(|e| RunDirError::Toml {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    write_atomic(path, text.as_bytes()).map_err(|source| RunDirError::Io {
        path: path.to_owned(),
        source,
    })
}

fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, RunDirError> {
    let text = std::fs::read_to_string(path).map_err(|source| RunDirError::Io {
        path: path.to_owned(),
        source,
    })?;
    toml::from_str(&text).map_err(|e| RunDirError::Toml {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// The commit this binary was built from (build.rs).
pub fn git_revision() -> &'static str {
    env!("ERL_RACING_GIT_REVISION")
}

/// What [`Manifest::kernels`] says of this build.
pub fn kernels() -> &'static str {
    if cfg!(feature = "fast-kernels") {
        "fast"
    } else {
        "portable"
    }
}

fn unrecorded() -> String {
    "unrecorded".to_owned()
}

fn machine() -> String {
    let host = std::fs::read_to_string("/etc/hostname")
        .map(|s| s.trim().to_owned())
        .unwrap_or_else(|_| "unknown".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "{host}, {cores} cores, {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

/// The current time as `YYYY-MM-DDTHH:MM:SSZ`.
pub fn utc_now() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    format_utc(secs)
}

/// Unix seconds as `YYYY-MM-DDTHH:MM:SSZ` (proleptic Gregorian, H. Hinnant's civil-from-days).
pub fn format_utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    struct Cfg {
        episodes: u32,
        track: String,
    }

    #[test]
    fn utc_formatting_matches_known_dates() {
        assert_eq!(format_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(format_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(format_utc(1_797_206_400 + 3_723), "2026-12-14T01:02:03Z");
    }

    #[test]
    fn a_run_is_not_overwritten_and_resume_keeps_its_config() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("run");
        let cfg = Cfg {
            episodes: 2500,
            track: "e-track-2".into(),
        };
        let (mut dir, _) = RunDir::open(&path, "neat", 7, cfg.clone(), false).unwrap();
        dir.finish().unwrap();
        let again = RunDir::open(&path, "neat", 7, cfg.clone(), false);
        assert!(matches!(again, Err(RunDirError::Exists(_))));
        let other = Cfg {
            episodes: 10,
            track: "forza".into(),
        };
        let (dir, stored) = RunDir::open(&path, "neat", 7, other, true).unwrap();
        assert_eq!(stored, cfg, "resume continues with the stored config");
        assert_eq!(dir.manifest().sessions, 2);
        assert_eq!(dir.manifest().finished, None);
    }

    #[test]
    fn the_manifest_names_the_commit_the_binary_was_built_from() {
        let tmp = tempfile::tempdir().unwrap();
        let (dir, _) =
            RunDir::open(tmp.path().join("run"), "neat", 1, Cfg::default(), false).unwrap();
        assert_eq!(dir.manifest().git_revision, git_revision());
        // The test binary was built from this checkout, so (build.rs reruns when HEAD
        // moves) its commit is the checkout's, whatever directory the run is in.
        let head = std::process::Command::new("git")
            .args(["rev-parse", "HEAD"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned());
        match head {
            Some(head) => {
                let commit = git_revision().trim_end_matches("-dirty");
                assert_eq!(commit, head);
                assert!(commit.len() == 40 && commit.bytes().all(|b| b.is_ascii_hexdigit()));
            }
            None => assert_eq!(git_revision(), "unknown"),
        }
    }

    #[test]
    fn resume_without_a_run_names_the_directory() {
        let tmp = tempfile::tempdir().unwrap();
        let err = RunDir::open(
            tmp.path().join("none"),
            "ddpg",
            1,
            Cfg {
                episodes: 1,
                track: "x".into(),
            },
            true,
        )
        .unwrap_err();
        assert!(err.to_string().contains("none"), "{err}");
    }
}
