//! Any server → client datagram: a control string or a sensor message.

use crate::control::Control;
use crate::error::{EncodeError, ParseError};
use crate::sensor::{ParseReport, SensorFrame, Strictness};
use crate::sink::{Sink, encode_to_slice};

/// A datagram from the server, owned. For the hot path use
/// [`parse_server_message`], which fills a frame you keep.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// A frame is ~650 bytes; boxing it would allocate per message, which is
// what this crate avoids.
#[allow(clippy::large_enum_variant)]
pub enum ServerMessage {
    Identified,
    Restart,
    Shutdown,
    Sensors(SensorFrame),
}

/// What [`parse_server_message`] found; for sensors the frame was filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServerKind {
    Identified,
    Restart,
    Shutdown,
    Sensors(ParseReport),
}

impl From<Control> for ServerMessage {
    fn from(c: Control) -> Self {
        match c {
            Control::Identified => ServerMessage::Identified,
            Control::Restart => ServerMessage::Restart,
            Control::Shutdown => ServerMessage::Shutdown,
        }
    }
}

/// Reads a server datagram without allocating: a control string, or a
/// sensor message parsed into `frame` (see [`SensorFrame::parse_into`]).
pub fn parse_server_message(
    bytes: &[u8],
    frame: &mut SensorFrame,
    strictness: Strictness,
) -> Result<ServerKind, ParseError> {
    Ok(match Control::classify(bytes) {
        Some(Control::Identified) => ServerKind::Identified,
        Some(Control::Restart) => ServerKind::Restart,
        Some(Control::Shutdown) => ServerKind::Shutdown,
        None => ServerKind::Sensors(frame.parse_into(bytes, strictness)?),
    })
}

impl ServerMessage {
    /// Reads a server datagram into an owned message.
    pub fn parse(bytes: &[u8], strictness: Strictness) -> Result<ServerMessage, ParseError> {
        if let Some(c) = Control::classify(bytes) {
            return Ok(c.into());
        }
        SensorFrame::parse(bytes, strictness).map(ServerMessage::Sensors)
    }

    /// The control string, if this is one.
    pub fn control(&self) -> Option<Control> {
        match self {
            ServerMessage::Identified => Some(Control::Identified),
            ServerMessage::Restart => Some(Control::Restart),
            ServerMessage::Shutdown => Some(Control::Shutdown),
            ServerMessage::Sensors(_) => None,
        }
    }

    /// Appends the exact datagram scr_server sends, trailing NUL included.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        self.encode(out);
    }

    /// Writes the exact datagram into `buf`, returning its length.
    pub fn encode_to_slice(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        encode_to_slice(buf, |sink| self.encode(sink))
    }

    fn encode<S: Sink>(&self, out: &mut S) {
        match (self.control(), self) {
            (Some(c), _) => out.put(c.datagram()),
            (None, ServerMessage::Sensors(frame)) => {
                frame.encode(out);
                out.put_byte(0);
            }
            (None, _) => {}
        }
    }
}
