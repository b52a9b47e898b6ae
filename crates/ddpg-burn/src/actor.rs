//! The actor abstraction the agent is generic over, and the standard MLP actor.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation::{relu, tanh};
use burn::tensor::{Device, Tensor};
use rand_chacha::ChaCha8Rng;

use crate::config::OutputInit;
use crate::frozen::{Activation, FrozenMlp};
use crate::layer::{fan_in_bound, linear_to_host, seeded_linear};

/// A burn module mapping a batch of observations `[batch, obs_dim]` to a batch of
/// actions `[batch, act_dim]` in [−1, 1].
///
/// The DDPG agent, its critic and its training loop know nothing else about the actor.
/// Parameters are found through [`Module`]'s visitors, so any `#[derive(Module)]` struct
/// works, including one whose tensors are masked.
pub trait Actor: Module + 'static {
    /// Actions for a batch of observations; must be differentiable w.r.t. the parameters.
    fn forward(&self, obs: Tensor<2>) -> Tensor<2>;
    /// Observation width.
    fn obs_dim(&self) -> usize;
    /// Action width.
    fn act_dim(&self) -> usize;
    /// Called on the online actor after every optimizer step, e.g. to re-apply connection
    /// masks that Adam's update would otherwise fill in. The default does nothing.
    fn after_step(self) -> Self {
        self
    }
}

/// The standard DDPG actor: `obs → ReLU(h1) → ReLU(h2) → tanh(act)`.
#[derive(Module, Debug)]
pub struct MlpActor {
    hidden1: Linear,
    hidden2: Linear,
    output: Linear,
}

impl MlpActor {
    /// A freshly initialised actor: U(±1/√fan_in) in every layer (PyTorch's default, the
    /// crate's default [`OutputInit`]).
    pub fn new(
        obs_dim: usize,
        hidden: [usize; 2],
        act_dim: usize,
        rng: &mut ChaCha8Rng,
        device: &Device,
    ) -> Self {
        Self::with_output_init(obs_dim, hidden, act_dim, OutputInit::default(), rng, device)
    }

    /// A freshly initialised actor whose output layer is initialised as `output_init` says.
    pub fn with_output_init(
        obs_dim: usize,
        hidden: [usize; 2],
        act_dim: usize,
        output_init: OutputInit,
        rng: &mut ChaCha8Rng,
        device: &Device,
    ) -> Self {
        let out_bound = output_init.bound(hidden[1]);
        Self {
            hidden1: seeded_linear(obs_dim, hidden[0], fan_in_bound(obs_dim), rng, device),
            hidden2: seeded_linear(hidden[0], hidden[1], fan_in_bound(hidden[0]), rng, device),
            output: seeded_linear(hidden[1], act_dim, out_bound, rng, device),
        }
    }

    /// Copy the weights into an allocation-free forward pass for acting and evaluation.
    ///
    /// On an owned `MlpActor`, `actor.freeze()` resolves to burn's `Module::freeze` (which
    /// takes `self`); write `(&actor).freeze()` or `MlpActor::freeze(&actor)` there.
    pub fn freeze(&self) -> FrozenMlp {
        let layers = [&self.hidden1, &self.hidden2, &self.output];
        let acts = [Activation::Relu, Activation::Relu, Activation::Tanh];
        let host = layers.iter().zip(acts).map(|(l, act)| {
            let (w, b, [d_in, d_out]) = linear_to_host(l);
            (w, b, d_in, d_out, act)
        });
        FrozenMlp::from_layers(host).expect("an MlpActor's layers chain")
    }
}

impl Actor for MlpActor {
    fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        let x = relu(self.hidden1.forward(obs));
        let x = relu(self.hidden2.forward(x));
        tanh(self.output.forward(x))
    }

    fn obs_dim(&self) -> usize {
        self.hidden1.weight.shape().dims::<2>()[0]
    }

    fn act_dim(&self) -> usize {
        self.output.weight.shape().dims::<2>()[1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frozen::FrozenActor;
    use crate::rng::seeded;
    use burn::tensor::TensorData;

    #[test]
    fn frozen_copy_acts_like_the_burn_module() {
        let device = Device::flex();
        // Paper init keeps the outputs near 0; fan-in init makes them large enough to compare.
        let actor = MlpActor::with_output_init(
            12,
            [150, 300],
            2,
            OutputInit::FanIn,
            &mut seeded(3, 0),
            &device,
        );
        let mut frozen = MlpActor::freeze(&actor); // `actor.freeze()` is burn's Module::freeze
        for k in 0..8 {
            let obs: Vec<f32> = (0..12)
                .map(|j| ((j * 7 + k * 3) as f32 * 0.61).sin() * 2.0)
                .collect();
            let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, 12]), &device);
            let want = actor.forward(x).into_data().try_into_vec::<f32>().unwrap();
            let mut got = [0.0f32; 2];
            frozen.act(&obs, &mut got);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-5, "frozen {got:?} vs burn {want:?}");
            }
            assert!(
                want.iter().any(|w| w.abs() > 1e-2),
                "outputs too small to compare: {want:?}"
            );
        }
    }
}
