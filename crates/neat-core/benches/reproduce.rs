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

#[path = "../examples/thesis_generation/mod.rs"]
mod thesis_generation;
use thesis_generation::{NextGeneration, config, genes_per_genome, grown};

fn bench(c: &mut Criterion) {
    for pop_size in [30usize, 150] {
        let config = config(pop_size);
        let state = grown(&config, 1, 20).unwrap();
        let (nodes, conns) = genes_per_genome(std::slice::from_ref(&state));
        println!("genes/seed1/pop{pop_size} nodes={nodes:.2} connections={conns:.2}");
        c.bench_function(&format!("reproduce_speciate/pop{pop_size}"), |b| {
            b.iter_batched(
                || NextGeneration::of(&state),
                |next| black_box(next.run(&config)),
                // The copy is made right before each timed generation, as the Python
                // side's deepcopy (and as in a run, where the population was just
                // evaluated); batched setup would time populations gone cold in cache.
                BatchSize::PerIteration,
            )
        });

        let states: Vec<PopulationState> = (1..=10)
            .map(|seed| grown(&config, seed, 20).unwrap())
            .collect();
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
                            let next = NextGeneration::of(s);
                            let start = Instant::now();
                            let out = black_box(next.run(&config));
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
