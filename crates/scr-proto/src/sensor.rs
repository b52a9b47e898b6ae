//! The server → client sensor message: `(angle 0.0033)(curLapTime -0.982)...`.

use crate::error::{EncodeError, ParseError};
use crate::groups::{Cursor, Item, Real, before_nul, is_blank};
use crate::number::{parse_int, write_g6, write_int};
use crate::sink::{Sink, encode_to_slice};

/// One sensor message, every field typed; arrays have the sizes scr_server
/// sends. Units are the server's: km/h for speeds, metres for distances,
/// radians for `angle`, 10 × rad/s for `rpm` (see `docs/protocol.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SensorFrame {
    pub angle: f64,
    pub cur_lap_time: f64,
    pub damage: f64,
    pub dist_from_start: f64,
    pub dist_raced: f64,
    pub fuel: f64,
    pub gear: i32,
    pub last_lap_time: f64,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub opponents: [f64; 36],
    pub race_pos: i32,
    pub rpm: f64,
    pub speed_x: f64,
    pub speed_y: f64,
    pub speed_z: f64,
    pub track: [f64; 19],
    pub track_pos: f64,
    pub wheel_spin_vel: [f64; 4],
    pub z: f64,
    pub focus: [f64; 5],
}

impl Default for SensorFrame {
    /// All zeros.
    fn default() -> Self {
        Self {
            angle: 0.0,
            cur_lap_time: 0.0,
            damage: 0.0,
            dist_from_start: 0.0,
            dist_raced: 0.0,
            fuel: 0.0,
            gear: 0,
            last_lap_time: 0.0,
            opponents: [0.0; 36],
            race_pos: 0,
            rpm: 0.0,
            speed_x: 0.0,
            speed_y: 0.0,
            speed_z: 0.0,
            track: [0.0; 19],
            track_pos: 0.0,
            wheel_spin_vel: [0.0; 4],
            z: 0.0,
            focus: [0.0; 5],
        }
    }
}

/// Whether every field must be present.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Strictness {
    /// Every one of the 19 fields exactly once, else [`ParseError::Missing`]
    /// or [`ParseError::Duplicate`].
    Strict,
    /// Missing fields keep the value the frame had; a repeated field's last
    /// copy wins.
    #[default]
    Lenient,
}

/// The 19 fields of a sensor message, in the order scr_server writes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SensorField {
    Angle,
    CurLapTime,
    Damage,
    DistFromStart,
    DistRaced,
    Fuel,
    Gear,
    LastLapTime,
    Opponents,
    RacePos,
    Rpm,
    SpeedX,
    SpeedY,
    SpeedZ,
    Track,
    TrackPos,
    WheelSpinVel,
    Z,
    Focus,
}

impl SensorField {
    /// All fields in wire order.
    pub const ALL: [SensorField; 19] = [
        Self::Angle,
        Self::CurLapTime,
        Self::Damage,
        Self::DistFromStart,
        Self::DistRaced,
        Self::Fuel,
        Self::Gear,
        Self::LastLapTime,
        Self::Opponents,
        Self::RacePos,
        Self::Rpm,
        Self::SpeedX,
        Self::SpeedY,
        Self::SpeedZ,
        Self::Track,
        Self::TrackPos,
        Self::WheelSpinVel,
        Self::Z,
        Self::Focus,
    ];

    /// The name on the wire (`curLapTime`, `wheelSpinVel`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Angle => "angle",
            Self::CurLapTime => "curLapTime",
            Self::Damage => "damage",
            Self::DistFromStart => "distFromStart",
            Self::DistRaced => "distRaced",
            Self::Fuel => "fuel",
            Self::Gear => "gear",
            Self::LastLapTime => "lastLapTime",
            Self::Opponents => "opponents",
            Self::RacePos => "racePos",
            Self::Rpm => "rpm",
            Self::SpeedX => "speedX",
            Self::SpeedY => "speedY",
            Self::SpeedZ => "speedZ",
            Self::Track => "track",
            Self::TrackPos => "trackPos",
            Self::WheelSpinVel => "wheelSpinVel",
            Self::Z => "z",
            Self::Focus => "focus",
        }
    }

    /// How many values the field carries.
    pub const fn value_count(self) -> usize {
        match self {
            Self::Opponents => 36,
            Self::Track => 19,
            Self::WheelSpinVel => 4,
            Self::Focus => 5,
            _ => 1,
        }
    }

    /// The field with this wire name (case-sensitive, as on the server).
    #[inline]
    pub fn from_name(name: &[u8]) -> Option<Self> {
        // The first byte narrows 19 names to at most four; each candidate is
        // then one fixed-length comparison, inlined (no `memcmp` call).
        Some(match name {
            [b'a', ..] => match name {
                b"angle" => Self::Angle,
                _ => return None,
            },
            [b'c', ..] => match name {
                b"curLapTime" => Self::CurLapTime,
                _ => return None,
            },
            [b'd', ..] => match name {
                b"damage" => Self::Damage,
                b"distFromStart" => Self::DistFromStart,
                b"distRaced" => Self::DistRaced,
                _ => return None,
            },
            [b'f', ..] => match name {
                b"fuel" => Self::Fuel,
                b"focus" => Self::Focus,
                _ => return None,
            },
            [b'g', ..] => match name {
                b"gear" => Self::Gear,
                _ => return None,
            },
            [b'l', ..] => match name {
                b"lastLapTime" => Self::LastLapTime,
                _ => return None,
            },
            [b'o', ..] => match name {
                b"opponents" => Self::Opponents,
                _ => return None,
            },
            [b'r', ..] => match name {
                b"racePos" => Self::RacePos,
                b"rpm" => Self::Rpm,
                _ => return None,
            },
            [b's', ..] => match name {
                b"speedX" => Self::SpeedX,
                b"speedY" => Self::SpeedY,
                b"speedZ" => Self::SpeedZ,
                _ => return None,
            },
            [b't', ..] => match name {
                b"track" => Self::Track,
                b"trackPos" => Self::TrackPos,
                _ => return None,
            },
            [b'w', ..] => match name {
                b"wheelSpinVel" => Self::WheelSpinVel,
                _ => return None,
            },
            [b'z', ..] => match name {
                b"z" => Self::Z,
                _ => return None,
            },
            _ => return None,
        })
    }

    const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// A set of sensor fields (a bit mask, `Copy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct FieldSet(u32);

impl FieldSet {
    /// No field.
    pub const EMPTY: FieldSet = FieldSet(0);
    /// All 19 fields.
    pub const ALL: FieldSet = FieldSet((1 << 19) - 1);

    pub fn contains(self, field: SensorField) -> bool {
        self.0 & field.bit() != 0
    }

    pub fn insert(&mut self, field: SensorField) {
        self.0 |= field.bit();
    }

    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True if all 19 fields are in the set.
    pub fn is_complete(self) -> bool {
        self == Self::ALL
    }

    /// The fields not in the set, in wire order.
    pub fn missing(self) -> impl Iterator<Item = SensorField> {
        SensorField::ALL
            .into_iter()
            .filter(move |&f| !self.contains(f))
    }
}

/// A byte range in the parsed message (`start..end`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    /// The bytes of this span in `message` (empty if out of range).
    pub fn of(self, message: &[u8]) -> &[u8] {
        message.get(self.start..self.end).unwrap_or_default()
    }
}

/// What a successful parse saw besides the values: which fields were
/// present, and the groups it skipped because it does not know their name
/// (a count and the first one's name, so reporting never allocates).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct ParseReport {
    pub seen: FieldSet,
    pub unknown_count: usize,
    pub first_unknown: Option<Span>,
}

impl SensorFrame {
    /// Reads a sensor message into `self`, overwriting the fields it carries.
    ///
    /// Fields may come in any order and are separated by optional
    /// whitespace; a trailing NUL (and anything after it) is ignored.
    /// Unknown fields are skipped and counted in the report. On error the
    /// frame may be partly updated.
    pub fn parse_into(
        &mut self,
        bytes: &[u8],
        strictness: Strictness,
    ) -> Result<ParseReport, ParseError> {
        let text = before_nul(bytes);
        if is_blank(text) {
            return Err(ParseError::Empty);
        }
        let mut report = ParseReport::default();
        let mut cursor = Cursor::new(text);
        while let Some(head) = cursor.next_group()? {
            let Some(field) = SensorField::from_name(head.name) else {
                report.unknown_count += 1;
                if report.first_unknown.is_none() {
                    let start = head.open + 1;
                    report.first_unknown = Some(Span {
                        start,
                        end: start + head.name.len(),
                    });
                }
                cursor.finish_group(head.open)?;
                continue;
            };
            if strictness == Strictness::Strict && report.seen.contains(field) {
                return Err(ParseError::Duplicate {
                    offset: head.open,
                    field: field.name(),
                });
            }
            self.read_field(&mut cursor, head.open, field)?;
            report.seen.insert(field);
        }
        if strictness == Strictness::Strict
            && let Some(field) = report.seen.missing().next()
        {
            return Err(ParseError::Missing {
                field: field.name(),
            });
        }
        Ok(report)
    }

    /// Parses a sensor message into a fresh frame (missing fields are 0 when
    /// lenient).
    pub fn parse(bytes: &[u8], strictness: Strictness) -> Result<SensorFrame, ParseError> {
        let mut frame = SensorFrame::default();
        frame.parse_into(bytes, strictness)?;
        Ok(frame)
    }

    fn read_field(
        &mut self,
        cursor: &mut Cursor<'_>,
        open: usize,
        field: SensorField,
    ) -> Result<(), ParseError> {
        let name = field.name();
        let slots: &mut [f64] = match field {
            SensorField::Gear | SensorField::RacePos => {
                let (at, token) = cursor.single_value(open, name)?;
                let value = parse_int(token).ok_or(ParseError::BadNumber {
                    offset: at,
                    field: name,
                    index: 0,
                })?;
                if field == SensorField::Gear {
                    self.gear = value;
                } else {
                    self.race_pos = value;
                }
                return Ok(());
            }
            SensorField::Angle => std::slice::from_mut(&mut self.angle),
            SensorField::CurLapTime => std::slice::from_mut(&mut self.cur_lap_time),
            SensorField::Damage => std::slice::from_mut(&mut self.damage),
            SensorField::DistFromStart => std::slice::from_mut(&mut self.dist_from_start),
            SensorField::DistRaced => std::slice::from_mut(&mut self.dist_raced),
            SensorField::Fuel => std::slice::from_mut(&mut self.fuel),
            SensorField::LastLapTime => std::slice::from_mut(&mut self.last_lap_time),
            SensorField::Opponents => &mut self.opponents,
            SensorField::Rpm => std::slice::from_mut(&mut self.rpm),
            SensorField::SpeedX => std::slice::from_mut(&mut self.speed_x),
            SensorField::SpeedY => std::slice::from_mut(&mut self.speed_y),
            SensorField::SpeedZ => std::slice::from_mut(&mut self.speed_z),
            SensorField::Track => &mut self.track,
            SensorField::TrackPos => std::slice::from_mut(&mut self.track_pos),
            SensorField::WheelSpinVel => &mut self.wheel_spin_vel,
            SensorField::Z => std::slice::from_mut(&mut self.z),
            SensorField::Focus => &mut self.focus,
        };
        let expected = slots.len();
        for (index, slot) in slots.iter_mut().enumerate() {
            match cursor.next_real(open)? {
                Real::Value(v) => *slot = v,
                Real::Bad(offset) => {
                    return Err(ParseError::BadNumber {
                        offset,
                        field: name,
                        index,
                    });
                }
                Real::NotFinite(offset) => {
                    return Err(ParseError::NotFinite {
                        offset,
                        field: name,
                        index,
                    });
                }
                Real::Close => {
                    return Err(ParseError::WrongCount {
                        offset: open,
                        field: name,
                        expected,
                        found: index,
                    });
                }
            }
        }
        match cursor.next_item(open)? {
            Item::Close => Ok(()),
            Item::Value(..) => {
                let extra = cursor.finish_group(open)?;
                Err(ParseError::WrongCount {
                    offset: open,
                    field: name,
                    expected,
                    found: expected + 1 + extra,
                })
            }
        }
    }

    /// Appends the message text, exactly as scr_server writes it but without
    /// the trailing NUL (see [`crate::ServerMessage::encode_into`] for the
    /// full datagram).
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        self.encode(out);
    }

    /// Writes the message text into `buf`, returning its length.
    pub fn encode_to_slice(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        encode_to_slice(buf, |sink| self.encode(sink))
    }

    pub(crate) fn encode<S: Sink>(&self, out: &mut S) {
        fn reals<S: Sink>(out: &mut S, name: &str, values: &[f64]) {
            out.put_byte(b'(');
            out.put(name.as_bytes());
            for &v in values {
                out.put_byte(b' ');
                write_g6(out, v);
            }
            out.put_byte(b')');
        }
        fn int<S: Sink>(out: &mut S, name: &str, value: i64) {
            out.put_byte(b'(');
            out.put(name.as_bytes());
            out.put_byte(b' ');
            write_int(out, value);
            out.put_byte(b')');
        }
        reals(out, "angle", &[self.angle]);
        reals(out, "curLapTime", &[self.cur_lap_time]);
        // The server's damage is a C++ int: whole values in int range print
        // in full ("1234567", where %g would write "1.23457e+06").
        if self.damage.trunc() == self.damage && self.damage.abs() <= f64::from(i32::MAX) {
            int(out, "damage", self.damage as i64);
        } else {
            reals(out, "damage", &[self.damage]);
        }
        reals(out, "distFromStart", &[self.dist_from_start]);
        reals(out, "distRaced", &[self.dist_raced]);
        reals(out, "fuel", &[self.fuel]);
        int(out, "gear", i64::from(self.gear));
        reals(out, "lastLapTime", &[self.last_lap_time]);
        reals(out, "opponents", &self.opponents);
        int(out, "racePos", i64::from(self.race_pos));
        reals(out, "rpm", &[self.rpm]);
        reals(out, "speedX", &[self.speed_x]);
        reals(out, "speedY", &[self.speed_y]);
        reals(out, "speedZ", &[self.speed_z]);
        reals(out, "track", &self.track);
        reals(out, "trackPos", &[self.track_pos]);
        reals(out, "wheelSpinVel", &self.wheel_spin_vel);
        reals(out, "z", &[self.z]);
        reals(out, "focus", &self.focus);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_name_finds_every_field_and_only_exact_names() {
        for field in SensorField::ALL {
            assert_eq!(SensorField::from_name(field.name().as_bytes()), Some(field));
        }
        for near_miss in [
            &b""[..],
            b"Angle",
            b"angl",
            b"angles",
            b"speedW",
            b"speed",
            b"trackPo",
            b"trackPoss",
            b"focusX",
            b"fuels",
            b"rpn",
            b"zz",
            b"dist",
            b"wheelSpinVe1",
        ] {
            assert_eq!(
                SensorField::from_name(near_miss),
                None,
                "{:?}",
                String::from_utf8_lossy(near_miss)
            );
        }
    }
}
