//! [`VecEnv`]: several environments stepped in parallel, one thread each (rayon).
//!
//! Embedded simulators scale with the cores; UDP environments (one server per port,
//! 3001, 3002, …) overlap their network waits.

use rayon::prelude::*;

use crate::EnvError;
use crate::action::ACTION_SIZE;
use crate::env::{EnvConfig, RacingEnv, Step};
use crate::link::Link;
use crate::udp::{UdpConfig, UdpLink};

/// A vector of environments with the same observation and action spaces.
///
/// Unlike Gymnasium's vector environments there is no automatic reset: a finished
/// environment answers `step` with [`EnvError::EpisodeOver`] until
/// [`VecEnv::reset_one`] (or [`VecEnv::reset`]) starts it again, so a training loop
/// decides itself which seed each new episode gets.
#[derive(Debug)]
pub struct VecEnv<L> {
    envs: Vec<RacingEnv<L>>,
}

impl<L: Link + Send> VecEnv<L> {
    /// Wraps `envs`; fails when it is empty or their observation sizes differ.
    pub fn new(envs: Vec<RacingEnv<L>>) -> Result<Self, EnvError> {
        let Some(first) = envs.first() else {
            return Err(EnvError::Config {
                key: "vector.envs",
                value: "0".into(),
                why: "a vector environment needs at least one environment",
            });
        };
        let size = first.observation_size();
        if let Some(odd) = envs.iter().find(|e| e.observation_size() != size) {
            return Err(EnvError::Config {
                key: "vector.envs",
                value: format!("observation sizes {size} and {}", odd.observation_size()),
                why: "all environments must share one observation size",
            });
        }
        Ok(Self { envs })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Always false ([`VecEnv::new`] refuses an empty vector).
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Resets every environment, `envs[i]` with `seeds[i]`, in parallel.
    pub fn reset(&mut self, seeds: &[u64]) -> Result<Vec<Vec<f32>>, EnvError> {
        self.check_len("seeds", seeds.len())?;
        self.envs
            .par_iter_mut()
            .zip(seeds.par_iter())
            .map(|(env, &seed)| env.reset(seed))
            .collect()
    }

    /// Resets environment `index` alone.
    pub fn reset_one(&mut self, index: usize, seed: u64) -> Result<Vec<f32>, EnvError> {
        let len = self.envs.len();
        let env = self.envs.get_mut(index).ok_or(EnvError::Config {
            key: "vector.index",
            value: format!("{index} of {len}"),
            why: "no environment with this index",
        })?;
        env.reset(seed)
    }

    /// Steps every environment, `envs[i]` with `actions[i]`, in parallel. Each result
    /// stands alone: one environment's error does not stop the others.
    pub fn step(
        &mut self,
        actions: &[[f32; ACTION_SIZE]],
    ) -> Result<Vec<Result<Step, EnvError>>, EnvError> {
        self.check_len("actions", actions.len())?;
        Ok(self
            .envs
            .par_iter_mut()
            .zip(actions.par_iter())
            .map(|(env, &action)| env.step(action))
            .collect())
    }

    /// The environments.
    pub fn envs(&self) -> &[RacingEnv<L>] {
        &self.envs
    }

    /// The environments, mutably.
    pub fn envs_mut(&mut self) -> &mut [RacingEnv<L>] {
        &mut self.envs
    }

    fn check_len(&self, what: &'static str, len: usize) -> Result<(), EnvError> {
        if len == self.envs.len() {
            Ok(())
        } else {
            Err(EnvError::Config {
                key: what,
                value: format!("{len} for {} environments", self.envs.len()),
                why: "one per environment",
            })
        }
    }
}

impl VecEnv<UdpLink> {
    /// `count` UDP environments on `base.server`'s port, port + 1, …
    /// (TORCS numbers its SCR cars' ports 3001, 3002, …); ports past 65535 are an error.
    pub fn udp(base: &UdpConfig, count: u16, config: &EnvConfig) -> Result<Self, EnvError> {
        let first = base.server.port();
        if count > 0 && first.checked_add(count - 1).is_none() {
            return Err(EnvError::Config {
                key: "vector.count",
                value: format!("{count} servers from port {first}"),
                why: "the consecutive ports run past 65535",
            });
        }
        let envs = (0..count)
            .map(|i| {
                let mut udp = base.clone();
                udp.server.set_port(first + i);
                RacingEnv::new(UdpLink::connect(udp)?, config.clone())
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(envs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn udp_ports_past_65535_are_an_error_not_a_wrap() {
        let base = UdpConfig::localhost(65535);
        let err = VecEnv::udp(&base, 3, &EnvConfig::thesis()).unwrap_err();
        assert!(
            err.to_string().contains("3 servers from port 65535"),
            "{err}"
        );
        // The last port itself is fine (nothing is sent before a reset).
        assert_eq!(
            VecEnv::udp(&base, 1, &EnvConfig::thesis()).unwrap().len(),
            1
        );
    }
}
