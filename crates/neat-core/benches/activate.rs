//! Network activation for a 12-input/2-output genome (the thesis's shape): direct
//! 12→2 (24 connections) and with 10 hidden nodes and 40 connections. The same genomes
//! are built by benches/peers/neat/bench_neat_python.py.
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use neat_core::genes::{ConnectionGene, NodeGene};
use neat_core::{Activation, Aggregation, Config, FeedForwardNetwork, Genome, NodeKey};

fn node(key: NodeKey) -> NodeGene {
    NodeGene {
        key,
        bias: 0.1 * key as f64,
        response: 1.0,
        activation: Activation::Tanh,
        aggregation: Aggregation::Sum,
    }
}

fn add(g: &mut Genome, a: NodeKey, b: NodeKey) {
    let weight = ((a * 7 + b * 13) % 11) as f64 / 11.0 - 0.5;
    g.connections.insert(
        (a, b),
        ConnectionGene {
            key: (a, b),
            weight,
            enabled: true,
        },
    );
}

/// Every input to both outputs.
pub fn direct_genome() -> Genome {
    let mut g = Genome::empty(1);
    for o in 0..2 {
        g.nodes.insert(o, node(o));
        for i in 1..=12 {
            add(&mut g, -i, o);
        }
    }
    g
}

/// Hidden nodes 2..=11: each fed by two inputs (20), each feeding one output (10),
/// five hidden→hidden links (5) and five direct input→output links (5): 40 in all.
pub fn hidden_genome() -> Genome {
    let mut g = Genome::empty(2);
    for o in 0..2 {
        g.nodes.insert(o, node(o));
    }
    for i in 0..10 {
        let h = 2 + i;
        g.nodes.insert(h, node(h));
        add(&mut g, -1 - (i % 12), h);
        add(&mut g, -1 - ((i + 5) % 12), h);
        add(&mut g, h, i % 2);
        if i < 5 {
            add(&mut g, h, h + 5);
        }
    }
    for i in 0..5 {
        add(&mut g, -1 - (i + 7), i % 2);
    }
    g
}

fn bench(c: &mut Criterion) {
    let config = Config::thesis_neat();
    let inputs: Vec<f64> = (0..12).map(|i| (i as f64 * 0.37).sin()).collect();
    for (name, genome, links) in [
        ("direct_12x2", direct_genome(), 24),
        ("hidden10_conn40", hidden_genome(), 40),
    ] {
        let mut net = FeedForwardNetwork::create(&genome, &config).unwrap();
        assert_eq!(net.num_links(), links);
        let mut out = [0.0; 2];
        c.bench_function(&format!("activate/{name}"), |b| {
            b.iter(|| {
                net.activate(black_box(&inputs), &mut out).unwrap();
                black_box(out)
            })
        });
        // The same network with identity activations: the evaluation's own cost, without
        // libm's `tanh` (which neat-python's formula needs once per node).
        let mut linear = genome.clone();
        for n in linear.nodes.values_mut() {
            n.activation = Activation::Identity;
        }
        let mut net = FeedForwardNetwork::create(&linear, &config).unwrap();
        c.bench_function(&format!("activate_identity/{name}"), |b| {
            b.iter(|| {
                net.activate(black_box(&inputs), &mut out).unwrap();
                black_box(out)
            })
        });
        // The activation alone, as many calls as the network makes (one per node): ours
        // and libm's `tanh` (what it replaced), back to back.
        let nodes = net.evaluation_order().count();
        let zs: Vec<f64> = (0..nodes).map(|i| (i as f64 * 0.61).sin()).collect();
        c.bench_function(&format!("tanh_calls/{name}"), |b| {
            b.iter(|| {
                black_box(&zs)
                    .iter()
                    .map(|&z| Activation::Tanh.apply(z))
                    .sum::<f64>()
            })
        });
        c.bench_function(&format!("libm_tanh_calls/{name}"), |b| {
            b.iter(|| {
                black_box(&zs)
                    .iter()
                    .map(|&z| (2.5 * z).clamp(-60.0, 60.0).tanh())
                    .sum::<f64>()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
