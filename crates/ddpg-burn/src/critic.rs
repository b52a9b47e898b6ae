//! The critic Q(s, a) with one output.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};
use rand_chacha::ChaCha8Rng;

use crate::layer::{OUTPUT_BOUND, fan_in_bound, seeded_linear};

/// `Q(s, a) = out(ReLU(h2([ReLU(h1(s)), a])))`, a single Q value per row.
///
/// The action enters at the second hidden layer, as in Lillicrap et al. (2015, §7):
/// the first layer builds state features alone, and the action is judged against them.
#[derive(Module, Debug)]
pub struct Critic {
    hidden1: Linear,
    hidden2: Linear,
    output: Linear,
}

impl Critic {
    /// A freshly initialised critic.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: [usize; 2],
        rng: &mut ChaCha8Rng,
        device: &Device,
    ) -> Self {
        let d2 = hidden[0] + act_dim;
        Self {
            hidden1: seeded_linear(obs_dim, hidden[0], fan_in_bound(obs_dim), rng, device),
            hidden2: seeded_linear(d2, hidden[1], fan_in_bound(d2), rng, device),
            output: seeded_linear(hidden[1], 1, OUTPUT_BOUND, rng, device),
        }
    }

    /// Q values `[batch, 1]` for observations `[batch, obs_dim]` and actions `[batch, act_dim]`.
    pub fn forward(&self, obs: Tensor<2>, action: Tensor<2>) -> Tensor<2> {
        let h = relu(self.hidden1.forward(obs));
        let h = relu(self.hidden2.forward(Tensor::cat(vec![h, action], 1)));
        self.output.forward(h)
    }
}
