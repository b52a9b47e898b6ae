//! TORCS XML import: errors, the JSON format, and (when the TORCS data is
//! installed in /tmp/torcs-data) agreement of the raw files with the built-ins.

use scr_sim::track::{Track, TrackData, TrackError};

const MINIMAL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE params SYSTEM "../../../src/libs/tgf/params.dtd" [
<!ENTITY default-surfaces SYSTEM "../../../data/tracks/surfaces.xml">
]>
<params name="square" type="trackdef">
  <section name="Surfaces">&default-surfaces;
    <section name="fast"><attnum name="friction" val="1.5"/></section>
  </section>
  <section name="Header">
    <attstr name="name" val="Square"/><attstr name="category" val="road"/>
    <attnum name="version" val="4"/><attstr name="author" val="Tester"/>
  </section>
  <section name="Main Track">
    <attstr name="surface" val="fast"/>
    <attnum name="width" unit="m" val="10"/>
    <attnum name="profil steps length" unit="m" val="5"/>
    <section name="Track Segments">
      SEGMENTS
    </section>
  </section>
</params>"#;

fn square(turn_radius: &str) -> String {
    let mut segs = String::new();
    for k in 0..4 {
        segs.push_str(&format!(
            r#"<section name="s{k}"><attstr name="type" val="str"/><attnum name="lg" unit="ft" val="328.084"/></section>
               <section name="t{k}"><attstr name="type" val="lft"/><attnum name="radius" unit="m" val="{turn_radius}"/><attnum name="arc" unit="deg" val="90"/></section>"#
        ));
    }
    MINIMAL.replace("SEGMENTS", &segs)
}

#[test]
fn imports_a_hand_written_track() {
    let t = Track::from_torcs_xml_str(&square("20"), "square").unwrap();
    let want = 4.0 * 100.0 + 2.0 * std::f64::consts::PI * 20.0;
    assert!((t.length() - want).abs() < 1e-3, "{}", t.length());
    let p = t.pose_at(50.0, 0.0);
    let s = scr_sim::surface::Ground::surface_at(&t, p.x, p.y);
    assert_eq!(s.friction, 1.5);
    // Default surfaces come from the built-in TORCS table.
    assert_eq!(t.data().surfaces["grass"].friction, 0.4);
    assert_eq!(t.data().surfaces["barrier"].rebound, 0.5);
}

#[test]
fn json_round_trip_is_lossless() {
    for name in Track::builtin_names() {
        let t = Track::builtin(name).unwrap();
        let text = t.data().to_json();
        let back = TrackData::from_json(&text, "round-trip").unwrap();
        assert_eq!(&back, t.data(), "{name}");
        assert!(text.contains("GPL-2.0-or-later"));
        assert!(!t.data().author.is_empty());
    }
}

#[test]
fn bad_radius_names_the_segment() {
    let err = Track::from_torcs_xml_str(&square("-5"), "square").unwrap_err();
    assert!(matches!(err, TrackError::BadSegment { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("\"t0\"") && msg.contains("radius"), "{msg}");
}

#[test]
fn bad_number_names_file_segment_and_attribute() {
    let xml = square("20").replace(r#"val="328.084""#, r#"val="long""#);
    let msg = Track::from_torcs_xml_str(&xml, "square.xml")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("square.xml") && msg.contains("Track Segments/s0") && msg.contains("\"lg\""),
        "{msg}"
    );
}

#[test]
fn bad_type_and_missing_section_are_reported() {
    let xml = square("20").replacen(r#"val="str""#, r#"val="straight""#, 1);
    let msg = Track::from_torcs_xml_str(&xml, "sq")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("type") && msg.contains("straight"), "{msg}");
    let msg = Track::from_torcs_xml_str("<params></params>", "empty")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("Main Track"), "{msg}");
    let msg = Track::from_torcs_xml_str("<params><section", "broken")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("broken") && msg.contains("malformed XML"),
        "{msg}"
    );
    let msg = Track::from_torcs_xml("/nonexistent/track.xml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("/nonexistent/track.xml"), "{msg}");
}

#[test]
fn json_errors_name_the_file() {
    let msg = Track::from_json_str("{\"format\": 3}", "mine.json")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("mine.json"), "{msg}");
    let good = Track::builtin("e-track-5").unwrap().data().to_json();
    let wrong = good.replace("scr-sim-track/1", "scr-sim-track/9");
    let msg = Track::from_json_str(&wrong, "old.json")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("old.json") && msg.contains("format"), "{msg}");
}

#[test]
fn raw_torcs_files_match_the_builtins() {
    let root = "/tmp/torcs-data/usr/share/games/torcs/tracks";
    if !std::path::Path::new(root).exists() {
        eprintln!("skipping: {root} not found (apt-get download torcs-data; dpkg-deb -x ...)");
        return;
    }
    for (cat, name) in [
        ("road", "e-track-2"),
        ("oval", "e-track-5"),
        ("road", "alpine-1"),
        ("road", "forza"),
    ] {
        let path = format!("{root}/{cat}/{name}/{name}.xml");
        let raw = Track::from_torcs_xml(&path).unwrap();
        let builtin = Track::builtin(name).unwrap();
        let mut data = raw.data().clone();
        data.source = builtin.data().source.clone();
        assert_eq!(&data, builtin.data(), "{name}");
        assert_eq!(raw.length(), builtin.length());
    }
}

/// The `tracks` directory of TORCS's data: under `$TORCS_DATA` (the game
/// data directory, or a `dpkg-deb -x` of Debian's `torcs-data`), the
/// installed package, or the package extracted into /tmp/torcs-data.
fn stock_tracks_dir() -> Option<std::path::PathBuf> {
    let mut roots: Vec<std::path::PathBuf> = Vec::new();
    if let Some(dir) = std::env::var_os("TORCS_DATA") {
        let dir = std::path::PathBuf::from(dir);
        roots.push(dir.join("usr/share/games/torcs"));
        roots.push(dir);
    }
    roots.push("/usr/share/games/torcs".into());
    roots.push("/tmp/torcs-data/usr/share/games/torcs".into());
    roots
        .into_iter()
        .map(|r| r.join("tracks"))
        .find(|t| t.is_dir())
}

#[test]
fn every_stock_torcs_track_imports() {
    let Some(tracks) = stock_tracks_dir() else {
        eprintln!(
            "skipping: no TORCS tracks found (set TORCS_DATA, or apt-get download torcs-data \
             and dpkg-deb -x it into /tmp/torcs-data)"
        );
        return;
    };
    let mut files = Vec::new();
    for category in std::fs::read_dir(&tracks).unwrap() {
        let category = category.unwrap().path();
        let Ok(entries) = std::fs::read_dir(&category) else {
            continue;
        };
        for entry in entries {
            let dir = entry.unwrap().path();
            let name = dir.file_name().unwrap().to_string_lossy().into_owned();
            let xml = dir.join(format!("{name}.xml"));
            if xml.is_file() {
                files.push(xml);
            }
        }
    }
    files.sort();
    let mut failures = Vec::new();
    for xml in &files {
        match Track::from_torcs_xml(xml) {
            Ok(t) => assert!(
                t.length() > 100.0,
                "{}: length {}",
                xml.display(),
                t.length()
            ),
            Err(e) => failures.push(format!("{}: {e}", xml.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // TORCS 1.3.7's torcs-data ships 38 tracks (docs/tracks.md).
    assert!(
        files.len() >= 38,
        "only {} tracks under {}",
        files.len(),
        tracks.display()
    );
    eprintln!(
        "{} stock tracks imported from {}",
        files.len(),
        tracks.display()
    );
}
