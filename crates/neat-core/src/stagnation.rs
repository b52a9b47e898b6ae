//! Stagnation: species whose fitness has not improved for `max_stagnation` generations
//! are removed, except the `species_elitism` best (neat-python's `DefaultStagnation`).

use std::collections::HashMap;
use std::hash::BuildHasher;

use crate::config::Config;
use crate::genome::GenomeKey;
use crate::species::{SpeciesKey, SpeciesSet};

/// Updates every species' fitness and history and returns `(species, is_stagnant)` in
/// ascending order of species fitness (stable), the order reproduction uses.
///
/// `fitness_of` gives each member's fitness.
pub fn update<S: BuildHasher>(
    config: &Config,
    species_set: &mut SpeciesSet,
    fitness_of: &HashMap<GenomeKey, f64, S>,
    generation: usize,
) -> Vec<(SpeciesKey, bool)> {
    let sc = &config.stagnation;
    let mut data: Vec<(SpeciesKey, f64)> = Vec::with_capacity(species_set.species.len());
    for (&sid, s) in species_set.species.iter_mut() {
        let prev = s
            .fitness_history
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let fitnesses: Vec<f64> = s.members.iter().map(|k| fitness_of[k]).collect();
        let f = sc.species_fitness_func.apply(&fitnesses);
        s.fitness = Some(f);
        s.fitness_history.push(f);
        s.adjusted_fitness = None;
        if f > prev {
            s.last_improved = generation;
        }
        data.push((sid, f));
    }
    data.sort_by(|a, b| a.1.total_cmp(&b.1));
    let n = data.len();
    let mut non_stagnant = n;
    let mut out = Vec::with_capacity(n);
    for (idx, (sid, _)) in data.into_iter().enumerate() {
        let s = &species_set.species[&sid];
        let stagnant_time = generation.saturating_sub(s.last_improved);
        let mut stagnant = non_stagnant > sc.species_elitism && stagnant_time >= sc.max_stagnation;
        if n - idx <= sc.species_elitism {
            stagnant = false;
        }
        if stagnant {
            non_stagnant -= 1;
        }
        out.push((sid, stagnant));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genome::Genome;
    use crate::species::Species;

    fn set_with(histories: &[(SpeciesKey, usize, f64)]) -> (SpeciesSet, HashMap<GenomeKey, f64>) {
        let mut set = SpeciesSet::new();
        let mut fit = HashMap::new();
        for &(sid, last_improved, f) in histories {
            set.species.insert(
                sid,
                Species {
                    key: sid,
                    created: 0,
                    last_improved,
                    representative: Genome::empty(sid),
                    members: vec![sid],
                    fitness: None,
                    adjusted_fitness: None,
                    fitness_history: vec![100.0],
                },
            );
            fit.insert(sid, f);
        }
        (set, fit)
    }

    #[test]
    fn stagnant_species_except_the_elite_ones() {
        let mut config = Config::thesis_neat(); // max_stagnation 10, species_elitism 2
        config.stagnation.species_elitism = 1;
        // Nobody improves on a history max of 100; all last improved at generation 0.
        let (mut set, fit) = set_with(&[(1, 0, 5.0), (2, 0, 7.0), (3, 0, 6.0)]);
        let r = update(&config, &mut set, &fit, 10);
        assert_eq!(
            r,
            vec![(1, true), (3, true), (2, false)],
            "ascending fitness, the best is protected"
        );
        let (mut set, fit) = set_with(&[(1, 0, 5.0), (2, 0, 7.0), (3, 0, 6.0)]);
        assert!(
            update(&config, &mut set, &fit, 9).iter().all(|&(_, s)| !s),
            "9 < max_stagnation"
        );
    }

    #[test]
    fn improvement_resets_the_clock() {
        let config = Config::thesis_neat();
        let (mut set, fit) = set_with(&[(1, 0, 150.0)]);
        let r = update(&config, &mut set, &fit, 20);
        assert_eq!(r, vec![(1, false)]);
        assert_eq!(set.species[&1].last_improved, 20);
        assert_eq!(set.species[&1].fitness_history, vec![100.0, 150.0]);
    }
}
