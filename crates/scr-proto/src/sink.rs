//! Where encoders write: a growable `Vec<u8>` or a fixed byte slice.
//! One generic encoder serves both, so neither path allocates by itself.

use crate::error::EncodeError;

/// A byte destination for the encoders.
pub(crate) trait Sink {
    fn put(&mut self, bytes: &[u8]);

    fn put_byte(&mut self, byte: u8) {
        self.put(&[byte]);
    }
}

impl Sink for Vec<u8> {
    fn put(&mut self, bytes: &[u8]) {
        self.extend_from_slice(bytes);
    }

    fn put_byte(&mut self, byte: u8) {
        self.push(byte);
    }
}

/// Writes into a fixed slice; past the end it only counts, so the error can
/// say how big the buffer must be.
pub(crate) struct SliceSink<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl<'a> SliceSink<'a> {
    pub(crate) fn new(buf: &'a mut [u8]) -> Self {
        Self { buf, len: 0 }
    }

    /// Bytes written, or the error if the message did not fit.
    pub(crate) fn finish(self) -> Result<usize, EncodeError> {
        if self.len <= self.buf.len() {
            Ok(self.len)
        } else {
            Err(EncodeError::BufferTooSmall {
                capacity: self.buf.len(),
                needed: self.len,
            })
        }
    }
}

impl Sink for SliceSink<'_> {
    fn put(&mut self, bytes: &[u8]) {
        let end = self.len + bytes.len();
        if let Some(dst) = self.buf.get_mut(self.len..end) {
            dst.copy_from_slice(bytes);
        }
        self.len = end;
    }
}

/// Runs an encoder into a fixed slice.
pub(crate) fn encode_to_slice(
    buf: &mut [u8],
    encode: impl FnOnce(&mut SliceSink<'_>),
) -> Result<usize, EncodeError> {
    let mut sink = SliceSink::new(buf);
    encode(&mut sink);
    sink.finish()
}
