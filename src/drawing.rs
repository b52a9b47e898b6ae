//! Genome drawings: Graphviz DOT always, and SVG and PNG beside it when Graphviz's `dot`
//! is installed (thesis Figures 13, 17, 20, 21 are such drawings).

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result};

use crate::atomic::write_atomic;

/// Writes `dot` to `path` (a `.dot` file) and, if `dot` runs, renders `.svg` and `.png`
/// next to it. A missing or failing Graphviz is not an error: the DOT file is the drawing,
/// the pictures are a convenience. Returns the pictures written.
pub fn write_drawing(path: &Path, dot: &str) -> Result<Vec<std::path::PathBuf>> {
    write_atomic(path, dot.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    let mut pictures = Vec::new();
    for format in ["svg", "png"] {
        let out = path.with_extension(format);
        let rendered = Command::new("dot")
            .arg(format!("-T{format}"))
            .arg(path)
            .arg("-o")
            .arg(&out)
            .output();
        match rendered {
            Ok(o) if o.status.success() => pictures.push(out),
            // No Graphviz: DOT only, quietly (the common case on a training machine).
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => break,
            Ok(o) => eprintln!(
                "warning: Graphviz could not draw {}: {}",
                out.display(),
                String::from_utf8_lossy(&o.stderr).trim()
            ),
            Err(e) => eprintln!("warning: cannot run Graphviz's dot: {e}"),
        }
    }
    Ok(pictures)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether Graphviz's `dot` can be run here.
    fn graphviz_installed() -> bool {
        Command::new("dot")
            .arg("-V")
            .output()
            .is_ok_and(|o| o.status.success())
    }

    #[test]
    fn writes_the_dot_file_and_pictures_exactly_when_graphviz_runs() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("genome.dot");
        let pictures = write_drawing(&path, "digraph { a -> b }").unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "digraph { a -> b }"
        );
        if graphviz_installed() {
            assert_eq!(
                pictures,
                [path.with_extension("svg"), path.with_extension("png")]
            );
            let svg = std::fs::read_to_string(path.with_extension("svg")).unwrap();
            assert!(svg.contains("<svg"), "{svg}");
            let png = std::fs::read(path.with_extension("png")).unwrap();
            assert_eq!(&png[1..4], b"PNG");
        } else {
            assert!(pictures.is_empty());
            assert!(!path.with_extension("svg").exists());
        }
    }
}
