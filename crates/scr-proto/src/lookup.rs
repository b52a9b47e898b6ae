//! How the real server finds a field: `SimpleParser::parse` of scr_server.
//!
//! From the first `(` it takes the text up to the next `)` as one group
//! (no nesting: `((a 1)` is a group whose first word is `(a`), reads the
//! group's first word as its tag, and moves on to the first `(` after that
//! `)`. The search stops at a `(` with no `)` after it. A field's value is
//! read from the first group whose tag equals the field name.

use crate::MAX_MESSAGE_LEN;
use crate::istream::is_c_space;

/// The bytes the server actually looks at: the first [`MAX_MESSAGE_LEN`]
/// bytes of the datagram (its `recv` buffer), up to the first NUL (it makes
/// a C string of them).
pub(crate) fn server_view(datagram: &[u8]) -> &[u8] {
    let head = &datagram[..datagram.len().min(MAX_MESSAGE_LEN)];
    match head.iter().position(|&b| b == 0) {
        Some(nul) => &head[..nul],
        None => head,
    }
}

/// One group as the server sees it: its tag and the text after the tag.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ServerGroup<'a> {
    pub tag: &'a [u8],
    pub rest: &'a [u8],
}

/// The groups in the order the server's search visits them.
#[derive(Debug, Clone)]
pub(crate) struct ServerGroups<'a> {
    text: &'a [u8],
    open: Option<usize>,
}

impl<'a> ServerGroups<'a> {
    pub(crate) fn new(text: &'a [u8]) -> Self {
        Self {
            text,
            open: find(text, 0, b'('),
        }
    }
}

impl<'a> Iterator for ServerGroups<'a> {
    type Item = ServerGroup<'a>;

    fn next(&mut self) -> Option<ServerGroup<'a>> {
        let open = self.open?;
        let Some(close) = find(self.text, open, b')') else {
            self.open = None;
            return None;
        };
        self.open = find(self.text, close + 1, b'(');
        let body = &self.text[open + 1..close];
        let start = body.iter().take_while(|&&b| is_c_space(b)).count();
        let len = body[start..]
            .iter()
            .take_while(|&&b| !is_c_space(b))
            .count();
        Some(ServerGroup {
            tag: &body[start..start + len],
            rest: &body[start + len..],
        })
    }
}

fn find(text: &[u8], from: usize, byte: u8) -> Option<usize> {
    text.get(from..)?
        .iter()
        .position(|&b| b == byte)
        .map(|i| i + from)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tags(text: &str) -> Vec<String> {
        ServerGroups::new(text.as_bytes())
            .map(|g| String::from_utf8_lossy(g.tag).into_owned())
            .collect()
    }

    #[test]
    fn visits_groups_like_simple_parser() {
        assert_eq!(tags("(a 1)(b 2)"), ["a", "b"]);
        assert_eq!(tags("junk (a 1) junk (b 2"), ["a"]);
        assert_eq!(tags("((a 1)(b 2)"), ["(a", "b"]);
        assert_eq!(tags("(a 1 (b 2)(c 3)"), ["a", "c"]);
        assert_eq!(tags("( )(x)"), ["", "x"]);
        assert!(tags("no groups").is_empty());
    }

    #[test]
    fn server_view_truncates_at_limit_and_nul() {
        assert_eq!(server_view(b"(a 1)\0(b 2)"), b"(a 1)");
        let long = vec![b' '; 1500];
        assert_eq!(server_view(&long).len(), MAX_MESSAGE_LEN);
    }
}
