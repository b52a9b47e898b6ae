//! Polyak averaging of target networks: `θ' ← τθ + (1 − τ)θ'`.
//!
//! burn 0.22 has no helper for this. A target made by cloning the online module keeps the
//! online [`ParamId`]s, so a visitor collects the online tensors by id and a mapper blends
//! each target tensor with its namesake. Any module works, whatever its layers. The blend
//! is one loop over host memory per parameter (three tensor operations each cost a pass and
//! an allocation), with the arithmetic of `θ' + τ(θ − θ')` in that order.

use std::collections::HashMap;

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::tensor::{DType, Tensor, TensorData};

use crate::host::{f32_buffer, f32s, f32s_mut};

/// Blend `target` towards `online` by `tau`; parameters without an online twin are kept.
///
/// `target` lives on the non-autodiff device; `online` may be on the autodiff one.
pub fn soft_update<M: Module>(target: M, online: &M, tau: f32) -> M {
    let mut collect = Collect::default();
    online.visit(&mut collect);
    target.map(&mut Blend {
        online: collect.tensors,
        tau,
    })
}

/// A copy of `online` without autodiff, keeping its parameter ids (a fresh target network).
pub fn detached_copy<M: Module>(online: &M) -> M {
    online.valid()
}

#[derive(Default)]
struct Collect {
    tensors: HashMap<ParamId, TensorData>,
}

impl ModuleVisitor for Collect {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let data = param.val().without_autodiff().into_data();
        let data = if data.dtype() == DType::F32 {
            f32_buffer(data)
        } else {
            data
        };
        self.tensors.insert(param.id, data);
    }
}

struct Blend {
    online: HashMap<ParamId, TensorData>,
    tau: f32,
}

impl ModuleMapper for Blend {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let Some(online) = self.online.remove(&param.id) else {
            return param;
        };
        let tau = self.tau;
        param.map(|target| {
            let device = target.device();
            if target.dtype() != DType::F32 || online.dtype() != DType::F32 {
                // Not f32: the same blend as tensor operations.
                let online = Tensor::<D>::from_data(online.convert_dtype(target.dtype()), &device);
                return target.clone() + (online.reshape(target.shape()) - target).mul_scalar(tau);
            }
            // Moved, not cloned: an unshared buffer is blended where it lies.
            let mut blended = f32_buffer(target.into_data());
            let (t, o) = (f32s_mut(&mut blended), f32s(&online));
            assert_eq!(t.len(), o.len(), "target and online parameter sizes differ");
            for (t, &o) in t.iter_mut().zip(o) {
                *t += (o - *t) * tau;
            }
            Tensor::from_data(blended, &device)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor::{Actor, MlpActor};
    use crate::rng::seeded;
    use burn::tensor::Device;

    use crate::finite::parameter_values as flat;

    #[test]
    fn blends_every_parameter_by_tau() {
        let device = Device::flex();
        let online = MlpActor::new(3, [4, 5], 2, &mut seeded(1, 0), &device);
        let target = detached_copy(&online);
        // Different weights with the same ids: θ = 2θ' + 1.
        struct Affine;
        impl ModuleMapper for Affine {
            fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
                p.map(|t| t.mul_scalar(2.0).add_scalar(1.0))
            }
        }
        let other = online.clone().map(&mut Affine);
        let (before, theta) = (flat(&target), flat(&other));
        let blended = soft_update(target, &other, 0.25);
        let after = flat(&blended);
        assert_eq!(after.len(), before.len());
        for ((a, b), o) in after.iter().zip(&before).zip(&theta) {
            // Exactly the tensor formula θ' + τ(θ − θ') in f32.
            assert_eq!(a.to_bits(), (b + (o - b) * 0.25).to_bits());
            assert!((a - (0.25 * o + 0.75 * b)).abs() < 1e-6);
        }
        assert_eq!(blended.act_dim(), 2);
    }
}
