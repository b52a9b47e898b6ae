//! What can go wrong when reading or building a track.

use std::path::PathBuf;

/// Errors from TORCS track import, our JSON format, and geometry building.
#[derive(Debug, thiserror::Error)]
pub enum TrackError {
    /// The file could not be read.
    #[error("cannot read track file {path}: {source}")]
    Io {
        /// The file we tried to read.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The XML itself is malformed.
    #[error("{file}: malformed XML: {message}")]
    Xml {
        /// File name (or `<string>`).
        file: String,
        /// What roxmltree reported, with its line/column.
        message: String,
    },
    /// A required section is missing (e.g. `Main Track`).
    #[error("{file}: missing section {section:?}")]
    MissingSection {
        /// File name.
        file: String,
        /// Section path, `/`-separated.
        section: String,
    },
    /// An attribute value could not be used.
    #[error("{file}: section {section:?}, attribute {attribute:?}: {message}")]
    BadAttribute {
        /// File name.
        file: String,
        /// Section path (for segments: `Main Track/Track Segments/<name>`).
        section: String,
        /// Attribute name.
        attribute: String,
        /// Why it was rejected, with the offending value.
        message: String,
    },
    /// A segment cannot be built (zero radius, negative length, ...).
    #[error("track {track:?}, segment {segment:?}: {message}")]
    BadSegment {
        /// Track name.
        track: String,
        /// Segment name.
        segment: String,
        /// What was wrong.
        message: String,
    },
    /// The track has no segments.
    #[error("track {0:?} has no segments")]
    Empty(String),
    /// A surface name used by a segment is not in the track's surface table.
    #[error("track {track:?}: unknown surface {surface:?}")]
    UnknownSurface {
        /// Track name.
        track: String,
        /// Surface (material) name.
        surface: String,
    },
    /// Our JSON track format failed to parse.
    #[error("{file}: invalid track JSON: {source}")]
    Json {
        /// File name (or `builtin:<name>`).
        file: String,
        /// serde_json's error, with line and column.
        source: serde_json::Error,
    },
    /// `Track::builtin` was asked for a name it does not have.
    #[error("no built-in track {name:?} (built-in: {known})")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// Comma-separated list of built-in names.
        known: String,
    },
}
