//! Frozen inference: weights copied out of burn into a fused, allocation-free forward pass.
//!
//! burn's per-operation dispatch costs microseconds per layer at batch 1; a racing loop that
//! acts every 20 ms of simulated time for millions of steps wants plain loops instead.

use thiserror::Error;

/// Activation applied after a frozen layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activation {
    /// No activation.
    Identity,
    /// max(0, x).
    Relu,
    /// tanh(x).
    Tanh,
}

impl Activation {
    #[inline(always)]
    fn apply(self, xs: &mut [f32]) {
        match self {
            Activation::Identity => {}
            Activation::Relu => xs.iter_mut().for_each(|x| *x = x.max(0.0)),
            Activation::Tanh => xs.iter_mut().for_each(|x| *x = x.tanh()),
        }
    }
}

/// A policy that acts on one observation at a time without gradients or allocation.
pub trait FrozenActor {
    /// Write the action for `obs` into `action`.
    fn act(&mut self, obs: &[f32], action: &mut [f32]);
    /// Observation width.
    fn obs_dim(&self) -> usize;
    /// Action width.
    fn act_dim(&self) -> usize;
}

/// Why layers could not be frozen into a network.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum FrozenError {
    /// No layers were given.
    #[error("a frozen network needs at least one layer")]
    Empty,
    /// A weight or bias buffer has the wrong length.
    #[error("layer {layer}: {what} has {got} values, expected {expected}")]
    Size {
        /// Layer index.
        layer: usize,
        /// "weight" or "bias".
        what: &'static str,
        /// Values given.
        got: usize,
        /// Values expected.
        expected: usize,
    },
    /// A layer's input width differs from the previous layer's output width.
    #[error("layer {layer} takes {d_in} inputs but the previous layer gives {previous}")]
    Chain {
        /// Layer index.
        layer: usize,
        /// Its input width.
        d_in: usize,
        /// The previous layer's output width.
        previous: usize,
    },
}

#[derive(Debug, Clone)]
struct Dense {
    /// Row-major `[d_in, d_out]` (burn's `Linear` layout): row `i` holds input `i`'s fan-out.
    weight: Vec<f32>,
    bias: Vec<f32>,
    d_in: usize,
    d_out: usize,
    activation: Activation,
}

/// A dense feed-forward network evaluated with plain loops on preallocated buffers.
#[derive(Debug, Clone)]
pub struct FrozenMlp {
    layers: Vec<Dense>,
    scratch: [Vec<f32>; 2],
    /// Whether this CPU has AVX2 and FMA (detected at construction).
    avx2: bool,
}

impl FrozenMlp {
    /// Build from `(weight [d_in × d_out] row-major, bias [d_out], d_in, d_out, activation)`.
    ///
    /// Masked networks freeze the same way: masked weights are simply zero.
    pub fn from_layers(
        layers: impl IntoIterator<Item = (Vec<f32>, Vec<f32>, usize, usize, Activation)>,
    ) -> Result<Self, FrozenError> {
        let mut dense: Vec<Dense> = Vec::new();
        for (layer, (weight, bias, d_in, d_out, activation)) in layers.into_iter().enumerate() {
            if weight.len() != d_in * d_out {
                return Err(FrozenError::Size {
                    layer,
                    what: "weight",
                    got: weight.len(),
                    expected: d_in * d_out,
                });
            }
            if bias.len() != d_out {
                return Err(FrozenError::Size {
                    layer,
                    what: "bias",
                    got: bias.len(),
                    expected: d_out,
                });
            }
            if let Some(prev) = dense.last()
                && prev.d_out != d_in
            {
                return Err(FrozenError::Chain {
                    layer,
                    d_in,
                    previous: prev.d_out,
                });
            }
            dense.push(Dense {
                weight,
                bias,
                d_in,
                d_out,
                activation,
            });
        }
        let widest = dense
            .iter()
            .map(|l| l.d_out)
            .max()
            .ok_or(FrozenError::Empty)?;
        Ok(Self {
            layers: dense,
            scratch: [vec![0.0; widest], vec![0.0; widest]],
            avx2: has_avx2(),
        })
    }
}

/// `out = x · W + b` for row-major `W [x.len(), out.len()]`: one contiguous axpy per input,
/// which the compiler vectorises without reassociating sums, so every instruction set gives
/// the same bits.
///
/// Inputs that are exactly zero (half of a ReLU layer's outputs) are skipped: `0·w` adds
/// nothing to a finite sum.
#[inline(always)]
fn dense_forward(x: &[f32], weight: &[f32], bias: &[f32], out: &mut [f32]) {
    out.copy_from_slice(bias);
    let d_out = out.len();
    for (&xi, row) in x.iter().zip(weight.chunks_exact(d_out)) {
        if xi == 0.0 {
            continue;
        }
        for (o, w) in out.iter_mut().zip(row) {
            *o += xi * w;
        }
    }
}

fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

impl FrozenActor for FrozenMlp {
    /// # Panics
    /// If `obs` or `action` has the wrong length.
    fn act(&mut self, obs: &[f32], action: &mut [f32]) {
        assert_eq!(obs.len(), self.obs_dim(), "observation width");
        assert_eq!(action.len(), self.act_dim(), "action width");
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is true only if the CPU reported AVX2 and FMA at construction.
            #[allow(unsafe_code)]
            unsafe {
                self.forward_avx2(obs, action)
            };
            return;
        }
        self.forward(obs, action);
    }

    fn obs_dim(&self) -> usize {
        self.layers[0].d_in
    }

    fn act_dim(&self) -> usize {
        self.layers[self.layers.len() - 1].d_out
    }
}

impl FrozenMlp {
    /// [`forward`](Self::forward) compiled for AVX2: the crate is built for baseline x86-64
    /// (SSE2, 4-wide), these loops vectorise 8-wide here. Rust never fuses `a·b + c` into an
    /// FMA on its own, and the loops do not reassociate, so both paths give the same bits.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn forward_avx2(&mut self, obs: &[f32], action: &mut [f32]) {
        self.forward(obs, action);
    }

    #[inline(always)]
    fn forward(&mut self, obs: &[f32], action: &mut [f32]) {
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
            dense_forward(x, &layer.weight, &layer.bias, out);
            layer.activation.apply(out);
            std::mem::swap(&mut input, &mut output);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computes_a_known_two_layer_network() {
        // x = [1, 2]; W1 = [[1, -1], [0.5, 1]] (rows = inputs); b1 = [0, -4]
        // h = relu([1 + 1, -1 + 2 - 4]) = [2, 0]; W2 = [[0.25], [3]], b2 = [0.1]
        let mut net = FrozenMlp::from_layers([
            (
                vec![1.0, -1.0, 0.5, 1.0],
                vec![0.0, -4.0],
                2,
                2,
                Activation::Relu,
            ),
            (vec![0.25, 3.0], vec![0.1], 2, 1, Activation::Tanh),
        ])
        .unwrap();
        let mut out = [0.0];
        net.act(&[1.0, 2.0], &mut out);
        assert!((out[0] - 0.6_f32.tanh()).abs() < 1e-7);
    }

    /// A 12 → 150 → 300 → 2 network with weights in ±0.2 and some exact zeros in the input.
    fn racing_sized() -> (FrozenMlp, Vec<Vec<f32>>) {
        let mut rng = crate::rng::seeded(7, 0);
        let mut draw = move || rand::RngExt::random_range(&mut rng, -0.2f32..0.2);
        let dims = [
            (12, 150, Activation::Relu),
            (150, 300, Activation::Relu),
            (300, 2, Activation::Tanh),
        ];
        let layers: Vec<_> = dims
            .iter()
            .map(|&(i, o, a)| {
                let w: Vec<f32> = (0..i * o).map(|_| draw()).collect();
                let b: Vec<f32> = (0..o).map(|_| draw()).collect();
                (w, b, i, o, a)
            })
            .collect();
        let obs = (0..16)
            .map(|k| {
                (0..12)
                    .map(|j| if (j + k) % 5 == 0 { 0.0 } else { draw() * 5.0 })
                    .collect()
            })
            .collect();
        (FrozenMlp::from_layers(layers).unwrap(), obs)
    }

    #[test]
    fn vectorised_and_baseline_paths_agree_bit_for_bit() {
        let (mut net, observations) = racing_sized();
        if !net.avx2 {
            println!("skipped: this CPU has no AVX2+FMA, so only the baseline path exists");
            return;
        }
        for obs in &observations {
            let (mut fast, mut plain) = ([0.0f32; 2], [0.0f32; 2]);
            net.act(obs, &mut fast);
            net.forward(obs, &mut plain);
            assert_eq!(
                fast.map(f32::to_bits),
                plain.map(f32::to_bits),
                "obs {obs:?}"
            );
            assert!(fast.iter().all(|a| a.abs() < 1.0 && *a != 0.0));
        }
    }

    #[test]
    fn rejects_layers_that_do_not_chain() {
        let err = FrozenMlp::from_layers([
            (vec![0.0; 6], vec![0.0; 3], 2, 3, Activation::Relu),
            (vec![0.0; 4], vec![0.0; 2], 2, 2, Activation::Tanh),
        ])
        .unwrap_err();
        assert_eq!(
            err,
            FrozenError::Chain {
                layer: 1,
                d_in: 2,
                previous: 3
            }
        );
    }
}
