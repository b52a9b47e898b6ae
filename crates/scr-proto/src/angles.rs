//! Range-finder angles for the identification.
//!
//! scr_server always has 19 track range finders and only takes the angles
//! from `(init …)` when there are (at least) 19 of them; otherwise it falls
//! back to -90, -80, …, 90. A client that wants fewer sensors (the thesis
//! uses 7, at -90…90 every 30°) must still send 19 angles, and then pick its
//! readings out of the 19 `track` values. [`AngleSelection`] does both.

use crate::error::AngleError;

/// The angles the server uses when the identification gives none (or too
/// few): -90 to 90 in steps of 10 degrees.
pub const SERVER_DEFAULT_ANGLES: [f64; 19] = [
    -90.0, -80.0, -70.0, -60.0, -50.0, -40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0,
    50.0, 60.0, 70.0, 80.0, 90.0,
];

/// The angles of the SCR sample clients (and of the captures): dense near
/// the front.
pub const CLIENT_DEFAULT_ANGLES: [f64; 19] = [
    -90.0, -75.0, -60.0, -45.0, -30.0, -20.0, -15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 30.0,
    45.0, 60.0, 75.0, 90.0,
];

/// The thesis's 7 range finders: -90 to 90 every 30 degrees.
pub const THESIS_ANGLES: [f64; 7] = [-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0];

/// 19 angles to send that contain the `N` wanted ones, and where each
/// wanted reading will be in [`SensorFrame::track`](crate::SensorFrame::track).
///
/// The free slots are filled from [`CLIENT_DEFAULT_ANGLES`] and the 19 are
/// sorted from left (-90) to right, as the standard layout is; so for
/// [`THESIS_ANGLES`] the result is exactly the standard layout, with
/// `indices = [0, 2, 4, 9, 14, 16, 18]`. Send it with
/// [`Identification::for_selection`](crate::Identification::for_selection).
///
/// ```
/// use scr_proto::{AngleSelection, THESIS_ANGLES, CLIENT_DEFAULT_ANGLES};
/// let sel = AngleSelection::new(THESIS_ANGLES).unwrap();
/// assert_eq!(sel.angles, CLIENT_DEFAULT_ANGLES);
/// assert_eq!(sel.indices, [0, 2, 4, 9, 14, 16, 18]);
/// let mut track = [0.0; 19];
/// track[9] = 200.0;
/// assert_eq!(sel.select(&track)[3], 200.0); // the 0° sensor
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleSelection<const N: usize> {
    /// What to send in `(init …)`.
    pub angles: [f64; 19],
    /// `track[indices[k]]` is the reading at the k-th wanted angle.
    pub indices: [usize; N],
}

impl<const N: usize> AngleSelection<N> {
    /// Builds the layout; repeated wanted angles share one sensor.
    pub fn new(wanted: [f64; N]) -> Result<Self, AngleError> {
        if let Some((index, &value)) = wanted.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(AngleError::NotFinite { index, value });
        }
        let distinct = (0..N)
            .filter(|&i| !wanted[..i].contains(&wanted[i]))
            .count();
        if distinct > 19 {
            return Err(AngleError::TooMany { distinct });
        }
        let mut angles = [0.0; 19];
        let mut len = 0;
        for &a in &wanted {
            if !angles[..len].contains(&a) {
                angles[len] = a;
                len += 1;
            }
        }
        for &a in &CLIENT_DEFAULT_ANGLES {
            if len == 19 {
                break;
            }
            if !angles[..len].contains(&a) {
                angles[len] = a;
                len += 1;
            }
        }
        angles.sort_by(f64::total_cmp);
        let mut indices = [0; N];
        for (slot, &a) in indices.iter_mut().zip(&wanted) {
            *slot = angles.iter().position(|&x| x == a).unwrap_or(0);
        }
        Ok(Self { angles, indices })
    }

    /// The wanted readings out of a frame's 19 `track` values.
    pub fn select(&self, track: &[f64; 19]) -> [f64; N] {
        self.indices.map(|i| track[i])
    }
}
