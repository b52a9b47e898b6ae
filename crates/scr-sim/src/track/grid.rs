//! Starting grid (TORCS `initStartingGrid`) and lap-line crossing.

use super::data::GridData;
use super::piece::{LapZone, PieceKind, Side};

/// A world pose: position and yaw (radians, CCW from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// Yaw, radians in [0, 2π) as TORCS normalises grid yaws.
    pub yaw: f64,
}

/// Grid layout: the race file's `Starting Grid` values, with the track's overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// Cars per row.
    pub rows: u32,
    /// Start line to pole car, metres.
    pub distance_to_start: f64,
    /// Row to row, metres.
    pub distance_between_columns: f64,
    /// Stagger within a row, metres.
    pub offset_within_column: f64,
    /// Side of the pole car; `None`: the inside of the first turn.
    pub pole_side: Option<Side>,
    /// Height the car is dropped from, metres.
    pub initial_height: f64,
}

impl GridSpec {
    /// TORCS's stock race files (quickrace, practice): 2 rows, 25 m, 20 m, 10 m, 0.2 m.
    pub const RACE_DEFAULT: GridSpec = GridSpec {
        rows: 2,
        distance_to_start: 25.0,
        distance_between_columns: 20.0,
        offset_within_column: 10.0,
        pole_side: None,
        initial_height: 0.2,
    };

    /// The race defaults with a track's own `Starting Grid` values applied.
    pub fn with_track(self, g: &GridData) -> GridSpec {
        GridSpec {
            rows: g.rows.unwrap_or(self.rows).max(1),
            distance_to_start: g.distance_to_start.unwrap_or(self.distance_to_start),
            distance_between_columns: g
                .distance_between_columns
                .unwrap_or(self.distance_between_columns),
            offset_within_column: g.offset_within_column.unwrap_or(self.offset_within_column),
            pole_side: match g.pole_position_side.as_deref() {
                Some("left") => Some(Side::Left),
                Some("right") => Some(Side::Right),
                _ => self.pole_side,
            },
            initial_height: g.initial_height.unwrap_or(self.initial_height),
        }
    }
}

/// Lap-line crossing between two consecutive positions of the CG.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LapCrossing {
    /// From the last 50 m into the first 50 m: one lap more.
    Forward,
    /// Backwards over the line: one lap less.
    Backward,
    /// No crossing.
    None,
}

/// TORCS's rule: a lap counts when the CG's piece changes from a LAST piece to a START piece.
pub fn crossing(prev: LapZone, now: LapZone) -> LapCrossing {
    match (prev, now) {
        (LapZone::Last, LapZone::Start) => LapCrossing::Forward,
        (LapZone::Start, LapZone::Last) => LapCrossing::Backward,
        _ => LapCrossing::None,
    }
}

/// Pole side when neither race nor track forces one: the inside of the first turn.
pub fn first_turn_side(kinds: impl Iterator<Item = PieceKind>) -> Side {
    for k in kinds {
        match k {
            PieceKind::Left => return Side::Left,
            PieceKind::Right => return Side::Right,
            PieceKind::Straight => {}
        }
    }
    Side::Right
}
