//! Batch-1 inference latency: the thesis-sized converted genome (12 inputs, one hidden
//! layer of 5 with 2 proxies, 2 outputs) as a burn `GenomeActor`, its frozen path and
//! neat-core's network, against ddpg-burn's 12→150→300→2 `MlpActor` and `FrozenMlp`.
//!
//! `cargo bench -p erl-bridge --bench inference`

#[path = "../examples/thesis_genome/mod.rs"]
mod thesis_genome;
use thesis_genome::thesis_shaped_genome;

use std::hint::black_box;

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{Criterion, criterion_group, criterion_main};
use ddpg_burn::{Actor, FrozenActor, MlpActor, seeded};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, FeedForwardNetwork};

const OBS: usize = 12;
const ACT: usize = 2;

fn bench(c: &mut Criterion) {
    let obs: Vec<f32> = (0..OBS).map(|i| (i as f32 * 0.37).sin()).collect();
    let obs64: Vec<f64> = obs.iter().map(|&x| f64::from(x)).collect();
    let device = Device::flex();
    let config = Config::thesis_erl();
    let genome = thesis_shaped_genome();
    let actor =
        GenomeActor::from_genome(&genome, &config.genome, ConvertOptions::default(), &device)
            .unwrap();
    assert_eq!(actor.structure().layering.widths(), vec![5, 2]);
    let mut group = c.benchmark_group("batch1");
    group.bench_function("genome_actor_burn_flex", |b| {
        b.iter(|| {
            let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
            black_box(actor.forward(x).into_data().try_to_vec::<f32>().unwrap())
        })
    });
    let mut frozen = actor.to_frozen();
    let mut out = [0.0f32; ACT];
    group.bench_function("genome_actor_frozen", |b| {
        b.iter(|| {
            frozen.act(black_box(&obs), &mut out);
            black_box(out)
        })
    });
    let mut net = FeedForwardNetwork::create(&genome, &config).unwrap();
    let mut out64 = [0.0f64; ACT];
    group.bench_function("neat_core_network", |b| {
        b.iter(|| {
            net.activate(black_box(&obs64), &mut out64).unwrap();
            black_box(out64)
        })
    });
    let mlp = MlpActor::new(OBS, [150, 300], ACT, &mut seeded(0, 0), &device);
    group.bench_function("mlp_150_300_burn_flex", |b| {
        b.iter(|| {
            let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
            black_box(mlp.forward(x).into_data().try_to_vec::<f32>().unwrap())
        })
    });
    let mut frozen_mlp = MlpActor::freeze(&mlp);
    group.bench_function("mlp_150_300_frozen", |b| {
        b.iter(|| {
            frozen_mlp.act(black_box(&obs), &mut out);
            black_box(out)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
