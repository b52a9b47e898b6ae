//! The population and the generational loop (neat-python's `Population.run`):
//! evaluate, report, test the fitness criterion, reproduce, handle extinction, speciate.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::checkpoint::{self, CheckpointError, PopulationState};
use crate::config::Config;
use crate::genome::{Genome, GenomeError, GenomeKey};
use crate::parallel;
use crate::reporting::Reporter;
use crate::reproduction::Reproduction;
use crate::rng::NeatRng;
use crate::species::SpeciesSet;

/// What can stop a run.
#[derive(Debug, Error)]
pub enum PopulationError {
    /// The fitness function left a genome without a fitness.
    #[error("generation {generation}: genome {genome} has no fitness after evaluation")]
    MissingFitness {
        generation: usize,
        genome: GenomeKey,
    },
    /// The fitness function gave NaN.
    #[error("generation {generation}: genome {genome} has fitness NaN")]
    NanFitness {
        generation: usize,
        genome: GenomeKey,
    },
    /// Every species stagnated and `reset_on_extinction` is False.
    #[error(
        "generation {generation}: complete extinction (every species stagnated) and reset_on_extinction is False"
    )]
    CompleteExtinction { generation: usize },
    /// `run` was asked for zero generations and nothing was evaluated before.
    #[error("no generation has been evaluated")]
    NothingEvaluated,
    /// An inserted genome does not fit the config.
    #[error(transparent)]
    InvalidGenome(#[from] GenomeError),
    /// No genome with that key in the current population.
    #[error("no genome {0} in the current population")]
    UnknownGenome(GenomeKey),
    /// Saving or loading a checkpoint failed.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// Checkpoint every `interval` generations to `{prefix}{next generation}`.
#[derive(Debug, Clone)]
struct Checkpointer {
    interval: usize,
    prefix: PathBuf,
}

/// A population of genomes evolving under a config.
pub struct Population {
    config: Config,
    rng: NeatRng,
    population: Vec<(GenomeKey, Genome)>,
    species: SpeciesSet,
    reproduction: Reproduction,
    generation: usize,
    best_genome: Option<Genome>,
    solved_at: Option<usize>,
    reporters: Vec<Box<dyn Reporter>>,
    checkpointer: Option<Checkpointer>,
}

impl std::fmt::Debug for Population {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Population")
            .field("generation", &self.generation)
            .field("genomes", &self.population.len())
            .field("species", &self.species.species.len())
            .field("reporters", &self.reporters.len())
            .finish_non_exhaustive()
    }
}

impl Population {
    /// `pop_size` new genomes (keys 1..=pop_size), speciated at generation 0. Every
    /// random draw of the run comes from a ChaCha8 generator seeded with `seed`.
    pub fn new(config: Config, seed: u64) -> Self {
        let mut rng = NeatRng::seed_from_u64(seed);
        let mut reproduction = Reproduction::new(&config);
        let population = reproduction.create_new(&config, config.neat.pop_size, &mut rng);
        let mut species = SpeciesSet::new();
        species.speciate(&config, &population, 0);
        Self {
            config,
            rng,
            population,
            species,
            reproduction,
            generation: 0,
            best_genome: None,
            solved_at: None,
            reporters: Vec::new(),
            checkpointer: None,
        }
    }

    /// [`Population::new`] seeded with the config's `seed` key (neat-python 2.0), or 0.
    pub fn from_config_seed(config: Config) -> Self {
        let seed = config.neat.seed.unwrap_or(0);
        Self::new(config, seed)
    }

    /// Adds a reporter; it receives every event from now on.
    pub fn add_reporter(&mut self, reporter: Box<dyn Reporter>) {
        self.reporters.push(reporter);
    }

    /// Saves a checkpoint every `interval` generations (after speciation) to
    /// `{prefix}{n}`, where `n` is the index of the next, not yet evaluated generation.
    pub fn checkpoint_every(&mut self, interval: usize, prefix: impl Into<PathBuf>) {
        self.checkpointer = Some(Checkpointer {
            interval: interval.max(1),
            prefix: prefix.into(),
        });
    }

    /// The config.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The current genomes, in neat-python's population order.
    pub fn genomes(&self) -> &[(GenomeKey, Genome)] {
        &self.population
    }

    /// The species of the current genomes.
    pub fn species(&self) -> &SpeciesSet {
        &self.species
    }

    /// The index of the generation to be evaluated next (or just evaluated, if the
    /// last run stopped on a solution).
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The fittest genome evaluated so far.
    pub fn best_genome(&self) -> Option<&Genome> {
        self.best_genome.as_ref()
    }

    /// The generation in which the fitness criterion was met, if it was.
    pub fn solved_at(&self) -> Option<usize> {
        self.solved_at
    }

    /// Adds `genome` (e.g. one trained elsewhere) to the current, not yet evaluated
    /// population under a fresh key, and re-speciates. Returns the new key. The next
    /// reproduction brings the population back to `pop_size`.
    pub fn insert_genome(&mut self, mut genome: Genome) -> Result<GenomeKey, PopulationError> {
        genome.validate(&self.config.genome)?;
        let key = self.reproduction.next_genome_key();
        genome.key = key;
        genome.fitness = None;
        self.reproduction.reserve_for(&genome);
        self.population.push((key, genome));
        self.species
            .speciate(&self.config, &self.population, self.generation);
        Ok(key)
    }

    /// Replaces the genome `old` of the current population by `genome` under a fresh
    /// key, and re-speciates. Returns the new key.
    pub fn replace_genome(
        &mut self,
        old: GenomeKey,
        genome: Genome,
    ) -> Result<GenomeKey, PopulationError> {
        genome.validate(&self.config.genome)?;
        let idx = self
            .population
            .iter()
            .position(|(k, _)| *k == old)
            .ok_or(PopulationError::UnknownGenome(old))?;
        self.population.remove(idx);
        self.insert_genome(genome)
    }

    /// Runs up to `n` generations with a fitness function that must set `fitness` on
    /// every genome of the slice (neat-python's `eval_genomes(genomes, config)`).
    /// Returns the fittest genome seen.
    pub fn run<F>(&mut self, mut fitness_fn: F, n: usize) -> Result<Genome, PopulationError>
    where
        F: FnMut(&mut [(GenomeKey, Genome)], &Config),
    {
        for _ in 0..n {
            let solved = self.step(&mut fitness_fn)?;
            if solved {
                break;
            }
        }
        if self.config.neat.no_fitness_termination
            && let Some(best) = &self.best_genome
        {
            for r in self.reporters.iter_mut() {
                r.found_solution(&self.config, self.generation, best);
            }
        }
        self.best_genome
            .clone()
            .ok_or(PopulationError::NothingEvaluated)
    }

    /// [`Population::run`] with a per-genome fitness, evaluated in parallel with the
    /// `parallel` feature; results are identical to serial evaluation.
    pub fn run_per_genome<F>(&mut self, fitness: F, n: usize) -> Result<Genome, PopulationError>
    where
        F: Fn(&Genome, &Config) -> f64 + Sync,
    {
        self.run(
            |genomes, config| parallel::evaluate(genomes, config, &fitness),
            n,
        )
    }

    /// One generation. Returns whether the fitness criterion was met (the loop stops
    /// before reproducing, as neat-python).
    fn step<F>(&mut self, fitness_fn: &mut F) -> Result<bool, PopulationError>
    where
        F: FnMut(&mut [(GenomeKey, Genome)], &Config),
    {
        let generation = self.generation;
        for r in self.reporters.iter_mut() {
            r.start_generation(generation);
        }
        fitness_fn(&mut self.population, &self.config);

        let mut best: Option<&Genome> = None;
        let mut fitnesses = Vec::with_capacity(self.population.len());
        for (k, g) in &self.population {
            let f = g.fitness.ok_or(PopulationError::MissingFitness {
                generation,
                genome: *k,
            })?;
            if f.is_nan() {
                return Err(PopulationError::NanFitness {
                    generation,
                    genome: *k,
                });
            }
            fitnesses.push(f);
            if best.is_none_or(|b| f > b.fitness.unwrap_or(f64::NEG_INFINITY)) {
                best = Some(g);
            }
        }
        let Some(best) = best.cloned() else {
            return Err(PopulationError::NothingEvaluated);
        };
        for r in self.reporters.iter_mut() {
            r.post_evaluate(&self.config, &self.population, &self.species, &best);
        }
        if self
            .best_genome
            .as_ref()
            .is_none_or(|b| best.fitness > b.fitness)
        {
            self.best_genome = Some(best.clone());
        }

        if !self.config.neat.no_fitness_termination {
            let value = self.config.neat.fitness_criterion.apply(&fitnesses);
            if value >= self.config.neat.fitness_threshold {
                self.solved_at = Some(generation);
                for r in self.reporters.iter_mut() {
                    r.found_solution(&self.config, generation, &best);
                }
                return Ok(true);
            }
        }

        let evaluated = std::mem::take(&mut self.population);
        self.population = self.reproduction.reproduce(
            &self.config,
            &mut self.species,
            evaluated,
            generation,
            &mut self.rng,
            &mut self.reporters,
        );
        if self.species.species.is_empty() {
            for r in self.reporters.iter_mut() {
                r.complete_extinction();
            }
            if !self.config.neat.reset_on_extinction {
                return Err(PopulationError::CompleteExtinction { generation });
            }
            self.population = self.reproduction.create_new(
                &self.config,
                self.config.neat.pop_size,
                &mut self.rng,
            );
        }
        for r in self.reporters.iter_mut() {
            r.post_reproduction(&self.config, &self.population, &self.species);
        }
        self.species
            .speciate(&self.config, &self.population, generation);
        for r in self.reporters.iter_mut() {
            r.end_generation(&self.config, &self.population, &self.species);
        }
        self.generation += 1;

        if let Some(c) = &self.checkpointer
            && self.generation.is_multiple_of(c.interval)
        {
            let mut path = c.prefix.clone().into_os_string();
            path.push(self.generation.to_string());
            self.save_checkpoint(Path::new(&path))?;
        }
        Ok(false)
    }

    /// The complete state, for a checkpoint.
    pub fn state(&self) -> PopulationState {
        PopulationState {
            config: self.config.clone(),
            generation: self.generation,
            population: self.population.clone(),
            species: self.species.clone(),
            reproduction: self.reproduction.clone(),
            best_genome: self.best_genome.clone(),
            solved_at: self.solved_at,
            rng: self.rng.state(),
        }
    }

    /// A population continuing exactly from `state` (without reporters).
    pub fn from_state(state: PopulationState) -> Self {
        Self {
            rng: NeatRng::from_state(&state.rng),
            config: state.config,
            population: state.population,
            species: state.species,
            reproduction: state.reproduction,
            generation: state.generation,
            best_genome: state.best_genome,
            solved_at: state.solved_at,
            reporters: Vec::new(),
            checkpointer: None,
        }
    }

    /// Writes the complete state to `path` (atomically).
    pub fn save_checkpoint(&self, path: impl AsRef<Path>) -> Result<(), CheckpointError> {
        checkpoint::save(path.as_ref(), &self.state())
    }

    /// Restores a population saved by [`Population::save_checkpoint`]; running it
    /// continues exactly as the saved run would have.
    pub fn restore_checkpoint(path: impl AsRef<Path>) -> Result<Self, CheckpointError> {
        checkpoint::load(path.as_ref()).map(Self::from_state)
    }
}
