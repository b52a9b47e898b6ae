//! A genome: node and connection genes keyed as in neat-python, with creation from the
//! config (`initial_connection`), crossover, structural and attribute mutation, and the
//! compatibility distance used for speciation.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::config::{GenomeConfig, InitialConnection};
use crate::gene_map::GeneMap;
use crate::genes::{ConnectionGene, ConnectionKey, NodeGene, NodeKey};
use crate::rng::NeatRng;

/// A genome key: a population-wide counter from 1, as neat-python.
pub type GenomeKey = u64;

/// Hands out fresh hidden-node keys, shared by the whole population (as neat-python's
/// genome-config node indexer): two genomes that split the same connection get
/// different keys.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct NodeIndexer {
    next: NodeKey,
}

impl NodeIndexer {
    /// Starts after the output keys (where neat-python's lazily created counter starts).
    pub fn new(config: &GenomeConfig) -> Self {
        Self {
            next: config.num_outputs as NodeKey,
        }
    }

    /// The next fresh key.
    pub fn next_key(&mut self) -> NodeKey {
        let k = self.next;
        self.next += 1;
        k
    }

    /// Makes sure future keys are above every node key of `genome`.
    pub fn reserve_for(&mut self, genome: &Genome) {
        if let Some((&max, _)) = genome.nodes.last_key_value() {
            self.next = self.next.max(max + 1);
        }
    }
}

/// An individual: node genes (outputs and hidden nodes; input pins are not genes),
/// connection genes, and the fitness set by the evaluation (`None` until then).
///
/// Maps are ordered by key, so every iteration (and hence every random draw over
/// them) is deterministic. They are [`GeneMap`]s (key-sorted vectors with the
/// `BTreeMap` methods): cloning, walking and merging them is what reproduction and
/// speciation spend their time on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Genome {
    pub key: GenomeKey,
    pub nodes: GeneMap<NodeKey, NodeGene>,
    pub connections: GeneMap<ConnectionKey, ConnectionGene>,
    pub fitness: Option<f64>,
}

/// A genome that does not fit its config.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GenomeError {
    #[error("genome {genome}: output node {node} is missing")]
    MissingOutput { genome: GenomeKey, node: NodeKey },
    #[error("genome {genome}: node gene key {node} is an input pin")]
    InputAsNodeGene { genome: GenomeKey, node: NodeKey },
    #[error("genome {genome}: node gene stored under {stored} has key {actual}")]
    NodeKeyMismatch {
        genome: GenomeKey,
        stored: NodeKey,
        actual: NodeKey,
    },
    #[error("genome {genome}: connection {key:?} stored under a different key {stored:?}")]
    ConnectionKeyMismatch {
        genome: GenomeKey,
        stored: ConnectionKey,
        key: ConnectionKey,
    },
    #[error("genome {genome}: connection {key:?} references unknown node {node}")]
    DanglingConnection {
        genome: GenomeKey,
        key: ConnectionKey,
        node: NodeKey,
    },
    #[error("genome {genome}: connection {key:?} closes a cycle in a feed-forward genome")]
    Cycle {
        genome: GenomeKey,
        key: ConnectionKey,
    },
    #[error("genome {genome}: {what} = {value} outside [{min}, {max}]")]
    OutOfBounds {
        genome: GenomeKey,
        what: String,
        value: f64,
        min: f64,
        max: f64,
    },
}

impl Genome {
    /// An empty genome (no genes) with the given key.
    pub fn empty(key: GenomeKey) -> Self {
        Self {
            key,
            nodes: GeneMap::new(),
            connections: GeneMap::new(),
            fitness: None,
        }
    }

    /// A new genome as neat-python's `configure_new`: output nodes, `num_hidden` hidden
    /// nodes with fresh keys, then connections by `initial_connection`.
    pub fn new_initial(
        key: GenomeKey,
        config: &GenomeConfig,
        indexer: &mut NodeIndexer,
        rng: &mut NeatRng,
    ) -> Self {
        let mut g = Genome::empty(key);
        for k in config.output_keys() {
            g.nodes.insert(k, NodeGene::new_random(k, config, rng));
        }
        for _ in 0..config.num_hidden {
            let k = indexer.next_key();
            g.nodes.insert(k, NodeGene::new_random(k, config, rng));
        }
        let pairs: Vec<ConnectionKey> = match config.initial_connection {
            InitialConnection::Unconnected => Vec::new(),
            InitialConnection::FsNeatNoHidden | InitialConnection::FsNeatHidden
                if config.num_inputs == 0 =>
            {
                Vec::new()
            }
            InitialConnection::FsNeatNoHidden => {
                let i = -(rng.below(config.num_inputs) as NodeKey) - 1;
                config.output_keys().into_iter().map(|o| (i, o)).collect()
            }
            InitialConnection::FsNeatHidden => {
                let i = -(rng.below(config.num_inputs) as NodeKey) - 1;
                g.nodes.keys().map(|&o| (i, o)).collect()
            }
            InitialConnection::FullNoDirect => g.full_connections(config, false),
            InitialConnection::FullDirect => g.full_connections(config, true),
            InitialConnection::PartialNoDirect(f) | InitialConnection::PartialDirect(f) => {
                let direct = matches!(
                    config.initial_connection,
                    InitialConnection::PartialDirect(_)
                );
                let mut all = g.full_connections(config, direct);
                rng.shuffle(&mut all);
                let n = (all.len() as f64 * f).round_ties_even() as usize;
                all.truncate(n);
                all
            }
        };
        for key in pairs {
            g.connections
                .insert(key, ConnectionGene::new_random(key, config, rng));
        }
        g
    }

    /// neat-python's `compute_full_connections`, in its order.
    fn full_connections(&self, config: &GenomeConfig, direct: bool) -> Vec<ConnectionKey> {
        let hidden: Vec<NodeKey> = self
            .nodes
            .keys()
            .copied()
            .filter(|&k| !config.is_output(k))
            .collect();
        let outputs = config.output_keys();
        let inputs = config.input_keys();
        let mut pairs = Vec::new();
        if !hidden.is_empty() {
            for &i in &inputs {
                pairs.extend(hidden.iter().map(|&h| (i, h)));
            }
            for &h in &hidden {
                pairs.extend(outputs.iter().map(|&o| (h, o)));
            }
        }
        if direct || hidden.is_empty() {
            for &i in &inputs {
                pairs.extend(outputs.iter().map(|&o| (i, o)));
            }
        }
        if !config.feed_forward {
            pairs.extend(self.nodes.keys().map(|&n| (n, n)));
        }
        pairs
    }

    /// A child of two evaluated parents (0.92's `configure_crossover`): genes are those
    /// of the fitter parent (`parent2` on a tie); genes both have are crossed
    /// attribute-wise; genes only the other parent has are dropped.
    pub fn crossover(
        key: GenomeKey,
        genome1: &Genome,
        genome2: &Genome,
        rng: &mut NeatRng,
    ) -> Genome {
        let mut child = Genome::empty(key);
        child.become_child_of(key, genome1, genome2, rng);
        child
    }

    /// [`Genome::crossover`] into this genome, reusing its memory: afterwards it is the
    /// child with key `key`, nothing of its old genes or fitness left (reproduction
    /// breeds children into the genomes of the generation that died).
    pub fn become_child_of(
        &mut self,
        key: GenomeKey,
        genome1: &Genome,
        genome2: &Genome,
        rng: &mut NeatRng,
    ) {
        let f1 = genome1.fitness.unwrap_or(f64::NEG_INFINITY);
        let f2 = genome2.fitness.unwrap_or(f64::NEG_INFINITY);
        let (p1, p2) = if f1 > f2 {
            (genome1, genome2)
        } else {
            (genome2, genome1)
        };
        // Copy the fitter parent's genes (one sorted vector each), then cross the
        // homologous genes in place, walking both key-sorted vectors together. The room
        // is what the structural mutations that follow add at most: add node (one node,
        // two connections) and add connection (one).
        self.key = key;
        self.nodes.copy_from(&p1.nodes, 1);
        self.connections.copy_from(&p1.connections, 3);
        self.fitness = None;
        cross_homologous(
            &mut self.connections,
            &p2.connections,
            |c1, c2, rng| c1.crossover(c2, rng),
            rng,
        );
        cross_homologous(
            &mut self.nodes,
            &p2.nodes,
            |n1, n2, rng| n1.crossover(n2, rng),
            rng,
        );
    }

    /// neat-python's `mutate`: the structural phase (four independent trials, or one
    /// with `single_structural_mutation`), then every connection gene, then every node.
    pub fn mutate(&mut self, config: &GenomeConfig, indexer: &mut NodeIndexer, rng: &mut NeatRng) {
        if config.single_structural_mutation {
            let div = (config.node_add_prob
                + config.node_delete_prob
                + config.conn_add_prob
                + config.conn_delete_prob)
                .max(1.0);
            let r = rng.uniform();
            if r < config.node_add_prob / div {
                self.mutate_add_node(config, indexer, rng);
            } else if r < (config.node_add_prob + config.node_delete_prob) / div {
                self.mutate_delete_node(config, rng);
            } else if r
                < (config.node_add_prob + config.node_delete_prob + config.conn_add_prob) / div
            {
                self.mutate_add_connection(config, rng);
            } else if r
                < (config.node_add_prob
                    + config.node_delete_prob
                    + config.conn_add_prob
                    + config.conn_delete_prob)
                    / div
            {
                self.mutate_delete_connection(rng);
            }
        } else {
            if rng.uniform() < config.node_add_prob {
                self.mutate_add_node(config, indexer, rng);
            }
            if rng.uniform() < config.node_delete_prob {
                self.mutate_delete_node(config, rng);
            }
            if rng.uniform() < config.conn_add_prob {
                self.mutate_add_connection(config, rng);
            }
            if rng.uniform() < config.conn_delete_prob {
                self.mutate_delete_connection(rng);
            }
        }
        for c in self.connections.values_mut() {
            c.mutate(config, rng);
        }
        for n in self.nodes.values_mut() {
            n.mutate(config, rng);
        }
    }

    /// Splits a random connection (disabled ones included): a new node with init
    /// attributes, the old connection disabled, `in → new` with weight 1 and
    /// `new → out` with the old weight. Returns the new node's key.
    pub fn mutate_add_node(
        &mut self,
        config: &GenomeConfig,
        indexer: &mut NodeIndexer,
        rng: &mut NeatRng,
    ) -> Option<NodeKey> {
        if self.connections.is_empty() {
            if config.structural_mutation_surer() {
                self.mutate_add_connection(config, rng);
            }
            return None;
        }
        let idx = rng.below(self.connections.len());
        let (&split_key, _) = self.connections.get_index(idx).expect("index in range");
        let new_key = indexer.next_key();
        self.nodes
            .insert(new_key, NodeGene::new_random(new_key, config, rng));
        let split = self
            .connections
            .get_mut(&split_key)
            .expect("chosen key exists");
        split.enabled = false;
        let old_weight = split.weight;
        let (i, o) = split_key;
        self.add_connection(config, (i, new_key), 1.0, true, rng);
        self.add_connection(config, (new_key, o), old_weight, true, rng);
        Some(new_key)
    }

    /// neat-python's `add_connection`: init-draws the attributes (consuming the
    /// generator), then overwrites weight and enabled.
    fn add_connection(
        &mut self,
        config: &GenomeConfig,
        key: ConnectionKey,
        weight: f64,
        enabled: bool,
        rng: &mut NeatRng,
    ) {
        let mut c = ConnectionGene::new_random(key, config, rng);
        c.weight = weight;
        c.enabled = enabled;
        self.connections.insert(key, c);
    }

    /// 0.92's add-connection: target any node gene, source any node gene or input pin;
    /// an existing pair is re-enabled when "surer" is on; output→output and (with
    /// `feed_forward`) cycle-closing pairs are rejected. Returns the added key.
    pub fn mutate_add_connection(
        &mut self,
        config: &GenomeConfig,
        rng: &mut NeatRng,
    ) -> Option<ConnectionKey> {
        if self.nodes.is_empty() {
            return None;
        }
        let n_nodes = self.nodes.len();
        let (&out_node, _) = self
            .nodes
            .get_index(rng.below(n_nodes))
            .expect("index in range");
        let j = rng.below(n_nodes + config.num_inputs);
        let in_node = if j < n_nodes {
            *self.nodes.get_index(j).expect("index in range").0
        } else {
            -((j - n_nodes) as NodeKey) - 1
        };
        let key = (in_node, out_node);
        if let Some(existing) = self.connections.get_mut(&key) {
            if config.structural_mutation_surer() {
                existing.enabled = true;
            }
            return None;
        }
        if config.is_output(in_node) && config.is_output(out_node) {
            return None;
        }
        if config.feed_forward && self.creates_cycle(key) {
            return None;
        }
        self.connections
            .insert(key, ConnectionGene::new_random(key, config, rng));
        Some(key)
    }

    /// Deletes a random hidden node and every connection touching it.
    pub fn mutate_delete_node(
        &mut self,
        config: &GenomeConfig,
        rng: &mut NeatRng,
    ) -> Option<NodeKey> {
        // A uniform pick among the non-output nodes, as `choice` of their list (the same
        // draw), without building the list.
        let hidden = || self.nodes.keys().copied().filter(|&k| !config.is_output(k));
        let count = hidden().count();
        if count == 0 {
            return None;
        }
        let del = hidden().nth(rng.below(count)).expect("index below count");
        self.connections.retain(|&(a, b), _| a != del && b != del);
        self.nodes.remove(&del);
        Some(del)
    }

    /// Deletes a random connection (enabled or not).
    pub fn mutate_delete_connection(&mut self, rng: &mut NeatRng) -> Option<ConnectionKey> {
        if self.connections.is_empty() {
            return None;
        }
        let idx = rng.below(self.connections.len());
        let (&key, _) = self.connections.get_index(idx).expect("index in range");
        self.connections.remove(&key);
        Some(key)
    }

    /// Whether adding `(i, o)` would close a cycle over all connection genes (disabled
    /// ones included), as neat-python's `creates_cycle`.
    pub fn creates_cycle(&self, (i, o): ConnectionKey) -> bool {
        if i == o {
            return true;
        }
        // Breadth-first from `o`; the nodes reached so far are also the work list. Genomes
        // are small: a vector beats a set, and one per thread is reused (this runs for
        // half the children of every generation).
        thread_local! {
            static REACHED: RefCell<Vec<NodeKey>> = const { RefCell::new(Vec::new()) };
        }
        REACHED.with_borrow_mut(|reached| {
            reached.clear();
            reached.push(o);
            let mut next_unexplored = 0;
            while let Some(&n) = reached.get(next_unexplored) {
                next_unexplored += 1;
                for (&(_, next), _) in self
                    .connections
                    .range((n, NodeKey::MIN)..=(n, NodeKey::MAX))
                {
                    if next == i {
                        return true;
                    }
                    if !reached.contains(&next) {
                        reached.push(next);
                    }
                }
            }
            false
        })
    }

    /// The compatibility distance (neat-python's `distance`): node and connection
    /// parts, each `(Σ homologous gene distances + c_d · #disjoint) / max(count)`.
    pub fn distance(&self, other: &Genome, config: &GenomeConfig) -> f64 {
        let cd = config.compatibility_disjoint_coefficient;
        let mut node_distance = 0.0;
        if !self.nodes.is_empty() || !other.nodes.is_empty() {
            let (homologous, disjoint) =
                merge_join(&self.nodes, &other.nodes, |a, b| a.distance(b, config));
            let max = self.nodes.len().max(other.nodes.len()) as f64;
            node_distance = (homologous + cd * disjoint as f64) / max;
        }
        let mut connection_distance = 0.0;
        if !self.connections.is_empty() || !other.connections.is_empty() {
            let (homologous, disjoint) =
                merge_join(&self.connections, &other.connections, |a, b| {
                    a.distance(b, config)
                });
            let max = self.connections.len().max(other.connections.len()) as f64;
            connection_distance = (homologous + cd * disjoint as f64) / max;
        }
        node_distance + connection_distance
    }

    /// `(number of node genes, number of enabled connections)`, as neat-python's `size`.
    pub fn size(&self) -> (usize, usize) {
        (
            self.nodes.len(),
            self.connections.values().filter(|c| c.enabled).count(),
        )
    }

    /// Checks that the genome fits `config`: outputs present, keys consistent, every
    /// connection between known nodes and never into an input, acyclic when
    /// `feed_forward`, and every attribute within its `[min, max]`.
    pub fn validate(&self, config: &GenomeConfig) -> Result<(), GenomeError> {
        let genome = self.key;
        for o in config.output_keys() {
            if !self.nodes.contains_key(&o) {
                return Err(GenomeError::MissingOutput { genome, node: o });
            }
        }
        for (&k, n) in &self.nodes {
            if k < 0 {
                return Err(GenomeError::InputAsNodeGene { genome, node: k });
            }
            if n.key != k {
                return Err(GenomeError::NodeKeyMismatch {
                    genome,
                    stored: k,
                    actual: n.key,
                });
            }
            check_bounds(genome, &format!("node {k} bias"), n.bias, &config.bias)?;
            check_bounds(
                genome,
                &format!("node {k} response"),
                n.response,
                &config.response,
            )?;
        }
        for (&key, c) in &self.connections {
            if c.key != key {
                return Err(GenomeError::ConnectionKeyMismatch {
                    genome,
                    stored: key,
                    key: c.key,
                });
            }
            let (a, b) = key;
            if !(config.is_input(a) || self.nodes.contains_key(&a)) {
                return Err(GenomeError::DanglingConnection {
                    genome,
                    key,
                    node: a,
                });
            }
            if !self.nodes.contains_key(&b) {
                return Err(GenomeError::DanglingConnection {
                    genome,
                    key,
                    node: b,
                });
            }
            check_bounds(
                genome,
                &format!("connection {key:?} weight"),
                c.weight,
                &config.weight,
            )?;
        }
        if config.feed_forward {
            let mut g = Genome::empty(genome);
            for &key in self.connections.keys() {
                if g.creates_cycle(key) {
                    return Err(GenomeError::Cycle { genome, key });
                }
                g.connections.insert(key, self.connections[&key]);
            }
        }
        Ok(())
    }
}

fn check_bounds(
    genome: GenomeKey,
    what: &str,
    value: f64,
    c: &crate::attributes::FloatAttributeConfig,
) -> Result<(), GenomeError> {
    if value >= c.min_value && value <= c.max_value {
        Ok(())
    } else {
        Err(GenomeError::OutOfBounds {
            genome,
            what: what.to_string(),
            value,
            min: c.min_value,
            max: c.max_value,
        })
    }
}

/// Replaces every gene of `mine` whose key `theirs` also has by `cross(mine, theirs)`,
/// in key order (the order of the random draws).
fn cross_homologous<K: Ord, V>(
    mine: &mut GeneMap<K, V>,
    theirs: &GeneMap<K, V>,
    cross: impl Fn(&V, &V, &mut NeatRng) -> V,
    rng: &mut NeatRng,
) {
    let mut theirs = theirs.as_slice();
    for (k, v) in mine.iter_mut() {
        while let [(ko, _), rest @ ..] = theirs
            && ko < k
        {
            theirs = rest;
        }
        if let [(ko, vo), rest @ ..] = theirs
            && ko == k
        {
            *v = cross(v, vo, rng);
            theirs = rest;
        }
    }
}

/// Walks two key-sorted maps together: the sum of `f` over shared keys and the number
/// of keys present in only one map.
fn merge_join<K: Ord, V>(
    a: &GeneMap<K, V>,
    b: &GeneMap<K, V>,
    f: impl Fn(&V, &V) -> f64,
) -> (f64, usize) {
    let mut ia = a.iter().peekable();
    let mut ib = b.iter().peekable();
    let mut sum = 0.0;
    let mut disjoint = 0;
    loop {
        match (ia.peek(), ib.peek()) {
            (Some((ka, va)), Some((kb, vb))) => match ka.cmp(kb) {
                std::cmp::Ordering::Less => {
                    disjoint += 1;
                    ia.next();
                }
                std::cmp::Ordering::Greater => {
                    disjoint += 1;
                    ib.next();
                }
                std::cmp::Ordering::Equal => {
                    sum += f(va, vb);
                    ia.next();
                    ib.next();
                }
            },
            (Some(_), None) => {
                disjoint += 1;
                ia.next();
            }
            (None, Some(_)) => {
                disjoint += 1;
                ib.next();
            }
            (None, None) => return (sum, disjoint),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::activations::Activation;
    use crate::aggregations::Aggregation;
    use crate::config::Config;

    fn node(key: NodeKey, bias: f64) -> NodeGene {
        NodeGene {
            key,
            bias,
            response: 1.0,
            activation: Activation::Sigmoid,
            aggregation: Aggregation::Sum,
        }
    }

    fn conn(a: NodeKey, b: NodeKey, w: f64) -> ConnectionGene {
        ConnectionGene {
            key: (a, b),
            weight: w,
            enabled: true,
        }
    }

    fn genome(key: GenomeKey, nodes: &[NodeGene], conns: &[ConnectionGene]) -> Genome {
        Genome {
            key,
            nodes: nodes.iter().map(|n| (n.key, *n)).collect(),
            connections: conns.iter().map(|c| (c.key, *c)).collect(),
            fitness: None,
        }
    }

    #[test]
    fn distance_hand_computed() {
        let c = Config::xor().genome; // c_d = 1, c_w = 0.5
        let a = genome(1, &[node(0, 0.0)], &[conn(-1, 0, 1.0), conn(-2, 0, 1.0)]);
        let b = genome(
            2,
            &[node(0, 1.0), node(3, 0.0)],
            &[conn(-1, 0, 0.0), conn(-1, 3, 1.0), conn(3, 0, 1.0)],
        );
        // nodes: shared 0 → 0.5·1 = 0.5; disjoint {3} → 1; / max(1, 2) = 0.75
        // conns: shared (-1,0) → 0.5·1 = 0.5; disjoint (-2,0),(-1,3),(3,0) → 3; / 3 = 3.5/3
        let expected = 0.75 + 3.5 / 3.0;
        assert!((a.distance(&b, &c) - expected).abs() < 1e-12);
        assert!((b.distance(&a, &c) - expected).abs() < 1e-12, "symmetric");
        assert_eq!(a.distance(&a, &c), 0.0);
    }

    #[test]
    fn initial_connection_modes_hand_counted() {
        let mut rng = NeatRng::seed_from_u64(0);
        let mut cfg = Config::thesis_neat().genome; // 12 in, 2 out
        let count = |cfg: &GenomeConfig, rng: &mut NeatRng| {
            let mut ix = NodeIndexer::new(cfg);
            Genome::new_initial(1, cfg, &mut ix, rng).connections.len()
        };
        assert_eq!(count(&cfg, &mut rng), 24);
        cfg.num_hidden = 3;
        cfg.initial_connection = InitialConnection::FullDirect;
        assert_eq!(count(&cfg, &mut rng), 12 * 3 + 3 * 2 + 24);
        cfg.initial_connection = InitialConnection::FullNoDirect;
        assert_eq!(count(&cfg, &mut rng), 12 * 3 + 3 * 2);
        cfg.initial_connection = InitialConnection::PartialNoDirect(0.5);
        assert_eq!(count(&cfg, &mut rng), 21);
        cfg.initial_connection = InitialConnection::PartialDirect(0.25);
        assert_eq!(
            count(&cfg, &mut rng),
            16,
            "66 · 0.25 = 16.5 rounds half to even"
        );
        cfg.initial_connection = InitialConnection::FsNeatNoHidden;
        assert_eq!(count(&cfg, &mut rng), 2);
        cfg.initial_connection = InitialConnection::FsNeatHidden;
        assert_eq!(count(&cfg, &mut rng), 5);
        cfg.initial_connection = InitialConnection::Unconnected;
        assert_eq!(count(&cfg, &mut rng), 0);
        cfg.feed_forward = false;
        cfg.initial_connection = InitialConnection::FullNoDirect;
        assert_eq!(
            count(&cfg, &mut rng),
            12 * 3 + 3 * 2 + 5,
            "self-loops when recurrent"
        );
    }

    #[test]
    fn hidden_nodes_get_fresh_keys_per_genome() {
        let mut rng = NeatRng::seed_from_u64(0);
        let mut cfg = Config::xor().genome;
        cfg.num_hidden = 2;
        let mut ix = NodeIndexer::new(&cfg);
        let g1 = Genome::new_initial(1, &cfg, &mut ix, &mut rng);
        let g2 = Genome::new_initial(2, &cfg, &mut ix, &mut rng);
        assert_eq!(g1.nodes.keys().copied().collect::<Vec<_>>(), vec![0, 1, 2]);
        assert_eq!(g2.nodes.keys().copied().collect::<Vec<_>>(), vec![0, 3, 4]);
    }

    #[test]
    fn add_node_splits_a_connection() {
        let mut rng = NeatRng::seed_from_u64(1);
        let cfg = Config::xor().genome;
        let mut ix = NodeIndexer::new(&cfg);
        let mut g = genome(1, &[node(0, 0.0)], &[conn(-1, 0, 0.7)]);
        let k = g.mutate_add_node(&cfg, &mut ix, &mut rng).unwrap();
        assert_eq!(k, 1);
        assert!(!g.connections[&(-1, 0)].enabled);
        assert_eq!(g.connections[&(-1, 1)].weight, 1.0);
        assert_eq!(g.connections[&(1, 0)].weight, 0.7);
        assert!(g.connections[&(1, 0)].enabled);
        g.validate(&cfg).unwrap();
    }

    #[test]
    fn add_connection_never_makes_cycles_or_output_pairs() {
        let mut rng = NeatRng::seed_from_u64(2);
        let mut cfg = Config::thesis_neat().genome;
        cfg.initial_connection = InitialConnection::Unconnected;
        let mut ix = NodeIndexer::new(&cfg);
        let mut g = Genome::new_initial(1, &cfg, &mut ix, &mut rng);
        for _ in 0..30 {
            g.mutate_add_node(&cfg, &mut ix, &mut rng);
            g.mutate_add_connection(&cfg, &mut rng);
        }
        for _ in 0..500 {
            if let Some((a, b)) = g.mutate_add_connection(&cfg, &mut rng) {
                assert!(!(cfg.is_output(a) && cfg.is_output(b)));
            }
        }
        g.validate(&cfg).unwrap();
    }

    #[test]
    fn delete_node_removes_its_connections_and_keeps_outputs() {
        let mut rng = NeatRng::seed_from_u64(3);
        let cfg = Config::xor().genome;
        let mut g = genome(
            1,
            &[node(0, 0.0), node(5, 0.0)],
            &[conn(-1, 5, 1.0), conn(5, 0, 1.0), conn(-2, 0, 1.0)],
        );
        assert_eq!(g.mutate_delete_node(&cfg, &mut rng), Some(5));
        assert_eq!(
            g.connections.keys().copied().collect::<Vec<_>>(),
            vec![(-2, 0)]
        );
        assert_eq!(
            g.mutate_delete_node(&cfg, &mut rng),
            None,
            "outputs are never deleted"
        );
        assert_eq!(g.mutate_delete_connection(&mut rng), Some((-2, 0)));
        assert_eq!(g.mutate_delete_connection(&mut rng), None);
    }

    #[test]
    fn crossover_keeps_the_fitter_parents_genes() {
        let mut rng = NeatRng::seed_from_u64(4);
        let mut a = genome(
            1,
            &[node(0, 0.0), node(3, 0.0)],
            &[conn(-1, 3, 1.0), conn(3, 0, 1.0)],
        );
        let mut b = genome(
            2,
            &[node(0, 1.0), node(4, 0.0)],
            &[conn(-1, 4, 1.0), conn(4, 0, 1.0), conn(3, 0, 2.0)],
        );
        a.fitness = Some(2.0);
        b.fitness = Some(1.0);
        let child = Genome::crossover(9, &a, &b, &mut rng);
        assert_eq!(child.key, 9);
        assert_eq!(child.nodes.keys().copied().collect::<Vec<_>>(), vec![0, 3]);
        assert_eq!(
            child.connections.keys().copied().collect::<Vec<_>>(),
            vec![(-1, 3), (3, 0)]
        );
        let w = child.connections[&(3, 0)].weight;
        assert!(w == 1.0 || w == 2.0);
        // On a tie the second parent is the fitter one.
        b.fitness = Some(2.0);
        let child = Genome::crossover(10, &a, &b, &mut rng);
        assert_eq!(child.nodes.keys().copied().collect::<Vec<_>>(), vec![0, 4]);
    }

    #[test]
    fn a_child_bred_into_a_dead_genome_is_the_same_child() {
        let mut a = genome(
            1,
            &[node(0, 0.5), node(3, 0.1)],
            &[conn(-1, 3, 1.0), conn(3, 0, 0.3)],
        );
        let mut b = genome(
            2,
            &[node(0, 1.0), node(3, 0.2)],
            &[conn(-1, 3, -1.0), conn(3, 0, 2.0)],
        );
        a.fitness = Some(2.0);
        b.fitness = Some(1.0);
        // A dead genome with another key, other genes, more of them, and a fitness.
        let mut dead = genome(
            99,
            &[node(0, 9.0), node(5, 9.0), node(6, 9.0)],
            &[
                conn(-1, 5, 9.0),
                conn(5, 6, 9.0),
                conn(6, 0, 9.0),
                conn(-2, 0, 9.0),
            ],
        );
        dead.fitness = Some(5.0);
        for seed in 0..20 {
            let fresh = Genome::crossover(7, &a, &b, &mut NeatRng::seed_from_u64(seed));
            let mut reused = dead.clone();
            reused.become_child_of(7, &a, &b, &mut NeatRng::seed_from_u64(seed));
            assert_eq!(reused, fresh);
        }
    }

    #[test]
    fn validate_catches_bad_genomes() {
        let cfg = Config::xor().genome;
        let g = genome(1, &[], &[]);
        assert!(matches!(
            g.validate(&cfg),
            Err(GenomeError::MissingOutput { .. })
        ));
        let g = genome(1, &[node(0, 0.0)], &[conn(-9, 0, 1.0)]);
        assert!(matches!(
            g.validate(&cfg),
            Err(GenomeError::DanglingConnection { .. })
        ));
        let g = genome(
            1,
            &[node(0, 0.0), node(2, 0.0)],
            &[conn(0, 2, 1.0), conn(2, 0, 1.0)],
        );
        assert!(matches!(g.validate(&cfg), Err(GenomeError::Cycle { .. })));
        let g = genome(1, &[node(0, 99.0)], &[]);
        assert!(matches!(
            g.validate(&cfg),
            Err(GenomeError::OutOfBounds { .. })
        ));
    }
}
