//! One DDPG update (batch 64 from a full 100k buffer: critic step, actor step, both soft
//! updates) for the thesis's networks with 12 observations and 2 actions.
//!
//! `cargo bench -p ddpg-burn --bench training_update [--features ndarray]`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ddpg_burn::{Backend, Ddpg, DdpgConfig, MlpActor, THESIS_TEXT_BATCH_SIZE, Transition, seeded};
use rand::RngExt;

const OBS: usize = 12;
const ACT: usize = 2;

fn full_agent(backend: Backend) -> Ddpg<MlpActor> {
    let config = DdpgConfig {
        batch_size: THESIS_TEXT_BATCH_SIZE,
        checkpoint_every: 0,
        ..DdpgConfig::thesis()
    };
    let mut agent = Ddpg::mlp(OBS, ACT, config, &backend.device());
    let mut rng = seeded(42, 0);
    let mut v = |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-1.0..1.0)).collect() };
    for _ in 0..agent.config().buffer_size {
        let (obs, act, next, r) = (v(OBS), v(ACT), v(OBS), v(1)[0]);
        agent
            .observe(&Transition {
                obs: &obs,
                action: &act,
                reward: r,
                next_obs: &next,
                terminated: r > 0.95,
            })
            .unwrap();
    }
    agent
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ddpg_update_batch64");
    #[allow(unused_mut)]
    let mut backends = vec![("flex", Backend::Flex)];
    #[cfg(feature = "ndarray")]
    backends.push(("ndarray", Backend::NdArray));
    for (name, backend) in backends {
        let mut agent = full_agent(backend);
        group.bench_function(name, |b| b.iter(|| black_box(agent.update().unwrap())));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
