//! Saving and loading the whole agent to one file.
//!
//! A file holds the config, counters, noise state, RNG positions, the four networks
//! (burn `ModuleRecord`s, which keep parameter ids) and both Adam states (burn
//! `OptimizerRecord`s, keyed by those ids), optionally the replay buffer, and TD3's second
//! critic, its target and Adam state when the agent has them, encoded with
//! postcard. In front of it a 24-byte header: the magic `DDPGCKPT`, the format version
//! (`u32`), the payload's length (`u64`) and its CRC-32 (`u32`), all little-endian. A file
//! of another kind, another version, cut short or with a flipped bit is refused with an
//! error that names it and says which. Files are written to a temporary file in the same
//! directory, flushed, renamed into place and the directory flushed, so a crash leaves
//! either the old file or the new one, and an error leaves no temporary file behind.

use std::fs;
use std::io::Write;
use std::path::Path;

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;
use serde::{Deserialize, Serialize};

use crate::config::DdpgConfig;
use crate::ddpg::Ddpg;
use crate::error::DdpgError;
use crate::fused_adam::{OptimizerSlot, adam};
use crate::networks::Actor;
use crate::noise::OuNoiseState;
use crate::replay::ReplayBuffer;
use crate::rng::RngState;
use crate::td3::TwinCritic;

/// The first bytes of every checkpoint.
const MAGIC: &[u8; 8] = b"DDPGCKPT";

/// Format version written in the header. Version 2 added
/// `DdpgConfig::{critic_action, output_init}`; version 3 added the header's length and
/// checksum (earlier files have no header and are refused as "not a checkpoint"); version
/// 4 added `DdpgConfig::action_gradient`, version 5 `DdpgConfig::updates_per_step`,
/// version 6 `DdpgConfig::critic_warmup_updates`, version 7 `DdpgConfig::td3` and the
/// second critic. Version 3 to 6 files still load, with the thesis's values for what they
/// lack (`Plain`, one update per step, no warm-up, no TD3).
const VERSION: u32 = 7;

/// The oldest version [`unframe`] accepts.
const OLDEST_READABLE: u32 = 3;

/// Magic, version, payload length and payload CRC-32.
const HEADER_LEN: usize = 8 + 4 + 8 + 4;

/// What a checkpoint file holds; `C` is the config as its version lays it out, `T` the
/// second critic (version 7 on) or [`Absent`] (versions 3 to 6, which end before it).
#[derive(Serialize, Deserialize)]
struct AgentFile<C = DdpgConfig, T = Option<TwinFile>> {
    config: C,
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
    twin: T,
}

/// TD3's second critic as a file holds it.
#[derive(Serialize, Deserialize)]
struct TwinFile {
    critic: Vec<u8>,
    target_critic: Vec<u8>,
    critic_optim: Vec<u8>,
}

/// A field that files before version 7 do not have: postcard writes a unit struct as no
/// bytes at all, so an older payload decodes with it in the place of the second critic.
#[derive(Deserialize)]
struct Absent;

impl<A: Actor> Ddpg<A> {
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
            twin: match &self.twin {
                Some(twin) => Some(TwinFile {
                    critic: module(twin.critic.clone().into_record(), "second critic")?,
                    target_critic: module(
                        twin.target.clone().into_record(),
                        "second target critic",
                    )?,
                    critic_optim: optim(&twin.optim.0, "second critic optimizer")?,
                }),
                None => None,
            },
        };
        let payload = postcard::to_stdvec(&file).map_err(|e| DdpgError::Format {
            path: path.to_path_buf(),
            detail: format!("encoding the agent: {e}"),
        })?;
        write_atomically(path, &frame(&payload)).map_err(|source| DdpgError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Replace this agent's state with the one saved at `path`.
    ///
    /// The agent must have been built with the same actor type and widths (as burn
    /// loads records into a module of the right shape). Without a saved buffer, the
    /// current buffer is kept.
    pub fn load(&mut self, path: impl AsRef<Path>) -> Result<(), DdpgError> {
        let path = path.as_ref();
        let mut file = self.read_file(path)?;
        // An agent takes the file's config, so it gains or drops TD3's second critic with it.
        let twin = file.twin.is_some().then(|| {
            self.twin.clone().unwrap_or_else(|| {
                let plain = self.device.clone().inner();
                let (obs, act) = (self.actor.obs_dim(), self.actor.act_dim());
                TwinCritic::new(obs, act, &file.config, &plain)
            })
        });
        self.install_networks(path, &mut file, twin)?;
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

    /// Replace only the four networks and both Adam states with those saved at `path`,
    /// keeping everything else: the step and update counters, the replay buffer, the
    /// exploration noise (and so its decay) and the minibatch RNG. A learner that falls
    /// back to an earlier, better policy thus keeps counting the transitions it has
    /// observed and goes on exploring and sampling where it is, as
    /// [`rollback`](Self::rollback) does from memory. The rollback snapshot is dropped:
    /// it holds the networks given up.
    pub fn restore_networks(&mut self, path: impl AsRef<Path>) -> Result<(), DdpgError> {
        let path = path.as_ref();
        let mut file = self.read_file(path)?;
        if file.twin.is_some() != self.twin.is_some() {
            let has = |yes: bool| if yes { "has" } else { "has no" };
            return Err(DdpgError::Format {
                path: path.to_path_buf(),
                detail: format!(
                    "the file {} TD3's second critic and this agent {}; restore networks \
                     saved by an agent of the same algorithm",
                    has(file.twin.is_some()),
                    has(self.twin.is_some())
                ),
            });
        }
        let twin = self.twin.clone();
        self.install_networks(path, &mut file, twin)?;
        self.last_good = None;
        Ok(())
    }

    /// The checked contents of the file at `path`, of this agent's widths.
    fn read_file(&self, path: &Path) -> Result<AgentFile, DdpgError> {
        let bytes = fs::read(path).map_err(|source| DdpgError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let (version, payload) = unframe(path, &bytes)?;
        let decoding = |e: postcard::Error| DdpgError::Format {
            path: path.to_path_buf(),
            detail: format!("decoding the agent: {e}"),
        };
        let file: AgentFile = match version {
            3 => postcard::from_bytes::<AgentFile<ConfigV3, Absent>>(payload)
                .map_err(decoding)?
                .upgrade(),
            4 => postcard::from_bytes::<AgentFile<ConfigV4, Absent>>(payload)
                .map_err(decoding)?
                .upgrade(),
            5 => postcard::from_bytes::<AgentFile<ConfigV5, Absent>>(payload)
                .map_err(decoding)?
                .upgrade(),
            6 => postcard::from_bytes::<AgentFile<ConfigV6, Absent>>(payload)
                .map_err(decoding)?
                .upgrade(),
            _ => postcard::from_bytes(payload).map_err(decoding)?,
        };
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
        Ok(file)
    }

    /// Loads the networks and optimizer states of `file` (read from `path`), the second
    /// critic's into `twin` (a critic of its shape; `None` for a file without one); on an
    /// error the agent is unchanged.
    fn install_networks(
        &mut self,
        path: &Path,
        file: &mut AgentFile,
        twin: Option<TwinCritic>,
    ) -> Result<(), DdpgError> {
        let bad = |detail: String| DdpgError::Format {
            path: path.to_path_buf(),
            detail,
        };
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
        let take = std::mem::take;
        let actor = load_module(self.actor.clone(), take(&mut file.actor), "actor").map_err(bad)?;
        let critic =
            load_module(self.critic.clone(), take(&mut file.critic), "critic").map_err(bad)?;
        let target_actor = load_module(
            self.target_actor.clone(),
            take(&mut file.target_actor),
            "target actor",
        )
        .map_err(bad)?;
        let target_critic = load_module(
            self.target_critic.clone(),
            take(&mut file.target_critic),
            "target critic",
        )
        .map_err(bad)?;
        let actor_optim = load_optim(take(&mut file.actor_optim), "actor optimizer")?;
        let critic_optim = load_optim(take(&mut file.critic_optim), "critic optimizer")?;
        let twin = match (twin, file.twin.as_mut()) {
            (Some(twin), Some(saved)) => Some(TwinCritic {
                critic: load_module(
                    twin.critic.clone(),
                    take(&mut saved.critic),
                    "second critic",
                )
                .map_err(bad)?,
                target: load_module(
                    twin.target.clone(),
                    take(&mut saved.target_critic),
                    "second target critic",
                )
                .map_err(bad)?,
                optim: load_optim(take(&mut saved.critic_optim), "second critic optimizer")?,
            }),
            _ => None,
        };
        self.twin = twin;
        self.actor_optim = actor_optim;
        self.critic_optim = critic_optim;
        self.actor = actor;
        self.critic = critic;
        self.target_actor = target_actor;
        self.target_critic = target_critic;
        Ok(())
    }
}

/// [`DdpgConfig`] as version 3 laid it out, before `action_gradient`.
#[derive(Deserialize)]
struct ConfigV3 {
    hidden: [usize; 2],
    buffer_size: usize,
    batch_size: usize,
    gamma: f32,
    tau: f32,
    lr_actor: f64,
    lr_critic: f64,
    learning_starts: usize,
    ou_mu: f32,
    ou_theta: f32,
    ou_sigma: f32,
    ou_steps: u64,
    checkpoint_every: u64,
    seed: u64,
    critic_action: crate::networks::CriticAction,
    output_init: crate::networks::OutputInit,
}

/// [`DdpgConfig`] as version 4 laid it out, before `updates_per_step`: version 3's fields
/// and then the action gradient (postcard writes a nested struct's fields in line, so the
/// bytes are the same as one flat struct's).
#[derive(Deserialize)]
struct ConfigV4 {
    v3: ConfigV3,
    action_gradient: crate::config::ActionGradient,
}

/// [`DdpgConfig`] as version 5 laid it out, before `critic_warmup_updates`.
#[derive(Deserialize)]
struct ConfigV5 {
    v4: ConfigV4,
    updates_per_step: u32,
}

/// [`DdpgConfig`] as version 6 laid it out, before `td3`.
#[derive(Deserialize)]
struct ConfigV6 {
    v5: ConfigV5,
    critic_warmup_updates: u64,
}

impl From<ConfigV3> for DdpgConfig {
    fn from(c: ConfigV3) -> Self {
        ConfigV4 {
            v3: c,
            action_gradient: crate::config::ActionGradient::Plain,
        }
        .into()
    }
}

impl From<ConfigV4> for DdpgConfig {
    fn from(v4: ConfigV4) -> Self {
        ConfigV5 {
            v4,
            updates_per_step: 1,
        }
        .into()
    }
}

impl From<ConfigV5> for DdpgConfig {
    fn from(v5: ConfigV5) -> Self {
        ConfigV6 {
            v5,
            critic_warmup_updates: 0,
        }
        .into()
    }
}

impl From<ConfigV6> for DdpgConfig {
    fn from(
        ConfigV6 {
            v5:
                ConfigV5 {
                    v4:
                        ConfigV4 {
                            v3: c,
                            action_gradient,
                        },
                    updates_per_step,
                },
            critic_warmup_updates,
        }: ConfigV6,
    ) -> Self {
        DdpgConfig {
            hidden: c.hidden,
            buffer_size: c.buffer_size,
            batch_size: c.batch_size,
            gamma: c.gamma,
            tau: c.tau,
            lr_actor: c.lr_actor,
            lr_critic: c.lr_critic,
            learning_starts: c.learning_starts,
            ou_mu: c.ou_mu,
            ou_theta: c.ou_theta,
            ou_sigma: c.ou_sigma,
            ou_steps: c.ou_steps,
            checkpoint_every: c.checkpoint_every,
            seed: c.seed,
            critic_action: c.critic_action,
            output_init: c.output_init,
            action_gradient,
            updates_per_step,
            critic_warmup_updates,
            td3: None,
        }
    }
}

impl<C: Into<DdpgConfig>> AgentFile<C, Absent> {
    /// The file with its config brought to today's layout, without a second critic.
    fn upgrade(self) -> AgentFile {
        AgentFile {
            config: self.config.into(),
            obs_dim: self.obs_dim,
            act_dim: self.act_dim,
            env_steps: self.env_steps,
            updates: self.updates,
            noise: self.noise,
            sampling: self.sampling,
            actor: self.actor,
            critic: self.critic,
            target_actor: self.target_actor,
            target_critic: self.target_critic,
            actor_optim: self.actor_optim,
            critic_optim: self.critic_optim,
            buffer: self.buffer,
            twin: None,
        }
    }
}

/// The header followed by `payload`.
fn frame(payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// The version and payload of a file made by [`frame`], after checking magic, version,
/// length and checksum, in that order.
fn unframe<'a>(path: &Path, bytes: &'a [u8]) -> Result<(u32, &'a [u8]), DdpgError> {
    let path_buf = || path.to_path_buf();
    let magic_len = bytes.len().min(MAGIC.len());
    if bytes[..magic_len] != MAGIC[..magic_len] {
        return Err(DdpgError::NotACheckpoint { path: path_buf() });
    }
    if bytes.len() < HEADER_LEN {
        return Err(DdpgError::Truncated {
            path: path_buf(),
            expected: HEADER_LEN as u64,
            found: bytes.len() as u64,
        });
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let version = word(8);
    if !(OLDEST_READABLE..=VERSION).contains(&version) {
        return Err(DdpgError::Version {
            path: path_buf(),
            found: version,
            expected: VERSION,
        });
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != len {
        return Err(DdpgError::Truncated {
            path: path_buf(),
            expected: HEADER_LEN as u64 + len,
            found: bytes.len() as u64,
        });
    }
    let (stored, computed) = (word(20), crc32fast::hash(payload));
    if stored != computed {
        return Err(DdpgError::Checksum {
            path: path_buf(),
            stored,
            computed,
        });
    }
    Ok((version, payload))
}

/// Writes `bytes` to a fresh temporary file beside `path`, flushes it, renames it over
/// `path` and flushes the directory. On any error the temporary file is removed (tempfile
/// deletes it when dropped) and `path` is untouched.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".ddpg-checkpoint-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    // The rename is durable only once the directory entry is on disk.
    #[cfg(unix)]
    fs::File::open(dir)?.sync_all()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_unframes_to_its_payload() {
        let path = Path::new("agent.ddpg");
        let framed = frame(b"payload");
        assert_eq!(framed.len(), HEADER_LEN + 7);
        assert_eq!(unframe(path, &framed).unwrap(), (VERSION, &b"payload"[..]));
    }

    /// The file `saved` (an agent without TD3) writes, as version `version` laid it out:
    /// today's payload without the config's last fields, whose bytes must be `expected`,
    /// and without the absent second critic at its end (one byte, `None`).
    fn older_file(
        saved: &Ddpg<crate::networks::MlpActor>,
        dir: &Path,
        version: u32,
        expected: &[u8],
    ) -> std::path::PathBuf {
        let today = dir.join("today.ddpg");
        saved.save(&today, false).unwrap();
        let (_, payload) = unframe(&today, &std::fs::read(&today).unwrap())
            .map(|(v, p)| (v, p.to_vec()))
            .unwrap();
        let end = postcard::to_stdvec(saved.config()).unwrap().len();
        let cut = end - expected.len();
        assert_eq!(
            &payload[cut..end],
            expected,
            "the fields version {version} lacks"
        );
        let mut old = payload[..cut].to_vec();
        old.extend_from_slice(&payload[end..]);
        assert_eq!(old.pop(), Some(0), "no second critic");
        let mut framed = frame(&old);
        framed[8..12].copy_from_slice(&version.to_le_bytes());
        let path = dir.join(format!("v{version}.ddpg"));
        std::fs::write(&path, framed).unwrap();
        path
    }

    #[test]
    fn version_3_to_6_files_load_with_the_thesis_values_they_lack() {
        let device = burn::tensor::Device::flex();
        let dir = tempfile::tempdir().unwrap();
        let obs = [0.1, -0.2, 0.3];

        // Version 3 has neither the action gradient (variant 0, `Plain`), the updates
        // per step (varint 1), the critic's warm-up (varint 0) nor TD3 (`None`, 0).
        let config = DdpgConfig::thesis().with_seed(5);
        let mut saved = Ddpg::mlp(3, 1, config.clone(), &device);
        let v3 = older_file(&saved, dir.path(), 3, &[0, 1, 0, 0]);
        let mut loaded = Ddpg::mlp(3, 1, DdpgConfig::thesis().with_seed(9), &device);
        loaded.load(&v3).unwrap();
        assert_eq!(loaded.config(), &config);
        assert_eq!(loaded.act(&obs, false), saved.act(&obs, false));

        // Version 4 keeps its action gradient and gets one update per step.
        let config = DdpgConfig {
            action_gradient: crate::config::ActionGradient::Inverted,
            ..DdpgConfig::thesis().with_seed(6)
        };
        let mut saved = Ddpg::mlp(3, 1, config.clone(), &device);
        let v4 = older_file(&saved, dir.path(), 4, &[1, 0, 0]);
        let mut loaded = Ddpg::mlp(3, 1, DdpgConfig::thesis().with_seed(9), &device);
        loaded.load(&v4).unwrap();
        assert_eq!(loaded.config(), &config);
        assert_eq!(loaded.config().updates_per_step, 1);
        assert_eq!(loaded.act(&obs, false), saved.act(&obs, false));

        // Version 5 keeps its updates per step and gets no warm-up.
        let config = DdpgConfig {
            updates_per_step: 4,
            ..DdpgConfig::thesis().with_seed(7)
        };
        let mut saved = Ddpg::mlp(3, 1, config.clone(), &device);
        let v5 = older_file(&saved, dir.path(), 5, &[0, 0]);
        let mut loaded = Ddpg::mlp(3, 1, DdpgConfig::thesis().with_seed(9), &device);
        loaded.load(&v5).unwrap();
        assert_eq!(loaded.config(), &config);
        assert_eq!(loaded.config().critic_warmup_updates, 0);
        assert_eq!(loaded.act(&obs, false), saved.act(&obs, false));

        // Version 6 keeps its warm-up and gets no TD3, even into an agent that had it.
        let config = DdpgConfig {
            critic_warmup_updates: 300,
            ..DdpgConfig::thesis().with_seed(8)
        };
        let mut saved = Ddpg::mlp(3, 1, config.clone(), &device);
        let v6 = older_file(&saved, dir.path(), 6, &[0]);
        let td3 = DdpgConfig {
            td3: Some(crate::config::Td3::paper()),
            ..DdpgConfig::thesis().with_seed(9)
        };
        let mut loaded = Ddpg::mlp(3, 1, td3, &device);
        loaded.load(&v6).unwrap();
        assert_eq!(loaded.config(), &config);
        assert!(loaded.twin.is_none(), "a DDPG file makes a DDPG agent");
        assert_eq!(loaded.act(&obs, false), saved.act(&obs, false));
    }

    fn filled(config: DdpgConfig) -> Ddpg<crate::networks::MlpActor> {
        let device = burn::tensor::Device::flex();
        let mut agent = Ddpg::mlp(2, 1, config, &device);
        for k in 0..16 {
            let x = k as f32 / 16.0;
            agent
                .observe(&crate::replay::Transition {
                    obs: &[x, -x],
                    action: &[x - 0.5],
                    reward: x,
                    next_obs: &[-x, x],
                    terminated: k % 5 == 4,
                })
                .unwrap();
        }
        agent
    }

    #[test]
    fn a_td3_agent_resumes_bit_for_bit_with_its_second_critic() {
        let config = DdpgConfig {
            hidden: [8, 8],
            batch_size: 4,
            learning_starts: 4,
            td3: Some(crate::config::Td3::paper()),
            ..DdpgConfig::thesis().with_seed(3)
        };
        let mut agent = filled(config.clone());
        for _ in 0..5 {
            agent.update().unwrap();
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("td3.ddpg");
        agent.save(&path, true).unwrap();

        // Into an agent built without TD3: it becomes the saved TD3 agent.
        let mut resumed = filled(DdpgConfig {
            td3: None,
            ..config.clone()
        });
        resumed.load(&path).unwrap();
        assert_eq!(resumed.config(), &config);
        use crate::host::parameter_values as flat;
        let twin = |a: &Ddpg<crate::networks::MlpActor>| {
            let t = a.twin.as_ref().expect("a second critic");
            (flat(&t.critic), flat(&t.target))
        };
        assert_eq!(twin(&resumed), twin(&agent));
        for _ in 0..4 {
            let (a, b) = (agent.update().unwrap(), resumed.update().unwrap());
            assert_eq!(a, b, "the same losses after resuming");
        }
        assert_eq!(flat(resumed.actor()), flat(agent.actor()));
        assert_eq!(twin(&resumed), twin(&agent), "Adam's state came back too");

        // Networks of a TD3 file do not go into a DDPG agent, and the other way round.
        let mut plain = filled(DdpgConfig {
            td3: None,
            ..config
        });
        let err = plain.restore_networks(&path).unwrap_err().to_string();
        assert!(
            err.contains("second critic") && err.contains("td3.ddpg"),
            "{err}"
        );
    }
}
