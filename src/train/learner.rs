//! The table of learners: each experiment type says its algorithm's name, how the command
//! line's settings reach its config, and how it trains; the CLI, the examples and
//! `compare` go through this one table.

use anyhow::{Context, Result, bail};
use ddpg_burn::DdpgConfig;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::episode_log::EpisodeRecord;
use crate::link::LinkSpec;
use crate::progress::Stage;
use crate::run_dir::RunDir;
use crate::task::TaskPreset;
use crate::train::Experiment;

/// The four learners, as `erl-racing train` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Algorithm {
    /// NEAT (thesis Appendix A).
    Neat,
    /// DDPG (thesis Appendix B).
    Ddpg,
    /// Sequential ERL (thesis Appendix C, then B).
    Erl,
    /// Iterative ERL: rounds of NEAT → DDPG (the thesis's future work).
    ErlIterative,
}

impl Algorithm {
    /// Every learner, in the order of the thesis's tables.
    pub const ALL: [Self; 4] = [Self::Neat, Self::Ddpg, Self::Erl, Self::ErlIterative];

    /// The name in `manifest.toml` and in default run directories (`erl-iterative`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Neat => "neat",
            Self::Ddpg => "ddpg",
            Self::Erl => "erl",
            Self::ErlIterative => "erl-iterative",
        }
    }

    /// The name in lap-time tables and charts (`ERL-iter`).
    pub fn label(self) -> &'static str {
        match self {
            Self::Neat => "NEAT",
            Self::Ddpg => "DDPG",
            Self::Erl => "ERL",
            Self::ErlIterative => "ERL-iter",
        }
    }

    /// The algorithm a manifest names.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }
}

/// One setting the command line can give a run; each flag of `RunArgs` is one of these.
#[derive(Debug, Clone, PartialEq)]
pub enum Setting {
    /// `--episodes`: training episodes in all.
    Episodes(u64),
    /// `--link`, given once or more: where the car drives (the first) and the pool of
    /// servers NEAT races across (all).
    Links(Vec<LinkSpec>),
    /// `--torcs-command` (and `--torcs-relaunch-every`): how each server is started.
    Torcs(crate::server_pool::TorcsCommand),
    /// `--task`: the racing task's preset (its environment with it).
    Task(TaskPreset),
    /// `--track`: the training track ([`crate::track_source`]).
    Track(String),
    /// `--eval-track`, repeated: the tracks of the evaluation laps.
    EvalTracks(Vec<String>),
    /// `--rolling-starts`: the non-grid starts under way (`laps` only).
    RollingStarts,
    /// `--action-repeat`: ticks each action is held for.
    ActionRepeat(u32),
    /// `--gearbox`: the automatic gearbox's shift points.
    Gearbox(crate::gearbox::Gearbox),
    /// `--updates-per-step`: DDPG updates per environment step (the DDPG stages').
    UpdatesPerStep(u32),
    /// `--critic-warmup`: updates that train the critic alone (the DDPG stages').
    CriticWarmup(u64),
    /// `--td3`: TD3's update with the paper's values (the DDPG stages').
    Td3,
    /// `--ddpg-ticks-per-episode`: the DDPG stages' step budget per episode.
    DdpgTicksPerEpisode(u64),
    /// `--demonstrations`: the reference bot's episodes each DDPG stage learns from.
    Demonstrations(u64),
    /// `--clone-demonstrations`: TD3+BC's α for cloning them (after `Demonstrations`).
    CloneDemonstrations(f32),
    /// `--demonstration-noise`: σ of the noise on the bot's actions (after `Demonstrations`).
    DemonstrationNoise(f32),
    /// `--max-steps`: the episodes' step limit.
    MaxSteps(u32),
    /// `--widen-actor`: hidden layers added to ERL's handed-over genome.
    WidenActor(Vec<usize>),
    /// `--neat-config`: the NEAT config's INI text (checked to parse).
    NeatIni(String),
    /// `--ddpg-config`: DDPG hyperparameters to change, as `[ddpg]` keys.
    Ddpg(toml::Table),
}

/// An experiment type: its config as `config.toml` stores it, and its training.
pub trait Learner: Serialize + DeserializeOwned + Clone + PartialEq + Send + Sync {
    /// Which learner this is.
    const ALGORITHM: Algorithm;

    /// The thesis's run of this learner with master seed `seed`.
    fn thesis(seed: u64) -> Self;

    /// The shared part: track, episodes, seed, link, task.
    fn experiment(&self) -> &Experiment;

    /// The same, to change.
    fn experiment_mut(&mut self) -> &mut Experiment;

    /// Sets the run to `episodes` episodes in all, keeping the thesis's proportions; fails
    /// with the smallest count it can run when `episodes` is too few.
    fn set_episodes(&mut self, episodes: u64) -> Result<()>;

    /// Applies one command-line setting.
    fn apply(&mut self, setting: &Setting) -> Result<()> {
        match setting {
            Setting::Episodes(episodes) => self.set_episodes(*episodes),
            Setting::Links(links) => self.experiment_mut().set_links(links),
            Setting::Torcs(torcs) => {
                self.experiment_mut().torcs = Some(torcs.clone());
                Ok(())
            }
            // The run's own task is no change: its environment, which may have been
            // edited in config.toml, stays.
            Setting::Task(task) => {
                if self.experiment().task != *task {
                    self.set_task(*task);
                }
                Ok(())
            }
            Setting::Track(track) => {
                crate::track_source::load(track)?;
                self.experiment_mut().track = track.clone();
                Ok(())
            }
            Setting::EvalTracks(tracks) => {
                for track in tracks {
                    crate::track_source::load(track)?;
                }
                self.experiment_mut().eval_tracks = tracks.clone();
                Ok(())
            }
            Setting::RollingStarts => {
                let task = self.experiment().task;
                if task.starts() == task.starts_rolling(true) {
                    bail!(
                        "the task {} starts at rest by its definition; rolling starts need --task laps",
                        task.name()
                    );
                }
                self.experiment_mut().rolling_starts = true;
                Ok(())
            }
            Setting::ActionRepeat(0) => bail!("an action is held for at least 1 tick"),
            Setting::ActionRepeat(ticks) => {
                self.experiment_mut().env.action_repeat = *ticks;
                Ok(())
            }
            Setting::Gearbox(gearbox) => {
                self.experiment_mut().env.action.gears = gearbox.shifter();
                Ok(())
            }
            Setting::MaxSteps(0) => bail!("an episode needs at least 1 step"),
            Setting::MaxSteps(steps) => {
                self.experiment_mut().env.termination.max_steps = Some(*steps);
                Ok(())
            }
            Setting::NeatIni(ini) => self.set_neat_ini(ini),
            Setting::WidenActor(widths) => {
                if widths.contains(&0) {
                    bail!("every layer --widen-actor adds needs at least 1 node");
                }
                let name = Self::ALGORITHM.name();
                *self.widen_mut().with_context(|| {
                    format!("{name} has no genome to hand to DDPG; --widen-actor is for erl")
                })? = widths.clone();
                Ok(())
            }
            Setting::UpdatesPerStep(updates) => {
                let changes = toml::Table::from_iter([(
                    "updates_per_step".to_owned(),
                    toml::Value::Integer(i64::from(*updates)),
                )]);
                self.apply(&Setting::Ddpg(changes))
            }
            Setting::CriticWarmup(updates) => {
                let updates = i64::try_from(*updates).context("too many warm-up updates")?;
                let changes = toml::Table::from_iter([(
                    "critic_warmup_updates".to_owned(),
                    toml::Value::Integer(updates),
                )]);
                self.apply(&Setting::Ddpg(changes))
            }
            Setting::Td3 => {
                let td3 = toml::Value::try_from(ddpg_burn::Td3::paper())?;
                let changes = toml::Table::from_iter([("td3".to_owned(), td3)]);
                self.apply(&Setting::Ddpg(changes))
            }
            Setting::DdpgTicksPerEpisode(0) => {
                bail!("a DDPG stage's budget needs at least 1 tick per episode")
            }
            Setting::DdpgTicksPerEpisode(ticks) => {
                let name = Self::ALGORITHM.name();
                self.ddpg_mut()
                    .with_context(|| format!("{name} has no DDPG stage"))?;
                self.experiment_mut().ddpg_ticks_per_episode = Some(*ticks);
                Ok(())
            }
            Setting::Demonstrations(episodes) => {
                let name = Self::ALGORITHM.name();
                self.ddpg_mut().with_context(|| {
                    format!("{name} has no DDPG stage to learn from demonstrations")
                })?;
                self.experiment_mut().demonstrations = *episodes;
                Ok(())
            }
            Setting::CloneDemonstrations(alpha) => {
                if !(alpha.is_finite() && *alpha > 0.0) {
                    bail!("the cloning weight α is a positive number, not {alpha}");
                }
                if self.experiment().demonstrations == 0 {
                    bail!("cloning needs demonstrations to clone: add --demonstrations EPISODES");
                }
                self.experiment_mut().demonstration_cloning = Some(*alpha);
                Ok(())
            }
            Setting::DemonstrationNoise(sigma) => {
                if !(sigma.is_finite() && *sigma >= 0.0) {
                    bail!("the demonstrations' noise σ is a number of at least 0, not {sigma}");
                }
                if self.experiment().demonstrations == 0 {
                    bail!(
                        "noise on demonstrations needs demonstrations: add --demonstrations EPISODES"
                    );
                }
                self.experiment_mut().demonstration_noise = Some(*sigma);
                Ok(())
            }
            Setting::Ddpg(changes) => {
                let name = Self::ALGORITHM.name();
                let ddpg = self
                    .ddpg_mut()
                    .with_context(|| format!("{name} has no DDPG stage"))?;
                let changed = overlay(ddpg, changes)?;
                if changed.updates_per_step == 0 {
                    bail!("a DDPG step makes at least 1 update (updates_per_step = 0)");
                }
                if let Some(td3) = &changed.td3 {
                    if td3.policy_delay == 0 {
                        bail!(
                            "TD3 moves the actor every d-th update, d at least 1 (policy_delay = 0)"
                        );
                    }
                    if !(td3.target_noise >= 0.0 && td3.target_noise_clip >= 0.0) {
                        bail!(
                            "TD3's target noise and its clip are at least 0 (target_noise = {}, target_noise_clip = {})",
                            td3.target_noise,
                            td3.target_noise_clip
                        );
                    }
                }
                *ddpg = changed;
                Ok(())
            }
        }
    }

    /// The NEAT config's INI text, if the learner has a NEAT stage.
    fn neat_ini_mut(&mut self) -> Option<&mut String> {
        None
    }

    /// The DDPG hyperparameters, if the learner has a DDPG stage.
    fn ddpg_mut(&mut self) -> Option<&mut DdpgConfig> {
        None
    }

    /// The widths added to the genome a DDPG stage trains, if the learner hands one over.
    fn widen_mut(&mut self) -> Option<&mut Vec<usize>> {
        None
    }

    /// Replaces the NEAT config, keeping the episodes (whose split between stages may
    /// follow the population size); learners without NEAT refuse.
    fn set_neat_ini(&mut self, ini: &str) -> Result<()> {
        let name = Self::ALGORITHM.name();
        *self
            .neat_ini_mut()
            .with_context(|| format!("{name} has no NEAT stage"))? = ini.to_owned();
        self.set_episodes(self.experiment().episodes)
    }

    /// Sets the task preset: its environment, its DDPG budget (for learners with a DDPG
    /// stage), and the NEAT config's `fitness_threshold` (the thesis's INI as the task
    /// adapts it).
    fn set_task(&mut self, task: TaskPreset) {
        self.experiment_mut().set_task(task);
        if self.ddpg_mut().is_none() {
            // No DDPG stage, no DDPG budget to record.
            self.experiment_mut().ddpg_ticks_per_episode = None;
        }
        let mut thesis = Self::thesis(self.experiment().seed);
        if let (Some(ini), Some(thesis_ini)) = (self.neat_ini_mut(), thesis.neat_ini_mut()) {
            *ini = task.neat_ini(thesis_ini);
        }
    }

    /// The stages the progress bar shows one at a time (none: the run is one stage).
    fn stages(&self) -> Result<Vec<Stage>> {
        Ok(Vec::new())
    }

    /// Runs (or resumes) the training in `dir`, calling `on_episode` for every logged row.
    fn train(&self, dir: &RunDir, on_episode: &mut dyn FnMut(&EpisodeRecord)) -> Result<()>;
}

/// `config` with the keys of `changes` set; a key `DdpgConfig` lacks is refused by name.
fn overlay(config: &DdpgConfig, changes: &toml::Table) -> Result<DdpgConfig> {
    let mut table = toml::Table::try_from(config)?;
    // A config writes no key for an optional part it lacks (TD3), so the keys are those
    // of a config that has every part.
    let every_part = toml::Table::try_from(DdpgConfig {
        td3: Some(ddpg_burn::Td3::paper()),
        ..config.clone()
    })?;
    for (key, value) in changes {
        if !every_part.contains_key(key) {
            let known: Vec<&str> = every_part.keys().map(String::as_str).collect();
            bail!("unknown DDPG key `{key}` (the keys: {})", known.join(", "));
        }
        table.insert(key.clone(), value.clone());
    }
    toml::Value::Table(table)
        .try_into()
        .context("the DDPG config with the given keys")
}

/// The parts of [`Learner`] every experiment type spells alike, written inside its `impl
/// Learner` block: `thesis` is its own `thesis`, the shared setup its `experiment` field,
/// and training its module's `train` function.
macro_rules! learner_by_fields {
    () => {
        fn thesis(seed: u64) -> Self {
            Self::thesis(seed)
        }

        fn experiment(&self) -> &$crate::train::Experiment {
            &self.experiment
        }

        fn experiment_mut(&mut self) -> &mut $crate::train::Experiment {
            &mut self.experiment
        }

        fn train(
            &self,
            dir: &$crate::run_dir::RunDir,
            on_episode: &mut dyn FnMut(&$crate::episode_log::EpisodeRecord),
        ) -> anyhow::Result<()> {
            train(dir, self, on_episode).map(drop)
        }
    };
}
pub(crate) use learner_by_fields;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for a in Algorithm::ALL {
            assert_eq!(Algorithm::from_name(a.name()), Some(a));
        }
        assert_eq!(Algorithm::from_name("erl-iter"), None);
    }
}
