//! The three control strings the server sends instead of a sensor message.

use crate::groups::is_space;

/// `***identified***`, `***restart***` or `***shutdown***`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Control {
    /// The identification was accepted; sensor messages follow.
    Identified,
    /// The race was restarted (after `meta 1`): identify again.
    Restart,
    /// The race is over: the server sends nothing more.
    Shutdown,
}

impl Control {
    /// The text, without the NUL the server appends.
    pub const fn text(self) -> &'static str {
        match self {
            Control::Identified => "***identified***",
            Control::Restart => "***restart***",
            Control::Shutdown => "***shutdown***",
        }
    }

    /// The exact datagram scr_server sends: the text and one NUL
    /// (17, 14 and 15 bytes).
    pub const fn datagram(self) -> &'static [u8] {
        match self {
            Control::Identified => b"***identified***\0",
            Control::Restart => b"***restart***\0",
            Control::Shutdown => b"***shutdown***\0",
        }
    }

    /// Recognises a control string, with or without its NUL; surrounding
    /// whitespace is tolerated.
    pub fn classify(bytes: &[u8]) -> Option<Control> {
        let end = bytes
            .iter()
            .rposition(|&b| b != 0 && !is_space(b))
            .map_or(0, |i| i + 1);
        let start = bytes
            .iter()
            .position(|&b| b != 0 && !is_space(b))
            .unwrap_or(end);
        match bytes.get(start..end)? {
            b"***identified***" => Some(Control::Identified),
            b"***restart***" => Some(Control::Restart),
            b"***shutdown***" => Some(Control::Shutdown),
            _ => None,
        }
    }
}

impl std::fmt::Display for Control {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.text())
    }
}
