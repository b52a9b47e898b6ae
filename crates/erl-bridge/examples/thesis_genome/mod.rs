//! A genome shaped like the thesis's Figure 20 evolved ERL genome, shared by the examples,
//! the benches and the tests (`#[path]`-included there; not part of the library's API): 12 inputs and 2 outputs, three hidden nodes (116, 65, 75) between ten of
//! the inputs and the outputs, and inputs −1 and −2 wired straight to the outputs, so
//! that conversion gives one hidden layer of 5 columns, 2 of them proxies (Figure 21).

use neat_core::{Activation, Aggregation, ConnectionGene, Genome, NodeGene, NodeKey};

/// The Figure-21-sized genome (weights and biases fixed, tanh everywhere, sum aggregation).
pub fn thesis_shaped_genome() -> Genome {
    let mut g = Genome::empty(1);
    for (k, bias) in [(0, 0.1), (1, -0.2), (116, 0.3), (65, -0.1), (75, 0.05)] {
        g.nodes.insert(
            k,
            NodeGene {
                key: k,
                bias,
                response: 1.0,
                activation: Activation::Tanh,
                aggregation: Aggregation::Sum,
            },
        );
    }
    let mut link = |a: NodeKey, b: NodeKey, weight: f64| {
        g.connections.insert(
            (a, b),
            ConnectionGene {
                key: (a, b),
                weight,
                enabled: true,
            },
        );
    };
    for i in 3..=12 {
        link(-i, [116, 65, 75][(i % 3) as usize], 0.1 * (i as f64) - 0.65);
    }
    link(116, 0, 1.2);
    link(65, 1, -0.9);
    link(75, 1, 0.5);
    link(-1, 0, 0.8);
    link(-2, 1, -0.4);
    g
}
