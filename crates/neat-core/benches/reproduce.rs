//! One generation of reproduce + speciate with the thesis config (Appendix A) at
//! population 30 and 150, after 20 warm-up generations so genomes have grown. The
//! fitness is a deterministic function of the genome (sum of enabled weights), as in
//! benches/peers/neat/bench_neat_python.py.
use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use neat_core::rng::NeatRng;
use neat_core::{Config, Genome, Population};

fn fitness(g: &Genome, _: &Config) -> f64 {
    g.connections
        .values()
        .filter(|c| c.enabled)
        .map(|c| c.weight)
        .sum::<f64>()
}

fn bench(c: &mut Criterion) {
    for pop_size in [30usize, 150] {
        let mut config = Config::thesis_neat();
        config.neat.pop_size = pop_size;
        let mut pop = Population::new(config.clone(), 1);
        pop.run(
            |gs, cfg| neat_core::parallel::evaluate_serial(gs, cfg, &fitness),
            20,
        )
        .unwrap();
        let mut state = pop.state();
        neat_core::parallel::evaluate_serial(&mut state.population, &config, &fitness);
        c.bench_function(&format!("reproduce_speciate/pop{pop_size}"), |b| {
            b.iter_batched(
                || {
                    (
                        state.population.clone(),
                        state.species.clone(),
                        state.reproduction.clone(),
                        NeatRng::from_state(&state.rng),
                    )
                },
                |(genomes, mut species, mut repro, mut rng)| {
                    let next = repro.reproduce(
                        &config,
                        &mut species,
                        genomes,
                        state.generation,
                        &mut rng,
                        &mut [],
                    );
                    species.speciate(&config, &next, state.generation);
                    black_box((next, species))
                },
                // The copy is made right before each timed generation, as the Python
                // side's deepcopy (and as in a run, where the population was just
                // evaluated); batched setup would time populations gone cold in cache.
                BatchSize::PerIteration,
            )
        });
        // The two halves separately, to see where the time goes.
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
