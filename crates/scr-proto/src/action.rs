//! The client → server action: `(accel a)(brake b)(gear g)(steer s)(clutch c)(focus f)(meta m)`.

use crate::MAX_MESSAGE_LEN;
use crate::error::{EncodeError, ParseError};
use crate::groups::{Cursor, before_nul, is_blank};
use crate::istream::{extract_f32, extract_int};
use crate::lookup::{ServerGroups, server_view};
use crate::number::{parse_float, parse_int, write_g6, write_int};
use crate::sink::{Sink, encode_to_slice};

/// The `meta` value that asks the server to restart the race.
pub const META_RESTART: i32 = 1;

/// One action. `Default` is what scr_server uses for a field it cannot
/// find: everything 0 except `gear` 1.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Action {
    /// Throttle, 0..1 (the simulator clamps; the server passes it on).
    pub accel: f64,
    /// Brake, 0..1.
    pub brake: f64,
    /// -1 reverse, 0 neutral, 1..6.
    pub gear: i32,
    /// -1 (full right) ..= 1 (full left).
    pub steer: f64,
    /// Clutch pedal, 0..1.
    pub clutch: f64,
    /// Direction of the 5 focus range finders, degrees in -90..=90.
    pub focus: f64,
    /// 1 = restart the race, 0 = nothing.
    pub meta: i32,
}

impl Default for Action {
    fn default() -> Self {
        Self {
            accel: 0.0,
            brake: 0.0,
            gear: 1,
            steer: 0.0,
            clutch: 0.0,
            focus: 0.0,
            meta: 0,
        }
    }
}

/// The seven action fields (for error messages and lookups).
const NAMES: [&str; 7] = ["accel", "brake", "gear", "steer", "clutch", "focus", "meta"];

impl Action {
    /// The server defaults with `meta` 1: asks for a race restart.
    pub fn restart() -> Action {
        Action {
            meta: META_RESTART,
            ..Action::default()
        }
    }

    /// True if the server will restart the race on this action.
    pub fn is_restart(&self) -> bool {
        self.meta == META_RESTART
    }

    /// Reads an action exactly as scr_server does; never fails.
    ///
    /// Only the first 1000 bytes count, up to the first NUL. Each field comes
    /// from the first `( … )` group whose first word is its name; a missing
    /// field (including one whose group is never closed) takes its default;
    /// a value that is not a number reads as 0. `accel`, `brake`, `steer` and
    /// `clutch` are C `float`s on the server and come back rounded to `f32`;
    /// `gear`, `focus` and `meta` are C `int`s (`2.7` reads as 2).
    pub fn parse(bytes: &[u8]) -> Action {
        let mut action = Action::default();
        let mut found = [false; 7];
        for group in ServerGroups::new(server_view(bytes)) {
            let Some(k) = NAMES.iter().position(|n| n.as_bytes() == group.tag) else {
                continue;
            };
            if found[k] {
                continue;
            }
            found[k] = true;
            let real = || f64::from(extract_f32(group.rest).value);
            let int = || extract_int(group.rest).value;
            match k {
                0 => action.accel = real(),
                1 => action.brake = real(),
                2 => action.gear = int(),
                3 => action.steer = real(),
                4 => action.clutch = real(),
                5 => action.focus = f64::from(int()),
                _ => action.meta = int(),
            }
        }
        action
    }

    /// Reads a well-formed action, failing where [`Action::parse`] would
    /// silently fall back.
    ///
    /// Groups `(name value)` with optional whitespace between them; names
    /// among the seven, each at most once; reals as finite numbers, `gear`
    /// and `meta` as integers, `focus` as a real (the server truncates it).
    /// A missing field takes the server default (2009-era clients send no
    /// `focus`). A trailing NUL is allowed; more than 1000 bytes is not.
    pub fn parse_strict(bytes: &[u8]) -> Result<Action, ParseError> {
        if bytes.len() > MAX_MESSAGE_LEN {
            return Err(ParseError::TooLong {
                len: bytes.len(),
                max: MAX_MESSAGE_LEN,
            });
        }
        let text = before_nul(bytes);
        if is_blank(text) {
            return Err(ParseError::Empty);
        }
        let mut action = Action::default();
        let mut found = [false; 7];
        let mut cursor = Cursor::new(text);
        while let Some(head) = cursor.next_group()? {
            let Some(k) = NAMES.iter().position(|n| n.as_bytes() == head.name) else {
                return Err(ParseError::UnknownField {
                    offset: head.open + 1,
                });
            };
            let field = NAMES[k];
            if found[k] {
                return Err(ParseError::Duplicate {
                    offset: head.open,
                    field,
                });
            }
            found[k] = true;
            let (at, token) = cursor.single_value(head.open, field)?;
            let bad = ParseError::BadNumber {
                offset: at,
                field,
                index: 0,
            };
            let real = || parse_float(token).filter(|v| v.is_finite()).ok_or(bad);
            let int = || parse_int(token).ok_or(bad);
            match k {
                0 => action.accel = real()?,
                1 => action.brake = real()?,
                2 => action.gear = int()?,
                3 => action.steer = real()?,
                4 => action.clutch = real()?,
                5 => action.focus = real()?,
                _ => action.meta = int()?,
            }
        }
        Ok(action)
    }

    /// Appends the action as the sample client writes it:
    /// `(accel 1)(brake 0)(gear 2)(steer 0.0172833)(clutch 0)(focus 0)(meta 0)`,
    /// reals with 6 significant digits. No NUL, no newline.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        self.encode(out);
    }

    /// Writes the action into `buf`, returning its length.
    pub fn encode_to_slice(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        encode_to_slice(buf, |sink| self.encode(sink))
    }

    fn encode<S: Sink>(&self, out: &mut S) {
        fn group<S: Sink>(out: &mut S, name: &str, write: impl FnOnce(&mut S)) {
            out.put_byte(b'(');
            out.put(name.as_bytes());
            out.put_byte(b' ');
            write(out);
            out.put_byte(b')');
        }
        group(out, "accel", |o| write_g6(o, self.accel));
        group(out, "brake", |o| write_g6(o, self.brake));
        group(out, "gear", |o| write_int(o, i64::from(self.gear)));
        group(out, "steer", |o| write_g6(o, self.steer));
        group(out, "clutch", |o| write_g6(o, self.clutch));
        group(out, "focus", |o| write_g6(o, self.focus));
        group(out, "meta", |o| write_int(o, i64::from(self.meta)));
    }
}
