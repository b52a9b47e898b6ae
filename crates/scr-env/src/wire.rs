//! The few scr-proto calls the links make, in one place.

use scr_proto::{Action, Control, Identification, SensorFrame, Strictness};

/// What a datagram from the server was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ServerDatagram {
    /// A sensor message (written into the frame).
    Sensors,
    /// `***identified***`.
    Identified,
    /// `***restart***`.
    Restart,
    /// `***shutdown***`.
    Shutdown,
}

/// Reads one server datagram; sensor values go into `frame` (parsed strictly: a
/// message missing a field is an error, not a half-updated frame).
pub(crate) fn read_server(bytes: &[u8], frame: &mut SensorFrame) -> Result<ServerDatagram, String> {
    match Control::classify(bytes) {
        Some(Control::Identified) => Ok(ServerDatagram::Identified),
        Some(Control::Restart) => Ok(ServerDatagram::Restart),
        Some(Control::Shutdown) => Ok(ServerDatagram::Shutdown),
        None => {
            // Parsed aside, so that a bad datagram leaves the last good frame intact.
            *frame = SensorFrame::parse(bytes, Strictness::Strict).map_err(|e| e.to_string())?;
            Ok(ServerDatagram::Sensors)
        }
    }
}

/// Writes the identification `id(init a1 … a19)` into `out` (cleared first).
pub(crate) fn encode_identification(id: &str, angles: &[f64; 19], out: &mut Vec<u8>) {
    out.clear();
    Identification::new(id, *angles).encode_into(out);
}

/// Writes `action` as an SCR action message into `out` (cleared first).
pub(crate) fn encode_action(action: &Action, out: &mut Vec<u8>) {
    out.clear();
    action.encode_into(out);
}
