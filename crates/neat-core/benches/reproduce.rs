//! One generation of reproduce + speciate with the thesis config (Appendix A) at
//! population 30 and 150, after 20 warm-up generations so genomes have grown. The
//! fitness is a deterministic function of the genome (sum of enabled weights), as in
//! benches/peers/neat/bench_neat_python.py.
//!
//! Two protocols. `reproduce_speciate/popN` times the population grown from seed 1, as
//! before. `reproduce_speciate_seeds1-10/popN` times one generation of each of the ten
//! populations grown from seeds 1..=10, in one iteration: a single seed's genomes can be
//! far from the typical size (seed 1 grows 43 connections per genome here, neat-python's
//! seed 1 grows 30; over 60 seeds both libraries average 36), so one seed times unequal
//! work on the two sides, ten seeds nearly equal work. The bench prints the mean genes per
//! genome of what it times; the Python side prints the same.
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use neat_core::checkpoint::PopulationState;
use neat_core::rng::NeatRng;
use neat_core::{Config, Genome, Population, SpeciesSet};

fn fitness(g: &Genome, _: &Config) -> f64 {
    g.connections
        .values()
        .filter(|c| c.enabled)
        .map(|c| c.weight)
        .sum::<f64>()
}

/// The evaluated population of `seed` after 20 generations.
fn grown(config: &Config, seed: u64) -> PopulationState {
    let mut pop = Population::new(config.clone(), seed);
    pop.run(
        |gs, cfg| neat_core::parallel::evaluate_serial(gs, cfg, &fitness),
        20,
    )
    .unwrap();
    let mut state = pop.state();
    neat_core::parallel::evaluate_serial(&mut state.population, config, &fitness);
    state
}

/// One generation from `state`: reproduce then speciate, on a fresh copy.
fn generation(
    config: &Config,
    state: &PopulationState,
) -> impl FnOnce() -> (Vec<(u64, Genome)>, SpeciesSet) + use<> {
    let (genomes, mut species, mut repro, mut rng) = (
        state.population.clone(),
        state.species.clone(),
        state.reproduction.clone(),
        NeatRng::from_state(&state.rng),
    );
    let (config, generation) = (config.clone(), state.generation);
    move || {
        let next = repro.reproduce(
            &config,
            &mut species,
            genomes,
            generation,
            &mut rng,
            &mut [],
        );
        species.speciate(&config, &next, generation);
        (next, species)
    }
}

/// Mean node and connection genes per genome over `states`.
fn genes_per_genome(states: &[PopulationState]) -> (f64, f64) {
    let genomes = states.iter().flat_map(|s| &s.population);
    let n = genomes.clone().count() as f64;
    let nodes: usize = genomes.clone().map(|(_, g)| g.nodes.len()).sum();
    let conns: usize = genomes.map(|(_, g)| g.connections.len()).sum();
    (nodes as f64 / n, conns as f64 / n)
}

fn bench(c: &mut Criterion) {
    for pop_size in [30usize, 150] {
        let mut config = Config::thesis_neat();
        config.neat.pop_size = pop_size;
        let state = grown(&config, 1);
        let (nodes, conns) = genes_per_genome(std::slice::from_ref(&state));
        println!("genes/seed1/pop{pop_size} nodes={nodes:.2} connections={conns:.2}");
        c.bench_function(&format!("reproduce_speciate/pop{pop_size}"), |b| {
            b.iter_batched(
                || generation(&config, &state),
                |run| black_box(run()),
                // The copy is made right before each timed generation, as the Python
                // side's deepcopy (and as in a run, where the population was just
                // evaluated); batched setup would time populations gone cold in cache.
                BatchSize::PerIteration,
            )
        });

        let states: Vec<PopulationState> = (1..=10).map(|seed| grown(&config, seed)).collect();
        let (nodes, conns) = genes_per_genome(&states);
        println!("genes/seeds1-10/pop{pop_size} nodes={nodes:.2} connections={conns:.2}");
        c.bench_function(
            &format!("reproduce_speciate_seeds1-10/pop{pop_size}"),
            |b| {
                // As the Python side: each generation on a copy made right before it, the
                // time summed over the ten seeds (and the copying and dropping not timed).
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        for s in &states {
                            let run = generation(&config, s);
                            let start = Instant::now();
                            let out = black_box(run());
                            total += start.elapsed();
                            drop(out);
                        }
                    }
                    total
                })
            },
        );

        // Speciation alone, to see where the time goes.
        let mut species = state.species.clone();
        let mut repro = state.reproduction.clone();
        let mut rng = NeatRng::from_state(&state.rng);
        let next = repro.reproduce(
            &config,
            &mut species,
            state.population.clone(),
            state.generation,
            &mut rng,
            &mut [],
        );
        c.bench_function(&format!("speciate_only/pop{pop_size}"), |b| {
            b.iter_batched(
                || species.clone(),
                |mut s| {
                    s.speciate(&config, &next, state.generation);
                    black_box(s)
                },
                BatchSize::SmallInput,
            )
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
