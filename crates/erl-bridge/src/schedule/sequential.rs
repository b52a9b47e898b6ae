//! Sequential ERL, as the thesis ran it (§3.5): NEAT for 30 generations of 30 genomes
//! (900 episodes, Appendix C), the best genome converted to an actor, then DDPG for
//! 1600 episodes (Appendix B): 2500 episodes, as many as the NEAT and DDPG baselines.
//!
//! [`SequentialErl`] runs the phases one at a time and exposes the population and the
//! agent between them (to checkpoint with `Population::save_checkpoint` and
//! `Ddpg::save`, and to resume with [`SequentialErl::from_parts`]).

use burn::tensor::Device;
use ddpg_burn::{ContinuousEnv, Ddpg, DdpgConfig};
use neat_core::{Config, Genome, Population};

use super::{Counter, EpisodeReport, ErlError, Stall, evolve, train_episodes};
use crate::actor::GenomeActor;
use crate::convert::ConvertOptions;

/// Everything a sequential run needs.
#[derive(Debug, Clone)]
pub struct SequentialConfig {
    /// NEAT settings (population size, mutation rates, …).
    pub neat: Config,
    /// Generations of the NEAT phase.
    pub generations: usize,
    /// DDPG settings for training the converted actor.
    pub ddpg: DdpgConfig,
    /// Episodes of the DDPG phase.
    pub ddpg_episodes: usize,
    /// End the DDPG phase early when returns stall (`None`: never, as the thesis).
    pub stall: Option<Stall>,
    /// How the genome becomes an actor.
    pub convert: ConvertOptions,
    /// Seed of the NEAT population and of the environment's episode seeds.
    pub seed: u64,
}

impl SequentialConfig {
    /// The thesis schedule for an environment with `obs_dim` observations and `act_dim`
    /// actions: Appendix C NEAT × 30 generations, Appendix B DDPG × 1600 episodes.
    pub fn thesis(obs_dim: usize, act_dim: usize) -> Self {
        let mut neat = Config::thesis_erl();
        neat.genome.num_inputs = obs_dim;
        neat.genome.num_outputs = act_dim;
        Self {
            neat,
            generations: 30,
            ddpg: DdpgConfig::thesis(),
            ddpg_episodes: 1600,
            stall: None,
            convert: ConvertOptions::default(),
            seed: 0,
        }
    }

    /// Episodes of the whole schedule when every generation has `pop_size` genomes
    /// (neat-python's reproduction may make a generation slightly larger or smaller).
    pub fn planned_episodes(&self) -> usize {
        self.generations * self.neat.neat.pop_size + self.ddpg_episodes
    }
}

/// What a finished run leaves.
#[derive(Debug)]
pub struct ErlOutcome {
    /// The genome the DDPG phase started from (the NEAT phase's fittest).
    pub evolved: Genome,
    /// The trained agent; `agent.actor()` is the trained [`GenomeActor`].
    pub agent: Ddpg<GenomeActor>,
    /// The trained actor written back as a genome (unclamped).
    pub trained: Genome,
    /// Episodes run in all.
    pub episodes: usize,
}

/// A sequential ERL run, phase by phase.
#[derive(Debug)]
pub struct SequentialErl {
    config: SequentialConfig,
    population: Population,
    evolved: Option<Genome>,
    agent: Option<Ddpg<GenomeActor>>,
    ddpg_done: usize,
    counter: Counter,
    device: Device,
}

impl SequentialErl {
    /// A fresh run: the initial population, nothing evaluated yet.
    pub fn new(config: SequentialConfig, device: Device) -> Self {
        let population = Population::new(config.neat.clone(), config.seed);
        let counter = Counter {
            seed: config.seed,
            next: 0,
        };
        Self {
            config,
            population,
            evolved: None,
            agent: None,
            ddpg_done: 0,
            counter,
            device,
        }
    }

    /// A run continuing from saved parts: the population, the evolved genome and agent
    /// if the DDPG phase had started, the episodes already run in all and in DDPG.
    pub fn from_parts(
        config: SequentialConfig,
        population: Population,
        evolved: Option<Genome>,
        agent: Option<Ddpg<GenomeActor>>,
        episodes_done: usize,
        ddpg_done: usize,
        device: Device,
    ) -> Self {
        let counter = Counter {
            seed: config.seed,
            next: episodes_done,
        };
        Self {
            config,
            population,
            evolved,
            agent,
            ddpg_done,
            counter,
            device,
        }
    }

    /// The population (evolved so far).
    pub fn population(&self) -> &Population {
        &self.population
    }

    /// The genome the DDPG phase starts from, once the NEAT phase is over.
    pub fn evolved(&self) -> Option<&Genome> {
        self.evolved.as_ref()
    }

    /// The DDPG agent, once the genome has been converted.
    pub fn agent(&self) -> Option<&Ddpg<GenomeActor>> {
        self.agent.as_ref()
    }

    /// Episodes run so far.
    pub fn episodes_done(&self) -> usize {
        self.counter.next
    }

    /// DDPG episodes run so far.
    pub fn ddpg_done(&self) -> usize {
        self.ddpg_done
    }

    /// Phase 1: evolve for the configured generations.
    pub fn run_neat<E: ContinuousEnv>(
        &mut self,
        env: &mut E,
        on_episode: &mut dyn FnMut(&EpisodeReport),
    ) -> Result<&Genome, ErlError<E::Error>> {
        let best = evolve(
            &mut self.population,
            env,
            self.config.generations,
            &mut self.counter,
            0,
            on_episode,
        )?;
        let best = best
            .or_else(|| self.population.best_genome().cloned())
            .ok_or(ErlError::NothingEvaluated)?;
        Ok(self.evolved.insert(best))
    }

    /// Phase 2: convert the evolved genome into the actor of a fresh DDPG agent.
    pub fn convert(&mut self) -> Result<&Ddpg<GenomeActor>, ErlError<std::convert::Infallible>> {
        let genome = self.evolved.as_ref().ok_or(ErlError::NothingEvaluated)?;
        let actor = GenomeActor::from_genome(
            genome,
            &self.config.neat.genome,
            self.config.convert,
            &self.device,
        )?;
        Ok(self
            .agent
            .insert(Ddpg::new(actor, self.config.ddpg.clone())))
    }

    /// Phase 3, in chunks: trains the converted actor for up to `episodes` more of the
    /// configured DDPG episodes (checkpoint between chunks). Returns the episodes run;
    /// 0 once the phase is over (all episodes run, or stalled).
    pub fn run_ddpg_chunk<E: ContinuousEnv>(
        &mut self,
        env: &mut E,
        episodes: usize,
        on_episode: &mut dyn FnMut(&EpisodeReport),
    ) -> Result<usize, ErlError<E::Error>> {
        let agent = self.agent.as_mut().ok_or(ErlError::NothingEvaluated)?;
        let n =
            episodes.min(self.config.ddpg_episodes - self.ddpg_done.min(self.config.ddpg_episodes));
        let ran = train_episodes(
            agent,
            env,
            n,
            self.config.stall,
            &mut self.counter,
            0,
            on_episode,
        )?;
        self.ddpg_done += ran;
        if ran < n {
            // Stalled: the phase is over.
            self.ddpg_done = self.config.ddpg_episodes;
        }
        Ok(ran)
    }

    /// Runs whatever phases are left and returns the outcome.
    pub fn run<E: ContinuousEnv>(
        mut self,
        env: &mut E,
        mut on_episode: impl FnMut(&EpisodeReport),
    ) -> Result<ErlOutcome, ErlError<E::Error>> {
        if self.evolved.is_none() {
            self.run_neat(env, &mut on_episode)?;
        }
        if self.agent.is_none() {
            self.convert().map_err(lift)?;
        }
        self.run_ddpg_chunk(env, usize::MAX, &mut on_episode)?;
        let agent = self.agent.take().ok_or(ErlError::NothingEvaluated)?;
        Ok(ErlOutcome {
            trained: agent.actor().to_genome()?,
            evolved: self.evolved.take().ok_or(ErlError::NothingEvaluated)?,
            agent,
            episodes: self.counter.next,
        })
    }
}

/// Runs the whole sequential schedule from scratch.
pub fn run_sequential<E: ContinuousEnv>(
    config: SequentialConfig,
    env: &mut E,
    device: Device,
    on_episode: impl FnMut(&EpisodeReport),
) -> Result<ErlOutcome, ErlError<E::Error>> {
    SequentialErl::new(config, device).run(env, on_episode)
}

/// An error of a phase that touches no environment, as an error of any environment.
pub(crate) fn lift<E: std::error::Error + 'static>(
    e: ErlError<std::convert::Infallible>,
) -> ErlError<E> {
    match e {
        ErlError::Env(never) => match never {},
        ErlError::Neat(e) => ErlError::Neat(e),
        ErlError::Convert(e) => ErlError::Convert(e),
        ErlError::Network(e) => ErlError::Network(e),
        ErlError::Ddpg(e) => ErlError::Ddpg(e),
        ErlError::NothingEvaluated => ErlError::NothingEvaluated,
    }
}
