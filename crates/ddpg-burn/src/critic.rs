//! The critic Q(s, a) with one output.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};
use rand_chacha::ChaCha8Rng;

use crate::config::{CriticAction, OutputInit};
use crate::layer::{fan_in_bound, seeded_linear};

/// `Q(s, a)`, a single Q value per row, from two ReLU hidden layers.
///
/// [`CriticAction::SecondLayer`]: `out(ReLU(h2([ReLU(h1(s)), a])))` (the paper: the first
/// layer builds state features alone). [`CriticAction::Input`]:
/// `out(ReLU(h2(ReLU(h1([s, a])))))` (stable-baselines3). The layout is read back from the
/// layer widths, so a loaded checkpoint needs no extra flag.
#[derive(Module, Debug)]
pub struct Critic {
    hidden1: Linear,
    hidden2: Linear,
    output: Linear,
}

impl Critic {
    /// A freshly initialised critic taking the action where `action_at` says.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: [usize; 2],
        action_at: CriticAction,
        output_init: OutputInit,
        rng: &mut ChaCha8Rng,
        device: &Device,
    ) -> Self {
        let (d1, d2) = match action_at {
            CriticAction::SecondLayer => (obs_dim, hidden[0] + act_dim),
            CriticAction::Input => (obs_dim + act_dim, hidden[0]),
        };
        Self {
            hidden1: seeded_linear(d1, hidden[0], fan_in_bound(d1), rng, device),
            hidden2: seeded_linear(d2, hidden[1], fan_in_bound(d2), rng, device),
            output: seeded_linear(hidden[1], 1, output_init.bound(hidden[1]), rng, device),
        }
    }

    /// Where this critic takes the action.
    pub fn action_at(&self) -> CriticAction {
        let h1_out = self.hidden1.weight.shape().dims::<2>()[1];
        if self.hidden2.weight.shape().dims::<2>()[0] == h1_out {
            CriticAction::Input
        } else {
            CriticAction::SecondLayer
        }
    }

    /// Q values `[batch, 1]` for observations `[batch, obs_dim]` and actions `[batch, act_dim]`.
    pub fn forward(&self, obs: Tensor<2>, action: Tensor<2>) -> Tensor<2> {
        let h = match self.action_at() {
            CriticAction::SecondLayer => {
                let h = relu(self.hidden1.forward(obs));
                relu(self.hidden2.forward(Tensor::cat(vec![h, action], 1)))
            }
            CriticAction::Input => {
                let h = relu(self.hidden1.forward(Tensor::cat(vec![obs, action], 1)));
                relu(self.hidden2.forward(h))
            }
        };
        self.output.forward(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded;
    use burn::tensor::TensorData;

    fn q(critic: &Critic, obs: &[f32], action: &[f32], device: &Device) -> Vec<f32> {
        let n = action.len();
        let obs = Tensor::<2>::from_data(TensorData::new(obs.to_vec(), [n, 3]), device);
        let action = Tensor::<2>::from_data(TensorData::new(action.to_vec(), [n, 1]), device);
        critic
            .forward(obs, action)
            .into_data()
            .try_into_vec::<f32>()
            .unwrap()
    }

    #[test]
    fn both_layouts_judge_the_action_and_are_read_back_from_the_widths() {
        let device = Device::flex();
        for layout in [CriticAction::SecondLayer, CriticAction::Input] {
            let critic = Critic::new(
                3,
                1,
                [16, 8],
                layout,
                OutputInit::FanIn,
                &mut seeded(5, 0),
                &device,
            );
            assert_eq!(critic.action_at(), layout);
            let obs = [0.1, -0.4, 0.7, 0.1, -0.4, 0.7];
            let values = q(&critic, &obs, &[-1.0, 1.0], &device);
            assert_eq!(values.len(), 2);
            assert!(
                (values[0] - values[1]).abs() > 1e-4,
                "{layout:?}: Q ignores the action: {values:?}"
            );
        }
    }
}
