//! Rollback to the last good state, and saving/loading the whole agent to one file.
//!
//! A file holds the config, counters, noise state, RNG positions, the four networks
//! (burn `ModuleRecord`s, which keep parameter ids) and both Adam states (burn
//! `OptimizerRecord`s, keyed by those ids), and optionally the replay buffer. It is
//! written to `<path>.tmp` and renamed into place, so a crash never leaves half a file.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;
use serde::{Deserialize, Serialize};

use crate::actor::Actor;
use crate::agent::{Ddpg, OptimizerSlot, adam};
use crate::config::DdpgConfig;
use crate::critic::Critic;
use crate::error::DdpgError;
use crate::noise::OuNoiseState;
use crate::replay::ReplayBuffer;
use crate::rng::RngState;

/// Format version written at the start of every checkpoint.
/// Version 2 added `DdpgConfig::{critic_action, output_init}`.
const VERSION: u32 = 2;

/// An in-memory copy of everything an update changes (burn tensors are immutable
/// values, so cloning the modules and optimizers is a snapshot).
#[derive(Debug, Clone)]
pub(crate) struct Snapshot<A: Actor> {
    actor: A,
    critic: Critic,
    target_actor: A,
    target_critic: Critic,
    actor_optim: OptimizerSlot,
    critic_optim: OptimizerSlot,
    updates: u64,
}

impl<A: Actor> Snapshot<A> {
    /// Swap in a new actor, its target and a fresh actor optimizer (see
    /// [`Ddpg::replace_actor`]); the critic side stays as it was.
    pub(crate) fn set_actor(&mut self, actor: A, target_actor: A, actor_optim: OptimizerSlot) {
        self.actor = actor;
        self.target_actor = target_actor;
        self.actor_optim = actor_optim;
    }
}

/// What a checkpoint file holds.
#[derive(Serialize, Deserialize)]
struct AgentFile {
    version: u32,
    config: DdpgConfig,
    obs_dim: usize,
    act_dim: usize,
    env_steps: u64,
    updates: u64,
    noise: OuNoiseState,
    sampling: RngState,
    actor: Vec<u8>,
    critic: Vec<u8>,
    target_actor: Vec<u8>,
    target_critic: Vec<u8>,
    actor_optim: Vec<u8>,
    critic_optim: Vec<u8>,
    buffer: Option<ReplayBuffer>,
}

impl<A: Actor> Ddpg<A> {
    /// Remember the current networks and optimizers as the last good state, if all
    /// parameters are finite.
    pub fn checkpoint_if_finite(&mut self) -> Result<(), DdpgError> {
        self.check_parameters()?;
        self.last_good = Some(Snapshot {
            actor: self.actor.clone(),
            critic: self.critic.clone(),
            target_actor: self.target_actor.clone(),
            target_critic: self.target_critic.clone(),
            actor_optim: self.actor_optim.clone(),
            critic_optim: self.critic_optim.clone(),
            updates: self.updates,
        });
        Ok(())
    }

    /// Restore the last good networks and optimizer states; returns the update count
    /// they were taken at. The replay buffer, noise and minibatch RNG carry on, so the
    /// retried updates see different minibatches.
    pub fn rollback(&mut self) -> Result<u64, DdpgError> {
        let snap = self.last_good.clone().ok_or(DdpgError::NoCheckpoint {
            checkpoint_every: self.config.checkpoint_every,
        })?;
        self.actor = snap.actor;
        self.critic = snap.critic;
        self.target_actor = snap.target_actor;
        self.target_critic = snap.target_critic;
        self.actor_optim = snap.actor_optim;
        self.critic_optim = snap.critic_optim;
        self.updates = snap.updates;
        Ok(snap.updates)
    }

    /// Write the whole agent to `path` atomically; the replay buffer only if `with_buffer`.
    pub fn save(&self, path: impl AsRef<Path>, with_buffer: bool) -> Result<(), DdpgError> {
        let path = path.as_ref();
        let format = |what: &str, e: burn::store::RecordError| DdpgError::Format {
            path: path.to_path_buf(),
            detail: format!("encoding {what}: {e}"),
        };
        let module = |m: ModuleRecord, what: &str| -> Result<Vec<u8>, DdpgError> {
            Ok(m.into_bytes().map_err(|e| format(what, e))?.to_vec())
        };
        let optim = |o: &ModuleOptimizer, what: &str| -> Result<Vec<u8>, DdpgError> {
            Ok(o.into_bytes().map_err(|e| format(what, e))?.to_vec())
        };
        let file = AgentFile {
            version: VERSION,
            config: self.config.clone(),
            obs_dim: self.actor.obs_dim(),
            act_dim: self.actor.act_dim(),
            env_steps: self.env_steps,
            updates: self.updates,
            noise: self.noise.state(),
            sampling: RngState::of(&self.sampling),
            actor: module(self.actor.clone().into_record(), "actor")?,
            critic: module(self.critic.clone().into_record(), "critic")?,
            target_actor: module(self.target_actor.clone().into_record(), "target actor")?,
            target_critic: module(self.target_critic.clone().into_record(), "target critic")?,
            actor_optim: optim(&self.actor_optim.0, "actor optimizer")?,
            critic_optim: optim(&self.critic_optim.0, "critic optimizer")?,
            buffer: with_buffer.then(|| self.buffer.clone()),
        };
        let bytes = postcard::to_stdvec(&file).map_err(|e| DdpgError::Format {
            path: path.to_path_buf(),
            detail: format!("encoding the agent: {e}"),
        })?;
        write_atomically(path, &bytes)
    }

    /// Replace this agent's state with the one saved at `path`.
    ///
    /// The agent must have been built with the same actor type and widths (as burn
    /// loads records into a module of the right shape). Without a saved buffer, the
    /// current buffer is kept.
    pub fn load(&mut self, path: impl AsRef<Path>) -> Result<(), DdpgError> {
        let path = path.as_ref();
        let bytes = fs::read(path).map_err(|source| DdpgError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let bad = |detail: String| DdpgError::Format {
            path: path.to_path_buf(),
            detail,
        };
        let file: AgentFile =
            postcard::from_bytes(&bytes).map_err(|e| bad(format!("decoding the agent: {e}")))?;
        if file.version != VERSION {
            return Err(bad(format!(
                "version {} (this build reads {VERSION})",
                file.version
            )));
        }
        let (obs, act) = (self.actor.obs_dim(), self.actor.act_dim());
        if (file.obs_dim, file.act_dim) != (obs, act) {
            return Err(DdpgError::Shape {
                path: path.to_path_buf(),
                file_obs: file.obs_dim,
                file_act: file.act_dim,
                obs,
                act,
            });
        }
        fn load_module<M: Module>(m: M, bytes: Vec<u8>, what: &str) -> Result<M, String> {
            let record = ModuleRecord::from_bytes(Bytes::from_bytes_vec(bytes))
                .map_err(|e| format!("decoding {what}: {e}"))?;
            m.try_load_record(record)
                .map_err(|e| format!("loading {what}: {e}"))
        }
        let load_optim = |bytes: Vec<u8>, what: &str| -> Result<OptimizerSlot, DdpgError> {
            adam()
                .from_bytes(Bytes::from_bytes_vec(bytes))
                .map(OptimizerSlot)
                .map_err(|e| bad(format!("loading {what}: {e}")))
        };
        let actor = load_module(self.actor.clone(), file.actor, "actor").map_err(bad)?;
        let critic = load_module(self.critic.clone(), file.critic, "critic").map_err(bad)?;
        let target_actor =
            load_module(self.target_actor.clone(), file.target_actor, "target actor")
                .map_err(bad)?;
        let target_critic = load_module(
            self.target_critic.clone(),
            file.target_critic,
            "target critic",
        )
        .map_err(bad)?;
        self.actor_optim = load_optim(file.actor_optim, "actor optimizer")?;
        self.critic_optim = load_optim(file.critic_optim, "critic optimizer")?;
        self.actor = actor;
        self.critic = critic;
        self.target_actor = target_actor;
        self.target_critic = target_critic;
        self.noise.set_state(&file.noise);
        self.sampling = file.sampling.restore();
        self.env_steps = file.env_steps;
        self.updates = file.updates;
        if let Some(buffer) = file.buffer {
            self.buffer = buffer;
        }
        self.config = file.config;
        self.last_good = None;
        Ok(())
    }
}

/// Write `bytes` to `<path>.tmp`, flush it to disk, then rename it over `path`.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), DdpgError> {
    let mut tmp = PathBuf::from(path);
    tmp.as_mut_os_string().push(".tmp");
    let io = |source| DdpgError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut f = fs::File::create(&tmp).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)?;
    drop(f);
    fs::rename(&tmp, path).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::Transition;
    use burn::module::{ModuleMapper, Param};
    use burn::tensor::{Device, Tensor};

    struct Poison;
    impl ModuleMapper for Poison {
        fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
            p.map(|t| t.mul_scalar(f32::NAN))
        }
    }

    fn filled_agent() -> Ddpg<crate::MlpActor> {
        let config = DdpgConfig {
            hidden: [8, 8],
            batch_size: 4,
            learning_starts: 4,
            ..DdpgConfig::thesis()
        };
        let mut agent = Ddpg::mlp(2, 1, config, &Device::flex());
        for k in 0..8 {
            let x = k as f32 / 8.0;
            agent
                .observe(&Transition {
                    obs: &[x, -x],
                    action: &[x],
                    reward: x,
                    next_obs: &[-x, x],
                    terminated: false,
                })
                .unwrap();
        }
        agent
    }

    #[test]
    fn non_finite_critic_is_reported_and_rolled_back() {
        let mut agent = filled_agent();
        assert!(agent.update().unwrap().is_some());
        agent.checkpoint_if_finite().unwrap();
        let good = agent.updates();

        agent.critic = agent.critic.clone().map(&mut Poison);
        assert!(agent.check_parameters().is_err());
        match agent.update() {
            Err(DdpgError::Diverged(d)) => {
                assert_eq!(d.what, "critic loss");
                assert!(d.value.is_nan());
            }
            other => panic!("expected a divergence, got {other:?}"),
        }
        assert_eq!(agent.rollback().unwrap(), good);
        agent.check_parameters().unwrap();
        assert!(
            agent.update().unwrap().is_some(),
            "training goes on after rollback"
        );
    }

    #[test]
    fn rollback_without_checkpoint_is_an_error() {
        let mut agent = filled_agent();
        assert!(matches!(
            agent.rollback(),
            Err(DdpgError::NoCheckpoint { .. })
        ));
    }

    #[test]
    fn observe_rejects_non_finite_and_misshapen_input() {
        let mut agent = filled_agent();
        let t = Transition {
            obs: &[0.0, f32::NAN],
            action: &[0.0],
            reward: 0.0,
            next_obs: &[0.0, 0.0],
            terminated: false,
        };
        let err = agent.observe(&t).unwrap_err().to_string();
        assert!(
            err.contains("observation") && err.contains("component 1"),
            "{err}"
        );
        let t = Transition {
            action: &[0.0, 1.0],
            obs: &[0.0, 0.0],
            ..t
        };
        let err = agent.observe(&t).unwrap_err().to_string();
        assert!(
            err.contains("action") && err.contains("expected 1"),
            "{err}"
        );
    }
}
