//! Phenotypes: networks built from genomes.

pub mod feed_forward;

pub use feed_forward::{FeedForwardNetwork, NetworkError};
