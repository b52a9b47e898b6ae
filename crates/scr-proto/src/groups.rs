//! The well-formed grammar used by the strict parsers and the sensor parser:
//! a message is a sequence of groups `(name v1 v2 ...)`, separated by
//! optional whitespace; names and values are runs of bytes other than
//! whitespace and parentheses. Offsets in errors count from the start of the
//! caller's bytes.

use crate::error::ParseError;
use crate::number::{scan_float, scan_plain_decimal};

/// The text of a message: everything before the first NUL (real servers end
/// every datagram with one), so `b"...\0"` and `b"..."` read the same.
pub(crate) fn before_nul(bytes: &[u8]) -> &[u8] {
    // `contains` on bytes is a word-at-a-time memchr; the byte-by-byte
    // search runs only for the rare datagram with a NUL inside.
    let text = bytes.strip_suffix(b"\0").unwrap_or(bytes);
    if !text.contains(&0) {
        return text;
    }
    match text.iter().position(|&b| b == 0) {
        Some(nul) => &text[..nul],
        None => text,
    }
}

/// True if the message holds nothing but whitespace.
pub(crate) fn is_blank(text: &[u8]) -> bool {
    text.iter().all(|&b| is_space(b))
}

/// Byte classes, looked up by table: one load per byte instead of a chain
/// of comparisons in the scanner's inner loops.
const SPACE: u8 = 1;
const PAREN: u8 = 2;
static CLASS: [u8; 256] = {
    let mut class = [0u8; 256];
    let spaces = [b' ', b'\t', b'\n', 0x0b, 0x0c, b'\r'];
    let mut i = 0;
    while i < spaces.len() {
        class[spaces[i] as usize] = SPACE;
        i += 1;
    }
    class[b'(' as usize] = PAREN;
    class[b')' as usize] = PAREN;
    class
};

/// Whitespace between groups and values (ASCII, vertical tab included).
#[inline]
pub(crate) fn is_space(b: u8) -> bool {
    CLASS[usize::from(b)] == SPACE
}

/// Whitespace or a parenthesis: what ends a name or a value.
#[inline]
fn is_delimiter(b: u8) -> bool {
    CLASS[usize::from(b)] != 0
}

/// The start of a group: where `(` is and the name after it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GroupHead<'a> {
    pub open: usize,
    pub name: &'a [u8],
}

/// What comes next inside a group.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Item<'a> {
    /// A value token and its offset.
    Value(usize, &'a [u8]),
    /// The group's `)`.
    Close,
}

/// What comes next inside a group whose values are reals.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Real {
    /// A number.
    Value(f64),
    /// A token at this offset that is not a number.
    Bad(usize),
    /// A number at this offset that is NaN or infinite (`nan`, `-inf`, `1e999`).
    NotFinite(usize),
    /// The group's `)`.
    Close,
}

/// A position in a message. It keeps the unread rest as a slice, so the
/// scanning loops run on slice iterators without per-byte bounds checks.
#[derive(Debug, Clone)]
pub(crate) struct Cursor<'a> {
    text: &'a [u8],
    rest: &'a [u8],
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(text: &'a [u8]) -> Self {
        Self { text, rest: text }
    }

    /// The offset of the next unread byte.
    #[inline]
    fn pos(&self) -> usize {
        self.text.len() - self.rest.len()
    }

    #[inline]
    fn skip_space(&mut self) {
        // A slice pattern per byte: no index, so no bounds check.
        while let [first, tail @ ..] = self.rest {
            if !is_space(*first) {
                break;
            }
            self.rest = tail;
        }
    }

    #[inline]
    fn token(&mut self) -> &'a [u8] {
        let len = self
            .rest
            .iter()
            .position(|&b| is_delimiter(b))
            .unwrap_or(self.rest.len());
        let (token, rest) = self.rest.split_at(len);
        self.rest = rest;
        token
    }

    /// The next group's head, or `None` at the end of the message.
    #[inline]
    pub(crate) fn next_group(&mut self) -> Result<Option<GroupHead<'a>>, ParseError> {
        self.skip_space();
        let open = self.pos();
        match self.rest {
            [] => Ok(None),
            [b'(', tail @ ..] => {
                self.rest = tail;
                let name = self.token();
                if name.is_empty() {
                    return Err(ParseError::EmptyName { offset: open });
                }
                Ok(Some(GroupHead { open, name }))
            }
            [other, ..] => Err(ParseError::ExpectedOpen {
                offset: open,
                found: char::from(*other),
            }),
        }
    }

    /// The next value or the closing `)` of the group opened at `open`.
    #[inline]
    pub(crate) fn next_item(&mut self, open: usize) -> Result<Item<'a>, ParseError> {
        self.skip_space();
        match self.rest {
            [b')', tail @ ..] => {
                self.rest = tail;
                Ok(Item::Close)
            }
            [] | [b'(', ..] => Err(ParseError::Unclosed { offset: open }),
            [_, ..] => {
                let at = self.pos();
                Ok(Item::Value(at, self.token()))
            }
        }
    }

    /// The next real value, read in place in one pass, or the group's `)`.
    #[inline]
    pub(crate) fn next_real(&mut self, open: usize) -> Result<Real, ParseError> {
        // Fast path for what servers send: one space, then a plain decimal.
        let after_space = match self.rest {
            [b' ', tail @ ..] => tail,
            rest => rest,
        };
        if let Some((value, rest)) = scan_plain_decimal(after_space, is_delimiter) {
            self.rest = rest;
            return Ok(Real::Value(value));
        }
        self.next_real_general(open)
    }

    /// [`Self::next_real`] for any spacing and the full number grammar.
    fn next_real_general(&mut self, open: usize) -> Result<Real, ParseError> {
        self.skip_space();
        match self.rest {
            [b')', tail @ ..] => {
                self.rest = tail;
                Ok(Real::Close)
            }
            [] | [b'(', ..] => Err(ParseError::Unclosed { offset: open }),
            [_, ..] => {
                let at = self.pos();
                let (value, used) = scan_float(self.rest);
                self.rest = self.rest.get(used..).unwrap_or_default();
                // A server never sends NaN or infinity for a sensor (docs/protocol.md).
                let real = |v: f64| {
                    if v.is_finite() {
                        Real::Value(v)
                    } else {
                        Real::NotFinite(at)
                    }
                };
                match (value, self.rest.first()) {
                    (Some(v), None) => Ok(real(v)),
                    (Some(v), Some(&b)) if is_delimiter(b) => Ok(real(v)),
                    _ => {
                        self.token();
                        Ok(Real::Bad(at))
                    }
                }
            }
        }
    }

    /// Skips the values of a group up to and including its `)`; returns how
    /// many values there were.
    pub(crate) fn finish_group(&mut self, open: usize) -> Result<usize, ParseError> {
        let mut values = 0;
        loop {
            match self.next_item(open)? {
                Item::Close => return Ok(values),
                Item::Value(..) => values += 1,
            }
        }
    }

    /// Reads exactly one value and the `)` after it.
    pub(crate) fn single_value(
        &mut self,
        open: usize,
        field: &'static str,
    ) -> Result<(usize, &'a [u8]), ParseError> {
        match self.next_item(open)? {
            Item::Close => Err(ParseError::WrongCount {
                offset: open,
                field,
                expected: 1,
                found: 0,
            }),
            Item::Value(at, token) => match self.next_item(open)? {
                Item::Close => Ok((at, token)),
                Item::Value(..) => {
                    let extra = self.finish_group(open)?;
                    Err(ParseError::WrongCount {
                        offset: open,
                        field,
                        expected: 1,
                        found: 2 + extra,
                    })
                }
            },
        }
    }
}

impl Cursor<'_> {
    /// Moves to `pos` (used to step over an identification's id).
    pub(crate) fn skip_to(&mut self, pos: usize) {
        self.rest = self.text.get(pos..).unwrap_or_default();
    }
}
