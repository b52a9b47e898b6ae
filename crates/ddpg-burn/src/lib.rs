//! DDPG (Lillicrap et al. 2015) on burn 0.22, generic over the actor module.
//!
//! Configured as in the thesis (§3.4, Appendix B) by [`DdpgConfig::thesis`]. Any burn
//! module implementing [`Actor`] can be trained; the critic and the loop know nothing else
//! about it. [`FrozenMlp`] acts without burn for fast inference; [`Pendulum`] is a
//! ready-made test task.
//!
//! ```no_run
//! use burn::tensor::Device;
//! use ddpg_burn::{Ddpg, DdpgConfig, Pendulum, train};
//!
//! let mut agent = Ddpg::mlp(3, 1, DdpgConfig::thesis().with_seed(1), &Device::flex());
//! let log = train(&mut agent, &mut Pendulum::new(), 10_000, |_| {}).unwrap();
//! println!("{} episodes", log.episodes.len());
//! ```
#![warn(missing_docs)]

/// Which burn CPU backend to compute on.
mod backend;
/// Saving and loading an agent: the checksummed file format.
mod checkpoint;
/// Every hyperparameter, with the paper's and the thesis's names.
mod config;
/// The algorithm: acting, storing, one update top to bottom, the divergence guard.
mod ddpg;
/// Typed errors.
mod error;
/// The actor without burn, for fast inference.
mod frozen;
/// Adam fused into one pass per parameter.
mod fused_adam;
/// Host `f32` buffers of tensors.
mod host;
/// The actor (trait and standard MLP) and the critic, seeded.
mod networks;
/// Ornstein–Uhlenbeck exploration noise with a decaying scale.
mod noise;
/// Pendulum-v1, a ready-made test task.
mod pendulum;
/// The replay buffer.
mod replay;
/// Seeded generators and their exact positions.
mod rng;
/// The last good copy of the networks, for rollback.
mod rollback;
/// TD3's second critic and target policy smoothing.
mod td3;
/// The environment interface, the training loop and evaluation.
mod train;

pub use backend::Backend;
pub use config::{ActionGradient, DdpgConfig, THESIS_TEXT_BATCH_SIZE, Td3};
pub use ddpg::{Ddpg, Losses};
pub use error::{DdpgError, Divergence};
pub use frozen::{Activation, FrozenActor, FrozenError, FrozenMlp};
pub use fused_adam::FusedAdam;
pub use networks::{Actor, Critic, CriticAction, MlpActor, OutputInit};
pub use noise::{OuNoise, OuNoiseState};
pub use pendulum::Pendulum;
pub use replay::{Batch, ReplayBuffer, Transition, sample_union_into};
pub use rng::{RngState, seeded};
pub use train::{
    ContinuousEnv, Episode, Step, TrainError, TrainLog, episode_seed, evaluate, train,
};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
