//! # erl-bridge
//!
//! ERL (thesis §2.2.4, §3.5): a NEAT genome becomes a DDPG actor and back.
//!
//! * [`Layering`] places the nodes that feed an output in dense layers and adds the
//!   fewest proxies that carry skip connections through (pure graph code).
//! * [`GenomeActor`] is the converted genome as a burn module: masked dense layers with
//!   each node's bias, response and activation; it implements [`ddpg_burn::Actor`].
//!   [`GenomeActor::from_genome`] builds it from a genome and [`GenomeActor::to_genome`]
//!   writes a trained one back.
//! * [`f32_error_bound`] bounds how far the f32 actor can be from neat-core's f64 network.
//! * [`widen`] adds hidden layers of new nodes to a genome without changing its outputs,
//!   so that DDPG can train an evolved policy with an actor of its own size.
//! * [`describe`] and [`to_dot`] give the converted structure in words and as Graphviz DOT.
//! * [`schedule`] runs sequential ERL (the thesis) and iterative ERL over any
//!   [`ddpg_burn::ContinuousEnv`].
//!
//! ```
//! use burn::tensor::{Device, Tensor, TensorData};
//! use ddpg_burn::Actor;
//! use erl_bridge::{ConvertOptions, GenomeActor};
//! use neat_core::{Config, FeedForwardNetwork, Population};
//!
//! let config = Config::thesis_erl();
//! let pop = Population::new(config.clone(), 1);
//! let genome = &pop.genomes()[0].1;
//! let actor = GenomeActor::from_genome(genome, &config.genome, ConvertOptions::default(), &Device::flex()).unwrap();
//! let obs = vec![0.1f32; 12];
//! let ours = actor.forward(Tensor::from_data(TensorData::new(obs.clone(), [1, 12]), &Device::flex()));
//! let ours = ours.into_data().try_to_vec::<f32>().unwrap();
//! let mut net = FeedForwardNetwork::create(genome, &config).unwrap();
//! let theirs = net.activate_to_vec(&obs.iter().map(|&x| f64::from(x)).collect::<Vec<_>>()).unwrap();
//! for (a, b) in ours.iter().zip(&theirs) {
//!     assert!((f64::from(*a) - b).abs() < 1e-5);
//! }
//! assert_eq!(actor.to_genome().unwrap().connections, genome.connections);
//! ```

/// neat-python's activations on burn tensors and on f32.
mod activation;
/// The burn module and its frozen twin.
mod actor;
/// Genome → actor → genome.
mod convert;
/// Words and Graphviz DOT for a converted structure.
mod dot;
/// Errors.
mod error;
/// Layers and proxies (no burn).
mod layering;
/// How far the f32 actor can be from neat-core's f64 network.
mod rounding;
/// The ERL schedules.
pub mod schedule;
/// New hidden layers beside a genome's own, its outputs unchanged.
mod widen;

pub use actor::{AbsentConnections, FrozenGenomeActor, GenomeActor, Structure};
pub use convert::{ConvertOptions, clamp_to_config};
pub use dot::{describe, to_dot};
pub use error::ConvertError;
pub use layering::{Layering, ParameterCount, Unit};
pub use rounding::{Bounded, f32_error_bound};
pub use widen::widen;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
