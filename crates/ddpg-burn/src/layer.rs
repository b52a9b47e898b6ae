//! Seeded construction of dense layers (burn's own initializers draw from a global RNG).

use burn::module::Param;
use burn::nn::Linear;
use burn::tensor::{Device, Tensor, TensorData};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// A `d_in → d_out` layer with weights and bias drawn from U(−bound, bound).
pub fn seeded_linear(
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
pub fn fan_in_bound(d_in: usize) -> f32 {
    1.0 / (d_in as f32).sqrt()
}

/// The DDPG paper's bound for output layers, so initial actions and Q values are near zero.
pub const OUTPUT_BOUND: f32 = 3e-3;

/// The weight `[d_in, d_out]` and bias of a layer, copied to host memory.
pub fn linear_to_host(layer: &Linear) -> (Vec<f32>, Vec<f32>, [usize; 2]) {
    let w = layer.weight.val();
    let dims = w.dims();
    let weight = w.into_data().try_into_vec::<f32>().expect("f32 weights");
    let bias = match &layer.bias {
        Some(b) => b.val().into_data().try_into_vec::<f32>().expect("f32 bias"),
        None => vec![0.0; dims[1]],
    };
    (weight, bias, dims)
}
