//! Time of one reproduce + speciate generation with the thesis config, by the protocol of
//! benches/peers/neat/bench_neat_python.py: the population of each seed after 20
//! generations (fitness: sum of enabled weights), the median over `reps` generations each
//! on a fresh copy, summed over the seeds. benches/peers/neat/reproduce_ratio.sh runs it
//! alternately with the Python side, so both see the same machine.
//! `cargo run -p neat-core --release --example reproduce_time -- [pop_size] [seeds] [reps]`
use std::hint::black_box;
use std::time::Instant;

use neat_core::rng::NeatRng;
use neat_core::{Config, Genome, Population};

fn fitness(g: &Genome, _: &Config) -> f64 {
    g.connections
        .values()
        .filter(|c| c.enabled)
        .map(|c| c.weight)
        .sum()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let pop_size: usize = args.next().map_or(Ok(150), |s| s.parse())?;
    let seeds: u64 = args.next().map_or(Ok(10), |s| s.parse())?;
    let reps: usize = args.next().map_or(Ok(30), |s| s.parse())?;
    let mut config = Config::thesis_neat();
    config.neat.pop_size = pop_size;
    let (mut total, mut genomes, mut nodes, mut conns) = (0.0, 0, 0, 0);
    for seed in 1..=seeds {
        let mut pop = Population::new(config.clone(), seed);
        let evaluate = |gs: &mut [(u64, Genome)], cfg: &Config| {
            neat_core::parallel::evaluate_serial(gs, cfg, &fitness)
        };
        pop.run(evaluate, 20)?;
        let mut state = pop.state();
        neat_core::parallel::evaluate_serial(&mut state.population, &config, &fitness);
        genomes += state.population.len();
        nodes += state
            .population
            .iter()
            .map(|(_, g)| g.nodes.len())
            .sum::<usize>();
        conns += state
            .population
            .iter()
            .map(|(_, g)| g.connections.len())
            .sum::<usize>();
        let mut times: Vec<f64> = (0..reps)
            .map(|_| {
                let (population, mut species, mut reproduction, mut rng) = (
                    state.population.clone(),
                    state.species.clone(),
                    state.reproduction.clone(),
                    NeatRng::from_state(&state.rng),
                );
                let start = Instant::now();
                let next = reproduction.reproduce(
                    &config,
                    &mut species,
                    population,
                    state.generation,
                    &mut rng,
                    &mut [],
                );
                species.speciate(&config, &next, state.generation);
                let elapsed = start.elapsed().as_secs_f64();
                black_box((next, species));
                elapsed
            })
            .collect();
        times.sort_by(f64::total_cmp);
        total += times[times.len() / 2];
    }
    let n = genomes as f64;
    println!(
        "genes/seeds1-{seeds}/pop{pop_size} nodes={:.2} connections={:.2}",
        nodes as f64 / n,
        conns as f64 / n
    );
    println!("metric=reproduce_speciate_seeds1-{seeds}/pop{pop_size} seconds={total:.9}");
    Ok(())
}
