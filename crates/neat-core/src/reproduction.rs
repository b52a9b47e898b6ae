//! Reproduction (neat-python's `DefaultReproduction`): stagnation, adjusted fitness,
//! spawn allocation, elitism, survival threshold, crossover and mutation.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::genome::{Genome, GenomeKey, NodeIndexer};
use crate::reporting::Reporter;
use crate::rng::NeatRng;
use crate::species::SpeciesSet;
use crate::stagnation;

/// The counters reproduction owns: genome keys (from 1) and hidden-node keys.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Reproduction {
    next_genome_key: GenomeKey,
    pub node_indexer: NodeIndexer,
}

impl Reproduction {
    /// Fresh counters.
    pub fn new(config: &Config) -> Self {
        Self {
            next_genome_key: 1,
            node_indexer: NodeIndexer::new(&config.genome),
        }
    }

    /// A fresh genome key.
    pub fn next_genome_key(&mut self) -> GenomeKey {
        let k = self.next_genome_key;
        self.next_genome_key += 1;
        k
    }

    /// Makes sure future genome and node keys are above those of `genome`.
    pub fn reserve_for(&mut self, genome: &Genome) {
        self.next_genome_key = self.next_genome_key.max(genome.key + 1);
        self.node_indexer.reserve_for(genome);
    }

    /// `n` new random genomes (neat-python's `create_new`).
    pub fn create_new(
        &mut self,
        config: &Config,
        n: usize,
        rng: &mut NeatRng,
    ) -> Vec<(GenomeKey, Genome)> {
        (0..n)
            .map(|_| {
                let key = self.next_genome_key();
                (
                    key,
                    Genome::new_initial(key, &config.genome, &mut self.node_indexer, rng),
                )
            })
            .collect()
    }

    /// The next generation from the evaluated `population`. An empty result means
    /// complete extinction (every species stagnated); `species_set` is then empty.
    pub fn reproduce(
        &mut self,
        config: &Config,
        species_set: &mut SpeciesSet,
        population: Vec<(GenomeKey, Genome)>,
        generation: usize,
        rng: &mut NeatRng,
        reporters: &mut [Box<dyn Reporter>],
    ) -> Vec<(GenomeKey, Genome)> {
        let pop_size = config.neat.pop_size;
        let fitness_of: HashMap<GenomeKey, f64, KeyHash> = population
            .iter()
            .map(|(k, g)| {
                (
                    *k,
                    g.fitness.expect("population evaluated before reproduction"),
                )
            })
            .collect();
        let mut by_key: HashMap<GenomeKey, Genome, KeyHash> = population.into_iter().collect();

        // Genomes of this generation that will not be elites, once they can no longer be
        // parents: children are bred into their memory (one allocation fewer per gene map;
        // the genes are copied in all the same).
        let mut dead: Vec<Genome> = Vec::new();
        let mut remaining = Vec::new();
        let mut all_fitnesses = Vec::new();
        for (sid, stagnant) in stagnation::update(config, species_set, &fitness_of, generation) {
            if stagnant {
                let s = species_set
                    .species
                    .remove(&sid)
                    .expect("species from update");
                dead.extend(s.members.iter().filter_map(|k| by_key.remove(k)));
                for r in reporters.iter_mut() {
                    r.species_stagnant(sid, &s);
                }
            } else {
                all_fitnesses.extend(
                    species_set.species[&sid]
                        .members
                        .iter()
                        .map(|k| fitness_of[k]),
                );
                remaining.push(sid);
            }
        }
        if remaining.is_empty() {
            species_set.clear();
            return Vec::new();
        }

        let min_f = all_fitnesses.iter().copied().fold(f64::INFINITY, f64::min);
        let max_f = all_fitnesses
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let range = (max_f - min_f).max(1.0);
        let mut adjusted = Vec::with_capacity(remaining.len());
        let mut previous_sizes = Vec::with_capacity(remaining.len());
        for sid in &remaining {
            let s = species_set.species.get_mut(sid).expect("remaining species");
            let mean =
                s.members.iter().map(|k| fitness_of[k]).sum::<f64>() / s.members.len() as f64;
            let af = (mean - min_f) / range;
            s.adjusted_fitness = Some(af);
            adjusted.push(af);
            previous_sizes.push(s.members.len());
        }
        let avg = adjusted.iter().sum::<f64>() / adjusted.len() as f64;
        for r in reporters.iter_mut() {
            r.info(&format!("Average adjusted fitness: {avg:.3}"));
        }

        let rc = &config.reproduction;
        // Every surviving species keeps at least one member (neat-python asserts this).
        let min_size = rc.min_species_size.max(rc.elitism).max(1);
        let spawn_amounts = compute_spawn(&adjusted, &previous_sizes, pop_size, min_size);

        let mut new_population = Vec::with_capacity(pop_size);
        // Elites are moved, not cloned, once every species has picked its parents:
        // (position in `new_population`, genome key).
        let mut elite_slots = Vec::new();
        for (sid, spawn) in remaining.iter().zip(spawn_amounts) {
            let mut spawn = spawn.max(rc.elitism);
            let s = species_set.species.get_mut(sid).expect("remaining species");
            let mut old: Vec<(GenomeKey, f64)> =
                s.members.iter().map(|&k| (k, fitness_of[&k])).collect();
            s.members.clear();
            // Best first; a stable sort keeps ties in member order (representative, then
            // ascending key), as 0.92. (2.0 puts the larger key first; with that, XOR
            // solved 189/200 seeds here instead of 194/200, see BENCHMARKS.md.)
            old.sort_by(|a, b| b.1.total_cmp(&a.1));
            for &(k, _) in old.iter().take(rc.elitism) {
                elite_slots.push((new_population.len(), k));
                new_population.push((k, Genome::empty(k)));
                spawn = spawn.saturating_sub(1);
            }
            let cutoff = ((rc.survival_threshold * old.len() as f64).ceil() as usize).max(2);
            // Neither elites nor parents: dead now.
            let keep = if spawn == 0 {
                rc.elitism
            } else {
                cutoff.max(rc.elitism)
            };
            dead.extend(old.iter().skip(keep).filter_map(|(k, _)| by_key.remove(k)));
            if spawn == 0 {
                continue;
            }
            old.truncate(cutoff);
            for _ in 0..spawn {
                let p1 = old[rng.below(old.len())].0;
                let p2 = old[rng.below(old.len())].0;
                let key = self.next_genome_key();
                let mut child = dead.pop().unwrap_or_else(|| Genome::empty(key));
                child.become_child_of(key, &by_key[&p1], &by_key[&p2], rng);
                child.mutate(&config.genome, &mut self.node_indexer, rng);
                new_population.push((key, child));
            }
            // The parents that are not elites are dead too, once their children are born.
            let elites = rc.elitism.min(old.len());
            dead.extend(old[elites..].iter().filter_map(|(k, _)| by_key.remove(k)));
        }
        for (slot, k) in elite_slots {
            new_population[slot].1 = by_key.remove(&k).expect("elites are members");
        }
        new_population
    }
}

/// Hashing for genome keys, which are distinct counters: one multiply (Fibonacci
/// hashing) instead of SipHash. Only used for lookups, never iterated, so it cannot
/// affect results.
type KeyHash = BuildHasherDefault<KeyHasher>;

#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }

    fn write_u64(&mut self, k: u64) {
        self.0 = (self.0 ^ k).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

/// Spawn counts per species (neat-python's `compute_spawn`): each species moves half
/// way from its previous size toward its share of `pop_size` by adjusted fitness, at
/// least `min_size`; then the counts are scaled to `pop_size` and corrected to sum to
/// exactly `pop_size` (2.0's fix of 0.92's drift), looping until it fits where 2.0 gives
/// up after one pass. Only if `#species · min_size > pop_size` is the sum larger.
pub fn compute_spawn(
    adjusted: &[f64],
    previous_sizes: &[usize],
    pop_size: usize,
    min_size: usize,
) -> Vec<usize> {
    let af_sum: f64 = adjusted.iter().sum();
    let mut spawn: Vec<f64> = Vec::with_capacity(adjusted.len());
    for (&af, &ps) in adjusted.iter().zip(previous_sizes) {
        let target = if af_sum > 0.0 {
            (af / af_sum * pop_size as f64).max(min_size as f64)
        } else {
            min_size as f64
        };
        let d = (target - ps as f64) * 0.5;
        let c = d.round_ties_even();
        let mut s = ps as f64;
        if c.abs() > 0.0 {
            s += c;
        } else if d > 0.0 {
            s += 1.0;
        } else if d < 0.0 {
            s -= 1.0;
        }
        spawn.push(s);
    }
    let total: f64 = spawn.iter().sum();
    let norm = pop_size as f64 / total;
    let mut counts: Vec<usize> = spawn
        .iter()
        .map(|&n| ((n * norm).round_ties_even().max(0.0) as usize).max(min_size))
        .collect();

    let mut sum: usize = counts.iter().sum();
    if sum < pop_size {
        let mut order: Vec<usize> = (0..counts.len()).collect();
        order.sort_by_key(|&i| counts[i]);
        for &i in order.iter().cycle() {
            if sum == pop_size {
                break;
            }
            counts[i] += 1;
            sum += 1;
        }
    }
    while sum > pop_size {
        let mut order: Vec<usize> = (0..counts.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(counts[i]));
        let mut removed = false;
        for i in order {
            if sum == pop_size {
                break;
            }
            if counts[i] > min_size {
                counts[i] -= 1;
                sum -= 1;
                removed = true;
            }
        }
        if !removed {
            break;
        }
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spawn_moves_half_way_and_sums_to_pop_size() {
        // Shares 30 · (0.5, 0.25, 0.25) = 15, 7.5, 7.5 from sizes 10, 10, 10:
        // d = 2.5 → round 2 → 12; d = −1.25 → −1 → 9, 9; total 30, norm 1.
        assert_eq!(
            compute_spawn(&[0.5, 0.25, 0.25], &[10, 10, 10], 30, 2),
            vec![12, 9, 9]
        );
        // Zero adjusted fitness: targets min_size = 2; 10 → d = −4 → 6; 2 → d = 0 → 2;
        // scaled by 30/8: 22.5 → 22 (half to even), 7.5 → 8.
        assert_eq!(compute_spawn(&[0.0, 0.0], &[10, 2], 30, 2), vec![22, 8]);
    }

    #[test]
    fn exact_adjustment_loops_where_neat_python_2_gives_up() {
        // neat-python 2.0 raises on [24, 2, 2, 2, 2, 2] with P = 30, m = 2.
        let adjusted = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let prev = [20, 2, 2, 2, 2, 2];
        let s = compute_spawn(&adjusted, &prev, 30, 2);
        assert_eq!(s.iter().sum::<usize>(), 30);
        assert!(s.iter().all(|&n| n >= 2));
        // Impossible: 4 species of at least 10 in a population of 30.
        let s = compute_spawn(&[0.1; 4], &[8; 4], 30, 10);
        assert_eq!(s, vec![10; 4]);
    }
}
