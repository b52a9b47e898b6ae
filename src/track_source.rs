//! Where a track comes from: a built-in name, a TORCS track XML file, or the JSON
//! `import-track` writes. Every command that takes a track reads it through [`load`].

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use scr_sim::track::Track;

/// The track `spec` names: a path ending in `.xml` is imported from TORCS, one ending in
/// `.json` is read as `import-track` wrote it, anything else is a built-in name (the
/// error lists them).
///
/// Each spec is built once per process and shared: training starts a simulator per
/// episode, and building e-track-2 costs more than many of its episodes.
pub fn load(spec: &str) -> Result<Arc<Track>> {
    static LOADED: Mutex<BTreeMap<String, Arc<Track>>> = Mutex::new(BTreeMap::new());
    if let Some(track) = LOADED.lock().expect("track cache").get(spec) {
        return Ok(Arc::clone(track));
    }
    let track = Arc::new(build(spec)?);
    LOADED
        .lock()
        .expect("track cache")
        .insert(spec.to_owned(), Arc::clone(&track));
    Ok(track)
}

fn build(spec: &str) -> Result<Track> {
    let lower = spec.to_ascii_lowercase();
    if lower.ends_with(".xml") {
        Track::from_torcs_xml(spec).with_context(|| format!("cannot import TORCS track {spec}"))
    } else if lower.ends_with(".json") {
        let json = std::fs::read_to_string(spec)
            .with_context(|| format!("cannot read track file {spec}"))?;
        Track::from_json_str(&json, spec).with_context(|| format!("cannot read track {spec}"))
    } else {
        Ok(Track::builtin(spec)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_of_spec_gives_the_same_track() {
        let builtin = load("e-track-5").unwrap();
        assert!(
            Arc::ptr_eq(&builtin, &load("e-track-5").unwrap()),
            "built once"
        );
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("mine.json");
        std::fs::write(&json, builtin.data().to_json()).unwrap();
        let from_json = load(json.to_str().unwrap()).unwrap();
        assert_eq!(from_json.length(), builtin.length());
        assert_eq!(from_json.pieces().len(), builtin.pieces().len());
    }

    #[test]
    fn a_bad_spec_names_what_is_wrong() {
        let err = format!("{:#}", load("e-track-9").unwrap_err());
        assert!(
            err.contains("e-track-9") && err.contains("e-track-2"),
            "{err}"
        );
        let err = format!("{:#}", load("/nonexistent/track.json").unwrap_err());
        assert!(err.contains("/nonexistent/track.json"), "{err}");
        let dir = tempfile::tempdir().unwrap();
        let broken = dir.path().join("broken.json");
        std::fs::write(&broken, "{\"name\": 1}").unwrap();
        let err = format!("{:#}", load(broken.to_str().unwrap()).unwrap_err());
        assert!(err.contains("broken.json"), "{err}");
    }
}
