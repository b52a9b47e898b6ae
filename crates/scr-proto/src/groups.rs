//! The well-formed grammar used by the strict parsers and the sensor parser:
//! a message is a sequence of groups `(name v1 v2 ...)`, separated by
//! optional whitespace; names and values are runs of bytes other than
//! whitespace and parentheses. Offsets in errors count from the start of the
//! caller's bytes.

use crate::error::ParseError;
use crate::number::scan_float;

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

/// Whitespace between groups and values (ASCII, vertical tab included).
pub(crate) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

fn is_delimiter(b: u8) -> bool {
    is_space(b) || b == b'(' || b == b')'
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
    /// The group's `)`.
    Close,
}

/// A position in a message.
#[derive(Debug, Clone)]
pub(crate) struct Cursor<'a> {
    text: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(text: &'a [u8]) -> Self {
        Self { text, pos: 0 }
    }

    fn skip_space(&mut self) {
        while self.text.get(self.pos).is_some_and(|&b| is_space(b)) {
            self.pos += 1;
        }
    }

    fn token(&mut self) -> &'a [u8] {
        let start = self.pos;
        while self.text.get(self.pos).is_some_and(|&b| !is_delimiter(b)) {
            self.pos += 1;
        }
        &self.text[start..self.pos]
    }

    /// The next group's head, or `None` at the end of the message.
    pub(crate) fn next_group(&mut self) -> Result<Option<GroupHead<'a>>, ParseError> {
        self.skip_space();
        let open = self.pos;
        match self.text.get(open) {
            None => Ok(None),
            Some(b'(') => {
                self.pos += 1;
                let name = self.token();
                if name.is_empty() {
                    return Err(ParseError::EmptyName { offset: open });
                }
                Ok(Some(GroupHead { open, name }))
            }
            Some(&other) => Err(ParseError::ExpectedOpen {
                offset: open,
                found: char::from(other),
            }),
        }
    }

    /// The next value or the closing `)` of the group opened at `open`.
    pub(crate) fn next_item(&mut self, open: usize) -> Result<Item<'a>, ParseError> {
        self.skip_space();
        match self.text.get(self.pos) {
            Some(b')') => {
                self.pos += 1;
                Ok(Item::Close)
            }
            None | Some(b'(') => Err(ParseError::Unclosed { offset: open }),
            Some(_) => {
                let at = self.pos;
                Ok(Item::Value(at, self.token()))
            }
        }
    }

    /// The next real value, read in place in one pass, or the group's `)`.
    pub(crate) fn next_real(&mut self, open: usize) -> Result<Real, ParseError> {
        self.skip_space();
        let at = self.pos;
        match self.text.get(at) {
            Some(b')') => {
                self.pos += 1;
                Ok(Real::Close)
            }
            None | Some(b'(') => Err(ParseError::Unclosed { offset: open }),
            Some(_) => {
                let (value, used) = scan_float(&self.text[at..]);
                self.pos = at + used;
                match (value, self.text.get(self.pos)) {
                    (Some(v), None) => Ok(Real::Value(v)),
                    (Some(v), Some(&b)) if is_delimiter(b) => Ok(Real::Value(v)),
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
        self.pos = pos.min(self.text.len());
    }
}
