//! [`BurnEnv`]: a [`RacingEnv`] as burn's own RL environment (`burn::rl::Environment`,
//! feature `burn-rl`).
//!
//! burn's trait has no seed, no error channel and a compile-time step limit, so the
//! adapter makes three choices: episodes are seeded `seed, seed + 1, …`; a link error
//! ends the episode (`done` and `truncated`) and is kept for [`BurnEnv::take_error`];
//! `MAX_STEPS` is the thesis's 1000 while the environment's own [`Termination`]
//! (crate::Termination) still decides when an episode ends.

use burn::rl::{Environment, StepResult};

use crate::EnvError;
use crate::action::ACTION_SIZE;
use crate::env::RacingEnv;
use crate::link::Link;

/// A [`RacingEnv`] behind `burn::rl::Environment`.
#[derive(Debug)]
pub struct BurnEnv<L> {
    env: RacingEnv<L>,
    state: Vec<f32>,
    next_seed: u64,
    error: Option<EnvError>,
}

impl<L: Link> BurnEnv<L> {
    /// Wraps `env`; the first `reset` uses `seed`, each later one the next integer.
    pub fn new(env: RacingEnv<L>, seed: u64) -> Self {
        let state = vec![0.0; env.observation_size()];
        Self {
            env,
            state,
            next_seed: seed,
            error: None,
        }
    }

    /// The error that ended the last episode early, if any (taken, so asked once).
    pub fn take_error(&mut self) -> Option<EnvError> {
        self.error.take()
    }

    /// The wrapped environment (statistics, frame, link).
    pub fn inner(&self) -> &RacingEnv<L> {
        &self.env
    }

    /// The wrapped environment, mutably.
    pub fn inner_mut(&mut self) -> &mut RacingEnv<L> {
        &mut self.env
    }

    fn failed(&mut self, error: EnvError) -> StepResult<Vec<f32>> {
        self.error = Some(error);
        StepResult {
            next_state: self.state.clone(),
            reward: 0.0,
            done: true,
            truncated: true,
        }
    }
}

impl<L: Link> Environment for BurnEnv<L> {
    type State = Vec<f32>;
    type Action = [f32; ACTION_SIZE];

    const MAX_STEPS: usize = 1000;

    fn state(&self) -> Vec<f32> {
        self.state.clone()
    }

    fn step(&mut self, action: [f32; ACTION_SIZE]) -> StepResult<Vec<f32>> {
        match self.env.step(action) {
            Ok(step) => {
                self.state.clone_from(&step.observation);
                StepResult {
                    next_state: step.observation,
                    reward: step.reward,
                    done: step.terminated,
                    truncated: step.truncated,
                }
            }
            Err(e) => self.failed(e),
        }
    }

    fn reset(&mut self) {
        let seed = self.next_seed;
        self.next_seed = self.next_seed.wrapping_add(1);
        match self.env.reset(seed) {
            Ok(obs) => {
                self.state = obs;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }
}

#[cfg(all(test, feature = "embedded"))]
mod tests {
    use super::*;
    use crate::{EnvConfig, SimLink};

    #[test]
    fn steps_and_resets_through_burns_trait() {
        let Ok(link) = SimLink::builtin("e-track-5") else {
            eprintln!("skipped: scr-sim has no built-in e-track-5 yet");
            return;
        };
        let env = RacingEnv::new(link, EnvConfig::thesis()).unwrap();
        let mut burn_env = BurnEnv::new(env, 5);
        burn_env.reset();
        assert!(burn_env.take_error().is_none());
        let first = burn_env.state();
        assert_eq!(first.len(), 12);
        let mut steps = 0;
        loop {
            let result = burn_env.step([0.0, 0.0]);
            steps += 1;
            if result.done || result.truncated {
                break;
            }
        }
        // Standing still: the speed rule ends the episode right after the grace period.
        assert_eq!(steps, 101);
        assert!(burn_env.take_error().is_none());
        // The episode is over: stepping again is an error, reported through take_error.
        let after = burn_env.step([0.0, 0.0]);
        assert!(after.done);
        assert!(matches!(
            burn_env.take_error(),
            Some(EnvError::EpisodeOver(_))
        ));
        // The next reset uses the next seed: another random start.
        burn_env.reset();
        assert_ne!(burn_env.state(), first);
    }
}
