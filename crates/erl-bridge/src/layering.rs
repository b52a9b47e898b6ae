//! Dense layers for a feed-forward genome (thesis §3.5.2), as pure graph code.
//!
//! The nodes that feed an output are placed in neat-core's evaluation layers
//! ([`neat_core::feed_forward_layers`]); the input pins form layer 0. A dense layer
//! only reads the layer before it, so a value that must reach a later layer is
//! carried through each skipped layer by a *proxy*: a column that repeats its
//! origin's value unchanged. A node gets a proxy in layer `l` exactly when something
//! at or after `l + 1` reads it (or it is an output and `l` is at most the last
//! layer), which is the fewest proxies this layering allows. The last layer holds
//! the outputs in key order: an output placed earlier is carried there by proxies.

use std::collections::{BTreeMap, BTreeSet};

use neat_core::config::GenomeConfig;
use neat_core::{
    ConnectionKey, Genome, NodeKey, OrphanNodes, feed_forward_layers, required_for_output,
};
use serde::{Deserialize, Serialize};

use crate::error::ConvertError;

/// What one column of a layer carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Unit {
    /// A genome node (an input pin in layer 0), computed in this layer.
    Node(NodeKey),
    /// A proxy: the value of node `origin`, computed in an earlier layer, carried unchanged.
    Proxy(NodeKey),
}

impl Unit {
    /// The node whose value the column holds.
    pub fn origin(self) -> NodeKey {
        match self {
            Unit::Node(k) | Unit::Proxy(k) => k,
        }
    }

    /// Whether the column is a proxy.
    pub fn is_proxy(self) -> bool {
        matches!(self, Unit::Proxy(_))
    }
}

/// Parameter counts of the dense model built on a layering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParameterCount {
    /// Weights that are genome connections (trained by default).
    pub connection_weights: usize,
    /// Biases of genome nodes (trained).
    pub node_biases: usize,
    /// Every entry of every dense weight matrix and bias vector, masked ones included.
    pub dense: usize,
}

impl ParameterCount {
    /// Trainable parameters when absent connections stay absent.
    pub fn trainable(&self) -> usize {
        self.connection_weights + self.node_biases
    }
}

/// The columns of every layer and the connections they realise.
#[derive(Debug, Clone, PartialEq)]
pub struct Layering {
    /// `layers[0]` are the input pins `-1, -2, …`; the rest are dense layers, the last
    /// one the outputs `0, 1, …` in key order.
    layers: Vec<Vec<Unit>>,
    /// The layer each placed node (and input pin) is computed in.
    layer_of: BTreeMap<NodeKey, usize>,
    /// Enabled connections into placed nodes, in genome key order.
    edges: Vec<ConnectionKey>,
    /// Column of each unit, per layer.
    columns: Vec<BTreeMap<Unit, usize>>,
}

impl Layering {
    /// The layering of `genome`'s enabled connections under `config`.
    pub fn of_genome(genome: &Genome, config: &GenomeConfig) -> Result<Self, ConvertError> {
        if config.orphan_nodes == OrphanNodes::Skip {
            return Err(ConvertError::OrphanNodesSkip);
        }
        let enabled: Vec<ConnectionKey> = genome
            .connections
            .values()
            .filter(|c| c.enabled)
            .map(|c| c.key)
            .collect();
        for &(a, b) in &enabled {
            for n in [a, b] {
                if !config.is_input(n) && !genome.nodes.contains_key(&n) {
                    return Err(ConvertError::UnknownNode {
                        key: (a, b),
                        node: n,
                    });
                }
            }
        }
        for o in config.output_keys() {
            if !genome.nodes.contains_key(&o) {
                return Err(ConvertError::MissingOutput { node: o });
            }
        }
        Self::from_connections(&config.input_keys(), &config.output_keys(), &enabled)
    }

    /// The layering of a graph given by its input pins, outputs and enabled connections.
    pub fn from_connections(
        inputs: &[NodeKey],
        outputs: &[NodeKey],
        enabled: &[ConnectionKey],
    ) -> Result<Self, ConvertError> {
        if inputs.is_empty() || outputs.is_empty() {
            return Err(ConvertError::Empty {
                inputs: inputs.len(),
                outputs: outputs.len(),
            });
        }
        let node_layers = feed_forward_layers(inputs, outputs, enabled);
        let mut layer_of: BTreeMap<NodeKey, usize> = inputs.iter().map(|&k| (k, 0)).collect();
        for (i, layer) in node_layers.iter().enumerate() {
            for &k in layer {
                layer_of.insert(k, i + 1);
            }
        }
        if let Some(&node) = required_for_output(inputs, outputs, enabled)
            .iter()
            .find(|k| !layer_of.contains_key(k))
        {
            return Err(ConvertError::Cycle { node });
        }
        let depth = node_layers.len();
        let input_set: BTreeSet<NodeKey> = inputs.iter().copied().collect();

        // The last layer each value must be present in.
        let mut last: BTreeMap<NodeKey, usize> = layer_of.clone();
        let mut edges = Vec::new();
        for &(s, t) in enabled {
            let Some(&lt) = layer_of.get(&t) else {
                continue;
            };
            if input_set.contains(&t) {
                continue;
            }
            edges.push((s, t));
            let need = last.entry(s).or_insert(lt - 1);
            *need = (*need).max(lt - 1);
        }
        for &o in outputs {
            last.insert(o, depth);
        }

        let mut layers = vec![inputs.iter().map(|&k| Unit::Node(k)).collect::<Vec<_>>()];
        for l in 1..depth {
            let mut units: Vec<Unit> = node_layers[l - 1].iter().map(|&k| Unit::Node(k)).collect();
            for (&v, &lv) in &layer_of {
                if lv < l && last[&v] >= l {
                    units.push(Unit::Proxy(v));
                }
            }
            layers.push(units);
        }
        layers.push(
            outputs
                .iter()
                .map(|&o| {
                    if layer_of[&o] == depth {
                        Unit::Node(o)
                    } else {
                        Unit::Proxy(o)
                    }
                })
                .collect(),
        );
        let mut layering = Self {
            layers,
            layer_of,
            edges,
            columns: Vec::new(),
        };
        layering.index();
        Ok(layering)
    }

    fn index(&mut self) {
        self.columns = self
            .layers
            .iter()
            .map(|units| units.iter().enumerate().map(|(i, &u)| (u, i)).collect())
            .collect();
    }

    /// Reorders the columns of the hidden layers (not the inputs, not the outputs) by
    /// `key`, stably: e.g. to make nodes with the same activation contiguous.
    pub fn sort_hidden_by<K: Ord>(&mut self, mut key: impl FnMut(Unit) -> K) {
        let n = self.layers.len();
        for units in &mut self.layers[1..n - 1] {
            units.sort_by_key(|&u| key(u));
        }
        self.index();
    }

    /// All layers: `layers()[0]` the inputs, then the dense layers.
    pub fn layers(&self) -> &[Vec<Unit>] {
        &self.layers
    }

    /// Number of dense layers (hidden layers plus the output layer).
    pub fn depth(&self) -> usize {
        self.layers.len() - 1
    }

    /// The layer `node` is computed in (0 for input pins), if it is placed at all.
    pub fn layer_of(&self, node: NodeKey) -> Option<usize> {
        self.layer_of.get(&node).copied()
    }

    /// The placed nodes (input pins included) and their layers.
    pub fn placed(&self) -> impl Iterator<Item = (NodeKey, usize)> + '_ {
        self.layer_of.iter().map(|(&k, &l)| (k, l))
    }

    /// Enabled connections into placed nodes, in genome key order.
    pub fn edges(&self) -> &[ConnectionKey] {
        &self.edges
    }

    /// Column of `unit` in `layer`.
    pub fn column(&self, layer: usize, unit: Unit) -> Option<usize> {
        self.columns.get(layer)?.get(&unit).copied()
    }

    /// Column holding `node`'s value in `layer`: the node itself or its proxy.
    pub fn carrier(&self, layer: usize, node: NodeKey) -> Option<usize> {
        self.column(layer, Unit::Node(node))
            .or_else(|| self.column(layer, Unit::Proxy(node)))
    }

    /// Number of proxy columns over all layers.
    pub fn proxy_count(&self) -> usize {
        self.layers
            .iter()
            .flatten()
            .filter(|u| u.is_proxy())
            .count()
    }

    /// Widths of the dense layers (hidden ones, then the output layer).
    pub fn widths(&self) -> Vec<usize> {
        self.layers[1..].iter().map(Vec::len).collect()
    }

    /// Parameter counts of the dense model.
    pub fn parameter_count(&self) -> ParameterCount {
        let dense = self
            .layers
            .windows(2)
            .map(|w| w[0].len() * w[1].len() + w[1].len())
            .sum();
        ParameterCount {
            connection_weights: self.edges.len(),
            node_biases: self.layers[1..]
                .iter()
                .flatten()
                .filter(|u| !u.is_proxy())
                .count(),
            dense,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skip_connection_gets_one_proxy_per_skipped_layer() {
        // -1 → 2 → 3 → 0, and -1 → 0 skipping layers 1 and 2.
        let c = [(-1, 2), (2, 3), (3, 0), (-1, 0)];
        let l = Layering::from_connections(&[-1], &[0], &c).unwrap();
        assert_eq!(
            l.layers(),
            &[
                vec![Unit::Node(-1)],
                vec![Unit::Node(2), Unit::Proxy(-1)],
                vec![Unit::Node(3), Unit::Proxy(-1)],
                vec![Unit::Node(0)],
            ]
        );
        assert_eq!(l.proxy_count(), 2);
        assert_eq!(l.carrier(2, -1), Some(1));
        let p = l.parameter_count();
        assert_eq!(
            (p.connection_weights, p.node_biases, p.dense),
            (4, 3, 2 + 2 + 6 + 3)
        );
    }

    #[test]
    fn early_output_is_carried_to_the_last_layer() {
        // Output 1 only needs inputs; output 0 sits two layers up.
        let c = [(-1, 1), (-1, 5), (5, 0)];
        let l = Layering::from_connections(&[-1], &[0, 1], &c).unwrap();
        assert_eq!(l.layers()[1], vec![Unit::Node(1), Unit::Node(5)]);
        assert_eq!(l.layers()[2], vec![Unit::Node(0), Unit::Proxy(1)]);
    }

    #[test]
    fn shared_proxy_for_a_source_read_by_several_later_nodes() {
        // -1 feeds 3 (layer 2) and 0 (layer 3): one proxy in layer 1, one in layer 2.
        let c = [(-2, 2), (2, 3), (-1, 3), (3, 0), (-1, 0)];
        let l = Layering::from_connections(&[-1, -2], &[0], &c).unwrap();
        assert_eq!(l.layers()[1], vec![Unit::Node(2), Unit::Proxy(-1)]);
        assert_eq!(l.layers()[2], vec![Unit::Node(3), Unit::Proxy(-1)]);
        assert_eq!(l.proxy_count(), 2);
    }

    #[test]
    fn cycles_are_refused() {
        let c = [(-1, 2), (2, 3), (3, 2), (3, 0)];
        assert!(matches!(
            Layering::from_connections(&[-1], &[0], &c),
            Err(ConvertError::Cycle { .. })
        ));
    }
}
