//! Evolve XOR with neat-python's own XOR config, as an outside user would.
//! `cargo run -p neat-core --release --example xor [-- path/to/config.ini]`
use neat_core::{Config, FeedForwardNetwork, Population, StdOutReporter};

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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/configs/xor.ini").into());
    let mut population = Population::new(Config::from_file(path)?, 42);
    population.add_reporter(Box::new(StdOutReporter::new(false)));
    let winner = population.run_per_genome(fitness, 300)?;
    let mut net = FeedForwardNetwork::create(&winner, population.config())?;
    for (x, y) in CASES {
        println!(
            "input {x:?}, expected {y}, got {:.4}",
            net.activate_to_vec(&x)?[0]
        );
    }
    Ok(())
}
