//! The ERL schedules over any [`ContinuousEnv`]: [`sequential`] (the thesis: NEAT, then
//! DDPG on the best genome) and [`iterative`] (evolve → convert → train, repeatedly,
//! re-seeding the population with the trained actor).
//!
//! Every episode, NEAT or DDPG, is reported through a callback with its global index,
//! so a harness can log `episodes.csv` and drive a progress bar. Episode `i` resets
//! the environment with [`episode_seed`]`(seed, i)`.

pub mod iterative;
pub mod sequential;

use ddpg_burn::{Actor, ContinuousEnv, Ddpg, DdpgError, Transition, episode_seed};
use neat_core::{FeedForwardNetwork, Genome, NetworkError, Population, PopulationError};
use thiserror::Error;

use crate::error::ConvertError;

/// Which learner produced an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// A genome evaluated by NEAT in `generation` (counted over the whole run).
    Neat {
        /// Generation of the population.
        generation: usize,
    },
    /// A DDPG training episode.
    Ddpg,
}

impl Phase {
    /// `"neat"` or `"ddpg"`, for logs.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Neat { .. } => "neat",
            Phase::Ddpg => "ddpg",
        }
    }
}

/// One finished episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeReport {
    /// Index over the whole schedule, from 0.
    pub index: usize,
    /// Round of an iterative schedule (always 0 for the sequential one).
    pub round: usize,
    /// The learner.
    pub phase: Phase,
    /// Undiscounted return (the genome's fitness in a NEAT phase).
    pub ret: f64,
    /// Steps taken.
    pub steps: usize,
}

/// What stops a schedule.
#[derive(Debug, Error)]
pub enum ErlError<E: std::error::Error + 'static> {
    /// The environment failed.
    #[error("environment: {0}")]
    Env(#[source] E),
    /// NEAT failed (extinction, a genome that does not fit the config, …).
    #[error("NEAT: {0}")]
    Neat(#[from] PopulationError),
    /// The genome could not be converted, or the actor back.
    #[error("conversion: {0}")]
    Convert(#[from] ConvertError),
    /// neat-core could not build a genome's network.
    #[error("NEAT network: {0}")]
    Network(#[from] NetworkError),
    /// DDPG failed (divergence with nothing to roll back to, bad input, …).
    #[error("DDPG: {0}")]
    Ddpg(#[from] DdpgError),
    /// A NEAT phase of zero generations left no genome to convert.
    #[error("no genome has been evaluated, so there is nothing to convert")]
    NothingEvaluated,
}

/// Runs one episode of `policy` from `env.reset(seed)`; returns (return, steps).
pub fn run_episode<E: ContinuousEnv>(
    env: &mut E,
    seed: u64,
    mut policy: impl FnMut(&[f32], &mut [f32]),
) -> Result<(f64, usize), E::Error> {
    let mut obs = env.reset(seed)?;
    let mut action = vec![0.0f32; env.act_dim()];
    let (mut ret, mut steps) = (0.0f64, 0usize);
    loop {
        policy(&obs, &mut action);
        let step = env.step(&action)?;
        ret += f64::from(step.reward);
        steps += 1;
        if step.terminated || step.truncated {
            return Ok((ret, steps));
        }
        obs = step.obs;
    }
}

/// A genome's network as a policy: f64 activation, actions clamped to [−1, 1].
pub fn genome_policy(net: &mut FeedForwardNetwork) -> impl FnMut(&[f32], &mut [f32]) + '_ {
    let mut input = vec![0.0f64; net.num_inputs()];
    let mut output = vec![0.0f64; net.num_outputs()];
    move |obs, action| {
        for (i, &o) in input.iter_mut().zip(obs) {
            *i = f64::from(o);
        }
        // Widths were fixed at construction from the same config as the environment's.
        if net.activate(&input, &mut output).is_ok() {
            for (a, &o) in action.iter_mut().zip(&output) {
                *a = (o as f32).clamp(-1.0, 1.0);
            }
        }
    }
}

/// Where the schedule is: the next episode's index, and the seed of the episode stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Counter {
    pub(crate) seed: u64,
    pub(crate) next: usize,
}

impl Counter {
    fn take(&mut self) -> (usize, u64) {
        let i = self.next;
        self.next += 1;
        (i, episode_seed(self.seed, i as u64))
    }
}

/// Evolves `population` for `generations` generations (fewer if the fitness threshold
/// is met), each genome's fitness the return of one episode. Returns the fittest
/// genome evaluated in this phase.
pub(crate) fn evolve<E: ContinuousEnv>(
    population: &mut Population,
    env: &mut E,
    generations: usize,
    counter: &mut Counter,
    round: usize,
    on_episode: &mut dyn FnMut(&EpisodeReport),
) -> Result<Option<Genome>, ErlError<E::Error>> {
    let mut best: Option<Genome> = None;
    for _ in 0..generations {
        let generation = population.generation();
        let mut failure: Option<ErlError<E::Error>> = None;
        population.run(
            |genomes, config| {
                for (_, genome) in genomes.iter_mut() {
                    if failure.is_some() {
                        genome.fitness = Some(f64::NEG_INFINITY);
                        continue;
                    }
                    let mut net = match FeedForwardNetwork::create(genome, config) {
                        Ok(net) => net,
                        Err(e) => {
                            failure = Some(ErlError::Network(e));
                            genome.fitness = Some(f64::NEG_INFINITY);
                            continue;
                        }
                    };
                    let (index, seed) = counter.take();
                    match run_episode(env, seed, genome_policy(&mut net)) {
                        Ok((ret, steps)) => {
                            genome.fitness = Some(ret);
                            on_episode(&EpisodeReport {
                                index,
                                round,
                                phase: Phase::Neat { generation },
                                ret,
                                steps,
                            });
                        }
                        Err(e) => {
                            failure = Some(ErlError::Env(e));
                            genome.fitness = Some(f64::NEG_INFINITY);
                        }
                    }
                }
                for (_, genome) in genomes.iter() {
                    if best.as_ref().is_none_or(|b| genome.fitness > b.fitness) {
                        best = Some(genome.clone());
                    }
                }
            },
            1,
        )?;
        if let Some(e) = failure {
            return Err(e);
        }
        if population.solved_at().is_some() {
            break;
        }
    }
    Ok(best)
}

/// Where a DDPG phase ends early: the best return of the last `patience` episodes
/// has not beaten the best before them by more than `min_delta`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stall {
    /// Episodes without improvement before giving up.
    pub patience: usize,
    /// Smallest improvement of the best return that counts.
    pub min_delta: f64,
}

/// Trains `agent` for up to `episodes` episodes (one update per step, divergences
/// rolled back); stops early on `stall`. Returns the episodes run.
pub(crate) fn train_episodes<A: Actor, E: ContinuousEnv>(
    agent: &mut Ddpg<A>,
    env: &mut E,
    episodes: usize,
    stall: Option<Stall>,
    counter: &mut Counter,
    round: usize,
    on_episode: &mut dyn FnMut(&EpisodeReport),
) -> Result<usize, ErlError<E::Error>> {
    let (mut best, mut since_best) = (f64::NEG_INFINITY, 0usize);
    for done in 0..episodes {
        let (index, seed) = counter.take();
        let mut obs = env.reset(seed).map_err(ErlError::Env)?;
        agent.begin_episode();
        let (mut ret, mut steps) = (0.0f64, 0usize);
        loop {
            let action = agent.act(&obs, true);
            let step = env.step(&action).map_err(ErlError::Env)?;
            agent.observe(&Transition {
                obs: &obs,
                action: &action,
                reward: step.reward,
                next_obs: &step.obs,
                terminated: step.terminated,
            })?;
            match agent.update() {
                Ok(_) => {}
                Err(DdpgError::Diverged(_)) => {
                    agent.rollback()?;
                }
                Err(e) => return Err(e.into()),
            }
            ret += f64::from(step.reward);
            steps += 1;
            if step.terminated || step.truncated {
                break;
            }
            obs = step.obs;
        }
        on_episode(&EpisodeReport {
            index,
            round,
            phase: Phase::Ddpg,
            ret,
            steps,
        });
        if let Some(s) = stall {
            if ret > best + s.min_delta {
                (best, since_best) = (ret, 0);
            } else {
                since_best += 1;
                if since_best >= s.patience {
                    return Ok(done + 1);
                }
            }
        }
    }
    Ok(episodes)
}
