//! Evaluating a generation's genomes one by one, serially or on rayon's thread pool
//! (feature `parallel`). Each genome's fitness depends only on that genome, so both
//! give identical results.

use crate::config::Config;
use crate::genome::{Genome, GenomeKey};

/// Sets every genome's fitness to `f(genome, config)`, in population order.
pub fn evaluate_serial<F>(population: &mut [(GenomeKey, Genome)], config: &Config, f: &F)
where
    F: Fn(&Genome, &Config) -> f64,
{
    for (_, g) in population.iter_mut() {
        g.fitness = Some(f(g, config));
    }
}

/// Sets every genome's fitness to `f(genome, config)` on rayon's thread pool.
#[cfg(feature = "parallel")]
pub fn evaluate_parallel<F>(population: &mut [(GenomeKey, Genome)], config: &Config, f: &F)
where
    F: Fn(&Genome, &Config) -> f64 + Sync,
{
    use rayon::prelude::*;
    population
        .par_iter_mut()
        .for_each(|(_, g)| g.fitness = Some(f(g, config)));
}

/// [`evaluate_parallel`] with the `parallel` feature, [`evaluate_serial`] without.
pub fn evaluate<F>(population: &mut [(GenomeKey, Genome)], config: &Config, f: &F)
where
    F: Fn(&Genome, &Config) -> f64 + Sync,
{
    #[cfg(feature = "parallel")]
    evaluate_parallel(population, config, f);
    #[cfg(not(feature = "parallel"))]
    evaluate_serial(population, config, f);
}
