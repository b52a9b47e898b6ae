//! Save/load resumes training exactly: N steps == N/2, save, load into a fresh agent, N/2.

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};
use ddpg_burn::{Ddpg, DdpgConfig, MlpActor, Pendulum, train};

fn params<M: Module>(m: &M) -> Vec<f32> {
    struct All(Vec<f32>);
    impl ModuleVisitor for All {
        fn visit_float<const D: usize>(&mut self, p: &Param<Tensor<D>>) {
            self.0
                .extend(p.val().into_data().try_into_vec::<f32>().unwrap());
        }
    }
    let mut all = All(vec![]);
    m.visit(&mut all);
    all.0
}

fn config() -> DdpgConfig {
    DdpgConfig {
        hidden: [32, 48],
        batch_size: 16,
        learning_starts: 50,
        ou_steps: 1_000,
        ..DdpgConfig::thesis().with_seed(11)
    }
}

fn agent() -> Ddpg<MlpActor> {
    Ddpg::mlp(3, 1, config(), &Device::flex())
}

fn state(a: &Ddpg<MlpActor>) -> Vec<Vec<f32>> {
    vec![
        params(a.actor()),
        params(a.critic()),
        params(a.target_actor()),
    ]
}

#[test]
fn resumed_training_is_bit_identical() {
    // 400 = two Pendulum episodes, so each half ends on an episode boundary.
    let mut straight = agent();
    train(&mut straight, &mut Pendulum::new(), 400, |_| {}).unwrap();
    train(&mut straight, &mut Pendulum::new(), 400, |_| {}).unwrap();

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("agent.ckpt");
    let mut first = agent();
    train(&mut first, &mut Pendulum::new(), 400, |_| {}).unwrap();
    first.save(&path, true).unwrap();
    drop(first);

    // A fresh agent with another seed: everything must come from the file.
    let mut resumed = Ddpg::mlp(3, 1, config().with_seed(99), &Device::flex());
    resumed.load(&path).unwrap();
    assert_eq!(resumed.env_steps(), 400);
    train(&mut resumed, &mut Pendulum::new(), 400, |_| {}).unwrap();

    assert_eq!(resumed.updates(), straight.updates());
    assert!(straight.updates() > 700, "training really ran");
    let (a, b) = (state(&straight), state(&resumed));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.len(), y.len());
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    // And the untrained starting point really differs (the test can fail).
    assert_ne!(params(agent().actor()), a[0]);
}

#[test]
fn load_rejects_a_corrupt_file_and_a_wrong_shape() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("agent.ckpt");
    std::fs::write(&path, b"not a checkpoint").unwrap();
    let err = agent().load(&path).unwrap_err().to_string();
    assert!(err.contains("agent.ckpt"), "{err}");

    agent().save(&path, false).unwrap();
    assert!(
        !dir.path().join("agent.ckpt.tmp").exists(),
        "temp file renamed away"
    );
    let mut other = Ddpg::mlp(4, 1, config(), &Device::flex());
    let err = other.load(&path).unwrap_err().to_string();
    assert!(err.contains("obs_dim 3"), "{err}");
}
