//! Species and speciation by compatibility distance (neat-python's `DefaultSpeciesSet`,
//! with 2.0's ascending-key iteration for order independence).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::distance::distance_below;
use crate::genome::{Genome, GenomeKey};

/// A species key: a counter from 1.
pub type SpeciesKey = u64;

/// A species: a representative and the current members.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Species {
    pub key: SpeciesKey,
    /// Generation in which it was founded.
    pub created: usize,
    /// Last generation in which its species fitness improved.
    pub last_improved: usize,
    pub representative: Genome,
    /// Member genome keys, representative first then ascending.
    pub members: Vec<GenomeKey>,
    /// `species_fitness_func` of the members at the last stagnation update.
    pub fitness: Option<f64>,
    /// Adjusted fitness at the last reproduction.
    pub adjusted_fitness: Option<f64>,
    pub fitness_history: Vec<f64>,
}

impl Species {
    fn new(key: SpeciesKey, generation: usize, representative: Genome) -> Self {
        Self {
            key,
            created: generation,
            last_improved: generation,
            representative,
            members: Vec::new(),
            fitness: None,
            adjusted_fitness: None,
            fitness_history: Vec::new(),
        }
    }
}

/// All species of the population.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SpeciesSet {
    pub species: BTreeMap<SpeciesKey, Species>,
    genome_to_species: BTreeMap<GenomeKey, SpeciesKey>,
    next_species_key: SpeciesKey,
}

impl SpeciesSet {
    /// No species yet; keys start at 1.
    pub fn new() -> Self {
        Self {
            next_species_key: 1,
            ..Self::default()
        }
    }

    /// The species of a genome of the current population.
    pub fn species_of(&self, genome: GenomeKey) -> Option<SpeciesKey> {
        self.genome_to_species.get(&genome).copied()
    }

    /// Drops every species (complete extinction).
    pub fn clear(&mut self) {
        self.species.clear();
        self.genome_to_species.clear();
    }

    /// Partitions `population` into species.
    ///
    /// 1. Every existing species (ascending key) takes as its new representative the
    ///    unassigned genome closest to its old representative, whatever the distance.
    /// 2. Every other genome (ascending key) joins the species of the closest
    ///    representative with distance `<` `compatibility_threshold` (first on ties),
    ///    or founds a new species.
    pub fn speciate(
        &mut self,
        config: &Config,
        population: &[(GenomeKey, Genome)],
        generation: usize,
    ) {
        let gc = &config.genome;
        let threshold = config.species_set.compatibility_threshold;
        let mut order: Vec<usize> = (0..population.len()).collect();
        order.sort_by_key(|&i| population[i].0);
        let mut unspeciated: Vec<bool> = vec![true; population.len()];

        // (species key, representative index, member indices), in creation order.
        let mut assignments: Vec<(SpeciesKey, usize, Vec<usize>)> = Vec::new();
        for (&sid, s) in &self.species {
            let mut best: Option<(f64, usize)> = None;
            for &i in order.iter().filter(|&&i| unspeciated[i]) {
                let bound = best.map_or(f64::INFINITY, |(bd, _)| bd);
                if let Some(d) = distance_below(&s.representative, &population[i].1, gc, bound) {
                    best = Some((d, i));
                } else if best.is_none() {
                    // Only an infinite or NaN distance lands here; keep the first genome.
                    best = Some((f64::INFINITY, i));
                }
            }
            if let Some((_, i)) = best {
                unspeciated[i] = false;
                assignments.push((sid, i, vec![i]));
            }
        }
        // Children of one species are bred (and keyed) together, so the species the previous
        // genome joined is tried first: its small distance then prunes the other species'
        // merges early. The choice stays the first closest species in creation order, as
        // without the hint: an earlier species equal to the hint's distance still wins.
        let mut hint: Option<usize> = None;
        for &i in &order {
            if !unspeciated[i] {
                continue;
            }
            let g = &population[i].1;
            let distance = |slot: usize, bound: f64| {
                distance_below(&population[assignments[slot].1].1, g, gc, bound)
            };
            let mut best: Option<(f64, usize)> =
                hint.and_then(|h| distance(h, threshold).map(|d| (d, h)));
            for slot in 0..assignments.len() {
                if Some(slot) == hint {
                    continue;
                }
                let bound = match best {
                    None => threshold,
                    // `d < next_up(bd)` is `d <= bd`: a tie with a later slot goes to this one.
                    Some((bd, bs)) if slot < bs => bd.next_up(),
                    Some((bd, _)) => bd,
                };
                if let Some(d) = distance(slot, bound) {
                    best = Some((d, slot));
                }
            }
            match best {
                Some((_, slot)) => {
                    assignments[slot].2.push(i);
                    hint = Some(slot);
                }
                None => {
                    let sid = self.next_species_key;
                    self.next_species_key += 1;
                    assignments.push((sid, i, vec![i]));
                    hint = Some(assignments.len() - 1);
                }
            }
        }

        let mut kept = BTreeMap::new();
        self.genome_to_species.clear();
        for (sid, rep, members) in assignments {
            let representative = population[rep].1.clone();
            let mut s = self
                .species
                .remove(&sid)
                .unwrap_or_else(|| Species::new(sid, generation, representative.clone()));
            s.representative = representative;
            s.members = members.iter().map(|&i| population[i].0).collect();
            for &i in &members {
                self.genome_to_species.insert(population[i].0, sid);
            }
            kept.insert(sid, s);
        }
        // Species that captured no genome (more species than genomes) are dropped.
        self.species = kept;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genes::ConnectionGene;
    use crate::genome::NodeIndexer;
    use crate::rng::NeatRng;

    fn population(config: &Config, weights: &[f64]) -> Vec<(GenomeKey, Genome)> {
        let mut rng = NeatRng::seed_from_u64(0);
        let mut ix = NodeIndexer::new(&config.genome);
        let base = Genome::new_initial(0, &config.genome, &mut ix, &mut rng);
        weights
            .iter()
            .enumerate()
            .map(|(i, &w)| {
                let mut g = base.clone();
                g.key = i as GenomeKey + 1;
                for c in g.connections.values_mut() {
                    *c = ConnectionGene { weight: w, ..*c };
                }
                (g.key, g)
            })
            .collect()
    }

    #[test]
    fn threshold_splits_species_hand_computed() {
        let mut config = Config::xor();
        // Distance between all-weight-a and all-weight-b genomes (2 conns, same nodes):
        // 0.5 · |a − b| · 2 / 2 = 0.5 · |a − b|.
        config.species_set.compatibility_threshold = 1.0;
        let pop = population(&config, &[0.0, 1.0, 1.9, 5.0, 5.5]);
        let mut set = SpeciesSet::new();
        set.speciate(&config, &pop, 0);
        let groups: Vec<Vec<GenomeKey>> = set.species.values().map(|s| s.members.clone()).collect();
        // 1.9 is 0.95 from 0.0 (joins 1); 5.0 founds 2; 5.5 joins 2.
        assert_eq!(groups, vec![vec![1, 2, 3], vec![4, 5]]);
        assert_eq!(set.species_of(5), Some(2));
    }

    #[test]
    fn a_tie_goes_to_the_older_species_even_after_the_hint() {
        let mut config = Config::xor();
        config.species_set.compatibility_threshold = 1.0;
        // 0.0 founds species 1, 2.0 (distance 1.0) founds 2, 1.8 joins 2 (the hint for the
        // next genome); 1.0 is 0.5 from both representatives and joins species 1.
        let pop = population(&config, &[0.0, 2.0, 1.8, 1.0]);
        let mut set = SpeciesSet::new();
        set.speciate(&config, &pop, 0);
        let groups: Vec<Vec<GenomeKey>> = set.species.values().map(|s| s.members.clone()).collect();
        assert_eq!(groups, vec![vec![1, 4], vec![2, 3]]);
    }

    #[test]
    fn existing_species_always_capture_the_closest_genome() {
        let mut config = Config::xor();
        config.species_set.compatibility_threshold = 1.0;
        let mut set = SpeciesSet::new();
        set.speciate(&config, &population(&config, &[0.0, 10.0]), 0);
        assert_eq!(set.species.len(), 2);
        // Next generation: both genomes near 10; species 1 still takes one of them.
        let next: Vec<_> = population(&config, &[9.0, 10.0])
            .into_iter()
            .map(|(k, mut g)| {
                g.key = k + 10;
                (k + 10, g)
            })
            .collect();
        set.speciate(&config, &next, 1);
        assert_eq!(set.species[&1].members, vec![11]);
        assert_eq!(set.species[&2].members, vec![12]);
    }

    #[test]
    fn a_representative_tie_goes_to_the_first_genome_in_key_order() {
        let mut config = Config::xor();
        config.species_set.compatibility_threshold = 1.0;
        let mut set = SpeciesSet::new();
        // Genome 2 (weights 4.0) represents species 2 and survives as an elite; genome 1 of
        // the next generation is its exact copy. Both are at distance 0 from the old
        // representative: the one first in key order, genome 1, must become the new one.
        set.speciate(&config, &population(&config, &[0.0, 4.0]), 0);
        assert_eq!(set.species[&2].representative.key, 2);
        set.speciate(&config, &population(&config, &[4.0, 4.0, 0.0]), 1);
        assert_eq!(set.species[&1].members, vec![3]);
        assert_eq!(set.species[&2].representative.key, 1);
        assert_eq!(set.species[&2].members, vec![1, 2]);
    }
}
