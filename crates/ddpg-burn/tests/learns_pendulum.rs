//! DDPG learns Pendulum swing-up: a short run that fails if learning is broken.
//!
//! The full proof (thesis settings, 20 000 steps, several seeds) is
//! `cargo run -p ddpg-burn --release --example pendulum`. This test trades the thesis's
//! slow τ = 0.001 and 150/300 networks for τ = 0.005 and 64/64 so it fits the test budget.

use burn::tensor::Device;
use ddpg_burn::{Ddpg, DdpgConfig, FrozenActor, Pendulum, evaluate, train};

fn mean_eval(agent: &Ddpg<ddpg_burn::MlpActor>) -> f32 {
    let mut policy = agent.actor().freeze();
    let r = evaluate(&mut Pendulum::new(), 10, 500, |o, a| policy.act(o, a)).unwrap();
    r.iter().sum::<f32>() / r.len() as f32
}

/// Trains the test's short run, with TD3's update if `td3`, and checks it learned: no
/// divergence, above −600 after 6000 steps and at least 400 better than untrained.
fn learns(td3: Option<ddpg_burn::Td3>, name: &str) -> ddpg_burn::TrainLog {
    let config = DdpgConfig {
        hidden: [64, 64],
        batch_size: 64,
        tau: 0.005,
        lr_actor: 1e-3,
        ou_steps: 0,
        td3,
        ..DdpgConfig::thesis().with_seed(3)
    };
    let mut agent = Ddpg::mlp(3, 1, config, &Device::flex());
    let before = mean_eval(&agent);
    let log = train(&mut agent, &mut Pendulum::new(), 6_000, |_| {}).unwrap();
    let after = mean_eval(&agent);
    println!("{name} mean evaluation return: before {before:.0}, after 6000 steps {after:.0}");
    assert!(log.divergences.is_empty(), "{:?}", log.divergences);
    // An untrained or random policy scores about −1200 to −1500 here.
    assert!(
        after > -600.0,
        "{name}: mean evaluation return {after} after 6000 steps"
    );
    assert!(
        after > before + 400.0,
        "{name}: before {before}, after {after}"
    );
    log
}

#[test]
fn pendulum_return_improves_far_beyond_random() {
    let log = learns(None, "DDPG");
    assert_eq!(log.episodes.len(), 30);
}

#[test]
fn td3_learns_pendulum_too() {
    learns(Some(ddpg_burn::Td3::paper()), "TD3");
}
