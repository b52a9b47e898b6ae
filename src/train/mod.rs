//! Training runs of the thesis's learners on the racing task, each writing a run directory.
//!
//! - [`neat`]: NEAT (thesis §3.3, Appendix A), a generation's genomes raced in parallel.
//! - [`ddpg`]: DDPG (thesis §3.4, Appendix B), one update per environment step.
//! - [`erl`]: sequential ERL (thesis §3.5, Appendix C then B): NEAT, convert, DDPG.
//! - [`iterative`]: iterative ERL (the thesis's future work), round after round.
//!
//! A stage (`neat`, `ddpg`) keeps `checkpoint.<stage>` and `progress-<stage>.toml`, so an
//! ERL run holds both side by side and resumes in whichever stage it stopped.

pub mod ddpg;
pub mod erl;
pub mod iterative;
pub mod neat;

use std::time::Instant;

use anyhow::Context;
use scr_env::{EndReason, EnvConfig, EpisodeStats, Link, RacingEnv, SimLink, Starts, UdpConfig};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::episode_log::{EpisodeLog, EpisodeRecord};
use crate::link::LinkSpec;
use crate::run_dir::RunDir;

/// What every experiment shares: where it trains, how long, and the task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Built-in track name (the thesis trained on `e-track-2`).
    pub track: String,
    /// Training episodes (the thesis: 2500 for each learner).
    pub episodes: u64,
    /// Master seed: episode `k` starts from the position drawn by `episode_seed(seed, k)`.
    pub seed: u64,
    /// Where the car drives: the embedded simulator, or an SCR server over UDP.
    #[serde(default)]
    pub link: LinkSpec,
    /// More SCR servers beside `link`, for NEAT to race genomes on in parallel
    /// ([`crate::server_pool`]); every other learner uses `link` alone.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pool: Vec<LinkSpec>,
    /// Starts (and restarts) the process behind each SCR server (`--torcs-command`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torcs: Option<crate::server_pool::TorcsCommand>,
    /// The task: observation, reward, termination (thesis §3.6–3.8, §4.2).
    pub env: EnvConfig,
}

impl Experiment {
    /// The thesis's setup: e-track-2, 2500 episodes, the thesis's task, seed `seed`.
    pub fn thesis(seed: u64) -> Self {
        Self {
            track: "e-track-2".to_owned(),
            episodes: 2500,
            seed,
            link: LinkSpec::Embedded,
            pool: Vec::new(),
            torcs: None,
            env: EnvConfig::thesis(),
        }
    }

    /// A training environment: the embedded simulator with random starts, or the SCR
    /// server of `link` (its own track and start).
    pub fn make_env(&self) -> anyhow::Result<RacingEnv<Box<dyn Link + Send>>> {
        let link: Box<dyn Link + Send> = match &self.link {
            LinkSpec::Embedded => {
                let track = Track::builtin(&self.track)?;
                Box::new(SimLink::new(track, SimConfig::default(), Starts::Random))
            }
            LinkSpec::Udp(host_port) => Box::new(crate::server_pool::udp_link(
                host_port,
                self.torcs.as_ref(),
            )?),
        };
        Ok(RacingEnv::new(link, self.env.clone())?)
    }

    /// `link` and then the servers of `pool`.
    pub fn links(&self) -> Vec<LinkSpec> {
        std::iter::once(self.link.clone())
            .chain(self.pool.iter().cloned())
            .collect()
    }

    /// Whether episodes may run at once, each on its own simulator (a server has one car).
    pub fn parallel(&self) -> bool {
        self.link == LinkSpec::Embedded
    }
}

/// The client settings for the server at `host_port`: scr-env's defaults, but the
/// identification is repeated every 500 ms rather than 5 ms, since a repeat that arrives
/// after the server answered is read as the race's first action.
pub fn udp_config(host_port: &str) -> Result<UdpConfig, scr_env::EnvError> {
    Ok(UdpConfig {
        identify_retry: std::time::Duration::from_millis(500),
        ..UdpConfig::resolve(host_port)?
    })
}

/// How far a stage got: written after each of its checkpoints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct StageProgress {
    /// Episodes of this stage whose results are in the checkpoint and in `episodes.csv`.
    pub(crate) episodes_done: u64,
    /// Wall-clock seconds spent in this stage over all sessions.
    pub(crate) wall_clock_s: f64,
}

impl StageProgress {
    /// The stage's progress in `dir`, or `None` when the stage has not checkpointed yet.
    pub(crate) fn load(dir: &RunDir, stage: &str) -> anyhow::Result<Option<Self>> {
        let path = dir.file(&format!("progress-{stage}.toml"));
        match std::fs::read_to_string(&path) {
            Ok(text) => Ok(Some(
                toml::from_str(&text).with_context(|| format!("{}", path.display()))?,
            )),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(anyhow::Error::new(e).context(format!("{}", path.display()))),
        }
    }

    /// Writes the progress atomically, adding the time of this session.
    pub(crate) fn save(&self, dir: &RunDir, stage: &str, session: Instant) -> anyhow::Result<()> {
        let now = Self {
            wall_clock_s: self.wall_clock_s + session.elapsed().as_secs_f64(),
            ..*self
        };
        write_atomic(
            &dir.file(&format!("progress-{stage}.toml")),
            toml::to_string(&now)?.as_bytes(),
        )?;
        Ok(())
    }
}

/// Drops the rows of `episodes.csv` after the first `rows` (episodes run after the last
/// checkpoint, which a resumed run runs again).
pub(crate) fn keep_logged(dir: &RunDir, rows: u64) -> anyhow::Result<()> {
    let path = dir.file("episodes.csv");
    if path.exists() {
        EpisodeLog::truncate(&path, rows as usize)?;
    }
    Ok(())
}

/// Seed of episode `k` of a run seeded `seed`: unrelated seeds for nearby episodes.
pub fn episode_seed(seed: u64, k: u64) -> u64 {
    ddpg_burn::episode_seed(seed, k)
}

/// The row of `episodes.csv` for a finished episode.
pub fn record(
    episode: u64,
    phase: &str,
    stats: &EpisodeStats,
    started: Instant,
    offset_s: f64,
) -> EpisodeRecord {
    EpisodeRecord {
        episode,
        phase: phase.to_owned(),
        episode_return: stats.episode_return,
        steps: stats.steps,
        distance_m: stats.distance_m,
        laps: stats.laps() as u32,
        best_lap_s: stats.best_lap(),
        wall_contacts: stats.wall_contacts,
        off_track_s: stats.off_track_s,
        end_reason: stats
            .end_reason
            .map_or_else(|| "unknown".to_owned(), |r: EndReason| r.to_string()),
        wall_clock_s: offset_s + started.elapsed().as_secs_f64(),
    }
}
