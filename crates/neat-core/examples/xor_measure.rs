//! Success rate, median generations and time per generation of XOR over many seeds.
//! `cargo run -p neat-core --release --example xor_measure -- [seeds] [max_gens] [config]`
//! Prints one line of key=value figures (read by benches/peers/neat/compare_xor.sh), the
//! last, `per_seed`, each seed's solving generation (`-`: unsolved).
use std::time::Instant;

use neat_core::{Config, FeedForwardNetwork, Genome, Population};

const CASES: [([f64; 2], f64); 4] = [
    ([0.0, 0.0], 0.0),
    ([0.0, 1.0], 1.0),
    ([1.0, 0.0], 1.0),
    ([1.0, 1.0], 0.0),
];

fn fitness(genome: &Genome, config: &Config) -> f64 {
    let mut net = FeedForwardNetwork::create(genome, config).expect("valid genome");
    let mut out = [0.0];
    let mut err = 0.0;
    for (x, y) in CASES {
        net.activate(&x, &mut out).expect("2 inputs");
        err += (out[0] - y).powi(2);
    }
    4.0 - err
}

const USAGE: &str = "\
Success rate, median generations and time per generation of XOR over many seeds; prints
one line of key=value figures, the last (per_seed) each seed's solving generation
(`-`: unsolved).

usage: cargo run -p neat-core --release --example xor_measure -- [seeds] [max_gens] [config.ini]
  defaults: 30 seeds, 300 generations, configs/xor.ini";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return Ok(());
    }
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().map_or(Ok(30), |s| s.parse())?;
    let max_gens: usize = args.next().map_or(Ok(300), |s| s.parse())?;
    let path = args
        .next()
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/configs/xor.ini").into());
    let config = Config::from_file(&path)?;
    let mut solved_gens = Vec::new();
    let mut total_gens = 0usize;
    let mut total_time = 0.0;
    let mut per_seed = Vec::new();
    for seed in 0..seeds {
        let mut pop = Population::new(config.clone(), seed);
        let t0 = Instant::now();
        // Serial evaluation: the figure is the cost of NEAT itself on one core.
        pop.run(
            |genomes, cfg| neat_core::parallel::evaluate_serial(genomes, cfg, &fitness),
            max_gens,
        )?;
        total_time += t0.elapsed().as_secs_f64();
        let evaluated = pop.solved_at().map_or(pop.generation(), |g| g + 1);
        total_gens += evaluated;
        if let Some(g) = pop.solved_at() {
            solved_gens.push(g as f64);
        }
        per_seed.push(pop.solved_at().map_or("-".to_string(), |g| g.to_string()));
    }
    solved_gens.sort_by(f64::total_cmp);
    let n = solved_gens.len();
    let median = match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => solved_gens[n / 2],
        _ => (solved_gens[n / 2 - 1] + solved_gens[n / 2]) / 2.0,
    };
    println!(
        "impl=neat-core seeds={seeds} solved={n} median_generations={median} ms_per_generation={:.4} generations_total={total_gens} per_seed={}",
        1000.0 * total_time / total_gens as f64,
        per_seed.join(",")
    );
    Ok(())
}
