//! The SCR range finders as scr_server computes them: rays from the CG to the
//! first main-track edge (borders, sides and barriers ignored), −1 for every
//! ray when the CG is off the asphalt. The ray casting is the track's
//! ([`Track::range_finder_max`]); this module holds the client's angles.

use crate::track::{Track, TrackPosition};

/// The 19 track range-finder directions a client asked for, degrees
/// (negative = left of the car's heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorAngles([f64; 19]);

impl SensorAngles {
    /// Angles in degrees (−90 = the car's left), as in a client's `init` group.
    pub fn new(degrees: [f64; 19]) -> Self {
        Self(degrees)
    }

    /// The angles in degrees.
    pub fn degrees(&self) -> &[f64; 19] {
        &self.0
    }
}

impl Default for SensorAngles {
    /// scr_server's defaults when a client sends none: −90, −80, …, 90.
    fn default() -> Self {
        Self::new(scr_proto::SERVER_DEFAULT_ANGLES)
    }
}

/// The 19 `track` readings: distance to the asphalt edge along each ray, m,
/// capped at `range`; all −1 when the CG is off the asphalt.
pub fn track_edges(
    track: &Track,
    here: &TrackPosition,
    angles: &SensorAngles,
    range: f64,
    out: &mut [f64; 19],
) {
    for (reading, &alpha) in out.iter_mut().zip(&angles.0) {
        *reading = track.range_finder_max(here, alpha, range);
    }
}

/// The 5 `focus` readings at `focus_deg − 2 … focus_deg + 2` degrees, like
/// [`track_edges`]; all −1 off the asphalt or for a request outside ±90°.
pub fn focus(track: &Track, here: &TrackPosition, focus_deg: f64, range: f64, out: &mut [f64; 5]) {
    if !(-90.0..=90.0).contains(&focus_deg) {
        *out = [-1.0; 5];
        return;
    }
    for (k, reading) in out.iter_mut().enumerate() {
        *reading = track.range_finder_max(here, focus_deg + k as f64 - 2.0, range);
    }
}
