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

mod actor;
mod agent;
mod backend;
mod checkpoint;
mod config;
mod critic;
mod env;
mod error;
mod finite;
mod frozen;
mod fused_adam;
mod host;
mod layer;
mod noise;
pub mod pendulum;
mod replay;
mod rng;
mod soft_update;
mod train;

pub use actor::{Actor, MlpActor};
pub use agent::{Ddpg, Losses};
pub use backend::Backend;
pub use config::{CriticAction, DdpgConfig, OutputInit, THESIS_TEXT_BATCH_SIZE};
pub use critic::Critic;
pub use env::{ContinuousEnv, Step};
pub use error::{DdpgError, Divergence};
pub use finite::first_non_finite;
pub use frozen::{Activation, FrozenActor, FrozenError, FrozenMlp};
pub use fused_adam::FusedAdam;
pub use layer::seeded_linear;
pub use noise::{OuNoise, OuNoiseState};
pub use pendulum::Pendulum;
pub use replay::{Batch, ReplayBuffer, Transition};
pub use rng::{RngState, seeded};
pub use soft_update::soft_update;
pub use train::{Episode, TrainError, TrainLog, episode_seed, evaluate, train};
