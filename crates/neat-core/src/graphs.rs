//! Directed-graph helpers over connection keys, as neat-python's `graphs.py`:
//! cycle test, the nodes an output needs, and the evaluation layers of a
//! feed-forward network (also what a layered converter, e.g. to burn, should use).

use std::collections::{BTreeMap, BTreeSet};

use crate::genes::{ConnectionKey, NodeKey};

/// Whether adding `test = (i, o)` to `connections` would create a cycle: true if
/// `i == o` or `i` is reachable from `o` along `connections`.
pub fn creates_cycle(connections: &[ConnectionKey], test: ConnectionKey) -> bool {
    let (i, o) = test;
    if i == o {
        return true;
    }
    let mut out_edges: BTreeMap<NodeKey, Vec<NodeKey>> = BTreeMap::new();
    for &(a, b) in connections {
        out_edges.entry(a).or_default().push(b);
    }
    let mut visited = BTreeSet::from([o]);
    let mut stack = vec![o];
    while let Some(n) = stack.pop() {
        for &next in out_edges.get(&n).into_iter().flatten() {
            if next == i {
                return true;
            }
            if visited.insert(next) {
                stack.push(next);
            }
        }
    }
    false
}

/// The non-input nodes whose value reaches an output along `connections` (outputs
/// included). Nodes with no path to an output are not needed and are pruned.
pub fn required_for_output(
    inputs: &[NodeKey],
    outputs: &[NodeKey],
    connections: &[ConnectionKey],
) -> BTreeSet<NodeKey> {
    let input_set: BTreeSet<NodeKey> = inputs.iter().copied().collect();
    let mut in_edges: BTreeMap<NodeKey, Vec<NodeKey>> = BTreeMap::new();
    for &(a, b) in connections {
        in_edges.entry(b).or_default().push(a);
    }
    let mut required: BTreeSet<NodeKey> = outputs.iter().copied().collect();
    let mut stack: Vec<NodeKey> = outputs.to_vec();
    while let Some(n) = stack.pop() {
        for &src in in_edges.get(&n).into_iter().flatten() {
            if !input_set.contains(&src) && required.insert(src) {
                stack.push(src);
            }
        }
    }
    required
}

/// The layers in which the required nodes can be evaluated, each sorted by key.
///
/// neat-python 2.0's rule (the fix of neat-python issue #255): required nodes with no
/// incoming connection are "bias neurons" and form the first layer (they output
/// `act(bias)`); then each layer holds the required nodes all of whose sources are
/// inputs or in earlier layers. 0.92 instead never evaluated such nodes nor anything
/// depending on them, leaving outputs stuck at 0 ([`crate::OrphanNodes::Skip`], which only
/// [`crate::FeedForwardNetwork`] follows). Nodes on a cycle are never placed.
pub fn feed_forward_layers(
    inputs: &[NodeKey],
    outputs: &[NodeKey],
    connections: &[ConnectionKey],
) -> Vec<Vec<NodeKey>> {
    let required = required_for_output(inputs, outputs, connections);
    let mut sources: BTreeMap<NodeKey, Vec<NodeKey>> = BTreeMap::new();
    for &(a, b) in connections {
        sources.entry(b).or_default().push(a);
    }
    let mut ready: BTreeSet<NodeKey> = inputs.iter().copied().collect();
    let mut layers = Vec::new();
    let bias_neurons: Vec<NodeKey> = required
        .iter()
        .copied()
        .filter(|n| !sources.contains_key(n))
        .collect();
    if !bias_neurons.is_empty() {
        ready.extend(bias_neurons.iter().copied());
        layers.push(bias_neurons);
    }
    let mut pending: BTreeSet<NodeKey> = required.difference(&ready).copied().collect();
    loop {
        let layer: Vec<NodeKey> = pending
            .iter()
            .copied()
            .filter(|n| sources[n].iter().all(|s| ready.contains(s)))
            .collect();
        if layer.is_empty() {
            break;
        }
        for n in &layer {
            pending.remove(n);
            ready.insert(*n);
        }
        layers.push(layer);
    }
    layers
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycles() {
        let c = [(-1, 2), (2, 3), (3, 0)];
        assert!(creates_cycle(&c, (0, 2)));
        assert!(creates_cycle(&c, (3, 2)));
        assert!(creates_cycle(&c, (5, 5)));
        assert!(!creates_cycle(&c, (2, 0)));
        assert!(!creates_cycle(&c, (-1, 3)));
    }

    #[test]
    fn required_prunes_dead_ends_and_keeps_sourceless_feeders() {
        // 4 feeds nothing useful; 5 has no inputs but feeds output 0.
        let c = [(-1, 2), (2, 0), (-2, 4), (5, 0), (-1, 1)];
        let r = required_for_output(&[-1, -2], &[0, 1], &c);
        assert_eq!(r, BTreeSet::from([0, 1, 2, 5]));
    }

    #[test]
    fn layers_hand_computed() {
        let inputs = [-1, -2];
        let c = [(-1, 2), (-2, 2), (2, 3), (-1, 3), (3, 0), (2, 0), (-2, 1)];
        assert_eq!(
            feed_forward_layers(&inputs, &[0, 1], &c),
            vec![vec![1, 2], vec![3], vec![0]]
        );
    }

    #[test]
    fn orphan_nodes_become_a_bias_layer() {
        // Output 1 has no inputs; hidden 7 has none but feeds output 0 (issue #255).
        let c = [(-1, 0), (7, 0)];
        assert_eq!(
            feed_forward_layers(&[-1], &[0, 1], &c),
            vec![vec![1, 7], vec![0]]
        );
    }
}
