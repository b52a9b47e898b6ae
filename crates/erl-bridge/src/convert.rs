//! Genome → [`GenomeActor`] and back (thesis §3.5.2).
//!
//! Forward: layer the genome ([`Layering`]), group each hidden layer's columns by
//! activation, and fill each dense layer from the genome's weights, biases and
//! responses, with proxies as frozen weight-1 links. Back: write the trained weights
//! and biases into a copy of the genome the actor came from.

use std::collections::BTreeSet;
use std::sync::Arc;

use burn::module::Param;
use burn::tensor::{Device, Tensor, TensorData};
use neat_core::config::GenomeConfig;
use neat_core::{Activation, Aggregation, ConnectionGene, ConnectionKey, Genome};
use serde::{Deserialize, Serialize};

use crate::actor::{AbsentConnections, GenomeActor, MaskedDense, Structure, host, runs};
use crate::error::ConvertError;
use crate::layering::{Layering, Unit};

/// How to convert a genome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ConvertOptions {
    /// What happens to connections the genome does not have.
    pub absent: AbsentConnections,
}

impl GenomeActor {
    /// Converts a feed-forward `genome` whose evaluated nodes all aggregate with `sum`.
    ///
    /// The actor's output for an observation equals
    /// `neat_core::FeedForwardNetwork::create(genome, config).activate(obs)` up to f32
    /// rounding, which [`crate::f32_error_bound`] bounds for a given observation.
    pub fn from_genome(
        genome: &Genome,
        config: &GenomeConfig,
        options: ConvertOptions,
        device: &Device,
    ) -> Result<Self, ConvertError> {
        let mut layering = Layering::of_genome(genome, config)?;
        for (k, l) in layering.placed() {
            if l == 0 {
                continue;
            }
            let node = &genome.nodes[&k];
            if node.aggregation != Aggregation::Sum {
                return Err(ConvertError::Aggregation {
                    node: k,
                    aggregation: node.aggregation,
                });
            }
            finite(&format!("node {k} bias"), node.bias)?;
            finite(&format!("node {k} response"), node.response)?;
        }
        for &key in layering.edges() {
            finite(
                &format!("connection {key:?} weight"),
                genome.connections[&key].weight,
            )?;
        }
        let activation_of = |u: Unit| match u {
            Unit::Node(k) => genome.nodes[&k].activation,
            Unit::Proxy(_) => Activation::Identity,
        };
        layering.sort_hidden_by(activation_of);

        let units = layering.layers();
        let mut layers = Vec::with_capacity(layering.depth());
        for l in 1..units.len() {
            let (d_in, d_out) = (units[l - 1].len(), units[l].len());
            let mut weight = vec![0.0f32; d_in * d_out];
            let mut mask = vec![0.0f32; d_in * d_out];
            let mut fixed = vec![0.0f32; d_in * d_out];
            let mut bias = vec![0.0f32; d_out];
            let mut bias_mask = vec![0.0f32; d_out];
            let mut response = vec![1.0f32; d_out];
            for (j, &u) in units[l].iter().enumerate() {
                match u {
                    Unit::Proxy(origin) => {
                        let i = carrier(&layering, l - 1, origin);
                        fixed[i * d_out + j] = 1.0;
                    }
                    Unit::Node(k) => {
                        let node = &genome.nodes[&k];
                        bias[j] = node.bias as f32;
                        bias_mask[j] = 1.0;
                        response[j] = node.response as f32;
                        if options.absent == AbsentConnections::Trainable {
                            // Any pair neat-python's add-connection could make: a gene
                            // already (e.g. disabled), or one closing no cycle.
                            for (i, src) in units[l - 1].iter().enumerate() {
                                let key = (src.origin(), k);
                                if genome.connections.contains_key(&key)
                                    || !genome.creates_cycle(key)
                                {
                                    mask[i * d_out + j] = 1.0;
                                }
                            }
                        }
                    }
                }
            }
            for &(s, t) in layering.edges() {
                if let Some(j) = layering.column(l, Unit::Node(t)) {
                    let i = carrier(&layering, l - 1, s);
                    weight[i * d_out + j] = genome.connections[&(s, t)].weight as f32;
                    mask[i * d_out + j] = 1.0;
                }
            }
            let activations: Vec<Activation> = units[l].iter().map(|&u| activation_of(u)).collect();
            let matrix =
                |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [d_in, d_out]), device);
            let vector = |v: Vec<f32>| Tensor::<1>::from_data(TensorData::new(v, [d_out]), device);
            layers.push(MaskedDense {
                weight: Param::from_tensor(matrix(weight)),
                bias: Param::from_tensor(vector(bias)),
                weight_mask: matrix(mask),
                weight_fixed: matrix(fixed),
                bias_mask: vector(bias_mask),
                response: response.iter().any(|&r| r != 1.0).then(|| vector(response)),
                runs: runs(&activations),
            });
        }
        let mut template = genome.clone();
        template.fitness = None;
        Ok(Self {
            layers,
            structure: Arc::new(Structure {
                layering,
                template,
                absent: options.absent,
            }),
        })
    }

    /// The genome the actor came from, with its current (trained) weights and biases.
    ///
    /// Values that did not change (their f32 equals the template's value rounded to
    /// f32) keep the template's exact f64, so an untrained actor gives back its genome
    /// bit for bit. Responses, activations, pruned nodes and disabled connections come
    /// back as they were. With [`AbsentConnections::Trainable`], absent weights that
    /// became non-zero come back as enabled connections. The fitness is `None`.
    pub fn to_genome(&self) -> Result<Genome, ConvertError> {
        let structure = &self.structure;
        let layering = &structure.layering;
        let units = layering.layers();
        let mut genome = structure.template.clone();
        let edges: BTreeSet<ConnectionKey> = layering.edges().iter().copied().collect();
        for (li, layer) in self.layers.iter().enumerate() {
            let l = li + 1;
            let (d_in, d_out) = (units[l - 1].len(), units[l].len());
            let weight = host(layer.weight.val() * layer.weight_mask.clone());
            let bias = host(layer.bias.val());
            check_len(li, "weight", weight.len(), d_in * d_out)?;
            check_len(li, "bias", bias.len(), d_out)?;
            for (j, &u) in units[l].iter().enumerate() {
                let Unit::Node(t) = u else { continue };
                let node = genome.nodes.get_mut(&t).expect("placed nodes have genes");
                node.bias = restore(node.bias, bias[j]);
                for (i, &src) in units[l - 1].iter().enumerate() {
                    let s = src.origin();
                    let w = weight[i * d_out + j];
                    if edges.contains(&(s, t)) {
                        let c = genome
                            .connections
                            .get_mut(&(s, t))
                            .expect("edges are genes");
                        c.weight = restore(c.weight, w);
                    } else if w != 0.0 && structure.absent == AbsentConnections::Trainable {
                        if !genome.connections.contains_key(&(s, t)) && genome.creates_cycle((s, t))
                        {
                            return Err(ConvertError::WouldCycle { key: (s, t) });
                        }
                        let c = genome.connections.entry((s, t)).or_insert(ConnectionGene {
                            key: (s, t),
                            weight: 0.0,
                            enabled: true,
                        });
                        c.weight = f64::from(w);
                        c.enabled = true;
                    }
                }
            }
        }
        Ok(genome)
    }
}

/// Clamps every bias, response and weight of `genome` into `config`'s `[min, max]`
/// ranges, so a trained genome can join a NEAT population. Returns how many values moved.
pub fn clamp_to_config(genome: &mut Genome, config: &GenomeConfig) -> usize {
    let mut moved = 0;
    let mut clamp = |v: &mut f64, min: f64, max: f64| {
        let c = v.clamp(min, max);
        if c != *v {
            *v = c;
            moved += 1;
        }
    };
    for n in genome.nodes.values_mut() {
        clamp(&mut n.bias, config.bias.min_value, config.bias.max_value);
        clamp(
            &mut n.response,
            config.response.min_value,
            config.response.max_value,
        );
    }
    for c in genome.connections.values_mut() {
        clamp(
            &mut c.weight,
            config.weight.min_value,
            config.weight.max_value,
        );
    }
    moved
}

/// The template value if training left it as it was, else the trained one.
fn restore(template: f64, trained: f32) -> f64 {
    if template as f32 == trained {
        template
    } else {
        f64::from(trained)
    }
}

fn carrier(layering: &Layering, layer: usize, node: neat_core::NodeKey) -> usize {
    layering
        .carrier(layer, node)
        .expect("the layering carries every value up to its last reader")
}

fn finite(what: &str, value: f64) -> Result<(), ConvertError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ConvertError::NonFinite {
            what: what.to_string(),
            value,
        })
    }
}

fn check_len(
    layer: usize,
    what: &'static str,
    got: usize,
    expected: usize,
) -> Result<(), ConvertError> {
    if got == expected {
        Ok(())
    } else {
        Err(ConvertError::Shape {
            layer,
            what,
            got,
            expected,
        })
    }
}
