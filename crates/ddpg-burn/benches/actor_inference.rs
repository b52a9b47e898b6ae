//! Actor inference latency at batch 1 for the thesis's 12→150→300→2 actor.
//!
//! `cargo bench -p ddpg-burn --bench actor_inference [--features ndarray]`

use std::hint::black_box;

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{Criterion, criterion_group, criterion_main};
use ddpg_burn::{Actor, Backend, Ddpg, DdpgConfig, FrozenActor, MlpActor, seeded};

const OBS: usize = 12;
const ACT: usize = 2;

fn backends() -> Vec<(&'static str, Backend)> {
    #[allow(unused_mut)]
    let mut v = vec![("flex", Backend::Flex)];
    #[cfg(feature = "ndarray")]
    v.push(("ndarray", Backend::NdArray));
    v
}

fn bench(c: &mut Criterion) {
    let obs: Vec<f32> = (0..OBS).map(|i| (i as f32 * 0.37).sin()).collect();
    let mut group = c.benchmark_group("actor_batch1");
    for (name, backend) in backends() {
        let device: Device = backend.device();
        let actor = MlpActor::new(OBS, [150, 300], ACT, &mut seeded(0, 0), &device);
        // burn forward on the plain (non-autodiff) device, module prepared once.
        group.bench_function(format!("burn_{name}_forward"), |b| {
            b.iter(|| {
                let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
                let y = actor.forward(x).into_data();
                black_box(y.try_into_vec::<f32>().unwrap())
            })
        });
        // The agent's act(): the same plus taking the non-autodiff view of the online actor.
        let mut agent = Ddpg::new(actor.clone(), DdpgConfig::thesis());
        group.bench_function(format!("agent_act_{name}"), |b| {
            b.iter(|| black_box(agent.act(black_box(&obs), false)))
        });
    }
    let actor = MlpActor::new(OBS, [150, 300], ACT, &mut seeded(0, 0), &Device::flex());
    let mut frozen = actor.freeze();
    let mut out = [0.0_f32; ACT];
    group.bench_function("frozen_mlp", |b| {
        b.iter(|| {
            frozen.act(black_box(&obs), &mut out);
            black_box(out)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
