//! A trained agent read back from its run directory, so it can drive again: on the
//! thesis's tracks, or against a real TORCS (`erl-racing eval --agent RUN --link udp://…`).
//!
//! What is read depends on the run's algorithm (its manifest): NEAT's `best-genome.json`,
//! DDPG's `checkpoint.ddpg`, ERL's `trained-genome.json` (the trained actor written back
//! as a genome; the conversion is exact, so converting it again gives the same actor).
//! [`Pick::Best`] takes the agent of the run's fastest selection lap when there is one
//! (`best-lap-genome.json`, `best.ddpg`, `best-trained-genome.json`; see
//! [`crate::selection`]).

use std::path::Path;

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use ddpg_burn::{Ddpg, FrozenMlp, MlpActor};
use erl_bridge::{FrozenGenomeActor, GenomeActor};
use neat_core::{Config, Genome};

use crate::genome_file;
use crate::policy::{FrozenPolicy, NetworkPolicy, Policy};
use crate::run_dir::{RunDir, files};
use crate::train::ddpg::DdpgExperiment;
use crate::train::erl::ErlExperiment;
use crate::train::iterative::IterativeExperiment;
use crate::train::learner::Algorithm;
use crate::train::neat::NeatExperiment;

/// A trained agent, ready to drive.
#[derive(Debug, Clone)]
pub enum SavedAgent {
    /// A NEAT genome and the config its network is built with.
    Neat {
        /// The best genome.
        genome: Genome,
        /// The NEAT config.
        config: Box<Config>,
    },
    /// DDPG's trained actor.
    Ddpg(FrozenMlp),
    /// A trained converted genome, from sequential (`iterative: false`) or iterative ERL.
    Erl {
        /// The actor.
        actor: FrozenGenomeActor,
        /// Whether it came from iterative ERL.
        iterative: bool,
    },
}

/// Which of a run's agents to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Pick {
    /// The agent of the fastest selection lap, or the last one if no lap was finished.
    #[default]
    Best,
    /// The agent at the last checkpoint.
    Last,
}

impl SavedAgent {
    /// Reads the best agent of the run in `dir` ([`Pick::Best`]).
    pub fn open(dir: &Path) -> Result<Self> {
        Self::open_pick(dir, Pick::Best)
    }

    /// Reads the agent `pick` names of the run in `dir`.
    pub fn open_pick(dir: &Path, pick: Pick) -> Result<Self> {
        let chosen = |best: &str, last: &str| match pick {
            Pick::Best if dir.join(best).exists() => dir.join(best),
            _ => dir.join(last),
        };
        let (manifest, _): (_, toml::Value) = RunDir::read(dir)?;
        let in_run = |what: &str| format!("{} (run {})", what, dir.display());
        match Algorithm::from_name(&manifest.algorithm) {
            Some(Algorithm::Neat) => {
                let (_, exp): (_, NeatExperiment) = RunDir::read(dir)?;
                let config = Config::from_str(&exp.neat_ini).context(in_run("the NEAT config"))?;
                let genome =
                    genome_file::read(&chosen(files::BEST_LAP_GENOME, files::BEST_GENOME))?;
                NetworkPolicy::new(&genome, &config).context(in_run("the best genome"))?;
                Ok(Self::Neat {
                    genome,
                    config: Box::new(config),
                })
            }
            Some(Algorithm::Ddpg) => {
                let (_, exp): (_, DdpgExperiment) = RunDir::read(dir)?;
                let mut agent = Ddpg::mlp(
                    exp.experiment.env.observation.len(),
                    scr_env::ACTION_SIZE,
                    exp.ddpg.clone(),
                    &Device::flex(),
                );
                agent
                    .load(chosen(files::BEST_DDPG, files::CHECKPOINT_DDPG))
                    .context(in_run("cannot load the DDPG checkpoint"))?;
                Ok(Self::Ddpg(MlpActor::freeze(agent.actor())))
            }
            Some(Algorithm::Erl) => {
                let (_, exp): (_, ErlExperiment) = RunDir::read(dir)?;
                Self::erl(
                    &chosen(files::BEST_TRAINED_GENOME, files::TRAINED_GENOME),
                    &exp.neat_ini,
                    exp.convert,
                    false,
                )
            }
            Some(Algorithm::ErlIterative) => {
                let (_, exp): (_, IterativeExperiment) = RunDir::read(dir)?;
                Self::erl(
                    &chosen(files::BEST_TRAINED_GENOME, files::TRAINED_GENOME),
                    &exp.neat_ini,
                    exp.convert,
                    true,
                )
            }
            None => bail!(
                "{}: unknown algorithm {:?} in manifest.toml (expected neat, ddpg, erl or erl-iterative)",
                dir.display(),
                manifest.algorithm
            ),
        }
    }

    fn erl(
        path: &Path,
        neat_ini: &str,
        convert: erl_bridge::ConvertOptions,
        iterative: bool,
    ) -> Result<Self> {
        let config = Config::from_str(neat_ini)
            .with_context(|| format!("the NEAT config of the run of {}", path.display()))?;
        let genome = genome_file::read(path).with_context(|| {
            format!(
                "the run has not finished training (no usable {})",
                path.display()
            )
        })?;
        let actor = GenomeActor::from_genome(&genome, &config.genome, convert, &Device::flex())
            .with_context(|| format!("cannot convert {}", path.display()))?;
        Ok(Self::Erl {
            actor: actor.to_frozen(),
            iterative,
        })
    }

    /// The agent's name in tables: `NEAT`, `DDPG`, `ERL`, `ERL-iter`.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Neat { .. } => Algorithm::Neat,
            Self::Ddpg(_) => Algorithm::Ddpg,
            Self::Erl {
                iterative: false, ..
            } => Algorithm::Erl,
            Self::Erl {
                iterative: true, ..
            } => Algorithm::ErlIterative,
        }
        .label()
    }

    /// A fresh policy that drives like the agent.
    pub fn policy(&self) -> Result<Box<dyn Policy>> {
        Ok(match self {
            Self::Neat { genome, config } => Box::new(NetworkPolicy::new(genome, config)?),
            Self::Ddpg(actor) => Box::new(FrozenPolicy(actor.clone())),
            Self::Erl { actor, .. } => Box::new(FrozenPolicy(actor.clone())),
        })
    }
}

/// The shared part of the config stored in the run directory `dir`: its tracks, and the
/// environment its agent drives laps in (an action held for `env.action_repeat` ticks).
pub fn stored_experiment(dir: &Path) -> Result<crate::train::Experiment> {
    let (_, stored): (_, toml::Value) = RunDir::read(dir)?;
    let config = || dir.join(files::CONFIG).display().to_string();
    stored
        .get("experiment")
        .cloned()
        .with_context(|| format!("{} has no [experiment]", config()))?
        .try_into()
        .with_context(config)
}

/// The table label of the run in `dir`, from its manifest.
pub fn run_label(dir: &Path) -> Result<String> {
    let (manifest, _): (_, toml::Value) = RunDir::read(dir)?;
    Ok(Algorithm::from_name(&manifest.algorithm)
        .map_or(manifest.algorithm, |a| a.label().to_owned()))
}

/// Names the agent `pick` reads from the run in `dir`, as the lap-time table shows it:
/// `best lap, episode 1,558` (the run's fastest selection lap, [`crate::selection`]) or
/// `last, episode 2,500` (the last agent; also what `Best` reads when no selection lap
/// was finished, as [`SavedAgent::open_pick`] does).
pub fn driver(dir: &Path, pick: Pick) -> Result<String> {
    if pick == Pick::Best
        && let Some(best) = crate::selection::best_lap(dir)?
    {
        return Ok(format!(
            "best lap, episode {}",
            crate::plot::format_number(best.episode as f64, 0)
        ));
    }
    let neat = RunDir::read::<toml::Value>(dir)
        .is_ok_and(|(manifest, _)| manifest.algorithm == Algorithm::Neat.name());
    if neat {
        // Without a finished selection lap NEAT's agent is its champion, not its last genome.
        return Ok("champion (best training return)".to_owned());
    }
    let episodes = crate::episode_log::EpisodeLog::read(&dir.join(files::EPISODES))?.len();
    Ok(format!(
        "last, episode {}",
        crate::plot::format_number(episodes as f64, 0)
    ))
}
