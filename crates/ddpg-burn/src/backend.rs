//! Which burn CPU backend the agent computes on.

use burn::tensor::Device;
use serde::{Deserialize, Serialize};

/// A burn CPU backend. `Flex` is burn 0.22's pure-Rust default; `NdArray` (deprecated in
/// burn 0.22) needs this crate's `ndarray` feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Backend {
    /// `Device::flex()`.
    #[default]
    Flex,
    /// `Device::ndarray()` (crate feature `ndarray`).
    #[cfg(feature = "ndarray")]
    NdArray,
}

impl Backend {
    /// The device without autodiff (for acting and target networks).
    pub fn device(self) -> Device {
        match self {
            Backend::Flex => Device::flex(),
            #[cfg(feature = "ndarray")]
            #[allow(deprecated)] // measured side by side with flex, on purpose
            Backend::NdArray => Device::ndarray(),
        }
    }

    /// The same device with autodiff (for the online networks being trained).
    pub fn autodiff_device(self) -> Device {
        self.device().autodiff()
    }
}
