//! Training runs of the thesis's learners on the racing task, each writing a run directory.
//!
//! - [`neat`]: NEAT (thesis §3.3, Appendix A), a generation's genomes raced in parallel.
//! - [`ddpg`]: DDPG (thesis §3.4, Appendix B), one update per environment step.
//! - [`erl`]: sequential ERL (thesis §3.5, Appendix C then B): NEAT, convert, DDPG.
//! - [`iterative`]: iterative ERL (the thesis's future work), round after round.
//! - [`collapse`]: the DDPG stages' collapse guard.
//! - [`demonstrations`]: the reference bot's episodes a DDPG stage may learn from (opt-in).
//! - [`learner`]: the table of the four: names, command-line settings, training.
//!
//! A stage (`neat`, `ddpg`) keeps `checkpoint.<stage>` and `progress-<stage>.toml`, so an
//! ERL run holds both side by side and resumes in whichever stage it stopped.

pub mod collapse;
pub mod ddpg;
pub mod demonstrations;
pub mod erl;
pub mod iterative;
pub mod learner;
pub mod neat;

use std::time::Instant;

use anyhow::Context;
use scr_env::{EndReason, EnvConfig, EpisodeStats, Link, RacingEnv, SimLink};
use scr_sim::world::SimConfig;
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::episode_log::EpisodeRecord;
use crate::link::LinkSpec;
use crate::run_dir::{RunDir, RunDirError, files};
use crate::server_pool::{ServerPool, TorcsCommand, check_links, udp_link};
use crate::task::TaskPreset;

/// What every experiment shares: where it trains, how long, and the task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// The training track, as `--track` named it: a built-in name (the thesis trained on
    /// `e-track-2`), a TORCS track XML file or the JSON `import-track` writes
    /// ([`crate::track_source`]).
    pub track: String,
    /// The tracks of the evaluation laps after training, named as `track` is; runs
    /// written before `--eval-track` read back as the thesis's four.
    #[serde(default = "thesis_tracks")]
    pub eval_tracks: Vec<String>,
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
    pub torcs: Option<TorcsCommand>,
    /// The named task the environment and starts come from ([`TaskPreset`]); runs
    /// written before presets existed are the thesis's text.
    #[serde(default)]
    pub task: TaskPreset,
    /// Whether the task's starts away from the grid are under way (`--rolling-starts`,
    /// beyond the thesis; docs/tasks.md): a random share of the reference bot's speed
    /// there, so that training meets every bend at a lap's speeds.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub rolling_starts: bool,
    /// Ticks each DDPG stage may drive per episode of its count (`--ddpg-ticks-per-episode`;
    /// the task's by default, [`TaskPreset::ddpg_ticks_per_episode`]). Absent: no limit,
    /// or for `laps` runs written before it was recorded, their 530.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ddpg_ticks_per_episode: Option<u64>,
    /// Episodes the reference bot drives before each DDPG stage, its transitions kept
    /// beside the replay buffer for the stage to learn from (`--demonstrations`, beyond
    /// the thesis; [`demonstrations`]). 0: none, the thesis's DDPG.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub demonstrations: u64,
    /// TD3+BC's α when the DDPG stages also clone the demonstrations where their critic
    /// rates them above the actor's own actions (`--clone-demonstrations`;
    /// `ddpg_burn::Ddpg::set_demonstration_cloning`). Absent: DDPG's actor loss.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demonstration_cloning: Option<f32>,
    /// σ of the Ornstein–Uhlenbeck noise on the bot's demonstrated actions
    /// (`--demonstration-noise`; [`demonstrations`]). Absent: the bot's own actions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demonstration_noise: Option<f32>,
    /// The task: observation, reward, termination (thesis §3.6–3.8, §4.2).
    pub env: EnvConfig,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// The thesis's evaluation tracks (its Table 5).
fn thesis_tracks() -> Vec<String> {
    crate::evaluate::THESIS_TRACKS.map(str::to_owned).to_vec()
}

impl Experiment {
    /// The thesis's setup: e-track-2, 2500 episodes, the thesis's task read literally,
    /// seed `seed`.
    pub fn thesis(seed: u64) -> Self {
        Self::with_task(seed, TaskPreset::ThesisText)
    }

    /// The thesis's setup with the task `task`.
    pub fn with_task(seed: u64, task: TaskPreset) -> Self {
        Self {
            track: "e-track-2".to_owned(),
            eval_tracks: thesis_tracks(),
            episodes: 2500,
            seed,
            link: LinkSpec::Embedded,
            pool: Vec::new(),
            torcs: None,
            task,
            rolling_starts: false,
            ddpg_ticks_per_episode: task.ddpg_ticks_per_episode(),
            demonstrations: 0,
            demonstration_cloning: None,
            demonstration_noise: None,
            env: task.env(),
        }
    }

    /// Switches to the task `task` (its environment and DDPG budget with it).
    pub fn set_task(&mut self, task: TaskPreset) {
        self.task = task;
        self.env = task.env();
        self.ddpg_ticks_per_episode = task.ddpg_ticks_per_episode();
    }

    /// Ticks a DDPG stage may drive per episode (`None`: no limit): the recorded value,
    /// or for a run that records none, its task's of then.
    pub fn ddpg_ticks(&self) -> Option<u64> {
        self.ddpg_ticks_per_episode
            .or(self.task.unrecorded_ticks_per_episode())
    }

    /// Ticks a DDPG stage of this experiment's `episodes` may drive at most (`None`: no
    /// limit).
    pub fn ddpg_step_budget(&self) -> Option<u64> {
        self.ddpg_ticks()
            .map(|ticks| ticks.saturating_mul(self.episodes))
    }

    /// A training environment: the embedded simulator with random starts, or the SCR
    /// server of `link` (its own track and start).
    pub fn make_env(&self) -> anyhow::Result<RacingEnv<Box<dyn Link + Send>>> {
        let link: Box<dyn Link + Send> = match &self.link {
            LinkSpec::Embedded => {
                let track = crate::track_source::load(&self.track)?;
                Box::new(SimLink::new(
                    track,
                    SimConfig::default(),
                    self.task.starts_rolling(self.rolling_starts),
                ))
            }
            LinkSpec::Udp(host_port) => Box::new(udp_link(host_port, self.torcs.as_ref())?),
        };
        Ok(RacingEnv::new(link, self.env.clone())?)
    }

    /// `link` and then the servers of `pool`.
    pub fn links(&self) -> Vec<LinkSpec> {
        std::iter::once(self.link.clone())
            .chain(self.pool.iter().cloned())
            .collect()
    }

    /// Sets the servers from `--link`, given once or more: the first is `link`, the
    /// others its `pool` (none given: the embedded simulator), as [`check_links`] allows.
    pub fn set_links(&mut self, links: &[LinkSpec]) -> anyhow::Result<()> {
        check_links(links)?;
        self.link = links.first().cloned().unwrap_or(LinkSpec::Embedded);
        self.pool = links.iter().skip(1).cloned().collect();
        Ok(())
    }

    /// One persistent client per server of the run, or `None` on the embedded simulator.
    pub fn server_pool(&self) -> anyhow::Result<Option<ServerPool>> {
        if self.parallel() {
            Ok(None)
        } else {
            ServerPool::connect(&self.links(), &self.env, self.torcs.as_ref()).map(Some)
        }
    }

    /// Whether episodes may run at once, each on its own simulator (a server has one car).
    pub fn parallel(&self) -> bool {
        self.link == LinkSpec::Embedded
    }
}

/// A stage of a run: its rows' phase and its two files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Stage {
    /// The phase of its rows in `episodes.csv`.
    pub(crate) name: &'static str,
    /// The learner's state.
    pub(crate) checkpoint: &'static str,
    /// Its [`StageProgress`].
    pub(crate) progress: &'static str,
}

/// NEAT, alone or as ERL's first stage.
pub(crate) const NEAT_STAGE: Stage = Stage {
    name: "neat",
    checkpoint: files::CHECKPOINT_NEAT,
    progress: files::PROGRESS_NEAT,
};

/// DDPG, alone or as ERL's second stage.
pub(crate) const DDPG_STAGE: Stage = Stage {
    name: "ddpg",
    checkpoint: files::CHECKPOINT_DDPG,
    progress: files::PROGRESS_DDPG,
};

/// How far a stage got: written after each of its checkpoints, the run's commit point (a
/// resumed run continues from the last one, see [`crate::run_dir::resume`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct StageProgress {
    /// Episodes of this stage whose results are in the checkpoint and in `episodes.csv`.
    pub(crate) episodes_done: u64,
    /// Environment steps of those episodes (the DDPG stages' step budget counts them).
    #[serde(default)]
    pub(crate) steps_done: u64,
    /// Wall-clock seconds spent in this stage over all sessions.
    pub(crate) wall_clock_s: f64,
    /// Where the checkpoint that goes with it stands (NEAT: its generation; DDPG: the
    /// transitions observed), so a checkpoint written just before a kill is recognised.
    /// Absent in progress files of older runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) checkpoint_step: Option<u64>,
}

impl StageProgress {
    /// Nothing done yet.
    pub(crate) const START: Self = Self {
        episodes_done: 0,
        steps_done: 0,
        wall_clock_s: 0.0,
        checkpoint_step: Some(0),
    };

    /// The stage's progress in `dir`, or `None` when the stage has not checkpointed yet.
    pub(crate) fn load(dir: &RunDir, stage: Stage) -> anyhow::Result<Option<Self>> {
        let path = dir.file(stage.progress);
        match std::fs::read_to_string(&path) {
            Ok(text) => Ok(Some(
                toml::from_str(&text).with_context(|| format!("{}", path.display()))?,
            )),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(anyhow::Error::new(e).context(format!("{}", path.display()))),
        }
    }

    /// Writes the progress atomically, adding the time of this invocation.
    pub(crate) fn save(&self, dir: &RunDir, stage: Stage, session: Instant) -> anyhow::Result<()> {
        let now = Self {
            wall_clock_s: self.wall_clock_s + session.elapsed().as_secs_f64(),
            ..*self
        };
        write_atomic(&dir.file(stage.progress), toml::to_string(&now)?.as_bytes())?;
        Ok(())
    }
}

/// Where a stage stands on disk when a run opens.
#[derive(Debug)]
pub(crate) enum StageOnDisk {
    /// Neither its checkpoint nor its progress file: the stage has not begun.
    Fresh,
    /// Its checkpoint, with the progress file beside it (`None`: killed before the first
    /// progress file was written).
    Checkpoint(Option<StageProgress>),
}

impl StageOnDisk {
    /// Reads where `stage` stands in `dir`; refuses a progress file whose checkpoint is
    /// missing, naming it.
    pub(crate) fn read(dir: &RunDir, stage: Stage) -> anyhow::Result<Self> {
        let stored = StageProgress::load(dir, stage)?;
        let checkpoint = dir.file(stage.checkpoint);
        if checkpoint.exists() {
            return Ok(Self::Checkpoint(stored));
        }
        match stored {
            None => Ok(Self::Fresh),
            Some(progress) => Err(RunDirError::Disagree {
                path: checkpoint,
                problem: format!(
                    "is missing, but {} says {} episodes are done",
                    stage.progress, progress.episodes_done
                ),
            }
            .into()),
        }
    }
}

/// A checkpoint and its progress file that do not belong together.
pub(crate) fn mismatch(
    dir: &RunDir,
    stage: Stage,
    checkpoint: u64,
    progress: u64,
    unit: &str,
) -> anyhow::Error {
    RunDirError::Disagree {
        path: dir.file(stage.progress),
        problem: format!(
            "records the checkpoint at {unit} {progress}, but {} is at {unit} {checkpoint}",
            stage.checkpoint
        ),
    }
    .into()
}

pub use scr_env::episode_seed;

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

#[cfg(test)]
mod tests {
    use super::*;

    fn udp(port: u16) -> LinkSpec {
        LinkSpec::Udp(format!("127.0.0.1:{port}"))
    }

    #[test]
    fn links_set_the_first_server_and_the_pool() {
        let mut exp = Experiment::thesis(1);
        exp.set_links(&[udp(3001), udp(3002)]).unwrap();
        assert_eq!(exp.links(), [udp(3001), udp(3002)]);
        let err = exp.set_links(&[LinkSpec::Embedded, udp(3002)]).unwrap_err();
        assert!(err.to_string().contains("mixed"), "{err}");
        let err = exp.set_links(&[udp(3002), udp(3002)]).unwrap_err();
        assert!(err.to_string().contains("twice"), "{err}");
        exp.set_links(&[]).unwrap();
        assert_eq!(exp.links(), vec![LinkSpec::Embedded]);
    }
}
