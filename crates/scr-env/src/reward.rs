//! The reward of one step (thesis §3.8): `progress = (1 − penalty) · v_long`.

use serde::{Deserialize, Serialize};

/// The penalty's coefficients. The thesis shows the penalty code only as a picture;
/// from its text ("abs_trackPos", an out-of-track and a collision coefficient, both 5)
/// we reconstruct
///
/// `penalty = track_pos_coefficient·|trackPos| + out_of_track_coefficient·[|trackPos| > 1]
///            + collision_coefficient·[damage rose this step]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Penalty {
    /// Weight of `|trackPos|`: 1 in the thesis, so the edge of the track costs the
    /// whole reward and the centre line nothing.
    pub track_pos_coefficient: f64,
    /// Added when the car is off the track (`|trackPos| > 1`): 5 in the thesis.
    pub out_of_track_coefficient: f64,
    /// Added when `damage` rose during the step (a wall contact): 5 in the thesis.
    pub collision_coefficient: f64,
}

impl Penalty {
    /// The thesis's coefficients: 1, 5, 5.
    pub fn thesis() -> Self {
        Self {
            track_pos_coefficient: 1.0,
            out_of_track_coefficient: 5.0,
            collision_coefficient: 5.0,
        }
    }

    /// The penalty for a step that ended at `track_pos`, `collided` if damage rose.
    pub fn value(&self, track_pos: f64, collided: bool) -> f64 {
        let off = track_pos.abs();
        let mut penalty = self.track_pos_coefficient * off;
        if off > 1.0 {
            penalty += self.out_of_track_coefficient;
        }
        if collided {
            penalty += self.collision_coefficient;
        }
        penalty
    }
}

impl Default for Penalty {
    fn default() -> Self {
        Self::thesis()
    }
}

/// Longitudinal velocity along the track axis, km/h: `speedX · cos(angle)`.
pub fn longitudinal_speed(speed_x_kmh: f64, angle: f64) -> f64 {
    speed_x_kmh * angle.cos()
}

/// The thesis reward `(1 − penalty) · v_long`, in km/h per step.
pub fn progress(speed_x_kmh: f64, angle: f64, penalty: f64) -> f64 {
    (1.0 - penalty) * longitudinal_speed(speed_x_kmh, angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_line_straight_ahead_earns_the_full_speed() {
        let p = Penalty::thesis().value(0.0, false);
        assert_eq!(p, 0.0);
        assert_eq!(progress(100.0, 0.0, p), 100.0);
    }

    #[test]
    fn half_way_to_the_edge_earns_half() {
        let p = Penalty::thesis().value(-0.5, false);
        assert!((progress(100.0, 0.0, p) - 50.0).abs() < 1e-12);
    }

    #[test]
    fn off_track_and_collision_add_their_coefficients() {
        let pen = Penalty::thesis();
        assert!((pen.value(1.2, false) - 6.2).abs() < 1e-12);
        assert!((pen.value(1.2, true) - 11.2).abs() < 1e-12);
        assert!((pen.value(0.2, true) - 5.2).abs() < 1e-12);
        // Exactly on the edge is still on the track.
        assert_eq!(pen.value(1.0, false), 1.0);
    }

    #[test]
    fn heading_across_the_track_earns_only_the_along_track_part() {
        let v = longitudinal_speed(100.0, std::f64::consts::FRAC_PI_3);
        assert!((v - 50.0).abs() < 1e-9);
    }
}
