//! The racing environment seen through the learners' small environment trait
//! ([`ddpg_burn::ContinuousEnv`]), so DDPG and the ERL schedules train on it unchanged.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use ddpg_burn::{ContinuousEnv, Step};
use scr_env::{EnvError, EpisodeStats, Link, RacingEnv};

/// A [`RacingEnv`] as a [`ContinuousEnv`]; keeps the statistics of finished episodes.
#[derive(Debug)]
pub struct RacingTask<L> {
    env: RacingEnv<L>,
    finished: FinishedEpisodes,
    reward_scale: f32,
}

/// The statistics of the episodes a [`RacingTask`] finished, in order, readable while a
/// schedule holds the task (from its per-episode callback).
#[derive(Debug, Clone, Default)]
pub struct FinishedEpisodes(Rc<RefCell<VecDeque<EpisodeStats>>>);

impl FinishedEpisodes {
    /// The oldest finished episode not taken yet (each episode is reported once).
    pub fn take(&self) -> Option<EpisodeStats> {
        self.0.borrow_mut().pop_front()
    }
}

impl<L: Link> RacingTask<L> {
    /// Wraps `env`.
    pub fn new(env: RacingEnv<L>) -> Self {
        Self {
            env,
            finished: FinishedEpisodes::default(),
            reward_scale: 1.0,
        }
    }

    /// Multiplies the rewards the learner sees by `scale` (the episode statistics keep
    /// the environment's own reward).
    pub fn with_reward_scale(mut self, scale: f32) -> Self {
        self.reward_scale = scale;
        self
    }

    /// The statistics of the oldest finished episode not taken yet.
    pub fn take_episode(&mut self) -> Option<EpisodeStats> {
        self.finished.take()
    }

    /// A handle on the finished episodes that outlives borrows of the task.
    pub fn finished_episodes(&self) -> FinishedEpisodes {
        self.finished.clone()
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
            self.finished.0.borrow_mut().push_back(stats);
        }
        Ok(Step {
            obs: step.observation,
            reward: step.reward as f32 * self.reward_scale,
            terminated: step.terminated,
            truncated: step.truncated,
        })
    }
}
