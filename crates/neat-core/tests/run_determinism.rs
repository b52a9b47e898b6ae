//! Whole-run properties: same seed ⇒ same run bit for bit; parallel evaluation equals
//! serial; checkpoint + restore resumes exactly; exact population size; termination
//! and extinction rules.

use std::path::{Path, PathBuf};

use neat_core::checkpoint::CheckpointError;
use neat_core::parallel::evaluate_serial;
use neat_core::{Config, FeedForwardNetwork, Genome, Population, PopulationError};

/// A deterministic fitness that depends on the network's behaviour.
fn fitness(genome: &Genome, config: &Config) -> f64 {
    let mut net = FeedForwardNetwork::create(genome, config).unwrap();
    let n = config.genome.num_inputs;
    let mut out = vec![0.0; config.genome.num_outputs];
    let mut total = 0.0;
    for case in 0..4 {
        let x: Vec<f64> = (0..n).map(|i| ((i + case) as f64 * 0.7).sin()).collect();
        net.activate(&x, &mut out).unwrap();
        total += out
            .iter()
            .enumerate()
            .map(|(j, y)| (y - (j as f64 - 0.5)).abs())
            .sum::<f64>();
    }
    -total
}

fn bytes(p: &Population) -> Vec<u8> {
    postcard::to_stdvec(&p.state()).unwrap()
}

fn run_serial(seed: u64, gens: usize) -> Population {
    let mut p = Population::new(Config::thesis_neat(), seed);
    p.run(|g, c| evaluate_serial(g, c, &fitness), gens).unwrap();
    p
}

#[test]
fn same_seed_same_run_bit_for_bit_and_other_seed_differs() {
    let a = run_serial(7, 10);
    let b = run_serial(7, 10);
    assert_eq!(a.generation(), 10);
    assert_eq!(bytes(&a), bytes(&b));
    assert_ne!(bytes(&a), bytes(&run_serial(8, 10)));
}

#[test]
fn parallel_evaluation_gives_the_serial_result() {
    let serial = run_serial(3, 8);
    let mut parallel = Population::new(Config::thesis_neat(), 3);
    parallel.run_per_genome(fitness, 8).unwrap();
    assert_eq!(bytes(&serial), bytes(&parallel));
    #[cfg(feature = "parallel")]
    {
        let mut explicit = Population::new(Config::thesis_neat(), 3);
        explicit
            .run(
                |g, c| neat_core::parallel::evaluate_parallel(g, c, &fitness),
                8,
            )
            .unwrap();
        assert_eq!(bytes(&serial), bytes(&explicit));
    }
}

#[test]
fn checkpoint_restore_resumes_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let straight = run_serial(11, 10);

    let first_half = run_serial(11, 5);
    let path = dir.path().join("ckpt");
    first_half.save_checkpoint(&path).unwrap();
    drop(first_half);
    let mut resumed = Population::restore_checkpoint(&path).unwrap();
    assert_eq!(resumed.generation(), 5);
    resumed
        .run(|g, c| evaluate_serial(g, c, &fitness), 5)
        .unwrap();
    assert_eq!(bytes(&straight), bytes(&resumed));
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn periodic_checkpoints_are_labelled_with_the_next_generation() {
    let dir = tempfile::tempdir().unwrap();
    let mut p = Population::new(Config::thesis_neat(), 2);
    p.checkpoint_every(2, dir.path().join("neat-checkpoint-"));
    p.run(|g, c| evaluate_serial(g, c, &fitness), 4).unwrap();
    let restored = Population::restore_checkpoint(dir.path().join("neat-checkpoint-4")).unwrap();
    assert_eq!(bytes(&restored), bytes(&p));
    assert!(dir.path().join("neat-checkpoint-2").exists());
}

/// A saved checkpoint of a short run, and its bytes.
fn saved_checkpoint(dir: &Path) -> (PathBuf, Vec<u8>) {
    let path = dir.join("checkpoint.neat");
    run_serial(1, 2).save_checkpoint(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    (path, bytes)
}

/// Restores from `bytes` written at `path`; the error, which must name the file.
fn refused(path: &Path, bytes: &[u8]) -> CheckpointError {
    std::fs::write(path, bytes).unwrap();
    let err = Population::restore_checkpoint(path).unwrap_err();
    assert!(
        err.to_string().contains(&path.display().to_string()),
        "the error names the file: {err}"
    );
    err
}

fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_flipped_bit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved_checkpoint(dir.path());
    for at in [24, good.len() / 2, good.len() - 1] {
        let mut bad = good.clone();
        bad[at] ^= 0x01;
        let err = refused(&path, &bad);
        assert!(
            matches!(err, CheckpointError::Checksum { .. }),
            "byte {at}: {err}"
        );
        assert!(err.to_string().contains("damaged"), "{err}");
    }
    std::fs::write(&path, &good).unwrap();
    Population::restore_checkpoint(&path).unwrap();
}

#[test]
fn a_truncated_checkpoint_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved_checkpoint(dir.path());
    for len in [0, 8, 23, 24, good.len() / 2, good.len() - 1] {
        let err = refused(&path, &good[..len]);
        assert!(
            matches!(err, CheckpointError::Truncated { .. }),
            "{len} bytes: {err}"
        );
        assert!(err.to_string().contains("truncated"), "{err}");
    }
    let mut longer = good;
    longer.push(0);
    assert!(matches!(
        refused(&path, &longer),
        CheckpointError::Truncated { .. }
    ));
}

#[test]
fn random_bytes_are_not_a_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.neat");
    let mut x = 0x2545_F491_4F6C_DD1D_u64;
    let random: Vec<u8> = (0..2048)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    let err = refused(&path, &random);
    assert!(matches!(err, CheckpointError::BadMagic { .. }), "{err}");
    assert!(
        err.to_string().contains("not a neat-core checkpoint"),
        "{err}"
    );
    let err = refused(&path, b"hello world, not a checkpoint");
    assert!(matches!(err, CheckpointError::BadMagic { .. }), "{err}");
}

#[test]
fn another_format_version_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, mut bytes) = saved_checkpoint(dir.path());
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    bytes[8..12].copy_from_slice(&(version + 1).to_le_bytes());
    let err = refused(&path, &bytes);
    assert!(
        matches!(err, CheckpointError::Version { found, expected, .. } if found == version + 1 && expected == version),
        "{err}"
    );
    assert!(err.to_string().contains("format version"), "{err}");
}

#[test]
fn saving_leaves_no_temporary_file_even_when_it_fails() {
    let dir = tempfile::tempdir().unwrap();
    let (path, good) = saved_checkpoint(dir.path());
    assert_eq!(file_names(dir.path()), ["checkpoint.neat"]);
    // A non-empty directory where the file should go: the rename fails after the write.
    let blocked = dir.path().join("blocked");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("inside"), b"x").unwrap();
    let err = run_serial(1, 1).save_checkpoint(&blocked).unwrap_err();
    assert!(err.to_string().contains("blocked"), "{err}");
    assert_eq!(file_names(dir.path()), ["blocked", "checkpoint.neat"]);
    assert_eq!(std::fs::read(&path).unwrap(), good);
}

#[test]
fn population_size_stays_exact() {
    for config in [Config::thesis_neat(), Config::thesis_erl()] {
        let mut p = Population::new(config, 5);
        for _ in 0..12 {
            p.run(|g, c| evaluate_serial(g, c, &fitness), 1).unwrap();
            assert_eq!(p.genomes().len(), 30);
            let members: usize = p.species().species.values().map(|s| s.members.len()).sum();
            assert_eq!(members, 30);
        }
    }
}

#[test]
fn fitness_threshold_stops_before_reproducing() {
    let mut config = Config::thesis_neat();
    config.neat.fitness_threshold = -1e9;
    let mut p = Population::new(config.clone(), 1);
    let keys: Vec<_> = p.genomes().iter().map(|(k, _)| *k).collect();
    p.run(|g, c| evaluate_serial(g, c, &fitness), 10).unwrap();
    assert_eq!(p.solved_at(), Some(0));
    assert_eq!(p.generation(), 0);
    assert_eq!(
        p.genomes().iter().map(|(k, _)| *k).collect::<Vec<_>>(),
        keys
    );

    config.neat.no_fitness_termination = true;
    let mut p = Population::new(config, 1);
    p.run(|g, c| evaluate_serial(g, c, &fitness), 3).unwrap();
    assert_eq!((p.solved_at(), p.generation()), (None, 3));
}

#[test]
fn missing_or_nan_fitness_is_an_error() {
    let mut p = Population::new(Config::thesis_neat(), 1);
    let e = p.run(|_, _| {}, 1).unwrap_err();
    assert!(
        matches!(e, PopulationError::MissingFitness { generation: 0, .. }),
        "{e}"
    );
    let e = p.run_per_genome(|_, _| f64::NAN, 1).unwrap_err();
    assert!(matches!(e, PopulationError::NanFitness { .. }), "{e}");
}

#[test]
fn extinction_resets_or_fails_as_configured() {
    let mut config = Config::thesis_neat();
    config.stagnation.species_elitism = 0;
    config.stagnation.max_stagnation = 2;
    let flat = |_: &Genome, _: &Config| 1.0;

    config.neat.reset_on_extinction = false;
    let mut p = Population::new(config.clone(), 4);
    let e = p.run_per_genome(flat, 10).unwrap_err();
    assert!(
        matches!(e, PopulationError::CompleteExtinction { .. }),
        "{e}"
    );

    config.neat.reset_on_extinction = true;
    let mut p = Population::new(config, 4);
    p.run_per_genome(flat, 10).unwrap();
    assert_eq!(p.generation(), 10);
    assert_eq!(p.genomes().len(), 30);
    // The fresh population after an extinction gets new keys, never reused ones.
    assert!(p.genomes().iter().all(|(k, _)| *k > 30));
}

#[test]
fn inserted_genomes_join_the_population_and_survive_validation() {
    let config = Config::thesis_erl();
    let mut donor = Population::new(config.clone(), 9);
    donor.run_per_genome(fitness, 5).unwrap();
    let best = donor.best_genome().unwrap().clone();

    let mut p = Population::new(config.clone(), 10);
    let key = p.insert_genome(best.clone()).unwrap();
    assert_eq!(p.genomes().len(), 31);
    assert!(p.species().species_of(key).is_some());
    let inserted = &p.genomes().last().unwrap().1;
    assert_eq!(
        (&inserted.nodes, &inserted.connections),
        (&best.nodes, &best.connections)
    );
    p.run_per_genome(fitness, 3).unwrap();
    assert_eq!(p.genomes().len(), 30);

    let replaced = p.genomes()[0].0;
    let new_key = p.replace_genome(replaced, best.clone()).unwrap();
    assert!(p.genomes().iter().all(|(k, _)| *k != replaced));
    assert!(p.genomes().iter().any(|(k, _)| *k == new_key));
    let mut broken = best;
    broken.nodes.remove(&0);
    assert!(matches!(
        p.insert_genome(broken),
        Err(PopulationError::InvalidGenome(_))
    ));
}

#[test]
fn stats_reporter_records_each_generation() {
    use std::sync::{Arc, Mutex};
    let stats = Arc::new(Mutex::new(neat_core::StatisticsReporter::new()));
    let mut p = Population::new(Config::thesis_neat(), 1);
    p.add_reporter(Box::new(stats.clone()));
    p.run_per_genome(fitness, 4).unwrap();
    let s = stats.lock().unwrap();
    assert_eq!(s.generations.len(), 4);
    for g in &s.generations {
        assert!(g.best_fitness >= g.mean_fitness);
        assert_eq!(g.species_sizes.values().sum::<usize>(), 30);
    }
    assert_eq!(
        s.best_genome().unwrap().fitness,
        p.best_genome().unwrap().fitness
    );
}

/// FNV-1a, 64 bits: a stable digest of a run's bytes.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The exact runs of this version, pinned: a change that alters any random draw, its
/// order or any arithmetic fails here, and with it the promise that a committed run
/// (docs/results) replays bit for bit. Speed-ups must keep these digests; a deliberate
/// change of the stream updates them and says so in docs/neat.md.
#[test]
fn the_random_stream_is_pinned() {
    let mut config = Config::thesis_neat();
    config.neat.pop_size = 150;
    let mut p = Population::new(config, 1);
    let sum_of_weights = |g: &Genome, _: &Config| -> f64 {
        g.connections
            .values()
            .filter(|c| c.enabled)
            .map(|c| c.weight)
            .sum()
    };
    p.run(|g, c| evaluate_serial(g, c, &sum_of_weights), 20)
        .unwrap();
    let digests = [fnv1a(&bytes(&p)), fnv1a(&bytes(&run_serial(7, 12)))];
    assert_eq!(
        digests,
        [0x1114_601a_4164_2319, 0xe79a_35e7_3c84_dcc0],
        "digests {digests:x?}"
    );
}
