//! The racing environment seen through the learners' small environment trait
//! ([`ddpg_burn::ContinuousEnv`]), so DDPG and the ERL schedules train on it unchanged.

use ddpg_burn::{ContinuousEnv, Step};
use scr_env::{EnvError, EpisodeStats, Link, RacingEnv};

/// A [`RacingEnv`] as a [`ContinuousEnv`]; keeps the statistics of the last finished episode.
#[derive(Debug)]
pub struct RacingTask<L> {
    env: RacingEnv<L>,
    last_episode: Option<EpisodeStats>,
}

impl<L: Link> RacingTask<L> {
    /// Wraps `env`.
    pub fn new(env: RacingEnv<L>) -> Self {
        Self {
            env,
            last_episode: None,
        }
    }

    /// The statistics of the last finished episode, taken (each episode is reported once).
    pub fn take_episode(&mut self) -> Option<EpisodeStats> {
        self.last_episode.take()
    }

    /// The wrapped environment.
    pub fn env(&self) -> &RacingEnv<L> {
        &self.env
    }
}

impl<L: Link> ContinuousEnv for RacingTask<L> {
    type Error = EnvError;

    fn obs_dim(&self) -> usize {
        self.env.observation_size()
    }

    fn act_dim(&self) -> usize {
        self.env.action_size()
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f32>, EnvError> {
        self.env.reset(seed)
    }

    fn step(&mut self, action: &[f32]) -> Result<Step, EnvError> {
        let action = [
            action.first().copied().unwrap_or(0.0),
            action.get(1).copied().unwrap_or(0.0),
        ];
        let step = self.env.step(action)?;
        if let Some(stats) = step.info.episode {
            self.last_episode = Some(stats);
        }
        Ok(Step {
            obs: step.observation,
            reward: step.reward as f32,
            terminated: step.terminated,
            truncated: step.truncated,
        })
    }
}
