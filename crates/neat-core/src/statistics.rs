//! Per-generation statistics (neat-python's `StatisticsReporter`): best, mean, stdev and
//! median fitness, species sizes, and the best genome of each generation.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::genome::{Genome, GenomeKey};
use crate::reporting::{Reporter, mean_stdev};
use crate::species::{SpeciesKey, SpeciesSet};

/// The statistics of one evaluated generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    pub generation: usize,
    pub best_fitness: f64,
    pub mean_fitness: f64,
    pub stdev_fitness: f64,
    pub median_fitness: f64,
    /// Members per species.
    pub species_sizes: BTreeMap<SpeciesKey, usize>,
    /// Mean member fitness per species.
    pub species_fitness: BTreeMap<SpeciesKey, f64>,
    pub best_genome: Genome,
}

/// Collects [`GenerationStats`] for every generation. Share it with
/// `Arc<Mutex<StatisticsReporter>>` to read it after the run.
#[derive(Debug, Clone, Default)]
pub struct StatisticsReporter {
    generation: usize,
    pub generations: Vec<GenerationStats>,
}

impl StatisticsReporter {
    /// Empty statistics.
    pub fn new() -> Self {
        Self::default()
    }

    /// Best fitness per generation.
    pub fn best_fitnesses(&self) -> Vec<f64> {
        self.generations.iter().map(|g| g.best_fitness).collect()
    }

    /// Mean fitness per generation.
    pub fn mean_fitnesses(&self) -> Vec<f64> {
        self.generations.iter().map(|g| g.mean_fitness).collect()
    }

    /// The fittest genome seen (first on ties).
    pub fn best_genome(&self) -> Option<&Genome> {
        self.generations
            .iter()
            .map(|g| &g.best_genome)
            .reduce(|a, b| if b.fitness > a.fitness { b } else { a })
    }

    /// Writes `generation,best,mean,stdev,median,species` as CSV (sizes joined by `;`).
    pub fn write_csv(&self, path: impl AsRef<Path>) -> std::io::Result<()> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(f, "generation,best,mean,stdev,median,species_sizes")?;
        for g in &self.generations {
            let sizes: Vec<String> = g
                .species_sizes
                .iter()
                .map(|(k, n)| format!("{k}:{n}"))
                .collect();
            writeln!(
                f,
                "{},{},{},{},{},{}",
                g.generation,
                g.best_fitness,
                g.mean_fitness,
                g.stdev_fitness,
                g.median_fitness,
                sizes.join(";")
            )?;
        }
        f.flush()
    }
}

impl Reporter for StatisticsReporter {
    fn start_generation(&mut self, generation: usize) {
        self.generation = generation;
    }

    fn post_evaluate(
        &mut self,
        _config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
        best: &Genome,
    ) {
        let mut f: Vec<f64> = population.iter().filter_map(|(_, g)| g.fitness).collect();
        let (mean, stdev) = mean_stdev(&f);
        f.sort_by(f64::total_cmp);
        let n = f.len();
        let median = match n {
            0 => 0.0,
            _ if n % 2 == 1 => f[n / 2],
            _ => (f[n / 2 - 1] + f[n / 2]) / 2.0,
        };
        let fitness_of: std::collections::HashMap<GenomeKey, f64> = population
            .iter()
            .filter_map(|(k, g)| g.fitness.map(|f| (*k, f)))
            .collect();
        let species_sizes = species
            .species
            .iter()
            .map(|(k, s)| (*k, s.members.len()))
            .collect();
        let species_fitness = species
            .species
            .iter()
            .map(|(k, s)| {
                let v: Vec<f64> = s
                    .members
                    .iter()
                    .filter_map(|m| fitness_of.get(m).copied())
                    .collect();
                (*k, mean_stdev(&v).0)
            })
            .collect();
        self.generations.push(GenerationStats {
            generation: self.generation,
            best_fitness: best.fitness.unwrap_or(f64::NAN),
            mean_fitness: mean,
            stdev_fitness: stdev,
            median_fitness: median,
            species_sizes,
            species_fitness,
            best_genome: best.clone(),
        });
    }
}
