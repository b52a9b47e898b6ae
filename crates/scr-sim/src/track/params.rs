//! TORCS "params" XML (`<section>`, `<attnum>`, `<attstr>`) read into a plain tree.
//!
//! TORCS track files pull shared data in through external DTD entities
//! (`&default-surfaces;` → `data/tracks/surfaces.xml`). We never fetch those:
//! the DOCTYPE is cut out and unknown entity references are dropped before
//! parsing, and the shared surfaces come from [`super::materials`].

use super::error::TrackError;
use super::units::si_factor;

/// One `<attnum>` or `<attstr>`.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number, already converted to SI with its `unit` attribute.
    Num(f64),
    /// A string.
    Str(String),
}

/// One `<section name=...>` with its attributes and sub-sections, in file order.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// The `name` attribute.
    pub name: String,
    /// Attributes in file order.
    pub attrs: Vec<(String, Value)>,
    /// Sub-sections in file order.
    pub sections: Vec<Section>,
}

impl Section {
    /// The sub-section at a `/`-separated path, if present.
    pub fn get(&self, path: &str) -> Option<&Section> {
        let mut cur = self;
        for part in path.split('/').filter(|p| !p.is_empty()) {
            cur = cur.sections.iter().find(|s| s.name == part)?;
        }
        Some(cur)
    }

    /// The raw value of an attribute (the last one if repeated, as TORCS does).
    pub fn value(&self, name: &str) -> Option<&Value> {
        self.attrs
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v)
    }

    /// A string attribute; numbers are not accepted as strings.
    pub fn str(&self, name: &str) -> Option<&str> {
        match self.value(name)? {
            Value::Str(s) => Some(s.as_str()),
            Value::Num(_) => None,
        }
    }
}

/// Cut the DOCTYPE (with its internal subset) and drop unknown entity references.
pub fn sanitize(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    if let Some(start) = rest.find("<!DOCTYPE") {
        out.push_str(&rest[..start]);
        let after = &rest[start..];
        // The internal subset ends with "]>", a plain DOCTYPE with ">".
        let end = match (after.find('['), after.find('>')) {
            (Some(b), Some(g)) if b < g => after.find("]>").map(|e| e + 2),
            (_, Some(g)) => Some(g + 1),
            _ => None,
        };
        rest = match end {
            Some(e) => &after[e..],
            None => "",
        };
    }
    // Drop "&name;" unless it is one of XML's own entities or a character reference.
    let bytes = rest.as_bytes();
    let mut i = 0;
    let mut copied = 0;
    while i < bytes.len() {
        if bytes[i] == b'&'
            && let Some(len) = rest[i + 1..].find(';')
        {
            {
                let name = &rest[i + 1..i + 1 + len];
                let known =
                    matches!(name, "amp" | "lt" | "gt" | "quot" | "apos") || name.starts_with('#');
                let is_name = !name.is_empty()
                    && name
                        .chars()
                        .all(|c| c.is_alphanumeric() || c == '-' || c == '_' || c == '.');
                if !known && is_name {
                    out.push_str(&rest[copied..i]);
                    i += len + 2;
                    copied = i;
                    continue;
                }
            }
        }
        i += 1;
    }
    out.push_str(&rest[copied..]);
    out
}

/// Parse a TORCS params document; `file` names it in errors.
pub fn parse(xml: &str, file: &str) -> Result<Section, TrackError> {
    let clean = sanitize(xml);
    let doc = roxmltree::Document::parse(&clean).map_err(|e| TrackError::Xml {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let root = doc.root_element();
    let mut top = Section {
        name: root.attribute("name").unwrap_or("").to_string(),
        ..Section::default()
    };
    read_children(root, &mut top, file, "")?;
    Ok(top)
}

/// A number as TORCS's `GfParmGetNum` reads it with `strtod`: decimal, or a
/// hexadecimal integer such as the `color="0xA04111"` of some `Objects`
/// sections (aalborg, alpine-2, g-track-1).
fn number(raw: &str) -> Option<f64> {
    if let Ok(v) = raw.parse::<f64>() {
        return Some(v);
    }
    let (sign, digits) = match raw.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, raw.strip_prefix('+').unwrap_or(raw)),
    };
    let hex = digits
        .strip_prefix("0x")
        .or_else(|| digits.strip_prefix("0X"))?;
    u64::from_str_radix(hex, 16).ok().map(|v| sign * v as f64)
}

fn read_children(
    node: roxmltree::Node<'_, '_>,
    into: &mut Section,
    file: &str,
    path: &str,
) -> Result<(), TrackError> {
    for child in node.children().filter(|n| n.is_element()) {
        let name = child.attribute("name").unwrap_or("").to_string();
        match child.tag_name().name() {
            "section" => {
                let sub_path = if path.is_empty() {
                    name.clone()
                } else {
                    format!("{path}/{name}")
                };
                let mut sub = Section {
                    name,
                    ..Section::default()
                };
                read_children(child, &mut sub, file, &sub_path)?;
                into.sections.push(sub);
            }
            "attnum" => {
                let raw = child.attribute("val").unwrap_or("").trim();
                let v: f64 = number(raw).ok_or_else(|| TrackError::BadAttribute {
                    file: file.to_string(),
                    section: path.to_string(),
                    attribute: name.clone(),
                    message: format!("val {raw:?} is not a number"),
                })?;
                let factor = child.attribute("unit").map_or(1.0, si_factor);
                into.attrs.push((name, Value::Num(v * factor)));
            }
            "attstr" => {
                let v = child.attribute("val").unwrap_or("").to_string();
                into.attrs.push((name, Value::Str(v)));
            }
            _ => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = r#"<?xml version="1.0"?>
<!DOCTYPE params SYSTEM "x.dtd" [
<!ENTITY default-surfaces SYSTEM "../../../data/tracks/surfaces.xml">
]>
<params name="t">
  <section name="Surfaces">&default-surfaces;<section name="a &amp; b"/></section>
  <section name="Main Track">
    <attnum name="width" unit="ft" val="10"/>
    <attstr name="surface" val="asphalt"/>
  </section>
</params>"#;

    #[test]
    fn strips_external_entities_and_converts_units() {
        let top = parse(DOC, "doc.xml").unwrap();
        let main = top.get("Main Track").unwrap();
        match main.value("width") {
            Some(Value::Num(w)) => assert!((w - 3.048).abs() < 1e-12),
            other => panic!("width was {other:?}"),
        }
        assert_eq!(main.str("surface"), Some("asphalt"));
        assert_eq!(top.get("Surfaces").unwrap().sections[0].name, "a & b");
    }

    #[test]
    fn hexadecimal_numbers_read_as_strtod_reads_them() {
        assert_eq!(number("0xA04111"), Some(10_502_417.0));
        assert_eq!(number("-0x10"), Some(-16.0));
        assert_eq!(number("0X00ff10"), Some(65_296.0));
        assert_eq!(number("2.5"), Some(2.5));
        assert_eq!(number("0x"), None);
        assert_eq!(number("0xZZ"), None);
        let doc = r#"<params><section name="Objects"><section name="tree"><attnum name="color" val="0xA04111"/></section></section></params>"#;
        let top = parse(doc, "t.xml").unwrap();
        assert!(top.get("Objects/tree").is_some());
    }

    #[test]
    fn bad_number_names_section_and_attribute() {
        let doc = r#"<params><section name="Main Track"><attnum name="width" val="wide"/></section></params>"#;
        let err = parse(doc, "f.xml").unwrap_err().to_string();
        assert!(
            err.contains("f.xml") && err.contains("Main Track") && err.contains("width"),
            "{err}"
        );
        assert!(err.contains("wide"), "{err}");
    }
}
