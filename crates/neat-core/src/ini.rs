//! A small, exact reader for the INI dialect of Python's `configparser.ConfigParser()`
//! with its default options, which is what neat-python uses to read its config files.
//!
//! Why not a crate: `rust-ini` and `configparser` each differ from Python on points that
//! change what a neat-python file means (duplicate keys, continuation lines, `%`
//! interpolation, case of section names, inline comments); see `docs/neat.md`.
//!
//! The dialect: `[section]` headers (case-sensitive names, text after the last `]`
//! ignored); `key = value` or `key: value`, split at the first `=` or `:`; keys
//! lower-cased; whitespace around keys and values stripped; lines whose first non-blank
//! character is `#` or `;` are comments (no inline comments: `x = 1 # c` has the value
//! `1 # c`); a line indented deeper than its key continues the value (joined with `\n`);
//! duplicate sections or keys are errors; `[DEFAULT]` keys are inherited by every section;
//! `%(name)s` interpolates another key of the same section, `%%` is a literal `%`.

use std::collections::BTreeMap;

use thiserror::Error;

/// The name of configparser's defaults section.
pub const DEFAULT_SECTION: &str = "DEFAULT";

/// How many nested `%(name)s` references configparser follows before giving up.
const MAX_INTERPOLATION_DEPTH: usize = 10;

/// A syntax error in an INI text, with its 1-based line number.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum IniError {
    /// A key line before the first `[section]` header.
    #[error("line {line}: key line {text:?} before any [section] header")]
    MissingSectionHeader { line: usize, text: String },
    /// A line that is neither a header, a comment, a key line nor a continuation.
    #[error(
        "line {line}: cannot parse {text:?} (expected `key = value`, `key: value` or `[section]`)"
    )]
    BadLine { line: usize, text: String },
    /// A section header that appeared before.
    #[error("line {line}: section [{section}] already defined")]
    DuplicateSection { line: usize, section: String },
    /// A key that appeared before in the same section.
    #[error("line {line}: key {key:?} already defined in section [{section}]")]
    DuplicateKey {
        line: usize,
        section: String,
        key: String,
    },
    /// A malformed or unresolvable `%` interpolation.
    #[error("section [{section}], key {key:?}, value {value:?}: {reason}")]
    Interpolation {
        section: String,
        key: String,
        value: String,
        reason: String,
    },
}

/// One `key = value` entry with the line it started on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IniEntry {
    /// The raw value (continuation lines joined with `\n`), before interpolation.
    pub raw: String,
    /// 1-based line number of the key.
    pub line: usize,
}

/// A parsed INI document: sections in file order, each a map of lower-cased keys.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Ini {
    defaults: BTreeMap<String, IniEntry>,
    sections: Vec<(String, BTreeMap<String, IniEntry>)>,
}

impl Ini {
    /// Parses `text` with configparser's default dialect.
    pub fn parse(text: &str) -> Result<Self, IniError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut ini = Ini::default();
        // (section index or None for DEFAULT, key, indent of the key line)
        let mut current: Option<Option<usize>> = None;
        let mut last_key: Option<(String, usize)> = None;
        let mut pending_blank = 0usize;

        for (idx, raw_line) in text.lines().enumerate() {
            let line_no = idx + 1;
            let stripped = raw_line.trim();
            if stripped.starts_with('#') || stripped.starts_with(';') {
                continue;
            }
            if stripped.is_empty() {
                if last_key.is_some() {
                    pending_blank += 1;
                }
                continue;
            }
            let indent = raw_line.len() - raw_line.trim_start().len();
            if let (Some(section), Some((key, key_indent))) = (current, last_key.as_ref())
                && indent > *key_indent
            {
                let entry = ini
                    .map_mut(section)
                    .get_mut(key)
                    .expect("last key exists in its section");
                for _ in 0..pending_blank {
                    entry.raw.push('\n');
                }
                pending_blank = 0;
                entry.raw.push('\n');
                entry.raw.push_str(stripped);
                continue;
            }
            pending_blank = 0;
            if stripped.starts_with('[')
                && let Some(close) = stripped.rfind(']')
                && close > 1
            {
                let name = &stripped[1..close];
                last_key = None;
                if name == DEFAULT_SECTION {
                    current = Some(None);
                    continue;
                }
                if ini.sections.iter().any(|(n, _)| n == name) {
                    return Err(IniError::DuplicateSection {
                        line: line_no,
                        section: name.to_string(),
                    });
                }
                ini.sections.push((name.to_string(), BTreeMap::new()));
                current = Some(Some(ini.sections.len() - 1));
                continue;
            }
            let Some(section) = current else {
                return Err(IniError::MissingSectionHeader {
                    line: line_no,
                    text: stripped.to_string(),
                });
            };
            let Some(sep) = stripped.find(['=', ':']) else {
                return Err(IniError::BadLine {
                    line: line_no,
                    text: stripped.to_string(),
                });
            };
            let key = stripped[..sep].trim_end().to_lowercase();
            if key.is_empty() {
                return Err(IniError::BadLine {
                    line: line_no,
                    text: stripped.to_string(),
                });
            }
            let value = stripped[sep + 1..].trim().to_string();
            let section_name = ini.section_name(section).to_string();
            let map = ini.map_mut(section);
            if map.contains_key(&key) {
                return Err(IniError::DuplicateKey {
                    line: line_no,
                    section: section_name,
                    key,
                });
            }
            map.insert(
                key.clone(),
                IniEntry {
                    raw: value,
                    line: line_no,
                },
            );
            last_key = Some((key, indent));
        }
        // configparser strips trailing whitespace (and so trailing blank lines) of values.
        for (_, map) in ini.sections.iter_mut() {
            for entry in map.values_mut() {
                entry.raw.truncate(entry.raw.trim_end().len());
            }
        }
        Ok(ini)
    }

    fn section_name(&self, section: Option<usize>) -> &str {
        match section {
            None => DEFAULT_SECTION,
            Some(i) => &self.sections[i].0,
        }
    }

    fn map_mut(&mut self, section: Option<usize>) -> &mut BTreeMap<String, IniEntry> {
        match section {
            None => &mut self.defaults,
            Some(i) => &mut self.sections[i].1,
        }
    }

    /// Whether a section of that exact (case-sensitive) name exists.
    pub fn has_section(&self, name: &str) -> bool {
        self.sections.iter().any(|(n, _)| n == name)
    }

    /// Section names in file order (without `DEFAULT`).
    pub fn section_names(&self) -> impl Iterator<Item = &str> {
        self.sections.iter().map(|(n, _)| n.as_str())
    }

    /// The keys visible in `section` (its own plus inherited `[DEFAULT]` keys), each with
    /// its interpolated value, sorted by key. `None` if there is no such section.
    pub fn items(&self, section: &str) -> Option<Result<BTreeMap<String, String>, IniError>> {
        let (_, own) = self.sections.iter().find(|(n, _)| n == section)?;
        let mut merged: BTreeMap<&str, &str> = self
            .defaults
            .iter()
            .map(|(k, v)| (k.as_str(), v.raw.as_str()))
            .collect();
        for (k, v) in own {
            merged.insert(k, v.raw.as_str());
        }
        let mut out = BTreeMap::new();
        for (key, raw) in &merged {
            match interpolate(section, key, raw, &merged, 0) {
                Ok(v) => {
                    out.insert((*key).to_string(), v);
                }
                Err(e) => return Some(Err(e)),
            }
        }
        Some(Ok(out))
    }
}

/// configparser's `BasicInterpolation`: `%%` → `%`, `%(name)s` → that key's value.
fn interpolate(
    section: &str,
    key: &str,
    raw: &str,
    scope: &BTreeMap<&str, &str>,
    depth: usize,
) -> Result<String, IniError> {
    let err = |reason: String| IniError::Interpolation {
        section: section.to_string(),
        key: key.to_string(),
        value: raw.to_string(),
        reason,
    };
    if depth > MAX_INTERPOLATION_DEPTH {
        return Err(err(format!(
            "more than {MAX_INTERPOLATION_DEPTH} nested %(name)s references"
        )));
    }
    if !raw.contains('%') {
        return Ok(raw.to_string());
    }
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    while let Some(pos) = rest.find('%') {
        out.push_str(&rest[..pos]);
        rest = &rest[pos..];
        if let Some(after) = rest.strip_prefix("%%") {
            out.push('%');
            rest = after;
        } else if let Some(after) = rest.strip_prefix("%(") {
            let Some(close) = after.find(")s") else {
                return Err(err(format!("bad interpolation syntax at {rest:?}")));
            };
            let name = after[..close].to_lowercase();
            let Some(target) = scope.get(name.as_str()) else {
                return Err(err(format!("references unknown key {name:?}")));
            };
            out.push_str(&interpolate(section, &name, target, scope, depth + 1)?);
            rest = &after[close + 2..];
        } else {
            return Err(err(format!(
                "'%' must be followed by '%' or '(' (found {rest:?})"
            )));
        }
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items(text: &str, section: &str) -> BTreeMap<String, String> {
        Ini::parse(text).unwrap().items(section).unwrap().unwrap()
    }

    #[test]
    fn both_separators_case_insensitive_keys_and_stripping() {
        let m = items("[S]\n  Alpha = 1 \nbeta: two words\n", "S");
        assert_eq!(m["alpha"], "1");
        assert_eq!(m["beta"], "two words");
    }

    #[test]
    fn split_at_first_separator() {
        let m = items("[S]\na:b = c\n", "S");
        assert_eq!(m["a"], "b = c");
    }

    #[test]
    fn comments_only_on_their_own_lines() {
        let m = items("[S]\n# c\n   ; c2\nx = 1  # note\n", "S");
        assert_eq!(m.len(), 1);
        assert_eq!(m["x"], "1  # note");
    }

    #[test]
    fn continuation_lines_join_with_newline() {
        let m = items("[S]\nx = a\n    b\n\n    c\ny = 2\n", "S");
        assert_eq!(m["x"], "a\nb\n\nc");
        assert_eq!(m["y"], "2");
    }

    #[test]
    fn default_section_is_inherited_and_overridden() {
        let text = "[DEFAULT]\nfoo = 1\nbar = 2\n[S]\nbar = 3\n";
        let m = items(text, "S");
        assert_eq!(m["foo"], "1");
        assert_eq!(m["bar"], "3");
    }

    #[test]
    fn interpolation_and_percent_escape() {
        let m = items("[S]\na = 5\nb = %(a)s0\nc = 100%%\n", "S");
        assert_eq!(m["b"], "50");
        assert_eq!(m["c"], "100%");
        let e = Ini::parse("[S]\nc = 100%\n").unwrap().items("S").unwrap();
        assert!(matches!(e, Err(IniError::Interpolation { .. })));
    }

    #[test]
    fn duplicates_are_errors() {
        assert_eq!(
            Ini::parse("[S]\nx=1\nX=2\n"),
            Err(IniError::DuplicateKey {
                line: 3,
                section: "S".into(),
                key: "x".into()
            })
        );
        assert!(matches!(
            Ini::parse("[S]\n[S]\n"),
            Err(IniError::DuplicateSection { line: 2, .. })
        ));
    }

    #[test]
    fn section_names_are_case_sensitive_and_trailing_text_ignored() {
        let ini = Ini::parse("[NEAT] trailing\nx = 1\n[neat]\ny = 2\n").unwrap();
        assert!(ini.has_section("NEAT"));
        assert!(ini.has_section("neat"));
        assert_eq!(ini.items("NEAT").unwrap().unwrap().len(), 1);
    }

    #[test]
    fn syntax_errors_carry_line_numbers() {
        assert!(matches!(
            Ini::parse("x = 1\n"),
            Err(IniError::MissingSectionHeader { line: 1, .. })
        ));
        assert!(matches!(
            Ini::parse("[S]\n\njunk\n"),
            Err(IniError::BadLine { line: 3, .. })
        ));
        assert!(matches!(
            Ini::parse("[S]\n = 3\n"),
            Err(IniError::BadLine { line: 2, .. })
        ));
    }
}
