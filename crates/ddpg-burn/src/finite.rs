//! Scanning a module's parameters for NaN and infinity.

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;

/// The first non-finite float parameter value of `module`, if any.
pub fn first_non_finite<M: Module>(module: &M) -> Option<f32> {
    let mut scan = Scan(None);
    module.visit(&mut scan);
    scan.0
}

struct Scan(Option<f32>);

impl ModuleVisitor for Scan {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0.is_some() {
            return;
        }
        let values = param
            .val()
            .into_data()
            .try_into_vec::<f32>()
            .unwrap_or_default();
        self.0 = values.into_iter().find(|v| !v.is_finite());
    }
}

/// Every float parameter value of `module`, in visiting order (tests compare networks
/// by it).
#[cfg(test)]
pub(crate) fn parameter_values<M: Module>(module: &M) -> Vec<f32> {
    struct All(Vec<f32>);
    impl ModuleVisitor for All {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let values = param.val().into_data().try_into_vec::<f32>();
            self.0.extend(values.expect("f32 parameters"));
        }
    }
    let mut all = All(Vec::new());
    module.visit(&mut all);
    all.0
}
