//! [`GenomeActor`]: a converted genome as a burn module of masked dense layers.
//!
//! Each dense layer computes `act(b ⊙ m_b + r ⊙ (x · (W ⊙ M + F)))`, where `M` marks
//! the trainable weights (the genome's connections), `F` holds the frozen weights
//! (1 from a proxy's origin), `m_b` the trainable biases (genome nodes, not proxies)
//! and `r` each node's response. Gradients never reach masked entries, so absent
//! connections stay absent and proxies stay exact through training.

use std::sync::Arc;

use burn::module::{Module, Param};
use burn::tensor::Tensor;
use ddpg_burn::{Actor, FrozenActor};
use neat_core::{Activation, Genome};
use serde::{Deserialize, Serialize};

use crate::activation::{apply_f32, apply_tensor};
use crate::layering::{Layering, ParameterCount};

/// A contiguous range of columns sharing one activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// The activation of these columns (`identity` for proxies).
    pub activation: Activation,
    /// First column.
    pub start: usize,
    /// Number of columns.
    pub len: usize,
}

/// Maximal runs of equal activations, in column order.
pub(crate) fn runs(activations: &[Activation]) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    for (i, &a) in activations.iter().enumerate() {
        match out.last_mut() {
            Some(r) if r.activation == a => r.len += 1,
            _ => out.push(Run {
                activation: a,
                start: i,
                len: 1,
            }),
        }
    }
    out
}

/// One dense layer with masks; see the module docs for the formula.
#[derive(Module, Debug)]
pub struct MaskedDense {
    /// `[d_in, d_out]`, burn's `Linear` layout.
    pub(crate) weight: Param<Tensor<2>>,
    /// `[d_out]`.
    pub(crate) bias: Param<Tensor<1>>,
    /// 1 where `weight` is trained, 0 where the entry is absent or frozen.
    pub(crate) weight_mask: Tensor<2>,
    /// Frozen weights (proxy links), 0 elsewhere.
    pub(crate) weight_fixed: Tensor<2>,
    /// 1 for genome nodes, 0 for proxies.
    pub(crate) bias_mask: Tensor<1>,
    /// Node responses; `None` when every response is 1.
    pub(crate) response: Option<Tensor<1>>,
    #[module(skip)]
    pub(crate) runs: Vec<Run>,
}

impl MaskedDense {
    /// The weight matrix actually applied.
    pub(crate) fn effective_weight(&self) -> Tensor<2> {
        self.weight.val() * self.weight_mask.clone() + self.weight_fixed.clone()
    }

    /// The bias actually applied.
    pub(crate) fn effective_bias(&self) -> Tensor<1> {
        self.bias.val() * self.bias_mask.clone()
    }

    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let mut z = x.matmul(self.effective_weight());
        if let Some(r) = &self.response {
            z = z * r.clone().unsqueeze::<2>();
        }
        let z = z + self.effective_bias().unsqueeze::<2>();
        match self.runs.as_slice() {
            [one] => apply_tensor(one.activation, z),
            runs => Tensor::cat(
                runs.iter()
                    .map(|r| apply_tensor(r.activation, z.clone().narrow(1, r.start, r.len)))
                    .collect(),
                1,
            ),
        }
    }
}

/// Whether the weights of connections the genome does not have may train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum AbsentConnections {
    /// Absent connections are zero and stay zero: the topology is kept (default).
    #[default]
    Frozen,
    /// Every weight into a genome node trains, starting from zero, except those whose
    /// connection would close a cycle through the genome's other (disabled or pruned)
    /// genes; a non-zero one comes back from [`GenomeActor::to_genome`] as an enabled
    /// connection. Proxy links stay frozen.
    Trainable,
}

/// What a [`GenomeActor`] was built from: enough to convert it back and to draw it.
#[derive(Debug, Clone)]
pub struct Structure {
    /// Columns of every layer, in the actor's column order.
    pub layering: Layering,
    /// The genome converted; back-conversion writes trained values into a copy of it, so
    /// pruned nodes and disabled connections come back as they were.
    pub template: Genome,
    /// Whether absent connections were allowed to train.
    pub absent: AbsentConnections,
}

/// A NEAT genome as a DDPG actor: masked dense layers with per-node bias, response
/// and activation, and exact pass-through proxies for skip connections.
///
/// Build it with [`GenomeActor::from_genome`](crate::GenomeActor::from_genome), train it
/// with `ddpg_burn::Ddpg::new`, and convert it back with
/// [`GenomeActor::to_genome`](crate::GenomeActor::to_genome).
#[derive(Module, Debug)]
pub struct GenomeActor {
    pub(crate) layers: Vec<MaskedDense>,
    #[module(skip)]
    pub(crate) structure: Arc<Structure>,
}

impl GenomeActor {
    /// The structure the actor was converted from.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// Parameter counts (genome connections, node biases, dense entries).
    pub fn parameter_count(&self) -> ParameterCount {
        let mut count = self.structure.layering.parameter_count();
        if self.structure.absent == AbsentConnections::Trainable {
            count.connection_weights = self
                .layers
                .iter()
                .map(|l| {
                    host(l.weight_mask.clone())
                        .iter()
                        .filter(|&&m| m != 0.0)
                        .count()
                })
                .sum();
        }
        count
    }

    /// Copies the effective weights out into an allocation-free forward pass.
    pub fn to_frozen(&self) -> FrozenGenomeActor {
        let layers: Vec<FrozenLayer> = self
            .layers
            .iter()
            .map(|l| {
                let w = l.effective_weight();
                let [d_in, d_out] = w.dims();
                FrozenLayer {
                    weight: host(w),
                    bias: host(l.effective_bias()),
                    response: l.response.clone().map(host),
                    runs: l.runs.clone(),
                    d_in,
                    d_out,
                }
            })
            .collect();
        let widest = layers.iter().map(|l| l.d_out).max().unwrap_or(0);
        FrozenGenomeActor {
            layers,
            scratch: [vec![0.0; widest], vec![0.0; widest]],
        }
    }
}

pub(crate) fn host<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("f32 data after convert")
}

impl Actor for GenomeActor {
    fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        self.layers.iter().fold(obs, |x, layer| layer.forward(x))
    }

    fn obs_dim(&self) -> usize {
        self.structure.layering.layers()[0].len()
    }

    fn act_dim(&self) -> usize {
        self.structure.layering.layers().last().map_or(0, Vec::len)
    }
}

#[derive(Debug, Clone)]
struct FrozenLayer {
    /// Row-major `[d_in, d_out]`.
    weight: Vec<f32>,
    bias: Vec<f32>,
    response: Option<Vec<f32>>,
    runs: Vec<Run>,
    d_in: usize,
    d_out: usize,
}

impl FrozenLayer {
    fn forward(&self, x: &[f32], out: &mut [f32]) {
        out.fill(0.0);
        for (xi, row) in x.iter().zip(self.weight.chunks_exact(self.d_out)) {
            for (o, w) in out.iter_mut().zip(row) {
                *o += xi * w;
            }
        }
        match &self.response {
            Some(r) => {
                for ((o, b), r) in out.iter_mut().zip(&self.bias).zip(r) {
                    *o = b + r * *o;
                }
            }
            None => {
                for (o, b) in out.iter_mut().zip(&self.bias) {
                    *o += b;
                }
            }
        }
        for run in &self.runs {
            let a = run.activation;
            if a != Activation::Identity {
                for o in &mut out[run.start..run.start + run.len] {
                    *o = apply_f32(a, *o);
                }
            }
        }
    }
}

/// A [`GenomeActor`]'s weights in plain buffers: one observation at a time, no burn,
/// no allocation.
#[derive(Debug, Clone)]
pub struct FrozenGenomeActor {
    layers: Vec<FrozenLayer>,
    scratch: [Vec<f32>; 2],
}

impl FrozenActor for FrozenGenomeActor {
    /// # Panics
    /// If `obs` or `action` has the wrong length.
    fn act(&mut self, obs: &[f32], action: &mut [f32]) {
        assert_eq!(obs.len(), self.obs_dim(), "observation width");
        assert_eq!(action.len(), self.act_dim(), "action width");
        let [a, b] = &mut self.scratch;
        let (mut input, mut output) = (a, b);
        let last = self.layers.len() - 1;
        for (k, layer) in self.layers.iter().enumerate() {
            let x: &[f32] = if k == 0 { obs } else { &input[..layer.d_in] };
            let out: &mut [f32] = if k == last {
                action
            } else {
                &mut output[..layer.d_out]
            };
            layer.forward(x, out);
            std::mem::swap(&mut input, &mut output);
        }
    }

    fn obs_dim(&self) -> usize {
        self.layers[0].d_in
    }

    fn act_dim(&self) -> usize {
        self.layers[self.layers.len() - 1].d_out
    }
}
