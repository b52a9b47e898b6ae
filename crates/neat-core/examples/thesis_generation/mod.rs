//! The workload the reproduce + speciate measurements share (benches/reproduce.rs and the
//! examples `reproduce_time` and `growth`), as benches/peers/neat/bench_neat_python.py
//! builds it on the Python side: the thesis config (Appendix A), a fitness that is a
//! deterministic function of the genome, populations grown for some generations.
#![allow(dead_code)] // each user takes what it needs

use neat_core::checkpoint::PopulationState;
use neat_core::rng::NeatRng;
use neat_core::{Config, Genome, GenomeKey, Population, PopulationError, SpeciesSet};

/// The sum of the enabled connections' weights.
pub fn fitness(g: &Genome, _: &Config) -> f64 {
    g.connections
        .values()
        .filter(|c| c.enabled)
        .map(|c| c.weight)
        .sum()
}

/// The thesis config at population `pop_size`.
pub fn config(pop_size: usize) -> Config {
    let mut config = Config::thesis_neat();
    config.neat.pop_size = pop_size;
    config
}

/// The population of `seed` after `generations`, evaluated, ready to reproduce.
pub fn grown(
    config: &Config,
    seed: u64,
    generations: usize,
) -> Result<PopulationState, PopulationError> {
    let mut pop = Population::new(config.clone(), seed);
    pop.run(
        |gs, cfg| neat_core::parallel::evaluate_serial(gs, cfg, &fitness),
        generations,
    )?;
    let mut state = pop.state();
    neat_core::parallel::evaluate_serial(&mut state.population, config, &fitness);
    Ok(state)
}

/// One generation from `state` on a fresh copy of it, the copy made here and the
/// generation run by [`NextGeneration::run`], so a timer can take the second alone.
pub struct NextGeneration {
    population: Vec<(GenomeKey, Genome)>,
    species: SpeciesSet,
    reproduction: neat_core::reproduction::Reproduction,
    rng: NeatRng,
    generation: usize,
}

impl NextGeneration {
    pub fn of(state: &PopulationState) -> Self {
        Self {
            population: state.population.clone(),
            species: state.species.clone(),
            reproduction: state.reproduction.clone(),
            rng: NeatRng::from_state(&state.rng),
            generation: state.generation,
        }
    }

    /// Reproduce, then speciate: the children and their species.
    pub fn run(mut self, config: &Config) -> (Vec<(GenomeKey, Genome)>, SpeciesSet) {
        let next = self.reproduction.reproduce(
            config,
            &mut self.species,
            self.population,
            self.generation,
            &mut self.rng,
            &mut [],
        );
        self.species.speciate(config, &next, self.generation);
        (next, self.species)
    }
}

/// Mean node and connection genes per genome over `states`.
pub fn genes_per_genome(states: &[PopulationState]) -> (f64, f64) {
    let genomes = states.iter().flat_map(|s| &s.population);
    let n = genomes.clone().count() as f64;
    let nodes: usize = genomes.clone().map(|(_, g)| g.nodes.len()).sum();
    let connections: usize = genomes.map(|(_, g)| g.connections.len()).sum();
    (nodes as f64 / n, connections as f64 / n)
}
