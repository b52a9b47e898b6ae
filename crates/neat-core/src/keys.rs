//! The keys naming nodes and connections, below both the genes and the config (which
//! names the input and output pins by them).

/// A node key: input pins are `-1..=-num_inputs`, outputs `0..num_outputs`, hidden nodes
/// get fresh keys from a population-wide counter (as neat-python).
pub type NodeKey = i64;

/// A connection key `(source, target)`. As in neat-python 0.92 it is also the gene's
/// innovation identity: crossover and distance match connection genes by this key.
pub type ConnectionKey = (NodeKey, NodeKey);
