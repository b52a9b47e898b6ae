//! The driver's commands, as SCR delivers them and simuv2 clamps them.

/// One set of driver commands, held for a whole control step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Throttle, 0..=1.
    pub accel: f64,
    /// Brake pedal, 0..=1.
    pub brake: f64,
    /// Steering, −1..=1; +1 is full left (21°).
    pub steer: f64,
    /// Requested gear: −1 reverse, 0 neutral, 1..=6; anything else is ignored.
    pub gear: i32,
    /// Clutch pedal, 0 (engaged) ..= 1 (open).
    pub clutch: f64,
}

/// simuv2 `ctrlCheck`: NaN and infinities become 0, then clamp.
fn clean(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_finite() { x.clamp(lo, hi) } else { 0.0 }
}

impl Controls {
    /// The commands as the physics sees them: pedals and clutch in [0, 1],
    /// steer in [−1, 1], non-finite values 0. The gear passes unchanged
    /// (the gearbox ignores values outside −1..=6).
    pub fn sanitized(&self) -> Self {
        Self {
            accel: clean(self.accel, 0.0, 1.0),
            brake: clean(self.brake, 0.0, 1.0),
            steer: clean(self.steer, -1.0, 1.0),
            gear: self.gear,
            clutch: clean(self.clutch, 0.0, 1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitizing_clamps_and_zeroes_non_finite_values() {
        let c = Controls {
            accel: 2.0,
            brake: f64::NAN,
            steer: -3.0,
            gear: 9,
            clutch: f64::INFINITY,
        };
        let s = c.sanitized();
        assert_eq!(
            (s.accel, s.brake, s.steer, s.gear, s.clutch),
            (1.0, 0.0, -1.0, 9, 0.0)
        );
    }
}
