//! The SCR (Simulated Car Racing) wire protocol of TORCS's `scr_server`, both
//! directions, as text over UDP with one message per datagram.
//!
//! - Server → client: [`SensorFrame`] messages and the [`Control`] strings,
//!   together [`ServerMessage`] / [`parse_server_message`].
//! - Client → server: the [`Identification`] (`SCR(init a1 … a19)`) and
//!   [`Action`]s.
//!
//! Every message can be parsed and encoded, so both clients and servers can
//! be built on this crate. Parsers never panic; the hot paths
//! ([`SensorFrame::parse_into`], `encode_into`, `encode_to_slice`) do not
//! allocate. Numbers are written like C++ `ostream` ([`number`]), so a frame
//! re-encodes byte for byte as the real server wrote it. No sockets here.
//! The wire format, timing and quirks are in `docs/protocol.md`.

mod action;
mod angles;
mod control;
mod error;
mod groups;
mod identification;
mod istream;
mod lookup;
mod message;
pub mod number;
mod sensor;
#[cfg(feature = "serde")]
mod serde_array;
mod sink;

pub use action::{Action, META_RESTART};
pub use angles::{AngleSelection, CLIENT_DEFAULT_ANGLES, SERVER_DEFAULT_ANGLES, THESIS_ANGLES};
pub use control::Control;
pub use error::{AngleError, EncodeError, ParseError};
pub use identification::{DEFAULT_ID, IdMatch, Identification};
pub use message::{ServerKind, ServerMessage, parse_server_message};
pub use sensor::{FieldSet, ParseReport, SensorField, SensorFrame, Span, Strictness};

/// The UDP port of the first `scr_server` car (car *i* listens on 3001 + *i*).
pub const DEFAULT_PORT: u16 = 3001;

/// The most bytes scr_server reads from one client datagram.
pub const MAX_MESSAGE_LEN: usize = 1000;

/// How long scr_server waits for an action each tick before reusing the
/// previous one (its `-t` flag changes it), in microseconds.
pub const DEFAULT_TIMEOUT_US: u64 = 10_000;

/// Nominal simulated time between two sensor messages, in seconds. Because
/// the server adds 0.002 s steps in floating point, many ticks are 22 ms.
pub const TICK_SECONDS: f64 = 0.02;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
