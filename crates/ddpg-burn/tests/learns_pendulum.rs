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

#[test]
fn pendulum_return_improves_far_beyond_random() {
    let config = DdpgConfig {
        hidden: [64, 64],
        batch_size: 64,
        tau: 0.005,
        lr_actor: 1e-3,
        ou_steps: 0,
        ..DdpgConfig::thesis().with_seed(3)
    };
    let mut agent = Ddpg::mlp(3, 1, config, &Device::flex());
    let before = mean_eval(&agent);
    let log = train(&mut agent, &mut Pendulum::new(), 6_000, |_| {}).unwrap();
    let after = mean_eval(&agent);
    println!("mean evaluation return: before {before:.0}, after 6000 steps {after:.0}");
    assert!(log.divergences.is_empty(), "{:?}", log.divergences);
    assert_eq!(log.episodes.len(), 30);
    // An untrained or random policy scores about −1200 to −1500 here.
    assert!(
        after > -600.0,
        "mean evaluation return {after} after 6000 steps"
    );
    assert!(after > before + 400.0, "before {before}, after {after}");
}

#[test]
fn td3_learns_pendulum_too() {
    let config = DdpgConfig {
        hidden: [64, 64],
        batch_size: 64,
        tau: 0.005,
        lr_actor: 1e-3,
        ou_steps: 0,
        td3: Some(ddpg_burn::Td3::paper()),
        ..DdpgConfig::thesis().with_seed(3)
    };
    let mut agent = Ddpg::mlp(3, 1, config, &Device::flex());
    let before = mean_eval(&agent);
    let log = train(&mut agent, &mut Pendulum::new(), 6_000, |_| {}).unwrap();
    let after = mean_eval(&agent);
    println!("TD3 mean evaluation return: before {before:.0}, after 6000 steps {after:.0}");
    assert!(log.divergences.is_empty(), "{:?}", log.divergences);
    assert!(
        after > -600.0,
        "mean evaluation return {after} after 6000 steps"
    );
    assert!(after > before + 400.0, "before {before}, after {after}");
}
