//! Node activation functions, with neat-python's exact formulas (several are scaled and
//! clamped: its `sigmoid` is `1/(1+exp(-5z))` and its `tanh` is `tanh(2.5z)`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// An activation function known by its neat-python name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Activation {
    /// `1 / (1 + exp(-clamp(5z, -60, 60)))`.
    Sigmoid,
    /// `tanh(clamp(2.5z, -60, 60))`.
    Tanh,
    /// `sin(clamp(5z, -60, 60))`.
    Sin,
    /// `exp(-5 · clamp(z, -3.4, 3.4)²)`.
    Gauss,
    /// `max(z, 0)`.
    Relu,
    /// `z` if `z > 0` else `exp(z) - 1` (neat-python ≥ 1.0).
    Elu,
    /// `z` if `z > 0` else `0.005 z` (neat-python ≥ 1.0).
    Lelu,
    /// Scaled ELU with λ ≈ 1.0507, α ≈ 1.6733 (neat-python ≥ 1.0).
    Selu,
    /// `0.2 · ln(1 + exp(clamp(5z, -60, 60)))`.
    Softplus,
    /// `z`.
    Identity,
    /// `clamp(z, -1, 1)`.
    Clamped,
    /// `1/z`, and `0` when `z == 0`.
    Inv,
    /// `ln(max(1e-7, z))`.
    Log,
    /// `exp(clamp(z, -60, 60))`.
    Exp,
    /// `|z|`.
    Abs,
    /// `max(0, 1 - |z|)`.
    Hat,
    /// `z²`.
    Square,
    /// `z³`.
    Cube,
}

const SELU_LAMBDA: f64 = 1.050_700_987_355_480_5;
const SELU_ALPHA: f64 = 1.673_263_242_354_377_2;

impl Activation {
    /// Every activation, in neat-python's registration order.
    pub const ALL: [Activation; 18] = [
        Activation::Sigmoid,
        Activation::Tanh,
        Activation::Sin,
        Activation::Gauss,
        Activation::Relu,
        Activation::Elu,
        Activation::Lelu,
        Activation::Selu,
        Activation::Softplus,
        Activation::Identity,
        Activation::Clamped,
        Activation::Inv,
        Activation::Log,
        Activation::Exp,
        Activation::Abs,
        Activation::Hat,
        Activation::Square,
        Activation::Cube,
    ];

    /// Applies the function to the pre-activation value `z`.
    #[inline]
    pub fn apply(self, z: f64) -> f64 {
        match self {
            Activation::Sigmoid => 1.0 / (1.0 + (-(5.0 * z).clamp(-60.0, 60.0)).exp()),
            // neat-python clamps 2.5z to ±60 first; this `tanh` is already ±1 (or NaN) there.
            Activation::Tanh => crate::tanh::tanh(2.5 * z),
            Activation::Sin => (5.0 * z).clamp(-60.0, 60.0).sin(),
            Activation::Gauss => {
                let z = z.clamp(-3.4, 3.4);
                (-5.0 * z * z).exp()
            }
            Activation::Relu => {
                if z > 0.0 {
                    z
                } else {
                    0.0
                }
            }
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
            Activation::Softplus => 0.2 * (1.0 + (5.0 * z).clamp(-60.0, 60.0).exp()).ln(),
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

    /// The neat-python name (`"sigmoid"`, `"tanh"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Activation::Sigmoid => "sigmoid",
            Activation::Tanh => "tanh",
            Activation::Sin => "sin",
            Activation::Gauss => "gauss",
            Activation::Relu => "relu",
            Activation::Elu => "elu",
            Activation::Lelu => "lelu",
            Activation::Selu => "selu",
            Activation::Softplus => "softplus",
            Activation::Identity => "identity",
            Activation::Clamped => "clamped",
            Activation::Inv => "inv",
            Activation::Log => "log",
            Activation::Exp => "exp",
            Activation::Abs => "abs",
            Activation::Hat => "hat",
            Activation::Square => "square",
            Activation::Cube => "cube",
        }
    }
}

impl fmt::Display for Activation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The name is not one of neat-python's activation functions.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown activation function {0:?}")]
pub struct UnknownActivation(pub String);

impl FromStr for Activation {
    type Err = UnknownActivation;

    /// Names are matched exactly, as neat-python's function table does.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Activation::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| UnknownActivation(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn scaled_and_clamped_formulas() {
        assert_relative_eq!(Activation::Sigmoid.apply(0.0), 0.5);
        assert_relative_eq!(
            Activation::Sigmoid.apply(0.2),
            1.0 / (1.0 + (-1.0f64).exp())
        );
        assert_relative_eq!(Activation::Tanh.apply(0.4), 1.0f64.tanh());
        assert_eq!(Activation::Tanh.apply(1e9), 60.0f64.tanh());
        assert_relative_eq!(Activation::Sin.apply(0.1), 0.5f64.sin());
        assert_relative_eq!(Activation::Gauss.apply(1.0), (-5.0f64).exp());
        assert_relative_eq!(Activation::Gauss.apply(10.0), (-5.0f64 * 3.4 * 3.4).exp());
        assert_relative_eq!(Activation::Softplus.apply(0.0), 0.2 * 2.0f64.ln());
        assert_eq!(Activation::Relu.apply(-2.0), 0.0);
        assert_eq!(Activation::Lelu.apply(-2.0), -0.01);
        assert_relative_eq!(Activation::Elu.apply(-1.0), (-1.0f64).exp() - 1.0);
        assert_relative_eq!(Activation::Selu.apply(1.0), SELU_LAMBDA);
        assert_eq!(Activation::Clamped.apply(-3.0), -1.0);
        assert_eq!(Activation::Inv.apply(0.0), 0.0);
        assert_eq!(Activation::Inv.apply(4.0), 0.25);
        assert_relative_eq!(Activation::Log.apply(-5.0), 1e-7f64.ln());
        assert_eq!(Activation::Exp.apply(100.0), 60.0f64.exp());
        assert_eq!(Activation::Hat.apply(0.25), 0.75);
        assert_eq!(Activation::Hat.apply(3.0), 0.0);
        assert_eq!(Activation::Square.apply(-3.0), 9.0);
        assert_eq!(Activation::Cube.apply(-2.0), -8.0);
        assert_eq!(Activation::Abs.apply(-2.5), 2.5);
    }

    #[test]
    fn names_round_trip() {
        for a in Activation::ALL {
            assert_eq!(a.name().parse::<Activation>(), Ok(a));
        }
        assert!("Tanh".parse::<Activation>().is_err());
    }
}
