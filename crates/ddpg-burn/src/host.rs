//! Host `f32` buffers of tensors, for the loops that update parameters where they lie.

use burn::tensor::TensorData;

/// An `f32` buffer that can be viewed as a slice: `data` itself, or re-packed if its bytes
/// are not aligned for `f32` (possible for bytes read back from a file).
pub(crate) fn f32_buffer(data: TensorData) -> TensorData {
    if data.as_slice::<f32>().is_ok() {
        return data;
    }
    let values = data
        .as_bytes()
        .chunks_exact(4)
        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
        .collect::<Vec<f32>>();
    TensorData::new(values, data.shape().clone())
}

/// The values of a buffer made by [`f32_buffer`].
pub(crate) fn f32s(data: &TensorData) -> &[f32] {
    data.as_slice().expect("an f32 buffer made by f32_buffer")
}

/// The values of a buffer made by [`f32_buffer`], writable.
pub(crate) fn f32s_mut(data: &mut TensorData) -> &mut [f32] {
    data.as_mut_slice()
        .expect("an f32 buffer made by f32_buffer")
}

/// Every float parameter value of `module`, in visiting order (tests compare networks
/// by it).
#[cfg(test)]
pub(crate) fn parameter_values<M: burn::module::Module>(module: &M) -> Vec<f32> {
    use burn::module::{ModuleVisitor, Param};
    use burn::tensor::Tensor;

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
