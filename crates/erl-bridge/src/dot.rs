//! The converted structure in words and as Graphviz DOT (the thesis's Figure 21):
//! one rank per layer, proxies drawn as dashed boxes and numbered from 1000 as in
//! the thesis, links labelled with their weights (a proxy's link is its frozen 1).

use std::fmt::Write;

use neat_core::{Genome, NodeKey};

use crate::layering::{Layering, Unit};

/// Display ids of the proxies, in layer then column order: 1000, 1001, … (or above
/// the largest node key if that is 1000 or more).
fn proxy_ids(layering: &Layering, genome: &Genome) -> Vec<Vec<Option<i64>>> {
    let max_key = genome.nodes.keys().copied().max().unwrap_or(0);
    let mut next = 1000.max(max_key + 1);
    layering
        .layers()
        .iter()
        .map(|units| {
            units
                .iter()
                .map(|u| {
                    u.is_proxy().then(|| {
                        next += 1;
                        next - 1
                    })
                })
                .collect()
        })
        .collect()
}

fn node_name(k: NodeKey) -> String {
    if k < 0 {
        format!("input {k}")
    } else {
        format!("node {k}")
    }
}

/// A few lines saying what the converted network is: layer widths, which columns are
/// genome nodes and which are proxies (and what they carry), and parameter counts.
pub fn describe(layering: &Layering, genome: &Genome) -> String {
    let ids = proxy_ids(layering, genome);
    let layers = layering.layers();
    let mut s = String::new();
    let widths: Vec<String> = layers.iter().map(|l| l.len().to_string()).collect();
    let _ = writeln!(
        s,
        "{} inputs, {} hidden layer(s), {} outputs; widths {}; {} proxies.",
        layers[0].len(),
        layering.depth() - 1,
        layers[layering.depth()].len(),
        widths.join(" → "),
        layering.proxy_count()
    );
    for (l, units) in layers.iter().enumerate().skip(1) {
        let kind = if l == layering.depth() {
            "output layer"
        } else {
            "hidden layer"
        };
        let nodes: Vec<String> = units
            .iter()
            .filter(|u| !u.is_proxy())
            .map(|u| u.origin().to_string())
            .collect();
        let proxies: Vec<String> = units
            .iter()
            .zip(&ids[l])
            .filter_map(|(u, id)| id.map(|id| format!("{id} (carries {})", node_name(u.origin()))))
            .collect();
        let _ = write!(
            s,
            "Layer {l} ({kind}, {} columns): nodes [{}]",
            units.len(),
            nodes.join(", ")
        );
        if !proxies.is_empty() {
            let _ = write!(s, ", proxies [{}]", proxies.join(", "));
        }
        s.push_str(".\n");
    }
    let p = layering.parameter_count();
    let _ = writeln!(
        s,
        "Parameters: {} connection weights + {} node biases = {} trainable ({} dense entries).",
        p.connection_weights,
        p.node_biases,
        p.trainable(),
        p.dense
    );
    s
}

/// The layered network as a DOT digraph; weights are read from `genome` (pass
/// `actor.to_genome()` to draw trained weights).
pub fn to_dot(layering: &Layering, genome: &Genome) -> String {
    let ids = proxy_ids(layering, genome);
    let id = |l: usize, col: usize| -> String {
        match layering.layers()[l][col] {
            Unit::Node(k) => format!("n{k}").replace('-', "m"),
            Unit::Proxy(_) => format!("p{}", ids[l][col].unwrap_or_default()),
        }
    };
    let mut s = String::from("digraph converted {\n  rankdir=LR;\n  node [fontsize=10];\n");
    let depth = layering.depth();
    for (l, units) in layering.layers().iter().enumerate() {
        let _ = writeln!(s, "  subgraph layer{l} {{\n    rank=same;");
        for (col, &u) in units.iter().enumerate() {
            let (label, style) = match u {
                Unit::Node(k) if l == 0 => (
                    k.to_string(),
                    "shape=box, style=filled, fillcolor=lightgray",
                ),
                Unit::Node(k) if l == depth => (
                    k.to_string(),
                    "shape=circle, style=filled, fillcolor=lightblue",
                ),
                Unit::Node(k) => (k.to_string(), "shape=circle"),
                Unit::Proxy(o) => (
                    format!("{}\\nproxy of {o}", ids[l][col].unwrap_or_default()),
                    "shape=box, style=dashed",
                ),
            };
            let _ = writeln!(s, "    {} [label=\"{label}\", {style}];", id(l, col));
        }
        s.push_str("  }\n");
    }
    let layers = layering.layers();
    for (l, units) in layers.iter().enumerate().skip(1) {
        for (col, &u) in units.iter().enumerate() {
            match u {
                Unit::Proxy(o) => {
                    let from = layering.carrier(l - 1, o).unwrap_or_default();
                    let _ = writeln!(
                        s,
                        "  {} -> {} [style=dashed, label=\"1\"];",
                        id(l - 1, from),
                        id(l, col)
                    );
                }
                Unit::Node(t) => {
                    for &(src, dst) in layering.edges() {
                        if dst != t {
                            continue;
                        }
                        let from = layering.carrier(l - 1, src).unwrap_or_default();
                        let w = genome
                            .connections
                            .get(&(src, dst))
                            .map_or(0.0, |c| c.weight);
                        let color = if w >= 0.0 { "darkgreen" } else { "red" };
                        let _ = writeln!(
                            s,
                            "  {} -> {} [color={color}, label=\"{w:.3}\"];",
                            id(l - 1, from),
                            id(l, col)
                        );
                    }
                }
            }
        }
    }
    s.push_str("}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use neat_core::{Activation, Aggregation, ConnectionGene, NodeGene};

    fn genome(nodes: &[NodeKey], conns: &[(NodeKey, NodeKey, f64)]) -> Genome {
        let mut g = Genome::empty(1);
        for &k in nodes {
            g.nodes.insert(
                k,
                NodeGene {
                    key: k,
                    bias: 0.0,
                    response: 1.0,
                    activation: Activation::Tanh,
                    aggregation: Aggregation::Sum,
                },
            );
        }
        for &(a, b, w) in conns {
            g.connections.insert(
                (a, b),
                ConnectionGene {
                    key: (a, b),
                    weight: w,
                    enabled: true,
                },
            );
        }
        g
    }

    #[test]
    fn proxies_are_numbered_from_1000_and_drawn_dashed() {
        let g = genome(
            &[0, 7],
            &[(-1, 7, 0.5), (7, 0, 0.5), (-2, 0, 0.5), (-1, 0, 0.5)],
        );
        let l = Layering::from_connections(
            &[-1, -2],
            &[0],
            &g.connections.keys().copied().collect::<Vec<_>>(),
        )
        .unwrap();
        let dot = to_dot(&l, &g);
        assert!(
            dot.contains("p1000 [label=\"1000\\nproxy of -2\", shape=box, style=dashed]"),
            "{dot}"
        );
        assert!(dot.contains("p1001 [label=\"1001\\nproxy of -1\""), "{dot}");
        assert!(dot.contains("nm1 -> p1001 [style=dashed"), "{dot}");
        assert!(
            dot.contains("n7 -> n0 [color=darkgreen, label=\"0.500\"]"),
            "{dot}"
        );
        let text = describe(&l, &g);
        assert!(text.contains("widths 2 → 3 → 1; 2 proxies"), "{text}");
        assert!(
            text.contains("proxies [1000 (carries input -2), 1001 (carries input -1)]"),
            "{text}"
        );
    }
}
