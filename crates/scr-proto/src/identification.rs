//! The client → server identification: `SCR(init a1 a2 … a19)`.

use crate::MAX_MESSAGE_LEN;
use crate::angles::{AngleSelection, CLIENT_DEFAULT_ANGLES, SERVER_DEFAULT_ANGLES};
use crate::error::{EncodeError, ParseError};
use crate::groups::{Cursor, Item, before_nul, is_blank, is_space};
use crate::istream::{extract_f32, is_c_space};
use crate::lookup::{ServerGroups, server_view};
use crate::number::{parse_float, write_g6};
use crate::sink::{Sink, encode_to_slice};

/// The id scr_server's `UDP_ID` starts with.
pub const DEFAULT_ID: &str = "SCR";

/// A client's identification: its id and the 19 range-finder angles
/// (degrees, negative = left) it asks for.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Identification {
    pub id: String,
    pub angles: [f64; 19],
}

impl Default for Identification {
    /// `SCR` with the sample client's angles
    /// ([`CLIENT_DEFAULT_ANGLES`](crate::CLIENT_DEFAULT_ANGLES)).
    fn default() -> Self {
        Self {
            id: DEFAULT_ID.to_owned(),
            angles: CLIENT_DEFAULT_ANGLES,
        }
    }
}

impl Identification {
    /// The identification to send for `selection`'s layout.
    pub fn for_selection<const N: usize>(
        id: impl Into<String>,
        selection: &AngleSelection<N>,
    ) -> Self {
        Self::new(id, selection.angles)
    }
}

/// Which ids a server accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IdMatch<'a> {
    /// The datagram starts with these bytes. The real server checks the
    /// first 3 characters of `UDP_ID`, i.e. `Prefix("SCR")` (so `SCRfoo`
    /// passes).
    Prefix(&'a str),
    /// The text before `(` (whitespace trimmed) is exactly this id.
    Exact(&'a str),
    /// Anything.
    Any,
}

impl Default for IdMatch<'_> {
    fn default() -> Self {
        IdMatch::Prefix(DEFAULT_ID)
    }
}

impl IdMatch<'_> {
    /// `Err(offset of the first byte that does not match)`.
    fn check(self, text: &[u8], id: &[u8], id_start: usize) -> Result<(), usize> {
        let (want, have, base) = match self {
            IdMatch::Any => return Ok(()),
            IdMatch::Prefix(p) => (p.as_bytes(), text, 0),
            IdMatch::Exact(e) => (e.as_bytes(), id, id_start),
        };
        let common = want.iter().zip(have).take_while(|(a, b)| a == b).count();
        let matched = match self {
            IdMatch::Exact(_) => common == want.len() && common == have.len(),
            _ => common == want.len(),
        };
        if matched { Ok(()) } else { Err(base + common) }
    }
}

impl Identification {
    pub fn new(id: impl Into<String>, angles: [f64; 19]) -> Self {
        Self {
            id: id.into(),
            angles,
        }
    }

    /// Reads an identification as scr_server does, accepting ids that start
    /// with `SCR`. See [`Identification::parse_with`].
    pub fn parse(bytes: &[u8]) -> Result<Identification, ParseError> {
        Self::parse_with(bytes, IdMatch::default())
    }

    /// Reads an identification as scr_server does, with the ids `rule`
    /// accepts.
    ///
    /// Only the first 1000 bytes count, up to the first NUL. The id is the
    /// text before the first `(`. The angles come from the first group whose
    /// first word is `init`: its first 19 numbers (extra ones are ignored).
    /// If there is no such group, or fewer than 19 numbers can be read, the
    /// server's defaults -90, -80, …, 90 are used
    /// ([`SERVER_DEFAULT_ANGLES`](crate::SERVER_DEFAULT_ANGLES)). Angles are
    /// C `float`s on the server and come back rounded to `f32`.
    pub fn parse_with(bytes: &[u8], rule: IdMatch<'_>) -> Result<Identification, ParseError> {
        let text = server_view(bytes);
        let (id_start, id) = id_part(text);
        rule.check(text, id, id_start)
            .map_err(|offset| ParseError::NotIdentification { offset })?;
        let angles = ServerGroups::new(text)
            .find(|g| g.tag == b"init")
            .and_then(|g| read_19_angles(g.rest))
            .unwrap_or(SERVER_DEFAULT_ANGLES);
        Ok(Identification {
            id: String::from_utf8_lossy(id).into_owned(),
            angles,
        })
    }

    /// Reads a well-formed identification: a non-empty id without spaces or
    /// parentheses, then optionally `(init a1 … a19)` with exactly 19 finite
    /// numbers, then nothing but whitespace or a NUL. Without the `init`
    /// group the angles are the server defaults. Any id is accepted: check
    /// [`Identification::id`] yourself.
    pub fn parse_strict(bytes: &[u8]) -> Result<Identification, ParseError> {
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
        let id_len = text
            .iter()
            .take_while(|&&b| !is_space(b) && b != b'(' && b != b')')
            .count();
        if id_len == 0 {
            return Err(ParseError::NotIdentification { offset: 0 });
        }
        let id = &text[..id_len];
        let mut angles = SERVER_DEFAULT_ANGLES;
        // Offsets stay relative to the caller's bytes: parse from the start
        // and step over the id.
        let mut cursor = Cursor::new(text);
        cursor.skip_to(id_len);
        let mut seen_init = false;
        while let Some(head) = cursor.next_group()? {
            if head.name != b"init" {
                return Err(ParseError::UnknownField {
                    offset: head.open + 1,
                });
            }
            if seen_init {
                return Err(ParseError::Duplicate {
                    offset: head.open,
                    field: "init",
                });
            }
            seen_init = true;
            for (index, slot) in angles.iter_mut().enumerate() {
                match cursor.next_item(head.open)? {
                    Item::Close => {
                        return Err(ParseError::WrongCount {
                            offset: head.open,
                            field: "init",
                            expected: 19,
                            found: index,
                        });
                    }
                    Item::Value(at, token) => {
                        *slot = parse_float(token).filter(|v| v.is_finite()).ok_or(
                            ParseError::BadNumber {
                                offset: at,
                                field: "init",
                                index,
                            },
                        )?;
                    }
                }
            }
            if let Item::Value(..) = cursor.next_item(head.open)? {
                let extra = cursor.finish_group(head.open)?;
                return Err(ParseError::WrongCount {
                    offset: head.open,
                    field: "init",
                    expected: 19,
                    found: 20 + extra,
                });
            }
        }
        Ok(Identification {
            id: String::from_utf8_lossy(id).into_owned(),
            angles,
        })
    }

    /// Appends `ID(init a1 … a19)`, angles with 6 significant digits.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        self.encode(out);
    }

    /// Writes the identification into `buf`, returning its length.
    pub fn encode_to_slice(&self, buf: &mut [u8]) -> Result<usize, EncodeError> {
        encode_to_slice(buf, |sink| self.encode(sink))
    }

    fn encode<S: Sink>(&self, out: &mut S) {
        out.put(self.id.as_bytes());
        out.put(b"(init");
        for &a in &self.angles {
            out.put_byte(b' ');
            write_g6(out, a);
        }
        out.put_byte(b')');
    }
}

/// The id: the text before the first `(`, C-whitespace trimmed, and where it starts.
fn id_part(text: &[u8]) -> (usize, &[u8]) {
    let end = text.iter().position(|&b| b == b'(').unwrap_or(text.len());
    let head = &text[..end];
    let start = head.iter().take_while(|&&b| is_c_space(b)).count();
    let trailing = head[start..]
        .iter()
        .rev()
        .take_while(|&&b| is_c_space(b))
        .count();
    (start, &head[start..end - trailing])
}

/// Reads 19 floats the way the server's array read does: all or nothing.
fn read_19_angles(mut rest: &[u8]) -> Option<[f64; 19]> {
    let mut angles = [0.0; 19];
    for slot in &mut angles {
        let e = extract_f32(rest);
        if !e.ok {
            return None;
        }
        *slot = f64::from(e.value);
        rest = &rest[e.consumed..];
    }
    Some(angles)
}
