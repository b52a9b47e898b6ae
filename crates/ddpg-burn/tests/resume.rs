//! Save/load resumes training exactly: N steps == N/2, save, load into a fresh agent, N/2.

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};
use ddpg_burn::{Ddpg, DdpgConfig, DdpgError, MlpActor, Pendulum, train};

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
    assert_eq!(
        files_in(dir.path()),
        ["agent.ckpt"],
        "temp file renamed away"
    );
    let mut other = Ddpg::mlp(4, 1, config(), &Device::flex());
    let err = other.load(&path).unwrap_err().to_string();
    assert!(err.contains("obs_dim 3"), "{err}");
}

/// The names of the files in `dir`, sorted.
fn files_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A checkpoint of a trained agent with its buffer, and the bytes of the file.
fn saved(dir: &std::path::Path) -> (std::path::PathBuf, Vec<u8>) {
    let mut trained = agent();
    train(&mut trained, &mut Pendulum::new(), 100, |_| {}).unwrap();
    let path = dir.join("checkpoint.ddpg");
    trained.save(&path, true).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    (path, bytes)
}

/// Loads `bytes` written at `path`; the error, which must name the file.
fn refused(path: &std::path::Path, bytes: &[u8]) -> DdpgError {
    std::fs::write(path, bytes).unwrap();
    let err = agent().load(path).unwrap_err();
    assert!(
        err.to_string().contains(&path.display().to_string()),
        "the error names the file: {err}"
    );
    err
}

#[test]
fn a_flipped_bit_anywhere_in_the_contents_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved(dir.path());
    // Spread over the payload: the networks, the optimizer states and the buffer.
    for at in [24, good.len() / 3, good.len() / 2, good.len() - 1] {
        let mut bad = good.clone();
        bad[at] ^= 0x10;
        let err = refused(&path, &bad);
        assert!(
            matches!(err, DdpgError::Checksum { .. }),
            "byte {at}: {err}"
        );
        assert!(err.to_string().contains("damaged"), "{err}");
    }
    // The undamaged file still loads (the test above could fail).
    std::fs::write(&path, &good).unwrap();
    agent().load(&path).unwrap();
}

#[test]
fn a_truncated_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved(dir.path());
    for len in [0, 5, 20, good.len() / 2, good.len() - 1] {
        let err = refused(&path, &good[..len]);
        assert!(
            matches!(err, DdpgError::Truncated { .. }),
            "{len} bytes: {err}"
        );
        assert!(err.to_string().contains("truncated"), "{err}");
    }
    let mut longer = good.clone();
    longer.extend_from_slice(b"tail");
    assert!(matches!(
        refused(&path, &longer),
        DdpgError::Truncated { .. }
    ));
}

#[test]
fn random_bytes_are_not_a_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.ddpg");
    // A fixed pseudo-random stream (xorshift), the size of a small checkpoint.
    let mut x = 0x9E37_79B9_7F4A_7C15_u64;
    let random: Vec<u8> = (0..4096)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    let err = refused(&path, &random);
    assert!(matches!(err, DdpgError::NotACheckpoint { .. }), "{err}");
    assert!(
        err.to_string().contains("not a ddpg-burn checkpoint"),
        "{err}"
    );
}

#[test]
fn another_format_version_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, mut bytes) = saved(dir.path());
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    bytes[8..12].copy_from_slice(&(version + 1).to_le_bytes());
    let err = refused(&path, &bytes);
    assert!(
        matches!(err, DdpgError::Version { found, expected, .. } if found == version + 1 && expected == version),
        "{err}"
    );
    assert!(err.to_string().contains("format version"), "{err}");
}

#[test]
fn a_failed_save_leaves_no_temporary_file_and_the_old_file_intact() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved(dir.path());
    // A directory where the file should go: the rename fails after the write.
    let blocked = dir.path().join("blocked");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("inside"), b"x").unwrap();
    let err = agent().save(&blocked, false).unwrap_err();
    assert!(err.to_string().contains("blocked"), "{err}");
    assert_eq!(files_in(dir.path()), ["blocked", "checkpoint.ddpg"]);
    assert_eq!(std::fs::read(&path).unwrap(), good);
}

#[test]
fn restore_networks_brings_back_the_networks_and_keeps_counters_buffer_and_noise() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.ddpg");
    let mut agent = agent();
    train(&mut agent, &mut Pendulum::new(), 400, |_| {}).unwrap();
    agent.save(&good, false).unwrap();
    let saved = state(&agent);
    train(&mut agent, &mut Pendulum::new(), 400, |_| {}).unwrap();
    let (steps, updates, buffered, noise) = (
        agent.env_steps(),
        agent.updates(),
        agent.buffer().len(),
        agent.noise_scale(),
    );
    assert_ne!(state(&agent), saved, "training moved the networks");

    agent.restore_networks(&good).unwrap();
    assert_eq!(state(&agent), saved);
    assert_eq!(agent.env_steps(), steps);
    assert_eq!(agent.updates(), updates);
    assert_eq!(agent.buffer().len(), buffered);
    assert_eq!(agent.noise_scale().to_bits(), noise.to_bits());
    // `load` of the same file rewinds the counters: the two really differ.
    agent.load(&good).unwrap();
    assert_eq!(agent.env_steps(), 400);

    // A file of other widths is refused and leaves the networks as they were.
    let other = dir.path().join("other.ddpg");
    Ddpg::mlp(4, 1, config(), &Device::flex())
        .save(&other, false)
        .unwrap();
    let before = state(&agent);
    let err = agent.restore_networks(&other).unwrap_err().to_string();
    assert!(err.contains("other.ddpg"), "{err}");
    assert_eq!(state(&agent), before);
}
