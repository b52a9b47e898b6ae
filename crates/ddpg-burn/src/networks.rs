//! The two networks of DDPG: the actor μ(s) the agent is generic over (with the standard
//! MLP actor), the critic Q(s, a), and their seeded initialisation (burn's own
//! initializers draw from a global RNG).

use burn::module::{Module, Param};
use burn::nn::Linear;
use burn::tensor::activation::{relu, tanh};
use burn::tensor::{Device, Tensor, TensorData};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::frozen::{Activation, FrozenMlp};

/// Where the critic takes the action. The thesis does not say; the default is
/// stable-baselines3's, which learned Pendulum faster here (docs/ddpg.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum CriticAction {
    /// Concatenated with the first hidden layer's state features (Lillicrap et al. 2015,
    /// §7: "actions were not included until the 2nd hidden layer of Q").
    SecondLayer,
    /// Concatenated with the observation at the input (stable-baselines3, TD3).
    #[default]
    Input,
}

/// How the output layers of actor and critic are initialised. The thesis does not say; the
/// default is stable-baselines3's (PyTorch's), which learned Pendulum faster here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum OutputInit {
    /// U(±3·10⁻³) (Lillicrap et al. 2015, §7), so initial actions and Q values are near zero.
    Paper,
    /// U(±1/√fan_in), PyTorch's default, as every other layer (stable-baselines3).
    #[default]
    FanIn,
}

impl OutputInit {
    /// The uniform bound for an output layer with `d_in` inputs.
    pub fn bound(self, d_in: usize) -> f32 {
        match self {
            OutputInit::Paper => OUTPUT_BOUND,
            OutputInit::FanIn => fan_in_bound(d_in),
        }
    }
}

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

/// A `d_in → d_out` layer with weights and bias drawn from U(−bound, bound).
pub(crate) fn seeded_linear(
    d_in: usize,
    d_out: usize,
    bound: f32,
    rng: &mut ChaCha8Rng,
    device: &Device,
) -> Linear {
    let mut draw =
        |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-bound..=bound)).collect() };
    let weight = draw(d_in * d_out);
    let bias = draw(d_out);
    Linear {
        weight: Param::from_tensor(Tensor::from_data(
            TensorData::new(weight, [d_in, d_out]),
            device,
        )),
        bias: Some(Param::from_tensor(Tensor::from_data(
            TensorData::new(bias, [d_out]),
            device,
        ))),
    }
}

/// PyTorch's default bound for a hidden layer, 1/√fan_in.
pub(crate) fn fan_in_bound(d_in: usize) -> f32 {
    1.0 / (d_in as f32).sqrt()
}

/// The DDPG paper's bound for output layers, so initial actions and Q values are near zero.
pub(crate) const OUTPUT_BOUND: f32 = 3e-3;

/// The weight `[d_in, d_out]` and bias of a layer, copied to host memory.
pub(crate) fn linear_to_host(layer: &Linear) -> (Vec<f32>, Vec<f32>, [usize; 2]) {
    let w = layer.weight.val();
    let dims = w.dims();
    let weight = w.into_data().try_into_vec::<f32>().expect("f32 weights");
    let bias = match &layer.bias {
        Some(b) => b.val().into_data().try_into_vec::<f32>().expect("f32 bias"),
        None => vec![0.0; dims[1]],
    };
    (weight, bias, dims)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frozen::FrozenActor;
    use crate::rng::seeded;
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
