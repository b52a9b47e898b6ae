//! Lap events and tick timing, read from consecutive sensor frames.
//!
//! TORCS counts a lap when the car's track segment passes the start line; the client
//! sees `distFromStart` wrap around and, from the second crossing on, `curLapTime`
//! drop back to about 0 while `lastLapTime` takes the lap time
//! (`scr-captures/lap-boundaries.txt`).

use scr_proto::SensorFrame;
use serde::{Deserialize, Serialize};

pub use scr_proto::TICK_SECONDS;

/// A `distFromStart` jump larger than this (metres) is a line crossing, as in TORCS's
/// own `distRaced` bookkeeping.
const WRAP_JUMP_M: f64 = 100.0;

/// Something that happened at the start/finish line during one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LapEvent {
    /// The car crossed the line; `forward` is false when it crossed it backwards.
    LineCrossed {
        /// Direction of the crossing.
        forward: bool,
    },
    /// The server recorded a lap time (seconds). TORCS records none at the first
    /// crossing from the grid, and the first time it records includes the grid run.
    LapCompleted {
        /// The lap time in seconds, from `lastLapTime`.
        lap_time: f64,
    },
}

/// What one new frame says about timing and laps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TickTiming {
    /// Simulated seconds since the previous frame (nominal tick when not measurable).
    pub dt: f64,
    /// Ticks the server ran without a fresh answer from us, estimated from `curLapTime`.
    pub late_ticks: u32,
    /// Line events of this step, in order.
    pub events: Vec<LapEvent>,
}

/// Follows `distFromStart` and `curLapTime` from frame to frame.
#[derive(Debug, Clone, Default)]
pub struct LapTracker {
    prev_dist_from_start: f64,
    prev_cur_lap_time: f64,
}

impl LapTracker {
    /// Starts a new episode at `frame`.
    pub fn start(&mut self, frame: &SensorFrame) {
        self.prev_dist_from_start = frame.dist_from_start;
        self.prev_cur_lap_time = frame.cur_lap_time;
    }

    /// Compares `frame` with the previous one.
    pub fn update(&mut self, frame: &SensorFrame) -> TickTiming {
        let mut timing = TickTiming {
            dt: TICK_SECONDS,
            ..TickTiming::default()
        };
        let jump = frame.dist_from_start - self.prev_dist_from_start;
        if jump < -WRAP_JUMP_M {
            timing.events.push(LapEvent::LineCrossed { forward: true });
        } else if jump > WRAP_JUMP_M {
            timing.events.push(LapEvent::LineCrossed { forward: false });
        }
        let (prev, now) = (self.prev_cur_lap_time, frame.cur_lap_time);
        if now < prev - 1.0 {
            // The lap clock was reset: a lap time was recorded.
            timing.events.push(LapEvent::LapCompleted {
                lap_time: frame.last_lap_time,
            });
        } else if now >= prev && !(prev < 0.0 && now >= 0.0) {
            // Same lap, not the countdown-to-race switch (where TORCS resets its clock).
            timing.dt = now - prev;
            // One tick is 0.020 or 0.022 s; 0.021 separates counts up to about ten.
            let ticks = (timing.dt / 0.021).round() as u32;
            timing.late_ticks = ticks.saturating_sub(1);
        }
        self.prev_dist_from_start = frame.dist_from_start;
        self.prev_cur_lap_time = now;
        timing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(dist_from_start: f64, cur_lap_time: f64, last_lap_time: f64) -> SensorFrame {
        SensorFrame {
            dist_from_start,
            cur_lap_time,
            last_lap_time,
            ..SensorFrame::default()
        }
    }

    #[test]
    fn lap_boundary_from_the_capture_gives_a_crossing_and_a_lap_time() {
        // lap-boundaries.txt: distFromStart 5379.6 → 0.57, curLapTime 197.8 → 0.01.
        let mut t = LapTracker::default();
        t.start(&frame(5379.6, 197.802, 0.0));
        let timing = t.update(&frame(0.57, 0.0119, 197.822));
        assert_eq!(
            timing.events,
            vec![
                LapEvent::LineCrossed { forward: true },
                LapEvent::LapCompleted { lap_time: 197.822 }
            ]
        );
    }

    #[test]
    fn first_crossing_from_the_grid_records_no_lap_time() {
        let mut t = LapTracker::default();
        t.start(&frame(5379.9, 3.0, 0.0));
        let timing = t.update(&frame(0.3, 3.02, 0.0));
        assert_eq!(timing.events, vec![LapEvent::LineCrossed { forward: true }]);
        assert_eq!(timing.late_ticks, 0);
    }

    #[test]
    fn curlaptime_jumps_count_late_ticks() {
        let mut t = LapTracker::default();
        t.start(&frame(10.0, 1.0, 0.0));
        assert_eq!(t.update(&frame(11.0, 1.022, 0.0)).late_ticks, 0);
        assert_eq!(t.update(&frame(12.0, 1.042, 0.0)).late_ticks, 0);
        // Three ticks (0.02 + 0.022 + 0.022) in one step: two were late.
        let timing = t.update(&frame(14.0, 1.106, 0.0));
        assert_eq!(timing.late_ticks, 2);
        assert!((timing.dt - 0.064).abs() < 1e-9);
    }

    #[test]
    fn race_start_after_the_countdown_is_not_late() {
        let mut t = LapTracker::default();
        t.start(&frame(5355.5, -0.022, 0.0));
        assert_eq!(t.update(&frame(5355.5, 0.04, 0.0)).late_ticks, 0);
    }
}
