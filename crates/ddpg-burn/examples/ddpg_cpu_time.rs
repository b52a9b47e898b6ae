//! Per-call CPU time (not wall time) of acting and updating, read from
//! `/proc/thread-self/schedstat`, so figures stay meaningful on a shared, loaded machine.
//! Linux only. `cargo run -p ddpg-burn --release --example ddpg_cpu_time [--features ndarray]
//! [-- update]` (`update`: the update alone, many rounds, for a profiler).

use std::hint::black_box;

use burn::optim::{AdamConfig, AdamState, AdaptiveMomentumState, Optimizer};
use burn::tensor::{Tensor, TensorData};
use ddpg_burn::{
    Actor, Backend, Ddpg, DdpgConfig, FrozenActor, FusedAdam, MlpActor, THESIS_TEXT_BATCH_SIZE,
    Td3, Transition, seeded,
};
use rand::RngExt;

const OBS: usize = 12;
const ACT: usize = 2;

/// Nanoseconds this thread has run on a CPU.
fn cpu_ns() -> u64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("Linux schedstat");
    s.split_whitespace().next().unwrap().parse().unwrap()
}

/// Median over `rounds` of the CPU time per call of `f`, each round `calls` calls.
fn median_cpu_us(rounds: usize, calls: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..calls {
        f();
    }
    let mut per_call: Vec<f64> = (0..rounds)
        .map(|_| {
            let t = cpu_ns();
            for _ in 0..calls {
                f();
            }
            (cpu_ns() - t) as f64 / calls as f64 / 1e3
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[rounds / 2]
}

/// An agent with a full buffer of random transitions; with TD3's update if `td3`.
fn full_agent(backend: Backend, td3: bool) -> Ddpg<MlpActor> {
    let config = DdpgConfig {
        batch_size: THESIS_TEXT_BATCH_SIZE,
        checkpoint_every: 0,
        td3: td3.then(Td3::paper),
        ..DdpgConfig::thesis()
    };
    let mut agent = Ddpg::mlp(OBS, ACT, config, &backend.device());
    let mut rng = seeded(42, 0);
    let mut v = |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-1.0..1.0)).collect() };
    for _ in 0..agent.config().buffer_size {
        let (obs, act, next, r) = (v(OBS), v(ACT), v(OBS), v(1)[0]);
        let t = Transition {
            obs: &obs,
            action: &act,
            reward: r,
            next_obs: &next,
            terminated: r > 0.95,
        };
        agent.observe(&t).unwrap();
    }
    agent
}

const USAGE: &str = "\
Per-call CPU time (not wall time, from /proc/thread-self/schedstat; Linux only) of
acting and of one DDPG update with the thesis's networks, per backend.

usage: cargo run -p ddpg-burn --release --example ddpg_cpu_time [--features ndarray] [-- update]
  update   time the update alone over many rounds (for a profiler), DDPG's and TD3's";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    if std::env::args().nth(1).as_deref() == Some("update") {
        let mut agent = full_agent(Backend::Flex, false);
        // 400 calls a round: the thread's CPU clock ticks in 4 ms steps (10 µs a call).
        let us = median_cpu_us(15, 400, || {
            black_box(agent.update().unwrap());
        });
        println!("update, batch 64, full 100k buffer (flex) | {us:.1}");
        // TD3 alternates updates with and without the actor's step: an even count of
        // calls per round keeps every round the same mix.
        let mut agent = full_agent(Backend::Flex, true);
        let td3 = median_cpu_us(15, 400, || {
            black_box(agent.update().unwrap());
        });
        println!(
            "TD3 update, batch 64, full 100k buffer (flex) | {td3:.1} ({:.2}× DDPG's)",
            td3 / us
        );
        return;
    }
    let obs: Vec<f32> = (0..OBS).map(|i| (i as f32 * 0.37).sin()).collect();
    #[allow(unused_mut)]
    let mut backends = vec![("flex", Backend::Flex)];
    #[cfg(feature = "ndarray")]
    backends.push(("ndarray", Backend::NdArray));
    println!("what | median CPU µs per call");
    for (name, backend) in backends {
        let device = backend.device();
        let actor = MlpActor::new(OBS, [150, 300], ACT, &mut seeded(0, 0), &device);
        let us = median_cpu_us(21, 2_000, || {
            let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, OBS]), &device);
            black_box(actor.forward(x).into_data());
        });
        println!("actor batch 1, burn {name} forward | {us:.2}");
        let mut agent = Ddpg::new(actor, DdpgConfig::thesis());
        let us = median_cpu_us(21, 2_000, || {
            black_box(agent.act(&obs, false));
        });
        println!("actor batch 1, Ddpg::act ({name}) | {us:.2}");
        let mut agent = full_agent(backend, false);
        let us = median_cpu_us(11, 100, || {
            black_box(agent.update().unwrap());
        });
        println!("update, batch 64, full 100k buffer ({name}) | {us:.1}");
    }
    let actor = MlpActor::new(
        OBS,
        [150, 300],
        ACT,
        &mut ddpg_burn::seeded(0, 0),
        &Backend::Flex.device(),
    );
    let mut frozen = actor.freeze();
    let mut out = [0.0_f32; ACT];
    let us = median_cpu_us(21, 20_000, || {
        frozen.act(black_box(&obs), &mut out);
        black_box(out);
    });
    println!("actor batch 1, FrozenMlp | {us:.2}");
    adam_steps();
}

/// One optimizer step on the 150×300 weight matrix: burn's Adam against [`FusedAdam`],
/// with ordinary moments and with moments decaying into the subnormal range (weights whose
/// gradient is zero, as behind a dead ReLU: their second moment stays subnormal for
/// thousands of steps under burn's Adam; `FusedAdam` stores it as zero).
fn adam_steps() {
    let device = Backend::Flex.device();
    let n = 150 * 300;
    let mut rng = seeded(7, 0);
    let mut v = |scale: f32| -> Tensor<2> {
        let values = (0..n)
            .map(|_| rng.random_range(-1.0..1.0f32) * scale)
            .collect();
        Tensor::from_data(TensorData::new(values, [150, 300]), &device)
    };
    let (param, grad) = (v(0.1), v(1e-3));
    let moments = (v(1e-3), v(1e-6).abs());
    let zero_grad = grad.zeros_like();
    let subnormal = (
        moments.0.ones_like().mul_scalar(f32::MIN_POSITIVE),
        moments.1.ones_like().mul_scalar(f32::MIN_POSITIVE),
    );
    let burn_adam = AdamConfig::new().with_epsilon(1e-8).build();
    let fused = FusedAdam::new(0.9, 0.999, 1e-8);
    let cases = [
        ("ordinary moments", &grad, &moments),
        ("subnormal moments, zero gradient", &zero_grad, &subnormal),
    ];
    for (what, grad, (m, v)) in cases {
        // Each step continues from the state the previous one left, as in training.
        let start = AdamState::new(AdaptiveMomentumState::new(900, m.clone(), v.clone()));
        let mut state = Some(start.clone());
        let burn_us = median_cpu_us(11, 50, || {
            let (p, s) = burn_adam.step(1e-3, param.clone(), grad.clone(), state.take());
            state = s;
            black_box(p);
        });
        let mut state = Some(start);
        let fused_us = median_cpu_us(11, 50, || {
            let (p, s) = fused.step(1e-3, param.clone(), grad.clone(), state.take());
            state = s;
            black_box(p);
        });
        println!("Adam step, 150×300 weights, {what}: burn Adam | {burn_us:.1}");
        println!(
            "Adam step, 150×300 weights, {what}: FusedAdam | {fused_us:.1} ({:.2}× burn)",
            fused_us / burn_us
        );
    }
}
