//! neat-python's activation functions on burn tensors and on `f32`, with the same
//! scaling and clamping as [`neat_core::Activation::apply`], written without masks
//! that would let an unselected branch's infinity turn a gradient into NaN.

use burn::tensor::Tensor;
use burn::tensor::activation::{relu, sigmoid};
use neat_core::Activation;

const SELU_LAMBDA: f32 = 1.050_701;
const SELU_ALPHA: f32 = 1.673_263_2;

/// `activation` applied element-wise to a batch of pre-activations, differentiably.
pub fn apply_tensor<const D: usize>(activation: Activation, z: Tensor<D>) -> Tensor<D> {
    match activation {
        Activation::Sigmoid => sigmoid(z.mul_scalar(5.0).clamp(-60.0, 60.0)),
        Activation::Tanh => z.mul_scalar(2.5).clamp(-60.0, 60.0).tanh(),
        Activation::Sin => z.mul_scalar(5.0).clamp(-60.0, 60.0).sin(),
        Activation::Gauss => z.clamp(-3.4, 3.4).square().mul_scalar(-5.0).exp(),
        Activation::Relu => relu(z),
        // z > 0 ? z : f(z) as max(z, 0) + f(min(z, 0)) with f(0) = 0: both sides finite.
        Activation::Elu => z.clone().clamp_min(0.0) + z.clamp_max(0.0).exp().sub_scalar(1.0),
        Activation::Lelu => z.clone().clamp_min(0.0) + z.clamp_max(0.0).mul_scalar(0.005),
        Activation::Selu => (z.clone().clamp_min(0.0)
            + z.clamp_max(0.0)
                .exp()
                .sub_scalar(1.0)
                .mul_scalar(SELU_ALPHA))
        .mul_scalar(SELU_LAMBDA),
        Activation::Softplus => z
            .mul_scalar(5.0)
            .clamp(-60.0, 60.0)
            .exp()
            .log1p()
            .mul_scalar(0.2),
        Activation::Identity => z,
        Activation::Clamped => z.clamp(-1.0, 1.0),
        Activation::Inv => {
            let zero = z.clone().equal_elem(0.0);
            z.mask_fill(zero.clone(), 1.0).recip().mask_fill(zero, 0.0)
        }
        Activation::Log => z.clamp_min(1e-7).log(),
        Activation::Exp => z.clamp(-60.0, 60.0).exp(),
        Activation::Abs => z.abs(),
        Activation::Hat => z.abs().neg().add_scalar(1.0).clamp_min(0.0),
        Activation::Square => z.clone() * z,
        Activation::Cube => z.clone() * z.clone() * z,
    }
}

/// `activation` applied to one `f32` pre-activation (the frozen path).
#[inline]
pub fn apply_f32(activation: Activation, z: f32) -> f32 {
    match activation {
        Activation::Sigmoid => 1.0 / (1.0 + (-(5.0 * z).clamp(-60.0, 60.0)).exp()),
        Activation::Tanh => (2.5 * z).clamp(-60.0, 60.0).tanh(),
        Activation::Sin => (5.0 * z).clamp(-60.0, 60.0).sin(),
        Activation::Gauss => {
            let z = z.clamp(-3.4, 3.4);
            (-5.0 * z * z).exp()
        }
        Activation::Relu => z.max(0.0),
        Activation::Elu => {
            if z > 0.0 {
                z
            } else {
                z.exp() - 1.0
            }
        }
        Activation::Lelu => {
            if z > 0.0 {
                z
            } else {
                0.005 * z
            }
        }
        Activation::Selu => {
            if z > 0.0 {
                SELU_LAMBDA * z
            } else {
                SELU_LAMBDA * SELU_ALPHA * (z.exp() - 1.0)
            }
        }
        Activation::Softplus => 0.2 * (5.0 * z).clamp(-60.0, 60.0).exp().ln_1p(),
        Activation::Identity => z,
        Activation::Clamped => z.clamp(-1.0, 1.0),
        Activation::Inv => {
            if z == 0.0 {
                0.0
            } else {
                1.0 / z
            }
        }
        Activation::Log => z.max(1e-7).ln(),
        Activation::Exp => z.clamp(-60.0, 60.0).exp(),
        Activation::Abs => z.abs(),
        Activation::Hat => (1.0 - z.abs()).max(0.0),
        Activation::Square => z * z,
        Activation::Cube => z * z * z,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::{Device, TensorData};

    #[test]
    fn tensor_and_f32_forms_match_neat_core() {
        let zs: Vec<f32> = vec![
            -70.0, -3.0, -1.0, -0.3, -1e-3, 0.0, 1e-3, 0.2, 0.9, 2.0, 5.0, 70.0,
        ];
        let device = Device::flex();
        for a in Activation::ALL {
            let t = Tensor::<1>::from_data(TensorData::new(zs.clone(), [zs.len()]), &device);
            let got = apply_tensor(a, t).into_data().try_to_vec::<f32>().unwrap();
            for (&z, &g) in zs.iter().zip(&got) {
                let want = a.apply(f64::from(z));
                let f = apply_f32(a, z);
                let tol = 1e-5 * want.abs().max(1.0);
                assert!(
                    (f64::from(g) - want).abs() <= tol,
                    "{a}({z}): burn {g}, neat {want}"
                );
                assert!(
                    (f64::from(f) - want).abs() <= tol,
                    "{a}({z}): f32 {f}, neat {want}"
                );
            }
        }
    }
}
