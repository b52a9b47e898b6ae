//! A feed-forward network compiled from a genome into flat arrays: node evaluations in
//! layer order, each reading a contiguous run of `(source slot, weight)` links. f64
//! throughout, like Python. `activate` does not allocate.

use std::cell::RefCell;

use thiserror::Error;

use crate::activations::Activation;
use crate::aggregations::Aggregation;
use crate::config::{Config, GenomeConfig, OrphanNodes};
use crate::genes::{ConnectionKey, NodeKey};
use crate::genome::Genome;

/// A network could not be built or fed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NetworkError {
    /// `activate` got the wrong number of inputs or output slots.
    #[error("expected {expected} {what}, got {got}")]
    WrongLength {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// An output node has no gene.
    #[error("output node {node} has no gene")]
    MissingOutput { node: NodeKey },
    /// A connection leads into a node key that has no node gene.
    #[error("connection {key:?} references node {node}, which has no gene")]
    UnknownNode { key: ConnectionKey, node: NodeKey },
}

/// One node's evaluation: `values[slot] = act(bias + response · agg(links))`.
///
/// Its links from input pins come first (connection keys sort by source, inputs are
/// negative) and read the caller's input slice directly; the rest read node values.
#[derive(Debug, Clone, PartialEq)]
struct NodeEval {
    key: NodeKey,
    slot: u32,
    links_start: u32,
    /// End of the links whose source is an input pin (`source` = input index).
    inputs_end: u32,
    links_end: u32,
    bias: f64,
    response: f64,
    activation: Activation,
    aggregation: Aggregation,
}

/// One incoming link of a node: the source's value slot and the weight, side by side so
/// the inner loop reads one contiguous array.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Link {
    source: u32,
    weight: f64,
}

/// A compiled feed-forward network.
///
/// Only nodes that feed an output are evaluated, in the layers of
/// [`crate::graphs::feed_forward_layers`]; links of a node are in connection-key order. Nodes with no
/// enabled input output `act(bias)` (neat-python 2.0's fix of issue #255).
#[derive(Debug, Clone, PartialEq)]
pub struct FeedForwardNetwork {
    num_inputs: usize,
    /// Outputs occupy the value slots right after the inputs.
    num_outputs: usize,
    evals: Vec<NodeEval>,
    links: Vec<Link>,
    values: Vec<f64>,
}

/// The working arrays of [`FeedForwardNetwork::create`], kept per thread: NEAT builds a
/// network for every genome of every generation, and for small genomes (XOR) a dozen
/// fresh vectors per build made allocation a quarter of a generation.
///
/// Each build stage is one method, run in order by [`FeedForwardNetwork::create`]; a node
/// is named by its index in `node_keys` (the genome's node keys, ascending).
#[derive(Default)]
struct Scratch {
    node_keys: Vec<NodeKey>,
    /// Enabled connections in key order: `(source, target index, weight)`, a source being
    /// `-(input index) - 1` or a node index.
    edges: Vec<(i64, u32, f64)>,
    incoming: Incoming,
    /// Write cursor per node while grouping the edges.
    fill: Vec<u32>,
    required: Vec<bool>,
    stack: Vec<usize>,
    ready: Vec<bool>,
    /// Node indices in evaluation order.
    order: Vec<usize>,
    pending: Vec<usize>,
    layer: Vec<usize>,
    slot_of_node: Vec<u32>,
}

/// Incoming edges per node in compressed-sparse-row form, each node's in key order.
#[derive(Default)]
struct Incoming {
    /// Node `i`'s edges are `edges[start[i]..start[i + 1]]`.
    start: Vec<u32>,
    /// `(source, weight)`.
    edges: Vec<(i64, f64)>,
}

impl Incoming {
    fn of(&self, i: usize) -> &[(i64, f64)] {
        &self.edges[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Replaces the contents of `v` with `items`, keeping its allocation.
fn refill<T>(v: &mut Vec<T>, items: impl IntoIterator<Item = T>) {
    v.clear();
    v.extend(items);
}

/// The index of node `k` in the ascending `node_keys`.
fn index_of(node_keys: &[NodeKey], k: NodeKey) -> Option<usize> {
    node_keys.binary_search(&k).ok()
}

impl Scratch {
    /// The genome's node keys, and its enabled edges in key order; fails on a missing
    /// output or a connection to a node without a gene.
    fn enabled_edges(&mut self, genome: &Genome, gc: &GenomeConfig) -> Result<(), NetworkError> {
        let node_keys = &mut self.node_keys;
        refill(node_keys, genome.nodes.keys().copied());
        for o in 0..gc.num_outputs as NodeKey {
            if index_of(node_keys, o).is_none() {
                return Err(NetworkError::MissingOutput { node: o });
            }
        }
        self.edges.clear();
        for c in genome.connections.values().filter(|c| c.enabled) {
            let (a, b) = c.key;
            let dst = index_of(node_keys, b).ok_or(NetworkError::UnknownNode {
                key: c.key,
                node: b,
            })?;
            let src = if gc.is_input(a) {
                a
            } else {
                index_of(node_keys, a).ok_or(NetworkError::UnknownNode {
                    key: c.key,
                    node: a,
                })? as i64
            };
            self.edges.push((src, dst as u32, c.weight));
        }
        Ok(())
    }

    /// Incoming edges per node (CSR), each node's in key order.
    fn group_incoming(&mut self) {
        let n = self.node_keys.len();
        let Incoming { start, edges } = &mut self.incoming;
        refill(start, std::iter::repeat_n(0u32, n + 1));
        for &(_, dst, _) in self.edges.iter() {
            start[dst as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        refill(&mut self.fill, start.iter().copied());
        refill(edges, std::iter::repeat_n((0, 0.0), self.edges.len()));
        for &(src, dst, w) in self.edges.iter() {
            edges[self.fill[dst as usize] as usize] = (src, w);
            self.fill[dst as usize] += 1;
        }
    }

    /// Required: the outputs and every node with a path to one.
    fn mark_required(&mut self, num_outputs: usize) {
        let (required, stack) = (&mut self.required, &mut self.stack);
        refill(required, std::iter::repeat_n(false, self.node_keys.len()));
        refill(
            stack,
            (0..num_outputs as NodeKey).filter_map(|o| index_of(&self.node_keys, o)),
        );
        for &o in stack.iter() {
            required[o] = true;
        }
        while let Some(i) = stack.pop() {
            for &(src, _) in self.incoming.of(i) {
                if src >= 0 && !required[src as usize] {
                    required[src as usize] = true;
                    stack.push(src as usize);
                }
            }
        }
    }

    /// Layers: bias neurons (no enabled input) first, then rounds of ready nodes. With
    /// `orphan_nodes = skip` (0.92, `bias_neurons` false) such nodes are never ready, so
    /// nothing that depends on them is evaluated either, and an output left out reads 0.0.
    fn order_layers(&mut self, bias_neurons: bool) {
        let n = self.node_keys.len();
        let Self {
            incoming,
            required,
            ready,
            order,
            pending,
            layer,
            ..
        } = self;
        refill(ready, std::iter::repeat_n(false, n));
        order.clear();
        for i in 0..n {
            if required[i] && incoming.of(i).is_empty() && bias_neurons {
                ready[i] = true;
                order.push(i);
            }
        }
        refill(
            pending,
            (0..n).filter(|&i| required[i] && !ready[i] && !incoming.of(i).is_empty()),
        );
        loop {
            layer.clear();
            layer.extend(pending.iter().copied().filter(|&i| {
                incoming
                    .of(i)
                    .iter()
                    .all(|&(src, _)| src < 0 || ready[src as usize])
            }));
            if layer.is_empty() {
                break;
            }
            for &i in layer.iter() {
                ready[i] = true;
            }
            pending.retain(|&i| !ready[i]);
            order.extend_from_slice(layer);
        }
    }

    /// Slots: inputs (-1 → 0, -2 → 1, …), outputs, then evaluated hidden nodes; returns
    /// the number of slots.
    fn assign_slots(&mut self, gc: &GenomeConfig) -> usize {
        let n_in = gc.num_inputs;
        let mut slots = n_in + gc.num_outputs;
        let slot_of_node = &mut self.slot_of_node;
        refill(
            slot_of_node,
            std::iter::repeat_n(u32::MAX, self.node_keys.len()),
        );
        for (i, &k) in self.node_keys.iter().enumerate() {
            if gc.is_output(k) {
                slot_of_node[i] = (n_in as NodeKey + k) as u32;
            }
        }
        for &i in self.order.iter() {
            if slot_of_node[i] == u32::MAX {
                slot_of_node[i] = slots as u32;
                slots += 1;
            }
        }
        slots
    }

    /// One evaluation per ordered node, its links (input pins first) in key order.
    fn compile(&self, genome: &Genome) -> (Vec<NodeEval>, Vec<Link>) {
        let mut evals = Vec::with_capacity(self.order.len());
        let mut links = Vec::with_capacity(self.edges.len());
        for &i in self.order.iter() {
            let node = &genome.nodes[&self.node_keys[i]];
            let incoming = self.incoming.of(i);
            let start = links.len() as u32;
            let from_inputs = incoming.iter().take_while(|&&(src, _)| src < 0).count();
            debug_assert!(incoming[from_inputs..].iter().all(|&(src, _)| src >= 0));
            for &(src, w) in incoming {
                let slot = if src < 0 {
                    (-src - 1) as u32
                } else {
                    self.slot_of_node[src as usize]
                };
                links.push(Link {
                    source: slot,
                    weight: w,
                });
            }
            evals.push(NodeEval {
                key: self.node_keys[i],
                slot: self.slot_of_node[i],
                links_start: start,
                inputs_end: start + from_inputs as u32,
                links_end: links.len() as u32,
                bias: node.bias,
                response: node.response,
                activation: node.activation,
                aggregation: node.aggregation,
            });
        }
        (evals, links)
    }
}

impl FeedForwardNetwork {
    /// Builds the network of `genome` under `config` (neat-python's
    /// `FeedForwardNetwork.create`), over enabled connections only. The evaluation
    /// order is [`crate::graphs::feed_forward_layers`]' (layers in turn, ascending keys within a
    /// layer), computed here on flat arrays because this runs once per genome and
    /// generation. With `orphan_nodes = skip` it leaves out the bias neurons and every node
    /// that depends on one (neat-python 0.92); `feed_forward_layers` is always 2.0's rule.
    pub fn create(genome: &Genome, config: &Config) -> Result<Self, NetworkError> {
        SCRATCH.with_borrow_mut(|scratch| Self::create_in(genome, config, scratch))
    }

    fn create_in(
        genome: &Genome,
        config: &Config,
        scratch: &mut Scratch,
    ) -> Result<Self, NetworkError> {
        let gc = &config.genome;
        scratch.enabled_edges(genome, gc)?;
        scratch.group_incoming();
        scratch.mark_required(gc.num_outputs);
        scratch.order_layers(gc.orphan_nodes == OrphanNodes::Bias);
        let slots = scratch.assign_slots(gc);
        let (evals, links) = scratch.compile(genome);
        Ok(Self {
            num_inputs: gc.num_inputs,
            num_outputs: gc.num_outputs,
            evals,
            links,
            values: vec![0.0; slots],
        })
    }

    /// Feeds `inputs` (one per input pin, `-1` first) and writes the outputs (key order)
    /// into `outputs`. Allocation-free.
    pub fn activate(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), NetworkError> {
        if inputs.len() != self.num_inputs {
            return Err(NetworkError::WrongLength {
                what: "inputs",
                expected: self.num_inputs,
                got: inputs.len(),
            });
        }
        if outputs.len() != self.num_outputs {
            return Err(NetworkError::WrongLength {
                what: "outputs",
                expected: self.num_outputs,
                got: outputs.len(),
            });
        }
        for e in &self.evals {
            let (start, mid, end) = (
                e.links_start as usize,
                e.inputs_end as usize,
                e.links_end as usize,
            );
            let (from_inputs, from_nodes) = (&self.links[start..mid], &self.links[mid..end]);
            let values = &self.values;
            let agg = match e.aggregation {
                // Left to right, one multiply and one add per link (no fused
                // multiply-add), as Python's `sum`.
                Aggregation::Sum => {
                    let mut s = 0.0;
                    for l in from_inputs {
                        s += inputs[l.source as usize] * l.weight;
                    }
                    for l in from_nodes {
                        s += values[l.source as usize] * l.weight;
                    }
                    s
                }
                other => other.apply(
                    from_inputs
                        .iter()
                        .map(|l| inputs[l.source as usize] * l.weight)
                        .chain(
                            from_nodes
                                .iter()
                                .map(|l| values[l.source as usize] * l.weight),
                        ),
                ),
            };
            self.values[e.slot as usize] = e.activation.apply(e.bias + e.response * agg);
        }
        let n_in = self.num_inputs;
        outputs.copy_from_slice(&self.values[n_in..n_in + self.num_outputs]);
        Ok(())
    }

    /// Convenience: activates and returns the outputs in a new `Vec`.
    pub fn activate_to_vec(&mut self, inputs: &[f64]) -> Result<Vec<f64>, NetworkError> {
        let mut out = vec![0.0; self.num_outputs];
        self.activate(inputs, &mut out)?;
        Ok(out)
    }

    /// Number of input pins.
    pub fn num_inputs(&self) -> usize {
        self.num_inputs
    }

    /// Number of outputs.
    pub fn num_outputs(&self) -> usize {
        self.num_outputs
    }

    /// The node keys evaluated, in evaluation order.
    pub fn evaluation_order(&self) -> impl Iterator<Item = NodeKey> + '_ {
        self.evals.iter().map(|e| e.key)
    }

    /// Number of links (enabled connections actually used).
    pub fn num_links(&self) -> usize {
        self.links.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genes::{ConnectionGene, NodeGene};

    fn node(key: NodeKey, bias: f64, act: Activation) -> NodeGene {
        NodeGene {
            key,
            bias,
            response: 1.0,
            activation: act,
            aggregation: Aggregation::Sum,
        }
    }

    fn genome(nodes: Vec<NodeGene>, conns: &[(NodeKey, NodeKey, f64, bool)]) -> Genome {
        let mut g = Genome::empty(1);
        for n in nodes {
            g.nodes.insert(n.key, n);
        }
        for &(a, b, w, e) in conns {
            g.connections.insert(
                (a, b),
                ConnectionGene {
                    key: (a, b),
                    weight: w,
                    enabled: e,
                },
            );
        }
        g
    }

    #[test]
    fn hand_computed_two_layer_network() {
        let config = Config::xor(); // 2 inputs, 1 output
        let g = genome(
            vec![
                node(0, 0.5, Activation::Identity),
                node(1, -1.0, Activation::Relu),
            ],
            &[
                (-1, 1, 2.0, true),
                (-2, 1, 1.0, true),
                (1, 0, 3.0, true),
                (-1, 0, 1.0, true),
                (-2, 0, 100.0, false),
            ],
        );
        let mut net = FeedForwardNetwork::create(&g, &config).unwrap();
        // h = relu(-1 + 2·1 + 1·0.5) = 1.5; out = 0.5 + 3·1.5 + 1·1 = 6
        assert_eq!(net.activate_to_vec(&[1.0, 0.5]).unwrap(), vec![6.0]);
        // h = relu(-1 + 0 + 0) = 0; out = 0.5
        assert_eq!(net.activate_to_vec(&[0.0, 0.0]).unwrap(), vec![0.5]);
        assert_eq!(net.evaluation_order().collect::<Vec<_>>(), vec![1, 0]);
    }

    #[test]
    fn neat_python_sigmoid_response_and_unused_nodes() {
        let config = Config::xor();
        let mut out = node(0, 0.1, Activation::Sigmoid);
        out.response = 2.0;
        let g = genome(
            vec![out, node(4, 0.0, Activation::Sigmoid)],
            &[(-1, 0, 0.5, true), (-2, 4, 1.0, true)],
        );
        let mut net = FeedForwardNetwork::create(&g, &config).unwrap();
        let z: f64 = 0.1 + 2.0 * 0.5 * 0.8;
        let expected = 1.0 / (1.0 + (-5.0 * z).exp());
        assert_eq!(net.activate_to_vec(&[0.8, 3.0]).unwrap(), vec![expected]);
        assert_eq!(
            net.evaluation_order().collect::<Vec<_>>(),
            vec![0],
            "node 4 feeds no output"
        );
    }

    #[test]
    fn nodes_without_enabled_inputs_act_as_bias_neurons() {
        // neat-python #255: output 0 has only a disabled input; hidden 3 has no input.
        let mut config = Config::thesis_neat();
        config.genome.num_inputs = 1;
        let g = genome(
            vec![
                node(0, 0.2, Activation::Tanh),
                node(1, 0.0, Activation::Tanh),
                node(3, 0.4, Activation::Tanh),
            ],
            &[(-1, 0, 1.0, false), (3, 1, 0.5, true)],
        );
        let mut net = FeedForwardNetwork::create(&g, &config).unwrap();
        let out = net.activate_to_vec(&[9.0]).unwrap();
        let tanh = crate::tanh::tanh;
        let h = tanh(2.5 * 0.4);
        assert_eq!(out, vec![tanh(2.5 * 0.2), tanh(2.5 * 0.5 * h)]);
    }

    #[test]
    fn orphan_nodes_skip_is_neat_python_0_92() {
        // Output 0 has only a disabled input, output 1 hangs off hidden 3 (no input),
        // output 2 is fed by the input: 0.92 evaluates only output 2.
        let mut config = Config::thesis_neat();
        config.genome.num_inputs = 1;
        config.genome.num_outputs = 3;
        config.genome.orphan_nodes = OrphanNodes::Skip;
        let g = genome(
            vec![
                node(0, 0.2, Activation::Tanh),
                node(1, 0.0, Activation::Tanh),
                node(2, 0.1, Activation::Tanh),
                node(3, 0.4, Activation::Tanh),
            ],
            &[(-1, 0, 1.0, false), (3, 1, 0.5, true), (-1, 2, 0.5, true)],
        );
        let mut net = FeedForwardNetwork::create(&g, &config).unwrap();
        assert_eq!(net.evaluation_order().collect::<Vec<_>>(), vec![2]);
        let out = net.activate_to_vec(&[0.6]).unwrap();
        assert_eq!(
            out,
            vec![0.0, 0.0, crate::tanh::tanh(2.5 * (0.1 + 0.5 * 0.6))]
        );
        config.genome.orphan_nodes = OrphanNodes::Bias;
        let net = FeedForwardNetwork::create(&g, &config).unwrap();
        assert_eq!(net.evaluation_order().collect::<Vec<_>>(), vec![0, 3, 1, 2]);
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let config = Config::xor();
        let g = genome(vec![node(0, 0.0, Activation::Identity)], &[]);
        let mut net = FeedForwardNetwork::create(&g, &config).unwrap();
        assert!(matches!(
            net.activate_to_vec(&[1.0]),
            Err(NetworkError::WrongLength { what: "inputs", .. })
        ));
        let mut out = [0.0; 2];
        assert!(net.activate(&[1.0, 2.0], &mut out).is_err());
        let bad = genome(
            vec![node(0, 0.0, Activation::Identity)],
            &[(7, 0, 1.0, true)],
        );
        assert!(matches!(
            FeedForwardNetwork::create(&bad, &config),
            Err(NetworkError::UnknownNode { node: 7, .. })
        ));
    }
}
