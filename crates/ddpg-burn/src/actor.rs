//! The actor abstraction the agent is generic over, and the standard MLP actor.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation::{relu, tanh};
use burn::tensor::{Device, Tensor};
use rand_chacha::ChaCha8Rng;

use crate::frozen::{Activation, FrozenMlp};
use crate::layer::{OUTPUT_BOUND, fan_in_bound, linear_to_host, seeded_linear};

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
    /// A freshly initialised actor (PyTorch-style hidden layers, ±3·10⁻³ output layer).
    pub fn new(
        obs_dim: usize,
        hidden: [usize; 2],
        act_dim: usize,
        rng: &mut ChaCha8Rng,
        device: &Device,
    ) -> Self {
        Self {
            hidden1: seeded_linear(obs_dim, hidden[0], fan_in_bound(obs_dim), rng, device),
            hidden2: seeded_linear(hidden[0], hidden[1], fan_in_bound(hidden[0]), rng, device),
            output: seeded_linear(hidden[1], act_dim, OUTPUT_BOUND, rng, device),
        }
    }

    /// Copy the weights into an allocation-free forward pass for acting and evaluation.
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
