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
use ddpg_burn::{Ddpg, FrozenActor, FrozenMlp, MlpActor};
use erl_bridge::{FrozenGenomeActor, GenomeActor};
use neat_core::{Config, Genome};

use crate::genome_file;
use crate::policy::{NetworkPolicy, Policy};
use crate::run_dir::RunDir;
use crate::train::ddpg::{BEST, DdpgExperiment};
use crate::train::erl::{BEST_TRAINED, ErlExperiment, TRAINED};
use crate::train::iterative::IterativeExperiment;
use crate::train::neat::{BEST_LAP, NeatExperiment};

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
        match manifest.algorithm.as_str() {
            "neat" => {
                let (_, exp): (_, NeatExperiment) = RunDir::read(dir)?;
                let config = Config::from_str(&exp.neat_ini).context(in_run("the NEAT config"))?;
                let genome = genome_file::read(&chosen(BEST_LAP, "best-genome.json"))?;
                NetworkPolicy::new(&genome, &config).context(in_run("the best genome"))?;
                Ok(Self::Neat {
                    genome,
                    config: Box::new(config),
                })
            }
            "ddpg" => {
                let (_, exp): (_, DdpgExperiment) = RunDir::read(dir)?;
                let mut agent = Ddpg::mlp(
                    exp.experiment.env.observation.len(),
                    scr_env::ACTION_SIZE,
                    exp.ddpg.clone(),
                    &Device::flex(),
                );
                agent
                    .load(chosen(BEST, "checkpoint.ddpg"))
                    .context(in_run("cannot load the DDPG checkpoint"))?;
                Ok(Self::Ddpg(MlpActor::freeze(agent.actor())))
            }
            "erl" => {
                let (_, exp): (_, ErlExperiment) = RunDir::read(dir)?;
                Self::erl(
                    &chosen(BEST_TRAINED, TRAINED),
                    &exp.neat_ini,
                    exp.convert,
                    false,
                )
            }
            "erl-iterative" => {
                let (_, exp): (_, IterativeExperiment) = RunDir::read(dir)?;
                Self::erl(
                    &chosen(BEST_TRAINED, TRAINED),
                    &exp.neat_ini,
                    exp.convert,
                    true,
                )
            }
            other => bail!(
                "{}: unknown algorithm {other:?} in manifest.toml (expected neat, ddpg, erl or erl-iterative)",
                dir.display()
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
        label_of(match self {
            Self::Neat { .. } => "neat",
            Self::Ddpg(_) => "ddpg",
            Self::Erl {
                iterative: false, ..
            } => "erl",
            Self::Erl {
                iterative: true, ..
            } => "erl-iterative",
        })
        .unwrap_or("?")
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

/// The table label of a run's algorithm as its manifest names it (`erl` → `ERL`).
pub fn label_of(algorithm: &str) -> Option<&'static str> {
    LABELS
        .iter()
        .find(|(name, _)| *name == algorithm)
        .map(|&(_, label)| label)
}

/// Manifest algorithm names and their table labels.
const LABELS: [(&str, &str); 4] = [
    ("neat", "NEAT"),
    ("ddpg", "DDPG"),
    ("erl", "ERL"),
    ("erl-iterative", "ERL-iter"),
];

/// The table label of the run in `dir`, from its manifest.
pub fn run_label(dir: &Path) -> Result<String> {
    let (manifest, _): (_, toml::Value) = RunDir::read(dir)?;
    Ok(label_of(&manifest.algorithm).map_or(manifest.algorithm, str::to_owned))
}

/// Any frozen actor as a policy.
#[derive(Debug, Clone)]
pub struct FrozenPolicy<F>(pub F);

impl<F: FrozenActor> Policy for FrozenPolicy<F> {
    fn act(&mut self, obs: &[f32]) -> [f32; 2] {
        let mut action = [0.0_f32; 2];
        self.0.act(obs, &mut action);
        action
    }
}
