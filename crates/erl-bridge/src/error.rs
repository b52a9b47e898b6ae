//! What can go wrong converting between genomes and actors, and running a schedule.

use neat_core::{Aggregation, ConnectionKey, NodeKey};
use thiserror::Error;

/// A genome could not be converted to a [`crate::GenomeActor`], or an actor back.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConvertError {
    /// An enabled connection names a node that is neither an input pin nor a node gene.
    #[error("connection {key:?} references node {node}, which is neither an input nor a node gene")]
    UnknownNode {
        /// The connection.
        key: ConnectionKey,
        /// The missing node.
        node: NodeKey,
    },
    /// An output node has no gene.
    #[error("output node {node} has no node gene")]
    MissingOutput {
        /// The output key.
        node: NodeKey,
    },
    /// The config asks for neat-python 0.92's orphan-node rule, which no layered network
    /// with trainable weights reproduces (an output left out must stay exactly 0.0).
    #[error("orphan_nodes = skip (neat-python 0.92) cannot be converted; use orphan_nodes = bias")]
    OrphanNodesSkip,
    /// A node needed by an output sits on a cycle, so the genome is not feed-forward.
    #[error(
        "node {node} is needed by an output but lies on a cycle: the genome is not feed-forward"
    )]
    Cycle {
        /// A node that could not be placed in any layer.
        node: NodeKey,
    },
    /// A node aggregates with something other than `sum`, which a dense layer cannot compute.
    #[error("node {node} aggregates with `{aggregation}`; only `sum` maps to a dense layer")]
    Aggregation {
        /// The node.
        node: NodeKey,
        /// Its aggregation.
        aggregation: Aggregation,
    },
    /// A genome parameter is not finite.
    #[error("{what} is {value}, not a finite number")]
    NonFinite {
        /// Which parameter (e.g. "node 3 bias").
        what: String,
        /// The value.
        value: f64,
    },
    /// The actor's tensors do not have the shapes its recorded structure says.
    #[error("layer {layer}: {what} has {got} values, expected {expected}")]
    Shape {
        /// Dense layer index (0 = first after the inputs).
        layer: usize,
        /// "weight" or "bias".
        what: &'static str,
        /// Values found.
        got: usize,
        /// Values expected.
        expected: usize,
    },
    /// The actor has no genome inputs or outputs (a config with zero inputs or outputs).
    #[error("the config has {inputs} inputs and {outputs} outputs; both must be at least 1")]
    Empty {
        /// `num_inputs`.
        inputs: usize,
        /// `num_outputs`.
        outputs: usize,
    },
    /// An observation has the wrong number of values.
    #[error("the observation has {got} values, the genome {expected} inputs")]
    ObservationWidth {
        /// Values given.
        got: usize,
        /// `num_inputs`.
        expected: usize,
    },
    /// Back-conversion would add a trained absent connection that closes a cycle
    /// through the genome's other (e.g. disabled) connections.
    #[error("trained absent connection {key:?} would close a cycle in the genome")]
    WouldCycle {
        /// The connection.
        key: ConnectionKey,
    },
    /// A widening ([`crate::widen`]) cannot be made as asked.
    #[error("cannot widen the genome: {0}")]
    Widen(String),
}
