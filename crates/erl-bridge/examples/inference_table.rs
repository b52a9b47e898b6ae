//! Batch-1 inference latency table (median of 31 runs of 2000 calls each), the same
//! contenders as `benches/inference.rs`, without criterion:
//!
//! `cargo run -p erl-bridge --example inference_table`

mod thesis_genome;
use thesis_genome::thesis_shaped_genome;

use std::hint::black_box;
use std::time::Instant;

use burn::tensor::{Device, Tensor, TensorData};
use ddpg_burn::{Actor, FrozenActor, MlpActor, seeded};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, FeedForwardNetwork};

const OBS: usize = 12;
const ACT: usize = 2;

/// Median nanoseconds per call of `f`.
fn median_ns(mut f: impl FnMut()) -> f64 {
    let calls = 2000;
    for _ in 0..calls {
        f();
    }
    let mut samples: Vec<f64> = (0..31)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..calls {
                f();
            }
            t.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

const USAGE: &str = "\
Batch-1 inference latency table (median of 31 runs of 2000 calls each): the converted
thesis-sized genome as a burn GenomeActor, its frozen twin and neat-core's network,
against ddpg-burn's MlpActor and FrozenMlp.

usage: cargo run -p erl-bridge --release --example inference_table";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let obs: Vec<f32> = (0..OBS).map(|i| (i as f32 * 0.37).sin()).collect();
    let obs64: Vec<f64> = obs.iter().map(|&x| f64::from(x)).collect();
    let device = Device::flex();
    let config = Config::thesis_erl();
    let genome = thesis_shaped_genome();
    let actor =
        GenomeActor::from_genome(&genome, &config.genome, ConvertOptions::default(), &device)
            .unwrap();
    let mut frozen = actor.to_frozen();
    let mut net = FeedForwardNetwork::create(&genome, &config).unwrap();
    let mlp = MlpActor::new(OBS, [150, 300], ACT, &mut seeded(0, 0), &device);
    let mut frozen_mlp = MlpActor::freeze(&mlp);
    let (mut out, mut out64) = ([0.0f32; ACT], [0.0f64; ACT]);

    let rows = [
        (
            "GenomeActor, burn flex",
            median_ns(|| {
                let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
                black_box(actor.forward(x).into_data().try_to_vec::<f32>().unwrap());
            }),
        ),
        (
            "GenomeActor, frozen",
            median_ns(|| {
                frozen.act(black_box(&obs), &mut out);
                black_box(out);
            }),
        ),
        (
            "neat-core FeedForwardNetwork (f64)",
            median_ns(|| {
                net.activate(black_box(&obs64), &mut out64).unwrap();
                black_box(out64);
            }),
        ),
        (
            "MlpActor 150/300, burn flex",
            median_ns(|| {
                let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
                black_box(mlp.forward(x).into_data().try_to_vec::<f32>().unwrap());
            }),
        ),
        (
            "FrozenMlp 150/300",
            median_ns(|| {
                frozen_mlp.act(black_box(&obs), &mut out);
                black_box(out);
            }),
        ),
    ];
    let base = rows[2].1;
    println!("| contender (batch 1) | median ns/call | × neat-core network |");
    println!("| --- | ---: | ---: |");
    for (name, ns) in rows {
        println!("| {name} | {ns:.0} | {:.2} |", ns / base);
    }
}
