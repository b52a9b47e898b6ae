//! # neat-core
//!
//! NEAT (NeuroEvolution of Augmenting Topologies) with the semantics of neat-python
//! 0.92 (the version the thesis used), reading neat-python's INI config files as they
//! are. Where neat-python 2.0 fixed a real bug, the fix is taken; every deliberate
//! difference is listed in `docs/neat.md`.
//!
//! ```no_run
//! use neat_core::{Config, FeedForwardNetwork, Population};
//!
//! let config = Config::from_file("xor.ini").unwrap();
//! let mut pop = Population::new(config, 3);
//! let winner = pop
//!     .run_per_genome(
//!         |genome, config| {
//!             let mut net = FeedForwardNetwork::create(genome, config).unwrap();
//!             let cases = [([0.0, 0.0], 0.0), ([0.0, 1.0], 1.0), ([1.0, 0.0], 1.0), ([1.0, 1.0], 0.0)];
//!             4.0 - cases
//!                 .iter()
//!                 .map(|(x, y)| (net.activate_to_vec(x).unwrap()[0] - y).powi(2))
//!                 .sum::<f64>()
//!         },
//!         300,
//!     )
//!     .unwrap();
//! println!("best fitness {:?}", winner.fitness);
//! ```
//!
//! Modules, as neat-python's:

/// Activation functions with neat-python's formulas.
pub mod activations;
/// Aggregation functions.
pub mod aggregations;
/// Gene attribute kinds and their init/mutation rules.
pub mod attributes;
/// Saving and restoring the whole population state.
pub mod checkpoint;
/// The configuration, read from neat-python INI files.
pub mod config;
/// The compatibility distance with pruning (speciation's inner loop).
pub mod distance;
/// Graphviz DOT export.
pub mod dot;
/// Key-sorted vector maps holding a genome's genes.
pub mod gene_map;
/// Node and connection genes.
pub mod genes;
/// Genomes: creation, crossover, mutation, distance.
pub mod genome;
/// Graph helpers: cycles, required nodes, feed-forward layers.
pub mod graphs;
/// The configparser-compatible INI reader.
pub mod ini;
/// Node and connection keys (re-exported by [`genes`]).
mod keys;
/// Networks built from genomes.
pub mod nn;
/// Serial and parallel evaluation of a generation.
pub mod parallel;
/// The population and its generational loop.
pub mod population;
/// Reporter hooks and the stdout reporter.
pub mod reporting;
/// Reproduction and spawn allocation.
pub mod reproduction;
/// The seeded random generator.
pub mod rng;
/// Species and speciation.
pub mod species;
/// Stagnation.
pub mod stagnation;
/// Per-generation statistics.
pub mod statistics;
/// `tanh` without a libm call (within 2 ulp of libm), for the `tanh` activation.
pub mod tanh;

pub use activations::Activation;
pub use aggregations::Aggregation;
pub use config::{Config, ConfigError, OrphanNodes};
pub use gene_map::GeneMap;
pub use genes::{ConnectionGene, ConnectionKey, NodeGene, NodeKey};
pub use genome::{Genome, GenomeKey};
pub use graphs::{creates_cycle, feed_forward_layers, required_for_output};
pub use nn::{FeedForwardNetwork, NetworkError};
pub use population::{Population, PopulationError};
pub use reporting::{Reporter, StdOutReporter};
pub use species::{SpeciesKey, SpeciesSet};
pub use statistics::StatisticsReporter;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
