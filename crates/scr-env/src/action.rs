//! What the policy does: two numbers in [−1, 1] turned into an SCR [`Action`]
//! (thesis §3.7, Table 3), with an automatic gearbox on the client side.

use scr_proto::{Action, SensorFrame};
use serde::{Deserialize, Serialize};

/// Number of policy outputs: steering and throttle/brake.
pub const ACTION_SIZE: usize = 2;

/// Picks the gear from the engine speed, like the SCR championship's sample drivers
/// (`SimpleDriver`): up a gear above `up_rpm[gear − 1]`, down below `down_rpm[gear − 1]`.
///
/// SCR's `rpm` is ten times the engine speed in rad/s (limiter ≈ 9584), and so are
/// these thresholds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GearShifter {
    /// Shift up from gear g (1-based) when rpm ≥ `up_rpm[g − 1]`; 0 disables.
    pub up_rpm: [f64; 6],
    /// Shift down from gear g when rpm ≤ `down_rpm[g − 1]`.
    pub down_rpm: [f64; 6],
}

impl GearShifter {
    /// The thresholds of the championship's `SimpleDriver`.
    pub fn championship() -> Self {
        Self {
            up_rpm: [5000.0, 6000.0, 6000.0, 6500.0, 7000.0, 0.0],
            down_rpm: [0.0, 2500.0, 3000.0, 3000.0, 3500.0, 3500.0],
        }
    }

    /// Up at 9500, just under the trb1's 9584 limiter, down at 5500: the rule of the
    /// documented simple driver of `torcs-reference/` (its README), which is where the
    /// trb1's wheel force is highest for shifts 1–2 to 4–5 and within 0.1 % of it for 5–6.
    /// After an upshift the engine turns at 6000–8100, after a downshift under 8700, so
    /// the two thresholds never chase each other.
    pub fn at_the_limiter() -> Self {
        Self {
            up_rpm: [9500.0, 9500.0, 9500.0, 9500.0, 9500.0, 0.0],
            down_rpm: [0.0, 5500.0, 5500.0, 5500.0, 5500.0, 5500.0],
        }
    }

    /// The gear to request given the gear and rpm the server reports.
    ///
    /// Neutral or reverse (as during the start countdown, when TORCS reports gear 0)
    /// selects first gear.
    pub fn gear(&self, gear: i32, rpm: f64) -> i32 {
        if gear < 1 {
            return 1;
        }
        let g = gear.min(6) as usize;
        let up = self.up_rpm[g - 1];
        if g < 6 && up > 0.0 && rpm >= up {
            gear + 1
        } else if g > 1 && rpm <= self.down_rpm[g - 1] {
            gear - 1
        } else {
            gear
        }
    }
}

impl Default for GearShifter {
    fn default() -> Self {
        Self::championship()
    }
}

/// How policy outputs become an SCR action.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionMapping {
    /// The automatic gearbox.
    pub gears: GearShifter,
}

impl ActionMapping {
    /// The thesis mapping: steer as is, positive throttle/brake accelerates, negative
    /// brakes, automatic gears, clutch 0.
    pub fn thesis() -> Self {
        Self {
            gears: GearShifter::championship(),
        }
    }

    /// `[steer, throttle_brake]`, each clamped to [−1, 1] (NaN counts as 0), into an
    /// [`Action`] for the state in `frame`.
    ///
    /// Steer +1 is full lock to the left, as in SCR. Throttle/brake > 0 is `accel`,
    /// < 0 is `brake`; the two are never applied together.
    pub fn to_action(&self, policy: [f32; ACTION_SIZE], frame: &SensorFrame) -> Action {
        let [steer, pedal] =
            policy.map(|v| if v.is_nan() { 0.0 } else { v.clamp(-1.0, 1.0) } as f64);
        Action {
            accel: pedal.max(0.0),
            brake: (-pedal).max(0.0),
            gear: self.gears.gear(frame.gear, frame.rpm),
            steer,
            clutch: 0.0,
            focus: 0.0,
            meta: 0,
        }
    }
}

impl Default for ActionMapping {
    fn default() -> Self {
        Self::thesis()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn countdown_neutral_selects_first_gear() {
        assert_eq!(GearShifter::championship().gear(0, 9000.0), 1);
        assert_eq!(GearShifter::championship().gear(-1, 2000.0), 1);
    }

    #[test]
    fn shifts_up_and_down_at_the_thresholds() {
        let g = GearShifter::championship();
        assert_eq!(g.gear(1, 4999.0), 1);
        assert_eq!(g.gear(1, 5000.0), 2);
        assert_eq!(g.gear(3, 2999.0), 2);
        assert_eq!(g.gear(6, 9500.0), 6);
        assert_eq!(g.gear(6, 3400.0), 5);
        assert_eq!(g.gear(1, 0.0), 1);
    }

    #[test]
    fn the_limiter_gearbox_never_shifts_back_at_once_on_the_trb1() {
        // The trb1's gear ratios 1..6 (torcs-reference/car-trb1-parameters.md): the
        // engine speed after a shift is the speed before it times the ratios' quotient.
        let ratio = [3.0, 1.9, 1.4, 1.1, 0.9, 0.77];
        let g = GearShifter::at_the_limiter();
        for gear in 1..6_usize {
            let up = g.up_rpm[gear - 1];
            assert_eq!(g.gear(gear as i32, up), gear as i32 + 1);
            let after_up = up * ratio[gear] / ratio[gear - 1];
            assert_eq!(
                g.gear(gear as i32 + 1, after_up),
                gear as i32 + 1,
                "{gear} up"
            );
            let down = g.down_rpm[gear];
            assert_eq!(g.gear(gear as i32 + 1, down), gear as i32);
            let after_down = down * ratio[gear - 1] / ratio[gear];
            assert_eq!(
                g.gear(gear as i32, after_down),
                gear as i32,
                "{} down",
                gear + 1
            );
        }
        assert_eq!(g.gear(6, 9583.0), 6);
    }

    #[test]
    fn pedal_sign_selects_accel_or_brake_and_values_are_clamped() {
        let m = ActionMapping::thesis();
        let frame = SensorFrame::default();
        let a = m.to_action([2.0, 0.25], &frame);
        assert_eq!((a.steer, a.accel, a.brake, a.clutch), (1.0, 0.25, 0.0, 0.0));
        let b = m.to_action([-0.5, -3.0], &frame);
        assert_eq!((b.steer, b.accel, b.brake), (-0.5, 0.0, 1.0));
        let c = m.to_action([f32::NAN, f32::NAN], &frame);
        assert_eq!((c.steer, c.accel, c.brake), (0.0, 0.0, 0.0));
    }
}
