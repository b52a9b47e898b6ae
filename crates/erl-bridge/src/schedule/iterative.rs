//! Iterative ERL (the thesis's §5.5 "future opportunities"): repeat evolve → convert →
//! train, putting each trained actor back into the NEAT population as a genome, so
//! that evolution can build on it and hand DDPG a fresh topology when training stalls.
//!
//! The population persists across rounds. Each round's DDPG agent is new (critic and
//! replay buffer included), seeded with `ddpg.seed + round`, unless
//! [`IterativeConfig::keep_critic`] hands the new actor to the same agent.

use burn::tensor::Device;
use ddpg_burn::{ContinuousEnv, Ddpg, DdpgConfig};
use neat_core::{Config, Genome, Population};

use super::{Counter, EpisodeReport, ErlError, Stall, evolve, train_episodes};
use crate::actor::GenomeActor;
use crate::convert::{ConvertOptions, clamp_to_config};

/// One round: `generations` of NEAT, then up to `ddpg_episodes` of DDPG.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Round {
    /// NEAT generations (0: train the previous round's actor further).
    pub generations: usize,
    /// DDPG episodes.
    pub ddpg_episodes: usize,
}

/// Everything an iterative run needs.
#[derive(Debug, Clone)]
pub struct IterativeConfig {
    /// NEAT settings.
    pub neat: Config,
    /// DDPG settings (each round's seed is `ddpg.seed + round`).
    pub ddpg: DdpgConfig,
    /// The schedule, round by round.
    pub rounds: Vec<Round>,
    /// End a round's DDPG phase early when returns stall, moving on to the next round.
    pub stall: Option<Stall>,
    /// How genomes become actors.
    pub convert: ConvertOptions,
    /// Seed of the population and of the episode seeds.
    pub seed: u64,
    /// Rounds after the first give their actor to the previous round's agent
    /// ([`Ddpg::replace_actor`]): critic, replay buffer, noise and step counters carry
    /// over, the target actor and the actor's Adam state start afresh. The new actor
    /// then learns from a critic that already values the task, and no experience is
    /// thrown away; but that critic was fitted to the old actor's actions, so a very
    /// different topology may first be pulled towards the old policy. Off (`false`):
    /// every round starts a new agent, seeded `ddpg.seed + round`.
    pub keep_critic: bool,
}

impl IterativeConfig {
    /// `rounds` equal rounds splitting the thesis's 2500 episodes (900 NEAT + 1600 DDPG)
    /// evenly, with Appendix C NEAT and Appendix B DDPG.
    pub fn thesis_split(obs_dim: usize, act_dim: usize, rounds: usize) -> Self {
        let mut neat = Config::thesis_erl();
        neat.genome.num_inputs = obs_dim;
        neat.genome.num_outputs = act_dim;
        let rounds = rounds.max(1);
        Self {
            neat,
            ddpg: DdpgConfig::thesis(),
            rounds: vec![
                Round {
                    generations: 30 / rounds,
                    ddpg_episodes: 1600 / rounds
                };
                rounds
            ],
            stall: None,
            convert: ConvertOptions::default(),
            seed: 0,
            keep_critic: false,
        }
    }
}

/// What a round left.
#[derive(Debug, Clone)]
pub struct RoundOutcome {
    /// The genome DDPG started from.
    pub evolved: Genome,
    /// The trained actor written back as a genome (clamped to the NEAT ranges), as
    /// inserted into the population.
    pub trained: Genome,
    /// DDPG episodes actually run (fewer than planned if training stalled).
    pub ddpg_episodes: usize,
}

/// An iterative ERL run, round by round.
#[derive(Debug)]
pub struct IterativeErl {
    config: IterativeConfig,
    population: Population,
    agent: Option<Ddpg<GenomeActor>>,
    rounds_done: Vec<RoundOutcome>,
    counter: Counter,
    device: Device,
}

impl IterativeErl {
    /// A fresh run.
    pub fn new(config: IterativeConfig, device: Device) -> Self {
        let population = Population::new(config.neat.clone(), config.seed);
        let counter = Counter {
            seed: config.seed,
            next: 0,
        };
        Self {
            config,
            population,
            agent: None,
            rounds_done: Vec::new(),
            counter,
            device,
        }
    }

    /// A run continuing after `rounds_done` finished rounds, from their saved
    /// population, last agent and episode count.
    pub fn from_parts(
        config: IterativeConfig,
        population: Population,
        agent: Option<Ddpg<GenomeActor>>,
        rounds_done: Vec<RoundOutcome>,
        episodes_done: usize,
        device: Device,
    ) -> Self {
        let counter = Counter {
            seed: config.seed,
            next: episodes_done,
        };
        Self {
            config,
            population,
            agent,
            rounds_done,
            counter,
            device,
        }
    }

    /// The population.
    pub fn population(&self) -> &Population {
        &self.population
    }

    /// The last round's agent.
    pub fn agent(&self) -> Option<&Ddpg<GenomeActor>> {
        self.agent.as_ref()
    }

    /// Finished rounds.
    pub fn rounds_done(&self) -> &[RoundOutcome] {
        &self.rounds_done
    }

    /// Episodes run so far.
    pub fn episodes_done(&self) -> usize {
        self.counter.next
    }

    /// Runs the next round; `None` when every round has run.
    pub fn run_round<E: ContinuousEnv>(
        &mut self,
        env: &mut E,
        on_episode: &mut dyn FnMut(&EpisodeReport),
    ) -> Result<Option<&RoundOutcome>, ErlError<E::Error>> {
        let r = self.rounds_done.len();
        let Some(&round) = self.config.rounds.get(r) else {
            return Ok(None);
        };
        let evolved = match evolve(
            &mut self.population,
            env,
            round.generations,
            &mut self.counter,
            r,
            on_episode,
        )? {
            Some(best) => best,
            // No generations this round: keep training the last trained genome.
            None => match self.rounds_done.last() {
                Some(last) => last.trained.clone(),
                None => self
                    .population
                    .best_genome()
                    .cloned()
                    .ok_or(ErlError::NothingEvaluated)?,
            },
        };
        let actor = GenomeActor::from_genome(
            &evolved,
            &self.config.neat.genome,
            self.config.convert,
            &self.device,
        )?;
        let agent = match self.agent.take() {
            Some(mut agent) if self.config.keep_critic => match agent.replace_actor(actor) {
                Ok(()) => agent,
                Err(e) => {
                    self.agent = Some(agent);
                    return Err(e.into());
                }
            },
            _ => {
                let mut ddpg = self.config.ddpg.clone();
                ddpg.seed = ddpg.seed.wrapping_add(r as u64);
                Ddpg::new(actor, ddpg)
            }
        };
        let agent = self.agent.insert(agent);
        let ran = train_episodes(
            agent,
            env,
            round.ddpg_episodes,
            self.config.stall,
            &mut self.counter,
            r,
            on_episode,
        )?;
        let mut trained = agent.actor().to_genome()?;
        clamp_to_config(&mut trained, &self.config.neat.genome);
        self.population.insert_genome(trained.clone())?;
        self.rounds_done.push(RoundOutcome {
            evolved,
            trained,
            ddpg_episodes: ran,
        });
        Ok(self.rounds_done.last())
    }

    /// Runs every remaining round; returns the last agent.
    pub fn run<E: ContinuousEnv>(
        mut self,
        env: &mut E,
        mut on_episode: impl FnMut(&EpisodeReport),
    ) -> Result<IterativeOutcome, ErlError<E::Error>> {
        while self.run_round(env, &mut on_episode)?.is_some() {}
        Ok(IterativeOutcome {
            agent: self.agent.take().ok_or(ErlError::NothingEvaluated)?,
            rounds: self.rounds_done,
            population: self.population,
            episodes: self.counter.next,
        })
    }
}

/// What a finished iterative run leaves.
#[derive(Debug)]
pub struct IterativeOutcome {
    /// The last round's trained agent.
    pub agent: Ddpg<GenomeActor>,
    /// Every round's genomes.
    pub rounds: Vec<RoundOutcome>,
    /// The population, with the last trained genome inserted.
    pub population: Population,
    /// Episodes run in all.
    pub episodes: usize,
}

/// Runs the whole iterative schedule from scratch.
pub fn run_iterative<E: ContinuousEnv>(
    config: IterativeConfig,
    env: &mut E,
    device: Device,
    on_episode: impl FnMut(&EpisodeReport),
) -> Result<IterativeOutcome, ErlError<E::Error>> {
    IterativeErl::new(config, device).run(env, on_episode)
}
