//! Plugging a custom actor into DDPG: a masked two-layer network, as a converted NEAT
//! genome would be. `cargo run -p ddpg-burn --release --example custom_actor`

use burn::module::{Module, Param};
use burn::nn::Linear;
use burn::tensor::activation::{relu, tanh};
use burn::tensor::{Device, Tensor, TensorData};
use ddpg_burn::{Actor, Ddpg, DdpgConfig, Pendulum, seeded, train};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Two dense layers whose first-layer connections are partly switched off by a mask.
#[derive(Module, Debug)]
struct MaskedActor {
    hidden: Linear,
    output: Linear,
    /// 0/1 per first-layer weight. A plain tensor field is a constant in burn: neither
    /// trained, blended into the target, nor saved (rebuild it from the genome).
    mask: Tensor<2>,
}

impl Actor for MaskedActor {
    fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        tanh(self.output.forward(relu(self.hidden.forward(obs))))
    }
    fn obs_dim(&self) -> usize {
        self.mask.dims()[0]
    }
    fn act_dim(&self) -> usize {
        self.output.weight.dims()[1]
    }
    /// Adam moves masked weights too; put them back to zero after every step.
    /// `detach()` then `require_grad()` keeps the weight a trainable leaf.
    fn after_step(mut self) -> Self {
        let mask = self.mask.clone();
        self.hidden.weight = self.hidden.weight.map(|w| {
            let w = (w * mask).detach();
            // During training the weight is an autodiff leaf; keep it trainable.
            if w.is_autodiff() { w.require_grad() } else { w }
        });
        self
    }
}

/// A `d_in → d_out` layer drawn from U(±bound) with a seeded generator (burn's own
/// initializers draw from a global one, so runs would differ).
fn seeded_linear(
    d_in: usize,
    d_out: usize,
    bound: f32,
    rng: &mut ChaCha8Rng,
    device: &Device,
) -> Linear {
    let mut draw =
        |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-bound..=bound)).collect() };
    let weight = TensorData::new(draw(d_in * d_out), [d_in, d_out]);
    let bias = TensorData::new(draw(d_out), [d_out]);
    Linear {
        weight: Param::from_tensor(Tensor::from_data(weight, device)),
        bias: Some(Param::from_tensor(Tensor::from_data(bias, device))),
    }
}

const USAGE: &str = "\
Trains DDPG on the built-in pendulum for 1000 steps with a custom actor: a two-layer
network with part of its first-layer connections masked off (as a converted NEAT genome
would be), and checks that the masked weights stay zero.

usage: cargo run -p ddpg-burn --release --example custom_actor";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let device = Device::flex();
    let mut rng = seeded(7, 0);
    let (obs, hidden, act) = (3, 16, 1);
    // Cut every connection from observation 0 (cos θ) to odd hidden units.
    let mask: Vec<f32> = (0..obs * hidden)
        .map(|k| {
            if k / hidden == 0 && k % 2 == 1 {
                0.0
            } else {
                1.0
            }
        })
        .collect();
    let mask = Tensor::<2>::from_data(TensorData::new(mask, [obs, hidden]), &device);
    let actor = MaskedActor {
        hidden: seeded_linear(obs, hidden, 0.5, &mut rng, &device),
        output: seeded_linear(hidden, act, 3e-3, &mut rng, &device),
        mask,
    }
    .after_step();

    let mut agent = Ddpg::new(actor, DdpgConfig::thesis());
    let log = train(&mut agent, &mut Pendulum::new(), 1_000, |_| {}).expect("training");
    let w = agent.actor().hidden.weight.val().into_data();
    let w = w.try_into_vec::<f32>().expect("f32");
    let masked_nonzero = (0..hidden).filter(|j| j % 2 == 1 && w[*j] != 0.0).count();
    println!(
        "{} episodes, {} updates, masked weights still nonzero: {masked_nonzero}",
        log.episodes.len(),
        agent.updates()
    );
    assert_eq!(masked_nonzero, 0);
}
