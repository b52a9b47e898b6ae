//! Training runs of the thesis's learners on the racing task, each writing a run directory.
//!
//! - [`neat`]: NEAT (thesis §3.3, Appendix A), a generation's genomes raced in parallel.
//! - [`ddpg`]: DDPG (thesis §3.4, Appendix B), one update per environment step.

pub mod ddpg;
pub mod neat;

use std::time::Instant;

use scr_env::{EndReason, EnvConfig, EpisodeStats, RacingEnv, SimLink, Starts};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;
use serde::{Deserialize, Serialize};

use crate::episode_log::EpisodeRecord;

/// What every experiment shares: where it trains, how long, and the task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Built-in track name (the thesis trained on `e-track-2`).
    pub track: String,
    /// Training episodes (the thesis: 2500 for each learner).
    pub episodes: u64,
    /// Master seed: episode `k` starts from the position drawn by `episode_seed(seed, k)`.
    pub seed: u64,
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
            env: EnvConfig::thesis(),
        }
    }

    /// A training environment on the embedded simulator with random starts.
    pub fn make_env(&self) -> anyhow::Result<RacingEnv<SimLink>> {
        let track = Track::builtin(&self.track)?;
        let link = SimLink::new(track, SimConfig::default(), Starts::Random);
        Ok(RacingEnv::new(link, self.env.clone())?)
    }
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
