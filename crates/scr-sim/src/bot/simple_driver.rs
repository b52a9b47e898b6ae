//! The "simple documented SCR driver" of the TORCS reference runs, exactly as
//! `torcs-reference/README.md` states its control law. It uses only SCR sensors,
//! so it drives real TORCS and this simulator alike; TORCS laps e-track-2 with it
//! in 149.754 s and e-track-5 in 41.630 s.

use scr_proto::{Action, SensorFrame};

/// Steering lock of car1-trb1, radians (21°): steer 1 turns the wheels this far.
const STEER_LOCK: f64 = 0.366519;
/// Upshift at or above this SCR rpm (10 × rad/s), just under the limiter.
const UPSHIFT_RPM: f64 = 9500.0;
/// Downshift at or below this SCR rpm.
const DOWNSHIFT_RPM: f64 = 5500.0;

/// The reference driver's state: only the gear it last commanded.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleDriver {
    gear: i32,
}

impl Default for SimpleDriver {
    fn default() -> Self {
        Self::new()
    }
}

impl SimpleDriver {
    /// The range-finder angles the reference client sends in its `init` group, degrees.
    pub const ANGLES: [f64; 19] = [
        -90.0, -75.0, -60.0, -45.0, -30.0, -20.0, -15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0,
        30.0, 45.0, 60.0, 75.0, 90.0,
    ];

    /// A driver about to start, in gear 1.
    pub fn new() -> Self {
        Self { gear: 1 }
    }

    /// One control tick: the action answering `frame`.
    pub fn drive(&mut self, frame: &SensorFrame) -> Action {
        let mut action = Action {
            gear: 1,
            ..Action::default()
        };
        if frame.cur_lap_time < 0.0 {
            return action;
        }
        action.steer = ((frame.angle - 0.5 * frame.track_pos) / STEER_LOCK).clamp(-1.0, 1.0);

        // Beams at −5°, 0° and +5° in `ANGLES`.
        let front = frame.track[8].max(frame.track[9]).max(frame.track[10]);
        let target = if front < 0.0 {
            50.0
        } else {
            (18.0 * front.sqrt()).min(300.0)
        };
        action.accel = ((target - frame.speed_x) / 5.0).clamp(0.0, 1.0);
        action.brake = ((frame.speed_x - target) / 5.0).clamp(0.0, 1.0);

        if frame.gear == self.gear {
            if self.gear < 6 && frame.rpm >= UPSHIFT_RPM {
                self.gear += 1;
            } else if self.gear > 1 && frame.rpm <= DOWNSHIFT_RPM {
                self.gear -= 1;
            }
        }
        action.gear = self.gear;
        action.clutch = 0.0;
        action
    }
}
