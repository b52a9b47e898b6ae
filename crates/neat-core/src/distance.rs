//! The compatibility distance with pruning: speciation's inner loop.
//!
//! Speciation computes `O(population · species)` distances per generation but only
//! needs those below the threshold (or below the best so far), so the merge of the two
//! genomes' key-sorted genes stops once the partial sum shows the bound is out of reach.
//! The sums run over the same genes in the same (key) order with the same per-gene
//! formulas as [`Genome::distance`], so a returned value is bit-identical to it.

use crate::config::GenomeConfig;
use crate::genes::{connection_distance, node_distance};
use crate::genome::Genome;

/// [`Genome::distance`] of `a` and `b` if it is `< bound`, else `None`.
pub fn distance_below(a: &Genome, b: &Genome, config: &GenomeConfig, bound: f64) -> Option<f64> {
    let cd = config.compatibility_disjoint_coefficient;
    let cw = config.compatibility_weight_coefficient;
    // Pruning needs partial sums that only grow; otherwise compute it all.
    let prune = cd >= 0.0 && cw >= 0.0 && bound.is_finite();
    // A small slack keeps rounding (the running total is summed in a different order
    // from the exact result) from pruning a winner.
    let slack = |limit: f64| {
        if prune {
            limit + limit.abs() * 1e-9 + f64::MIN_POSITIVE
        } else {
            f64::INFINITY
        }
    };
    let (na, nb) = (a.nodes.as_slice(), b.nodes.as_slice());
    let mut node_part = 0.0;
    if !na.is_empty() || !nb.is_empty() {
        let max = na.len().max(nb.len()) as f64;
        let (h, d) = merge_bounded(
            na,
            nb,
            |(_, x), (_, y)| {
                node_distance(
                    x.bias - y.bias,
                    x.response - y.response,
                    x.activation != y.activation,
                    x.aggregation != y.aggregation,
                    cw,
                )
            },
            cd,
            slack(bound * max),
        )?;
        node_part = (h + cd * d as f64) / max;
    }
    let (ca, cb) = (a.connections.as_slice(), b.connections.as_slice());
    let mut connection_part = 0.0;
    if !ca.is_empty() || !cb.is_empty() {
        let max = ca.len().max(cb.len()) as f64;
        let (h, d) = merge_bounded(
            ca,
            cb,
            |(_, x), (_, y)| connection_distance(x.weight - y.weight, x.enabled != y.enabled, cw),
            cd,
            slack((bound - node_part) * max),
        )?;
        connection_part = (h + cd * d as f64) / max;
    }
    let total = node_part + connection_part;
    (total < bound).then_some(total)
}

/// Walks two key-sorted entry slices together: the sum of `dist` over shared keys (in
/// key order) and the number of keys present in only one. Gives up (`None`) once the
/// running `sum + cd · disjoint` exceeds `limit`.
#[inline]
fn merge_bounded<K: Ord, V>(
    a: &[(K, V)],
    b: &[(K, V)],
    dist: impl Fn(&(K, V), &(K, V)) -> f64,
    cd: f64,
    limit: f64,
) -> Option<(f64, usize)> {
    let (mut i, mut j) = (0, 0);
    let mut sum = 0.0;
    let mut disjoint = 0usize;
    // `sum + cd · disjoint` accumulated step by step: one add and compare per step.
    let mut running = 0.0;
    while let (Some(x), Some(y)) = (a.get(i), b.get(j)) {
        match x.0.cmp(&y.0) {
            std::cmp::Ordering::Less => {
                disjoint += 1;
                running += cd;
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                disjoint += 1;
                running += cd;
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                let d = dist(x, y);
                sum += d;
                running += d;
                i += 1;
                j += 1;
            }
        }
        if running > limit {
            return None;
        }
    }
    // The rest of the longer slice is disjoint: count it in one step.
    disjoint += (a.len() - i) + (b.len() - j);
    if sum + cd * disjoint as f64 > limit {
        return None;
    }
    Some((sum, disjoint))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::genome::NodeIndexer;
    use crate::rng::NeatRng;

    #[test]
    fn bounded_distance_agrees_with_distance() {
        let c = Config::thesis_neat().genome;
        let mut rng = NeatRng::seed_from_u64(8);
        let mut ix = NodeIndexer::new(&c);
        let mut pool: Vec<Genome> = (0..6)
            .map(|k| Genome::new_initial(k, &c, &mut ix, &mut rng))
            .collect();
        for _ in 0..10 {
            for g in pool.iter_mut() {
                g.mutate(&c, &mut ix, &mut rng);
            }
        }
        for a in &pool {
            for b in &pool {
                let d = a.distance(b, &c);
                for bound in [
                    0.0,
                    d * 0.5,
                    d,
                    d * 1.000001 + 1e-12,
                    d * 2.0,
                    f64::INFINITY,
                ] {
                    let expected = (d < bound).then_some(d);
                    assert_eq!(
                        distance_below(a, b, &c, bound),
                        expected,
                        "d {d} bound {bound}"
                    );
                }
            }
        }
    }
}
