//! Reporters: hooks called by the population loop at each stage of a generation (as
//! neat-python's `reporting.py`), and a stdout reporter printing what neat-python's does.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use crate::config::Config;
use crate::genome::{Genome, GenomeKey};
use crate::species::{Species, SpeciesKey, SpeciesSet};

/// Receives the events of a run. Every method has an empty default.
pub trait Reporter: Send {
    /// A generation is about to be evaluated.
    fn start_generation(&mut self, _generation: usize) {}
    /// The generation was evaluated; `best` is its fittest genome.
    fn post_evaluate(
        &mut self,
        _config: &Config,
        _population: &[(GenomeKey, Genome)],
        _species: &SpeciesSet,
        _best: &Genome,
    ) {
    }
    /// The next generation was bred (neat-python defines but never calls this; we do).
    fn post_reproduction(
        &mut self,
        _config: &Config,
        _population: &[(GenomeKey, Genome)],
        _species: &SpeciesSet,
    ) {
    }
    /// Every species went extinct.
    fn complete_extinction(&mut self) {}
    /// The fitness criterion was met (or, with `no_fitness_termination`, the run ended).
    fn found_solution(&mut self, _config: &Config, _generation: usize, _best: &Genome) {}
    /// A species was removed for stagnation.
    fn species_stagnant(&mut self, _key: SpeciesKey, _species: &Species) {}
    /// The new generation was speciated.
    fn end_generation(
        &mut self,
        _config: &Config,
        _population: &[(GenomeKey, Genome)],
        _species: &SpeciesSet,
    ) {
    }
    /// A free-form message.
    fn info(&mut self, _message: &str) {}
}

/// A shared reporter, so the caller can read it (e.g. statistics) after the run.
impl<R: Reporter> Reporter for Arc<Mutex<R>> {
    fn start_generation(&mut self, generation: usize) {
        lock(self).start_generation(generation);
    }
    fn post_evaluate(
        &mut self,
        config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
        best: &Genome,
    ) {
        lock(self).post_evaluate(config, population, species, best);
    }
    fn post_reproduction(
        &mut self,
        config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
    ) {
        lock(self).post_reproduction(config, population, species);
    }
    fn complete_extinction(&mut self) {
        lock(self).complete_extinction();
    }
    fn found_solution(&mut self, config: &Config, generation: usize, best: &Genome) {
        lock(self).found_solution(config, generation, best);
    }
    fn species_stagnant(&mut self, key: SpeciesKey, species: &Species) {
        lock(self).species_stagnant(key, species);
    }
    fn end_generation(
        &mut self,
        config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
    ) {
        lock(self).end_generation(config, population, species);
    }
    fn info(&mut self, message: &str) {
        lock(self).info(message);
    }
}

fn lock<R>(m: &Mutex<R>) -> std::sync::MutexGuard<'_, R> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Prints progress to stdout in neat-python's `StdOutReporter` layout.
#[derive(Debug)]
pub struct StdOutReporter {
    show_species_detail: bool,
    generation: usize,
    started: Option<Instant>,
    times: Vec<f64>,
}

impl StdOutReporter {
    /// `show_species_detail` prints the species table every generation.
    pub fn new(show_species_detail: bool) -> Self {
        Self {
            show_species_detail,
            generation: 0,
            started: None,
            times: Vec::new(),
        }
    }
}

impl Reporter for StdOutReporter {
    fn start_generation(&mut self, generation: usize) {
        self.generation = generation;
        println!("\n ****** Running generation {generation} ****** \n");
        self.started = Some(Instant::now());
    }

    fn post_evaluate(
        &mut self,
        _config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
        best: &Genome,
    ) {
        let f: Vec<f64> = population.iter().filter_map(|(_, g)| g.fitness).collect();
        let (mean, stdev) = mean_stdev(&f);
        println!("Population's average fitness: {mean:.5} stdev: {stdev:.5}");
        let sid = species
            .species_of(best.key)
            .map_or("-".to_string(), |s| s.to_string());
        let (nodes, conns) = best.size();
        println!(
            "Best fitness: {:.5} - size: ({nodes}, {conns}) - species {sid} - id {}",
            best.fitness.unwrap_or(f64::NAN),
            best.key
        );
    }

    fn end_generation(
        &mut self,
        _config: &Config,
        population: &[(GenomeKey, Genome)],
        species: &SpeciesSet,
    ) {
        let ns = species.species.len();
        if self.show_species_detail {
            println!(
                "Population of {} members in {ns} species:",
                population.len()
            );
            println!("   ID   age  size  fitness  adj fit  stag");
            println!("  ====  ===  ====  =======  =======  ====");
            for (sid, s) in &species.species {
                let age = self.generation - s.created;
                let f = s.fitness.map_or("--".to_string(), |f| format!("{f:.1}"));
                let af = s
                    .adjusted_fitness
                    .map_or("--".to_string(), |f| format!("{f:.3}"));
                let stag = self.generation - s.last_improved.min(self.generation);
                println!(
                    "  {sid:>4}  {age:>3}  {:>4}  {f:>7}  {af:>7}  {stag:>4}",
                    s.members.len()
                );
            }
        } else {
            println!("Population of {} members in {ns} species", population.len());
        }
        if let Some(t0) = self.started {
            let elapsed = t0.elapsed().as_secs_f64();
            self.times.push(elapsed);
            let last: Vec<f64> = self.times.iter().rev().take(10).copied().collect();
            let avg = last.iter().sum::<f64>() / last.len() as f64;
            println!("Generation time: {elapsed:.3} sec ({avg:.3} average)");
        }
    }

    fn complete_extinction(&mut self) {
        println!("All species extinct.");
    }

    fn found_solution(&mut self, _config: &Config, generation: usize, best: &Genome) {
        let (nodes, conns) = best.size();
        println!(
            "\nBest individual in generation {generation} meets fitness threshold - complexity: ({nodes}, {conns})"
        );
    }

    fn species_stagnant(&mut self, key: SpeciesKey, species: &Species) {
        if self.show_species_detail {
            println!(
                "\nSpecies {key} with {} members is stagnated: removing it",
                species.members.len()
            );
        }
    }

    fn info(&mut self, message: &str) {
        println!("{message}");
    }
}

/// Mean and population standard deviation (Python's `statistics.pstdev`, as
/// neat-python's `math_util.stdev`); `(0, 0)` for no values.
pub fn mean_stdev(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}
