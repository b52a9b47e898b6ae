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

/// f32's unit roundoff `2^-24`: a correctly rounded f32 operation is off by at most
/// this fraction of its result.
pub const UNIT_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// An upper bound on `|activation'|` over `[z - e, z + e]`, in neat-python's scaling
/// (`tanh(2.5z)` has slope up to 2.5, `sin(5z)` up to 5, a saturated `tanh` almost
/// none): how much an error of `e` in the pre-activation can grow through the activation.
pub fn slope_bound(activation: Activation, z: f64, e: f64) -> f64 {
    let (lo, hi) = (z - e, z + e);
    // |z| over the interval: nearest to and farthest from zero.
    let near = if lo <= 0.0 && hi >= 0.0 {
        0.0
    } else {
        lo.abs().min(hi.abs())
    };
    let far = lo.abs().max(hi.abs());
    let inside = |a: f64, b: f64| hi > a && lo < b;
    let sigmoid = |t: f64| 1.0 / (1.0 + (-t).exp());
    match activation {
        // 5σ(5z)(1 − σ(5z)) and 2.5(1 − tanh²(2.5z)) fall with |z|.
        Activation::Sigmoid => {
            let s = sigmoid(5.0 * near);
            5.0 * s * (1.0 - s)
        }
        Activation::Tanh => 2.5 * (1.0 - (2.5 * near).tanh().powi(2)),
        // 5|cos(5z)|, and |cos| moves by at most 5e over the interval.
        Activation::Sin => 5.0 * ((5.0 * z).cos().abs() + 5.0 * e).min(1.0),
        // 10|z|·exp(−5z²) rises up to |z| = 1/√10 (where it is √10·e^(−1/2) ≈ 1.918), then falls.
        Activation::Gauss => {
            let g = |t: f64| 10.0 * t * (-5.0 * t * t).exp();
            let peak = 1.0 / 10f64.sqrt();
            if near <= peak && peak <= far {
                1.92
            } else {
                g(near).max(g(far)) * (1.0 + 1e-12)
            }
        }
        Activation::Relu => f64::from(u8::from(hi > 0.0)),
        Activation::Identity | Activation::Abs => 1.0,
        Activation::Clamped | Activation::Hat => f64::from(u8::from(inside(-1.0, 1.0))),
        Activation::Elu => {
            if hi > 0.0 {
                1.0
            } else {
                hi.exp()
            }
        }
        Activation::Lelu => {
            if hi > 0.0 {
                1.0
            } else {
                0.005
            }
        }
        // λ for z > 0, λα·e^z (at most λα ≈ 1.7581) for z ≤ 0.
        Activation::Selu => {
            let positive: f64 = if hi > 0.0 { 1.0508 } else { 0.0 };
            let negative = if lo <= 0.0 {
                1.7582 * hi.min(0.0).exp()
            } else {
                0.0
            };
            positive.max(negative)
        }
        // 0.2·ln(1 + e^(5z)) has slope σ(5z).
        Activation::Softplus => sigmoid(5.0 * hi),
        Activation::Inv => {
            if near == 0.0 {
                f64::INFINITY
            } else {
                1.0 / (near * near)
            }
        }
        Activation::Log => 1.0 / lo.max(1e-7),
        Activation::Exp => hi.min(60.0).exp(),
        Activation::Square => 2.0 * far,
        Activation::Cube => 3.0 * far * far,
    }
}

/// An upper bound on how far [`apply_f32`] (and [`apply_tensor`]) of an exact f32 `z`
/// can be from the exact `activation(z)` (`a`): the scaling of the argument (`2.5z`,
/// `5z`, `-5z²`) moves it by up to `2u·|z|` relative, which the slope turns into
/// `slope·|z|·2u`, and the evaluation itself costs a few roundings, `4u·(|a| + 1)`
/// (absolute near zero, where `e^z − 1` and friends cancel).
pub fn rounding_bound(activation: Activation, z: f64, a: f64) -> f64 {
    let u = UNIT_ROUNDOFF;
    if activation == Activation::Identity {
        return 0.0;
    }
    let scaling = 2.0 * u * z.abs();
    slope_bound(activation, z, scaling) * scaling + 4.0 * u * (a.abs() + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::{Device, TensorData};

    #[test]
    fn f32_forms_stay_within_their_rounding_bound() {
        // A dense grid of f32 pre-activations over the range the genomes reach.
        let zs: Vec<f32> = (-4000..=4000).map(|i| i as f32 * 0.0025 + 1e-4).collect();
        let device = Device::flex();
        for a in Activation::ALL {
            let t = Tensor::<1>::from_data(TensorData::new(zs.clone(), [zs.len()]), &device);
            let got = apply_tensor(a, t).into_data().try_to_vec::<f32>().unwrap();
            for (&z, &g) in zs.iter().zip(&got) {
                let want = a.apply(f64::from(z));
                let bound = rounding_bound(a, f64::from(z), want);
                for (form, v) in [("burn", g), ("f32", apply_f32(a, z))] {
                    let err = (f64::from(v) - want).abs();
                    assert!(
                        err <= bound,
                        "{a}({z}): {form} {v}, neat {want}, bound {bound:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn slope_bound_bounds_finite_differences() {
        for a in Activation::ALL {
            for i in -400..400 {
                let z = f64::from(i) * 0.01 + 0.003;
                let h = 1e-6;
                let slope = (a.apply(z + h) - a.apply(z - h)).abs() / (2.0 * h);
                assert!(
                    slope <= slope_bound(a, z, h) * (1.0 + 1e-6) + 1e-9,
                    "{a} at {z}: slope {slope}"
                );
                // Over a wider interval, every slope inside it is bounded too.
                let e = 0.05;
                let inner = slope_bound(a, z + 0.03, h);
                assert!(
                    inner <= slope_bound(a, z, e) * (1.0 + 1e-9) + 1e-12,
                    "{a} near {z}"
                );
            }
        }
    }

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
