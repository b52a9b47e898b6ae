//! Evolve XOR with neat-python's own XOR config, as an outside user would, and say whether
//! it was solved (exit status 1 if not).
//! `cargo run -p neat-core --release --example xor [-- [config.ini] [seed]]`
use std::process::ExitCode;

use neat_core::{Config, FeedForwardNetwork, Population, StdOutReporter};

const USAGE: &str = "\
Evolves a network for XOR with NEAT and prints the winner's four answers. Exits with
status 0 when the winner reaches the config's fitness_threshold (XOR solved), 1 if not.

usage: cargo run -p neat-core --release --example xor [-- [config.ini] [seed]]
  config.ini  a neat-python config (default: configs/xor.ini, neat-python's XOR example)
  seed        the population's seed (default 3)";

/// A seed that solves XOR with `configs/xor.ini` (in generation 30; 39 of seeds 0..40 solve
/// within 300 generations, seed 11 does not, nor did 42, this example's seed before 2026-12-17).
const SEED: u64 = 3;
const GENERATIONS: usize = 300;

const CASES: [([f64; 2], f64); 4] = [
    ([0.0, 0.0], 0.0),
    ([0.0, 1.0], 1.0),
    ([1.0, 0.0], 1.0),
    ([1.0, 1.0], 0.0),
];

fn fitness(genome: &neat_core::Genome, config: &Config) -> f64 {
    let mut net = FeedForwardNetwork::create(genome, config).expect("valid genome");
    4.0 - CASES
        .iter()
        .map(|(x, y)| (net.activate_to_vec(x).expect("2 inputs")[0] - y).powi(2))
        .sum::<f64>()
}

fn main() -> Result<ExitCode, Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return Ok(ExitCode::SUCCESS);
    }
    let path = args
        .first()
        .cloned()
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/configs/xor.ini").into());
    let seed = match args.get(1) {
        Some(s) => s.parse().map_err(|e| format!("seed {s:?}: {e}"))?,
        None => SEED,
    };
    let config = Config::from_file(&path)?;
    let threshold = config.neat.fitness_threshold;
    let mut population = Population::new(config, seed);
    population.add_reporter(Box::new(StdOutReporter::new(false)));
    let winner = population.run_per_genome(fitness, GENERATIONS)?;
    let mut net = FeedForwardNetwork::create(&winner, population.config())?;
    for (x, y) in CASES {
        println!(
            "input {x:?}, expected {y}, got {:.4}",
            net.activate_to_vec(&x)?[0]
        );
    }
    let fitness = winner.fitness.unwrap_or(f64::NEG_INFINITY);
    match population.solved_at() {
        Some(generation) => {
            println!(
                "XOR solved in generation {generation}: fitness {fitness:.4} >= threshold {threshold} (seed {seed}, {path})"
            );
            Ok(ExitCode::SUCCESS)
        }
        None => {
            println!(
                "XOR NOT solved in {GENERATIONS} generations: best fitness {fitness:.4} < threshold {threshold} (seed {seed}, {path})"
            );
            Ok(ExitCode::FAILURE)
        }
    }
}
