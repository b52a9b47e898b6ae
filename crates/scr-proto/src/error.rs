//! Typed errors. Every variant is `Copy` and allocation-free, so failing on
//! the hot path costs no more than succeeding.

use thiserror::Error;

/// Why a message could not be read. Offsets are byte indices into the bytes
/// the caller passed in; field names are the names used on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum ParseError {
    /// Nothing but whitespace (or NUL padding) in the message.
    #[error("empty message")]
    Empty,
    /// The message is longer than the protocol allows (strict parsers only).
    #[error("message is {len} bytes long, more than the {max} bytes scr_server reads")]
    TooLong { len: usize, max: usize },
    /// A byte outside a group that is neither whitespace nor `(`.
    #[error("byte {offset}: expected `(` to open a group, found {found:?}")]
    ExpectedOpen { offset: usize, found: char },
    /// `(` directly followed by whitespace, `)` or the end.
    #[error("byte {offset}: group has no name")]
    EmptyName { offset: usize },
    /// A group opened at `offset` is never closed by `)` (or a `(` comes first).
    #[error("byte {offset}: group is not closed by `)`")]
    Unclosed { offset: usize },
    /// A known field with the wrong number of values.
    #[error("byte {offset}: field `{field}` needs {expected} value(s), found {found}")]
    WrongCount {
        offset: usize,
        field: &'static str,
        expected: usize,
        found: usize,
    },
    /// A value that is not a number of the field's type.
    #[error("byte {offset}: field `{field}` value {index} is not a valid number")]
    BadNumber {
        offset: usize,
        field: &'static str,
        index: usize,
    },
    /// A value that is NaN or infinite (`nan`, `inf`, or beyond `f64`'s range): no sensor
    /// is, so the message is refused rather than passed on to a learner.
    #[error("byte {offset}: field `{field}` value {index} is not a finite number")]
    NotFinite {
        offset: usize,
        field: &'static str,
        index: usize,
    },
    /// The same field twice in a message parsed strictly.
    #[error("byte {offset}: field `{field}` appears a second time")]
    Duplicate { offset: usize, field: &'static str },
    /// A field that strict parsing requires is absent.
    #[error("field `{field}` is missing")]
    Missing { field: &'static str },
    /// A group whose name this message type does not have (strict parsers only).
    #[error("byte {offset}: unknown field name")]
    UnknownField { offset: usize },
    /// The datagram does not start with the client id the server accepts.
    #[error("byte {offset}: not an identification (client id does not match)")]
    NotIdentification { offset: usize },
}

/// Why a message could not be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum EncodeError {
    /// The fixed buffer is too small; `needed` is the full message length.
    #[error("buffer of {capacity} bytes is too small: the message needs {needed} bytes")]
    BufferTooSmall { capacity: usize, needed: usize },
}

/// Why a set of range-finder angles cannot be sent.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum AngleError {
    /// A wanted angle is NaN or infinite.
    #[error("angle {index} is {value}, not a finite number of degrees")]
    NotFinite { index: usize, value: f64 },
    /// More distinct angles than the 19 range finders scr_server has.
    #[error("{distinct} distinct angles wanted, but scr_server has only 19 range finders")]
    TooMany { distinct: usize },
}
