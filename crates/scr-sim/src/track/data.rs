//! Our own track format: the TORCS segment list as JSON, units already SI.
//!
//! It keeps what a TORCS track file says and nothing it leaves out: every
//! optional attribute is `None` when the file does not set it, and
//! [`super::build`] applies TORCS's inheritance rules (previous segment, then
//! Main Track default) exactly once, for XML and JSON alike. Angles are kept
//! in degrees (`arc_deg`, `banking_*_deg`) so the files stay readable.
//! Built-in files write one segment per line; see `docs/tracks.md`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::error::TrackError;

/// The `format` tag of files this version reads and writes.
pub const FORMAT: &str = "scr-sim-track/1";

/// A whole track as stored in `crates/scr-sim/tracks/*.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackData {
    /// Always [`FORMAT`].
    pub format: String,
    /// Short internal name, e.g. `e-track-2`.
    pub name: String,
    /// Display name from the TORCS header, e.g. `E-Track 2`.
    pub title: String,
    /// TORCS category: `road`, `oval`, `dirt`.
    pub category: String,
    /// TORCS loader version of the source file (3 or 4): selects a few defaults.
    pub torcs_version: u32,
    /// Track authors, from the TORCS header.
    pub author: String,
    /// Copyright line of the source file, if it had one.
    #[serde(default)]
    pub copyright: String,
    /// Where the data came from.
    #[serde(default)]
    pub source: String,
    /// Licence of the data (TORCS tracks: GPL-2.0-or-later).
    #[serde(default)]
    pub license: String,
    /// Main Track defaults.
    pub main: MainData,
    /// The track's own `Starting Grid` overrides (race-file values apply otherwise).
    #[serde(default)]
    pub grid: GridData,
    /// Every surface (material) the track uses, resolved.
    pub surfaces: BTreeMap<String, Material>,
    /// The `Main Track` segment list, in file order.
    pub segments: Vec<SegmentData>,
}

/// `Main Track` section values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MainData {
    /// Asphalt width, metres (constant for the whole track).
    pub width: f64,
    /// Default surface of the asphalt.
    pub surface: String,
    /// Global `profil steps length` (metres), if set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_steps_length: Option<f64>,
    /// Right-hand side, border and barrier defaults.
    #[serde(default)]
    pub right: SideData,
    /// Left-hand side, border and barrier defaults.
    #[serde(default)]
    pub left: SideData,
}

/// Side, border and barrier attributes of one side (Main Track default or a segment override).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SideData {
    /// Side width at the segment start, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_start_width: Option<f64>,
    /// Side `width` (v4: default end width, and the Main Track default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_width: Option<f64>,
    /// Side width at the segment end, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_end_width: Option<f64>,
    /// Side surface name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_surface: Option<String>,
    /// `tangent` (continues the banking) or `level`; read from Main Track only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_banking: Option<String>,
    /// Border (curb) width, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border_width: Option<f64>,
    /// Border height, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border_height: Option<f64>,
    /// Border style: `plan`, `curb` or `wall`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border_style: Option<String>,
    /// Border surface name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border_surface: Option<String>,
    /// Barrier style: `fence` or `wall`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barrier_style: Option<String>,
    /// Barrier (wall) width, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barrier_width: Option<f64>,
    /// Barrier height, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barrier_height: Option<f64>,
    /// Barrier surface name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barrier_surface: Option<String>,
}

impl SideData {
    /// True when nothing is set (so it need not be written).
    pub fn is_empty(&self) -> bool {
        *self == SideData::default()
    }
}

/// Segment shape as TORCS names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// Straight (`lg`).
    Str,
    /// Left turn (`radius`, `end radius`, `arc`).
    Lft,
    /// Right turn.
    Rgt,
}

/// One entry of the Main Track segment list. `None` means "not in the file".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentData {
    /// Segment name (TORCS section name).
    pub name: String,
    /// Shape.
    #[serde(rename = "type")]
    pub kind: SegmentKind,
    /// Straight length, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lg: Option<f64>,
    /// Centre-line radius at the start of a turn, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Centre-line radius at the end of a turn (spiral), metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_radius: Option<f64>,
    /// Total heading change of a turn, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_deg: Option<f64>,
    /// Asphalt surface from here on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface: Option<String>,
    /// `spline` (default) or `linear`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil: Option<String>,
    /// Explicit number of sub-segments.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_steps: Option<f64>,
    /// Sub-segment length for this segment, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_steps_length: Option<f64>,
    /// `z start`, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_start: Option<f64>,
    /// `z end`, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_end: Option<f64>,
    /// `z start left`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_start_left: Option<f64>,
    /// `z start right`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_start_right: Option<f64>,
    /// `z end left`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_end_left: Option<f64>,
    /// `z end right`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_end_right: Option<f64>,
    /// `grade` as a fraction (sticky: applies to later segments too).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grade: Option<f64>,
    /// `banking start`, degrees, positive = left edge higher.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub banking_start_deg: Option<f64>,
    /// `banking end`, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub banking_end_deg: Option<f64>,
    /// `profil start tangent` (slope, both edges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_start_tangent: Option<f64>,
    /// `profil end tangent` (slope, both edges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_end_tangent: Option<f64>,
    /// `profil start tangent left`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_start_tangent_left: Option<f64>,
    /// `profil start tangent right`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_start_tangent_right: Option<f64>,
    /// `profil end tangent left`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_end_tangent_left: Option<f64>,
    /// `profil end tangent right`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profil_end_tangent_right: Option<f64>,
    /// Right side/border/barrier overrides.
    #[serde(default, skip_serializing_if = "SideData::is_empty")]
    pub right: SideData,
    /// Left side/border/barrier overrides.
    #[serde(default, skip_serializing_if = "SideData::is_empty")]
    pub left: SideData,
}

impl SegmentData {
    /// A segment of the given kind with nothing else set.
    pub fn new(name: impl Into<String>, kind: SegmentKind) -> Self {
        SegmentData {
            name: name.into(),
            kind,
            lg: None,
            radius: None,
            end_radius: None,
            arc_deg: None,
            surface: None,
            profil: None,
            profil_steps: None,
            profil_steps_length: None,
            z_start: None,
            z_end: None,
            z_start_left: None,
            z_start_right: None,
            z_end_left: None,
            z_end_right: None,
            grade: None,
            banking_start_deg: None,
            banking_end_deg: None,
            profil_start_tangent: None,
            profil_end_tangent: None,
            profil_start_tangent_left: None,
            profil_start_tangent_right: None,
            profil_end_tangent_left: None,
            profil_end_tangent_right: None,
            right: SideData::default(),
            left: SideData::default(),
        }
    }
}

/// The track's `Starting Grid` section (each value overrides the race file's).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GridData {
    /// Cars per row.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rows: Option<u32>,
    /// Distance from the start line back to the pole car, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_to_start: Option<f64>,
    /// Distance between rows, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_between_columns: Option<f64>,
    /// Stagger within a row, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset_within_column: Option<f64>,
    /// `left` or `right`; default: inside of the first turn.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pole_position_side: Option<String>,
    /// Drop height, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_height: Option<f64>,
}

/// A resolved surface material (TORCS `tTrackSurface`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Friction coefficient µ (TORCS `friction`).
    pub friction: f64,
    /// Rolling resistance coefficient.
    pub rolling_resistance: f64,
    /// Roughness amplitude as written in the file (TORCS halves it internally).
    pub roughness: f64,
    /// Roughness wavelength, metres.
    pub roughness_wavelength: f64,
    /// Damage factor for barrier hits (TORCS `dammage`).
    pub damage: f64,
    /// Rebound (restitution) for barrier hits.
    pub rebound: f64,
}

impl TrackData {
    /// Parse our JSON format; `file` names the source in errors.
    pub fn from_json(text: &str, file: &str) -> Result<TrackData, TrackError> {
        let data: TrackData = serde_json::from_str(text).map_err(|source| TrackError::Json {
            file: file.to_string(),
            source,
        })?;
        if data.format != FORMAT {
            return Err(TrackError::BadAttribute {
                file: file.to_string(),
                section: String::new(),
                attribute: "format".into(),
                message: format!("expected {FORMAT:?}, found {:?}", data.format),
            });
        }
        Ok(data)
    }

    /// Write our JSON format: header fields one per line, one segment per line.
    pub fn to_json(&self) -> String {
        fn j<T: Serialize>(v: &T) -> String {
            serde_json::to_string(v).expect("track data serialises")
        }
        let mut out = String::from("{\n");
        let fields: [(&str, String); 11] = [
            ("format", j(&self.format)),
            ("name", j(&self.name)),
            ("title", j(&self.title)),
            ("category", j(&self.category)),
            ("torcs_version", j(&self.torcs_version)),
            ("author", j(&self.author)),
            ("copyright", j(&self.copyright)),
            ("source", j(&self.source)),
            ("license", j(&self.license)),
            ("main", j(&self.main)),
            ("grid", j(&self.grid)),
        ];
        for (k, v) in fields {
            out.push_str(&format!("  {}: {v},\n", j(&k)));
        }
        out.push_str("  \"surfaces\": {\n");
        let n = self.surfaces.len();
        for (i, (name, m)) in self.surfaces.iter().enumerate() {
            let comma = if i + 1 < n { "," } else { "" };
            out.push_str(&format!("    {}: {}{comma}\n", j(name), j(m)));
        }
        out.push_str("  },\n  \"segments\": [\n");
        let n = self.segments.len();
        for (i, s) in self.segments.iter().enumerate() {
            let comma = if i + 1 < n { "," } else { "" };
            out.push_str(&format!("    {}{comma}\n", j(s)));
        }
        out.push_str("  ]\n}\n");
        out
    }
}
