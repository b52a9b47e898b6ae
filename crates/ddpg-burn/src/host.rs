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
