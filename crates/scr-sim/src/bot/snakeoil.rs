//! The public SCR example client whose laps of e-track-2 showed the
//! off-road gap: snakeoil's `drive_example` (the Python client of the SCR
//! championship), as a law from an SCR [`SensorFrame`] to an [`Action`].
//! Its throttle reads wheel spin, so it feels roughness; in turn 12b it runs
//! into the gravel trap outside the hairpin, where TORCS's car sinks to
//! about 10 km/h (`docs/simulator.md`, "Gravel").

use scr_proto::{Action, SensorFrame};

/// The throttle and gear law of `drive_example`: the throttle creeps up by
/// 0.01 per tick below the target speed (lowered by 50 km/h per unit of
/// steering), jumps by `1/(v + 0.1)` below 10 km/h, and drops by 0.2
/// whenever the rear wheels spin more than 5 rad/s faster than the front
/// ones (summed); the client clips it to [0, 1] as it sends it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinWatchingThrottle {
    /// Target `speedX`, km/h.
    pub target: f64,
    /// The throttle carried from tick to tick.
    pub accel: f64,
}

impl SpinWatchingThrottle {
    /// Throttle and gear for this tick, driving straight (steer 0).
    pub fn update(&mut self, frame: &SensorFrame) -> (f64, i32) {
        self.update_steered(frame, 0.0)
    }

    /// Throttle and gear for this tick with the steering `steer` the client
    /// sends with them.
    pub fn update_steered(&mut self, frame: &SensorFrame, steer: f64) -> (f64, i32) {
        let v = frame.speed_x;
        let w = frame.wheel_spin_vel;
        self.accel += if v < self.target - steer * 50.0 {
            0.01
        } else {
            -0.01
        };
        if v < 10.0 {
            self.accel += 1.0 / (v + 0.1);
        }
        if (w[2] + w[3]) - (w[0] + w[1]) > 5.0 {
            self.accel -= 0.2;
        }
        self.accel = self.accel.clamp(0.0, 1.0);
        let gear = match v {
            v if v > 170.0 => 6,
            v if v > 140.0 => 5,
            v if v > 110.0 => 4,
            v if v > 80.0 => 3,
            v if v > 50.0 => 2,
            _ => 1,
        };
        (self.accel, gear)
    }
}

/// The whole of `drive_example`, target 100 km/h: steer `10·angle/π −
/// 0.1·trackPos` (clipped to [−1, 1] when sent), the spin-watching throttle
/// starting from the client's 0.2, no brake, no clutch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnakeoilExample {
    throttle: SpinWatchingThrottle,
}

impl Default for SnakeoilExample {
    fn default() -> Self {
        Self {
            throttle: SpinWatchingThrottle {
                target: 100.0,
                accel: 0.2,
            },
        }
    }
}

impl SnakeoilExample {
    /// The action for this tick.
    pub fn drive(&mut self, frame: &SensorFrame) -> Action {
        // The throttle reads the steering before the client clips it for
        // sending.
        let steer = frame.angle * 10.0 / std::f64::consts::PI - frame.track_pos * 0.10;
        let (accel, gear) = self.throttle.update_steered(frame, steer);
        Action {
            accel,
            gear,
            steer: steer.clamp(-1.0, 1.0),
            ..Action::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_throttle_creeps_jumps_when_slow_and_backs_off_on_rear_spin() {
        let mut t = SpinWatchingThrottle {
            target: 100.0,
            accel: 0.5,
        };
        let rolling = SensorFrame {
            speed_x: 60.0,
            wheel_spin_vel: [50.0; 4],
            ..SensorFrame::default()
        };
        let (accel, gear) = t.update(&rolling);
        assert!((accel - 0.51).abs() < 1e-12 && gear == 2, "{accel} {gear}");
        // Steering lowers the target: at steer 1 it is 50 km/h.
        assert!((t.update_steered(&rolling, 1.0).0 - 0.50).abs() < 1e-12);
        let spinning = SensorFrame {
            wheel_spin_vel: [50.0, 50.0, 53.0, 53.0],
            ..rolling
        };
        assert!((t.update(&spinning).0 - 0.31).abs() < 1e-12);
        let slow = SensorFrame {
            speed_x: 0.9,
            ..SensorFrame::default()
        };
        assert_eq!(t.update(&slow), (1.0, 1));
    }

    #[test]
    fn the_example_steers_to_the_track_axis_and_its_centre() {
        let mut d = SnakeoilExample::default();
        let f = SensorFrame {
            angle: 0.1,
            track_pos: 0.5,
            speed_x: 30.0,
            ..SensorFrame::default()
        };
        let a = d.drive(&f);
        assert!((a.steer - (1.0 / std::f64::consts::PI - 0.05)).abs() < 1e-12);
        assert_eq!((a.brake, a.clutch, a.gear), (0.0, 0.0, 1));
        let far = SensorFrame { angle: -1.0, ..f };
        assert_eq!(d.drive(&far).steer, -1.0);
    }
}
