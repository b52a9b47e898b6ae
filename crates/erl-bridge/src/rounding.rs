//! How far a [`GenomeActor`](crate::GenomeActor) (f32) can be from neat-core's
//! network (f64) on one observation: a first-order forward error bound, node by node.
//!
//! The actor computes every node in f32, so each node's value carries a rounding
//! error, and every later node multiplies the errors it reads by `|weight|` and by its
//! activation's slope (up to 2.5 for `tanh`, 5 for `sin`). A deep genome can therefore
//! miss neat-core by more than any fixed tolerance although nothing is wrong but f32;
//! this bound says by how much at most, whatever order the sums are taken in.

use std::collections::BTreeMap;

use neat_core::config::GenomeConfig;
use neat_core::{Genome, NodeKey};

use crate::activation::{UNIT_ROUNDOFF, rounding_bound, slope_bound};
use crate::error::ConvertError;
use crate::layering::Layering;

/// A neat-core output and the bound on how far the f32 actor's output can be from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounded {
    /// The output as neat-core's network computes it (f64).
    pub value: f64,
    /// `|actor output − value| ≤ error` (first order in the unit roundoff).
    pub error: f64,
}

/// `γ_n = n·u / (1 − n·u)`: the relative error of `n` chained f32 roundings.
fn gamma(n: usize) -> f64 {
    let nu = n as f64 * UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// Each output of `genome` on `obs` with the f32 error bound of the converted actor.
///
/// For a node `v = act(b + r·Σ wᵢ xᵢ)` whose inputs carry errors `eᵢ`, the f32 sum is
/// off by at most `Σ |wᵢ| eᵢ + γ_{n+2} Σ |wᵢ|(|xᵢ| + eᵢ)` (weights rounded to f32, `n`
/// products and additions in any order), the pre-activation by `|r|·e_s + γ_3(|b| +
/// |r|·|s|)` more (bias and response rounded, one product, one addition), and the
/// value by the activation's slope over that interval times it, plus the activation's
/// own rounding ([`rounding_bound`]). Proxies copy values exactly. Inputs are exact
/// (both sides read the same f32 observation).
pub fn f32_error_bound(
    genome: &Genome,
    config: &GenomeConfig,
    obs: &[f32],
) -> Result<Vec<Bounded>, ConvertError> {
    if obs.len() != config.num_inputs {
        return Err(ConvertError::ObservationWidth {
            got: obs.len(),
            expected: config.num_inputs,
        });
    }
    let layering = Layering::of_genome(genome, config)?;
    let mut incoming: BTreeMap<NodeKey, Vec<(NodeKey, f64)>> = BTreeMap::new();
    for &(s, t) in layering.edges() {
        incoming
            .entry(t)
            .or_default()
            .push((s, genome.connections[&(s, t)].weight));
    }
    let mut known: BTreeMap<NodeKey, Bounded> = config
        .input_keys()
        .into_iter()
        .zip(obs)
        .map(|(k, &x)| {
            let value = f64::from(x);
            (k, Bounded { value, error: 0.0 })
        })
        .collect();
    let mut order: Vec<(usize, NodeKey)> = layering
        .placed()
        .filter(|&(_, l)| l > 0)
        .map(|(k, l)| (l, k))
        .collect();
    order.sort_unstable();
    for (_, k) in order {
        let node = &genome.nodes[&k];
        let links = incoming.get(&k).map_or(&[][..], Vec::as_slice);
        let (mut sum, mut carried, mut magnitude) = (0.0f64, 0.0f64, 0.0f64);
        for &(s, w) in links {
            let x = known[&s];
            sum += w * x.value;
            carried += w.abs() * x.error;
            magnitude += w.abs() * (x.value.abs() + x.error);
        }
        let e_sum = carried + gamma(links.len() + 2) * magnitude;
        let (b, r) = (node.bias, node.response);
        let z = b + r * sum;
        let e_z = r.abs() * e_sum + gamma(3) * (b.abs() + r.abs() * (sum.abs() + e_sum));
        let a = node.activation.apply(z);
        // The activation's own rounding is taken at the exact z: the difference at the
        // f32 z is second order (u · e_z).
        let error =
            slope_bound(node.activation, z, e_z) * e_z + rounding_bound(node.activation, z, a);
        known.insert(k, Bounded { value: a, error });
    }
    Ok(config
        .output_keys()
        .into_iter()
        .map(|k| known[&k])
        .collect())
}
