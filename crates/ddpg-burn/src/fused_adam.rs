//! Adam in one pass over each parameter, on the host.
//!
//! burn's [`Adam`] spends about fifteen tensor operations per parameter per step, each a
//! full pass over memory with its own allocation; on a CPU that cost more than the matrix
//! products of a DDPG update. [`FusedAdam`] does the same arithmetic in one loop over the
//! parameter, its gradient and both moments, in the same order of floating-point
//! operations, so it gives burn's results bit for bit (a test holds it to that) except
//! that a moment that would be subnormal is stored as zero (see [`flush_subnormal`]). Its
//! per-parameter state *is* burn's [`AdamState`], so checkpoints written with either
//! optimizer load into the other. Tensors that are not `f32` go to burn's own Adam.

use burn::optim::{
    Adam, AdamConfig, AdamState, AdaptiveMomentumState, LearningRate, ModuleOptimizer, Optimizer,
};
use burn::tensor::{DType, Device, Tensor, TensorData};

use crate::host::{f32_buffer, f32s, f32s_mut};

/// Adam as PyTorch and stable-baselines3 configure it (ε = 1e-8; burn's default is 1e-5),
/// fused: the agent's optimizer for both networks.
pub(crate) fn adam() -> ModuleOptimizer {
    FusedAdam::new(0.9, 0.999, 1e-8).init()
}

/// burn's `ModuleOptimizer` is not `Debug`; this wrapper is.
#[derive(Clone)]
pub(crate) struct OptimizerSlot(pub(crate) ModuleOptimizer);

impl std::fmt::Debug for OptimizerSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ModuleOptimizer(Adam)")
    }
}

/// Adam (Kingma & Ba 2015, burn's formulation, no AMSGrad or weight decay) fused per
/// parameter.
#[derive(Clone)]
pub struct FusedAdam {
    beta_1: f32,
    beta_2: f32,
    epsilon: f32,
    /// burn's Adam with the same settings, for tensors that are not `f32`.
    reference: Adam,
}

impl std::fmt::Debug for FusedAdam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FusedAdam")
            .field("beta_1", &self.beta_1)
            .field("beta_2", &self.beta_2)
            .field("epsilon", &self.epsilon)
            .finish_non_exhaustive()
    }
}

impl FusedAdam {
    /// β₁, β₂ and ε as in [`AdamConfig`].
    pub fn new(beta_1: f32, beta_2: f32, epsilon: f32) -> Self {
        let reference = AdamConfig::new()
            .with_beta_1(beta_1)
            .with_beta_2(beta_2)
            .with_epsilon(epsilon)
            .build();
        Self {
            beta_1,
            beta_2,
            epsilon,
            reference,
        }
    }

    /// A whole-module optimizer, like [`AdamConfig::init`].
    pub fn init(self) -> ModuleOptimizer {
        ModuleOptimizer::from(self)
    }
}

impl Optimizer for FusedAdam {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let device = tensor.device();
        let time = state.as_ref().map_or(0, |s| s.momentum.time) + 1;
        let mut tensors = vec![&tensor, &grad];
        if let Some(s) = &state {
            tensors.extend([&s.momentum.moment_1, &s.momentum.moment_2]);
        }
        let all_f32 = tensors.iter().all(|t| t.dtype() == DType::F32);
        if !all_f32 {
            // burn's Adam does the same step with tensor operations.
            return self.reference.step(lr, tensor, grad, state);
        }
        // Consumed, not cloned: a buffer nobody else holds is taken without a copy.
        let mut param = f32_buffer(tensor.into_data());
        let grad = f32_buffer(grad.into_data());
        let (mut m, mut v) = match state {
            Some(s) => (
                f32_buffer(s.momentum.moment_1.into_data()),
                f32_buffer(s.momentum.moment_2.into_data()),
            ),
            None => {
                let zeros =
                    || TensorData::new(vec![0.0f32; param.num_elements()], param.shape().clone());
                (zeros(), zeros())
            }
        };
        fused_step(
            self,
            lr as f32,
            time,
            f32s_mut(&mut param),
            f32s(&grad),
            f32s_mut(&mut m),
            f32s_mut(&mut v),
        );
        let back = |d: TensorData| Tensor::<D>::from_data(d, &device);
        let state = AdamState::new(AdaptiveMomentumState::new(time, back(m), back(v)));
        (back(param), Some(state))
    }

    fn to_device<const D: usize>(state: Self::State<D>, device: &Device) -> Self::State<D> {
        Adam::to_device(state, device)
    }
}

/// Zero for a subnormal `x` (|x| < 1.2·10⁻³⁸), else `x`.
///
/// A weight whose gradient stays zero (a dead ReLU) has moments that decay geometrically
/// into the subnormal range, where x86 arithmetic takes a microcode assist per operation:
/// in a DDPG run on the racing task that made this loop cost more than the rest of the
/// update. A moment that small moves its weight by less than 10⁻³⁰.
#[inline]
fn flush_subnormal(x: f32) -> f32 {
    if x.abs() < f32::MIN_POSITIVE { 0.0 } else { x }
}

/// One Adam step at iteration `time` (1-based), updating the parameter and both moments
/// in place.
///
/// The operations and their order are burn's (`adam.rs`): `m ← β₁m + (1−β₁)g`,
/// `v ← β₂v + (1−β₂)g²`, `θ ← θ − lr·(m·c)/(√v + ε·√(1−β₂ᵗ))` with
/// `c = √(1−β₂ᵗ)/(1−β₁ᵗ)`; on the first step burn starts from `m = (1−β₁)g`,
/// `v = (1−β₂)g²` rather than blending zeros, which the first branch repeats. The one
/// departure: moments that would be subnormal are stored as zero ([`flush_subnormal`]).
fn fused_step(
    adam: &FusedAdam,
    lr: f32,
    time: usize,
    param: &mut [f32],
    grad: &[f32],
    m: &mut [f32],
    v: &mut [f32],
) {
    let n = param.len();
    assert!(
        grad.len() == n && m.len() == n && v.len() == n,
        "Adam buffers of one parameter differ in length"
    );
    let (b1, b2) = (adam.beta_1, adam.beta_2);
    let (f1, f2) = (1.0 - b1, 1.0 - b2);
    let t = i32::try_from(time).unwrap_or(i32::MAX);
    let bias_correction2_sqrt = (1.0 - b2.powi(t)).sqrt();
    let combined_factor = bias_correction2_sqrt / (1.0 - b1.powi(t));
    let eps = adam.epsilon * bias_correction2_sqrt;
    let moments = param
        .iter_mut()
        .zip(grad)
        .zip(m.iter_mut().zip(v.iter_mut()));
    for ((p, &g), (m, v)) in moments {
        let (mi, vi) = if time == 1 {
            (g * f1, (g * g) * f2)
        } else {
            (*m * b1 + g * f1, *v * b2 + (g * g) * f2)
        };
        let (mi, vi) = (flush_subnormal(mi), flush_subnormal(vi));
        *m = mi;
        *v = vi;
        *p -= ((mi * combined_factor) / (vi.sqrt() + eps)) * lr;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::module::Module;
    use burn::optim::GradientsParams;

    use crate::host::parameter_values;
    use crate::networks::{Actor, MlpActor};
    use crate::rng::seeded;

    /// Parameters as bits: bit-for-bit comparisons.
    fn flat<M: Module>(m: &M) -> Vec<u32> {
        parameter_values(m).iter().map(|x| x.to_bits()).collect()
    }

    fn actor() -> MlpActor {
        MlpActor::new(3, [16, 8], 2, &mut seeded(4, 0), &Device::flex().autodiff())
    }

    /// `steps` steps (numbered from `from`) of a regression loss on an MLP.
    fn train(
        mut actor: MlpActor,
        optim: &mut ModuleOptimizer,
        from: usize,
        steps: usize,
    ) -> MlpActor {
        let device = Device::flex().autodiff();
        let x: Vec<f32> = (0..15).map(|i| (i as f32 * 0.7).sin()).collect();
        for step in from..from + steps {
            let obs = Tensor::<2>::from_data(TensorData::new(x.clone(), [5, 3]), &device);
            let target = (step as f32 * 0.1).cos();
            let loss = actor.forward(obs).sub_scalar(target).square().mean();
            let grads = GradientsParams::from_grads(loss.backward(), &actor);
            actor = optim.step(1e-2, actor, grads);
        }
        actor
    }

    fn burns_adam() -> ModuleOptimizer {
        AdamConfig::new().with_epsilon(1e-8).init()
    }

    fn fused() -> ModuleOptimizer {
        FusedAdam::new(0.9, 0.999, 1e-8).init()
    }

    fn differing(a: &MlpActor, b: &MlpActor) -> usize {
        let (a, b) = (flat(a), flat(b));
        assert_eq!(a.len(), b.len());
        a.iter().zip(&b).filter(|(x, y)| x != y).count()
    }

    #[test]
    fn gives_burns_adam_bit_for_bit() {
        let a = train(actor(), &mut burns_adam(), 0, 10);
        let b = train(actor(), &mut fused(), 0, 10);
        assert_eq!(differing(&a, &b), 0);
        // The comparison can fail: one step fewer leaves parameters elsewhere.
        let c = train(actor(), &mut burns_adam(), 0, 9);
        assert!(differing(&a, &c) > 0);
    }

    #[test]
    fn its_state_carries_over_to_burns_adam_and_back() {
        let mut optim = fused();
        let half = train(actor(), &mut optim, 0, 5);
        let bytes = optim.into_bytes().unwrap();
        let mut straight = fused().from_bytes(bytes.clone()).unwrap();
        let straight = train(half.clone(), &mut straight, 5, 5);

        // Fused state → burn's Adam for five steps → fused again for five.
        let mut as_burn = burns_adam()
            .from_bytes(bytes)
            .expect("burn's Adam reads FusedAdam's state");
        let three_quarters = train(half, &mut as_burn, 5, 3);
        let mut back = fused()
            .from_bytes(as_burn.into_bytes().unwrap())
            .expect("FusedAdam reads burn's state");
        let round_trip = train(three_quarters, &mut back, 8, 2);
        assert_eq!(differing(&straight, &round_trip), 0);
    }

    #[test]
    fn moments_that_would_be_subnormal_become_zero() {
        let adam = FusedAdam::new(0.9, 0.999, 1e-8);
        // A weight whose gradient has stopped: its moments decay by β each step.
        let (mut p, mut m, mut v) = ([0.5f32], [f32::MIN_POSITIVE], [f32::MIN_POSITIVE]);
        fused_step(&adam, 1e-3, 900, &mut p, &[0.0], &mut m, &mut v);
        assert_eq!((m[0].to_bits(), v[0].to_bits()), (0, 0));
        assert_eq!(p[0], 0.5);
        // Normal moments keep burn's arithmetic.
        let (mut m, mut v) = ([1.0f32], [1.0f32]);
        fused_step(&adam, 1e-3, 900, &mut p, &[0.0], &mut m, &mut v);
        assert_eq!((m[0], v[0]), (0.9, 0.999));
    }
}
