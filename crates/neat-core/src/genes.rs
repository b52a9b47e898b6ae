//! Node and connection genes: their attributes, mutation, crossover and distance.

use serde::{Deserialize, Serialize};

use crate::activations::Activation;
use crate::aggregations::Aggregation;
use crate::config::GenomeConfig;
pub use crate::keys::{ConnectionKey, NodeKey};
use crate::rng::NeatRng;

/// A hidden or output node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NodeGene {
    pub key: NodeKey,
    pub bias: f64,
    pub response: f64,
    pub activation: Activation,
    pub aggregation: Aggregation,
}

impl NodeGene {
    /// A node with attributes drawn from their init distributions, in neat-python's
    /// order: bias, response, activation, aggregation.
    pub fn new_random(key: NodeKey, config: &GenomeConfig, rng: &mut NeatRng) -> Self {
        let bias = config.bias.init_value(rng);
        let response = config.response.init_value(rng);
        let activation = config.activation.init_value(rng);
        let aggregation = config.aggregation.init_value(rng);
        Self {
            key,
            bias,
            response,
            activation,
            aggregation,
        }
    }

    /// Mutates every attribute, in the same order as [`NodeGene::new_random`].
    pub fn mutate(&mut self, config: &GenomeConfig, rng: &mut NeatRng) {
        self.bias = config.bias.mutate_value(self.bias, rng);
        self.response = config.response.mutate_value(self.response, rng);
        self.activation = config.activation.mutate_value(self.activation, rng);
        self.aggregation = config.aggregation.mutate_value(self.aggregation, rng);
    }

    /// Attribute-wise crossover: each attribute from `self` if `rand() > 0.5`, else `other`.
    pub fn crossover(&self, other: &NodeGene, rng: &mut NeatRng) -> NodeGene {
        NodeGene {
            key: self.key,
            bias: pick_f64(rng, self.bias, other.bias),
            response: pick_f64(rng, self.response, other.response),
            activation: pick(rng, self.activation, other.activation),
            aggregation: pick(rng, self.aggregation, other.aggregation),
        }
    }

    /// `c_w · (|Δbias| + |Δresponse| + [activation differs] + [aggregation differs])`.
    pub fn distance(&self, other: &NodeGene, config: &GenomeConfig) -> f64 {
        node_distance(
            self.bias - other.bias,
            self.response - other.response,
            self.activation != other.activation,
            self.aggregation != other.aggregation,
            config.compatibility_weight_coefficient,
        )
    }
}

/// A connection between two nodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConnectionGene {
    pub key: ConnectionKey,
    pub weight: f64,
    pub enabled: bool,
}

impl ConnectionGene {
    /// A connection with weight and enabled flag drawn from their init distributions.
    pub fn new_random(key: ConnectionKey, config: &GenomeConfig, rng: &mut NeatRng) -> Self {
        let weight = config.weight.init_value(rng);
        let enabled = config.enabled.init_value(rng);
        Self {
            key,
            weight,
            enabled,
        }
    }

    /// Mutates weight then enabled.
    pub fn mutate(&mut self, config: &GenomeConfig, rng: &mut NeatRng) {
        self.weight = config.weight.mutate_value(self.weight, rng);
        self.enabled = config.enabled.mutate_value(self.enabled, rng);
    }

    /// Attribute-wise crossover (0.92: `enabled` is inherited 50/50 like the weight).
    pub fn crossover(&self, other: &ConnectionGene, rng: &mut NeatRng) -> ConnectionGene {
        ConnectionGene {
            key: self.key,
            weight: pick_f64(rng, self.weight, other.weight),
            enabled: pick(rng, self.enabled, other.enabled),
        }
    }

    /// `c_w · (|Δweight| + [enabled differs])`.
    pub fn distance(&self, other: &ConnectionGene, config: &GenomeConfig) -> f64 {
        connection_distance(
            self.weight - other.weight,
            self.enabled != other.enabled,
            config.compatibility_weight_coefficient,
        )
    }
}

/// The node gene distance from attribute differences; the one formula every distance
/// computation uses, so they agree bit for bit.
#[inline]
pub(crate) fn node_distance(
    d_bias: f64,
    d_response: f64,
    activation_differs: bool,
    aggregation_differs: bool,
    weight_coefficient: f64,
) -> f64 {
    let mut d = d_bias.abs() + d_response.abs();
    if activation_differs {
        d += 1.0;
    }
    if aggregation_differs {
        d += 1.0;
    }
    d * weight_coefficient
}

/// The connection gene distance from attribute differences (see [`node_distance`]).
#[inline]
pub(crate) fn connection_distance(
    d_weight: f64,
    enabled_differs: bool,
    weight_coefficient: f64,
) -> f64 {
    let mut d = d_weight.abs();
    if enabled_differs {
        d += 1.0;
    }
    d * weight_coefficient
}

/// `mine` if `rand() > 0.5`, else `theirs`. A coin flip cannot be predicted, so it is a
/// select (a conditional move) rather than a branch that mispredicts every other gene.
#[inline]
fn pick<T>(rng: &mut NeatRng, mine: T, theirs: T) -> T {
    std::hint::select_unpredictable(rng.uniform() > 0.5, mine, theirs)
}

/// [`pick`] for a float, selected as bits: x86 has no conditional move for float
/// registers, and LLVM lowers a float select to a branch.
#[inline]
fn pick_f64(rng: &mut NeatRng, mine: f64, theirs: f64) -> f64 {
    f64::from_bits(pick(rng, mine.to_bits(), theirs.to_bits()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    fn node(key: NodeKey, bias: f64, act: Activation) -> NodeGene {
        NodeGene {
            key,
            bias,
            response: 1.0,
            activation: act,
            aggregation: Aggregation::Sum,
        }
    }

    #[test]
    fn node_distance_hand_computed() {
        let c = Config::xor().genome; // c_w = 0.5
        let a = node(0, 1.0, Activation::Sigmoid);
        let b = node(0, -0.5, Activation::Tanh);
        assert_eq!(a.distance(&b, &c), 0.5 * (1.5 + 1.0));
        assert_eq!(a.distance(&a, &c), 0.0);
    }

    #[test]
    fn connection_distance_hand_computed() {
        let c = Config::xor().genome;
        let a = ConnectionGene {
            key: (-1, 0),
            weight: 2.0,
            enabled: true,
        };
        let b = ConnectionGene {
            key: (-1, 0),
            weight: 0.5,
            enabled: false,
        };
        assert_eq!(a.distance(&b, &c), 0.5 * (1.5 + 1.0));
    }

    #[test]
    fn crossover_takes_each_attribute_from_one_parent() {
        let mut rng = NeatRng::seed_from_u64(5);
        let a = node(3, 1.0, Activation::Sigmoid);
        let b = node(3, 2.0, Activation::Tanh);
        let mut from_a = 0;
        for _ in 0..400 {
            let c = a.crossover(&b, &mut rng);
            assert_eq!(c.key, 3);
            assert!(c.bias == 1.0 || c.bias == 2.0);
            assert!(c.activation == Activation::Sigmoid || c.activation == Activation::Tanh);
            from_a += usize::from(c.bias == 1.0);
        }
        assert!((150..250).contains(&from_a), "{from_a}");
    }

    #[test]
    fn new_node_draws_from_init_distributions() {
        let mut rng = NeatRng::seed_from_u64(9);
        let c = Config::thesis_erl().genome;
        let n = NodeGene::new_random(7, &c, &mut rng);
        assert_eq!(n.response, 1.0, "stdev 0 and min = max = 1");
        assert_eq!(n.activation, Activation::Tanh);
        assert!((-30.0..=30.0).contains(&n.bias));
    }
}
