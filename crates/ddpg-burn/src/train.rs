//! The environment interface, the plain training loop over it, and deterministic
//! evaluation.

use thiserror::Error;

use crate::ddpg::{Ddpg, Losses};
use crate::error::{DdpgError, Divergence};
use crate::networks::Actor;
use crate::replay::Transition;

/// The outcome of one environment step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Observation after the step.
    pub obs: Vec<f32>,
    /// Reward for the step.
    pub reward: f32,
    /// The episode ended in a terminal state: nothing follows, no bootstrap.
    pub terminated: bool,
    /// The episode was cut short (time limit, ...): the next state still has a value.
    pub truncated: bool,
}

/// A continuous-control environment with actions in [−1, 1] (Gymnasium-style).
pub trait ContinuousEnv {
    /// What can go wrong talking to the environment (`Infallible` for simulations).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Observation width.
    fn obs_dim(&self) -> usize;
    /// Action width.
    fn act_dim(&self) -> usize;
    /// Start an episode, seeding the environment's own randomness; returns the first observation.
    fn reset(&mut self, seed: u64) -> Result<Vec<f32>, Self::Error>;
    /// Apply `action` (each component in [−1, 1]) for one step.
    fn step(&mut self, action: &[f32]) -> Result<Step, Self::Error>;
}

/// One finished (terminated or truncated) training episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// Agent environment steps when the episode ended.
    pub env_steps: u64,
    /// Undiscounted return.
    pub ret: f32,
    /// Steps in the episode.
    pub len: usize,
    /// Losses of the episode's last update (None during warm-up).
    pub last_losses: Option<Losses>,
}

/// What [`train`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainLog {
    /// Finished episodes, in order.
    pub episodes: Vec<Episode>,
    /// Divergences detected (each followed by a rollback).
    pub divergences: Vec<Divergence>,
}

/// Failure of the training loop.
#[derive(Debug, Error)]
pub enum TrainError<E: std::error::Error + 'static> {
    /// The environment failed.
    #[error("environment: {0}")]
    Env(#[source] E),
    /// The agent failed (including divergence with nothing to roll back to).
    #[error(transparent)]
    Agent(#[from] DdpgError),
}

/// Seed of episode `k` of a run seeded `seed`: unrelated seeds for nearby episodes
/// (SplitMix64's finaliser). [`train`] counts `k` in environment steps, so that a resumed
/// run resets its environment exactly as an uninterrupted one; erl-bridge's schedules,
/// which run DDPG's episodes, count episodes. Committed runs replay only while it stays
/// the same (scr-env's `episode_seed`, for the harness's NEAT and DDPG, gives the same).
pub fn episode_seed(seed: u64, k: u64) -> u64 {
    let mut z = seed ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Run `steps` environment steps: act with exploration, observe, update once per step.
///
/// Every call starts a fresh episode. A divergence is logged and rolled back to the
/// last good checkpoint; without one, it ends training with an error.
/// `on_episode` sees each finished episode (for progress output).
pub fn train<A: Actor, E: ContinuousEnv>(
    agent: &mut Ddpg<A>,
    env: &mut E,
    steps: u64,
    mut on_episode: impl FnMut(&Episode),
) -> Result<TrainLog, TrainError<E::Error>> {
    let mut log = TrainLog::default();
    let seed = agent.config().seed;
    let mut obs = env
        .reset(episode_seed(seed, agent.env_steps()))
        .map_err(TrainError::Env)?;
    agent.begin_episode();
    let (mut ret, mut len, mut last_losses) = (0.0_f32, 0_usize, None);
    for _ in 0..steps {
        let action = agent.act(&obs, true);
        let step = env.step(&action).map_err(TrainError::Env)?;
        agent.observe(&Transition {
            obs: &obs,
            action: &action,
            reward: step.reward,
            next_obs: &step.obs,
            terminated: step.terminated,
        })?;
        match agent.update() {
            Ok(Some(losses)) => last_losses = Some(losses),
            Ok(None) => {}
            Err(DdpgError::Diverged(d)) => {
                log.divergences.push(d);
                agent.rollback()?;
            }
            Err(e) => return Err(e.into()),
        }
        ret += step.reward;
        len += 1;
        if step.terminated || step.truncated {
            let episode = Episode {
                env_steps: agent.env_steps(),
                ret,
                len,
                last_losses,
            };
            on_episode(&episode);
            log.episodes.push(episode);
            (ret, len) = (0.0, 0);
            obs = env
                .reset(episode_seed(seed, agent.env_steps()))
                .map_err(TrainError::Env)?;
            agent.begin_episode();
        } else {
            obs = step.obs;
        }
    }
    Ok(log)
}

/// Returns of `episodes` deterministic episodes of `policy` (writes the action for an
/// observation), episode `k` reset with seed `seed + k`.
pub fn evaluate<E: ContinuousEnv>(
    env: &mut E,
    episodes: usize,
    seed: u64,
    mut policy: impl FnMut(&[f32], &mut [f32]),
) -> Result<Vec<f32>, E::Error> {
    let mut action = vec![0.0; env.act_dim()];
    let mut returns = Vec::with_capacity(episodes);
    for k in 0..episodes as u64 {
        let mut obs = env.reset(seed.wrapping_add(k))?;
        let mut ret = 0.0;
        loop {
            policy(&obs, &mut action);
            let step = env.step(&action)?;
            ret += step.reward;
            if step.terminated || step.truncated {
                break;
            }
            obs = step.obs;
        }
        returns.push(ret);
    }
    Ok(returns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episode_seeds_are_pinned() {
        // The stream resumed runs rely on: changing it changes every run.
        assert_eq!(episode_seed(0, 0), 0);
        let got = [episode_seed(1, 0), episode_seed(1, 1), episode_seed(7, 200)];
        assert_eq!(
            got,
            [
                0x5692_161d_100b_05e5,
                0xe4d9_7177_1b65_2c20,
                0x9620_fdc5_2938_a82a
            ],
            "{got:x?}"
        );
    }
}
