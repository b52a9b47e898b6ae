//! When an episode ends (thesis §4.2) and why.

use std::collections::VecDeque;
use std::fmt;

use scr_proto::SensorFrame;
use serde::{Deserialize, Serialize};

use crate::reward::longitudinal_speed;

/// Why an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// `speedX` fell below the minimum after the start-up grace period (terminated).
    TooSlow,
    /// The car points backwards (`cos(angle) < 0`) or moves backwards along the track
    /// faster than the limit (terminated).
    Backwards,
    /// The car stayed off the track without making progress (terminated).
    Stuck,
    /// The car left the track further than [`Termination::off_track_limit`] allows
    /// (terminated).
    LeftTrack,
    /// The requested number of timed laps was completed (terminated).
    LapsCompleted,
    /// The step limit was reached (truncated).
    StepLimit,
    /// The server ended the race (`***shutdown***`: race distance done, car eliminated
    /// or broken); truncated, because the cause lies outside the agent's state.
    RaceOver,
}

impl EndReason {
    /// Whether this ending is a truncation (Gymnasium's `truncated`) rather than a
    /// terminal state of the task (`terminated`).
    pub fn is_truncation(self) -> bool {
        matches!(self, EndReason::StepLimit | EndReason::RaceOver)
    }
}

impl fmt::Display for EndReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EndReason::TooSlow => "too slow",
            EndReason::Backwards => "driving backwards",
            EndReason::Stuck => "stuck off the track",
            EndReason::LeftTrack => "left the track",
            EndReason::LapsCompleted => "laps completed",
            EndReason::StepLimit => "step limit",
            EndReason::RaceOver => "race over",
        })
    }
}

/// "Stuck": off the track for `window_steps` consecutive steps while `distRaced` grew
/// by less than `min_progress_m`. Catches a car pinned against a wall when the
/// speed rule is off (evaluation laps) or still in its grace period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StuckRule {
    /// Length of the window, in steps (250 steps ≈ 5 s of race time).
    pub window_steps: u32,
    /// Progress needed within the window, in metres.
    pub min_progress_m: f64,
}

impl Default for StuckRule {
    fn default() -> Self {
        Self {
            window_steps: 250,
            min_progress_m: 2.0,
        }
    }
}

/// The termination rules; every one can be switched off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Termination {
    /// End when `speedX` (km/h) is below this; the thesis uses 5 km/h.
    pub min_speed_kmh: Option<f64>,
    /// Steps from the start during which the speed rule is off: the car starts at rest
    /// (and on real TORCS, ~49 ticks of frozen countdown come first).
    pub grace_steps: u32,
    /// End when the car points backwards or `v_long` is below minus this (km/h).
    pub backwards_speed_kmh: Option<f64>,
    /// End when the car is stuck off the track.
    pub stuck: Option<StuckRule>,
    /// End as soon as `|trackPos|` exceeds this (1: the car's centre crossed the
    /// track's edge). Off in the thesis (`None`), where a car off the track only earns
    /// a penalty and may drive back.
    pub off_track_limit: Option<f64>,
    /// Truncate after this many steps (thesis: 1000); `None` for evaluation laps.
    pub max_steps: Option<u32>,
    /// End after this many timed laps (`None`: never). Evaluation uses `Some(1)`.
    pub max_laps: Option<u32>,
}

impl Termination {
    /// Thesis §4.2: below 5 km/h, backwards, 1000 steps; plus the stuck rule.
    pub fn thesis() -> Self {
        Self {
            min_speed_kmh: Some(5.0),
            grace_steps: 100,
            backwards_speed_kmh: Some(5.0),
            stuck: Some(StuckRule::default()),
            off_track_limit: None,
            max_steps: Some(1000),
            max_laps: None,
        }
    }

    /// An evaluation lap: no speed rule, no step limit, end after one timed lap or when
    /// the car is stuck or turned round.
    pub fn evaluation_lap() -> Self {
        Self {
            min_speed_kmh: None,
            max_steps: None,
            max_laps: Some(1),
            ..Self::thesis()
        }
    }
}

impl Default for Termination {
    fn default() -> Self {
        Self::thesis()
    }
}

/// Applies [`Termination`] step by step; holds the little history the stuck rule needs.
#[derive(Debug, Clone, Default)]
pub struct TerminationCheck {
    /// `distRaced` over the current off-track stretch, newest last.
    off_track_distances: VecDeque<f64>,
}

impl TerminationCheck {
    /// Forgets the previous episode.
    pub fn reset(&mut self) {
        self.off_track_distances.clear();
    }

    /// The reason the episode ends after step number `steps` (1-based) that produced
    /// `frame` with `laps` timed laps so far, or `None` to go on. Terminal reasons win
    /// over the step limit.
    pub fn check(
        &mut self,
        rules: &Termination,
        frame: &SensorFrame,
        steps: u32,
        laps: u32,
    ) -> Option<EndReason> {
        let stuck = self.update_stuck(rules.stuck.as_ref(), frame);
        if rules.max_laps.is_some_and(|max| laps >= max) {
            return Some(EndReason::LapsCompleted);
        }
        if let Some(limit) = rules.backwards_speed_kmh {
            let v_long = longitudinal_speed(frame.speed_x, frame.angle);
            if frame.angle.cos() < 0.0 || v_long < -limit {
                return Some(EndReason::Backwards);
            }
        }
        if let Some(min) = rules.min_speed_kmh
            && steps > rules.grace_steps
            && frame.speed_x < min
        {
            return Some(EndReason::TooSlow);
        }
        if stuck {
            return Some(EndReason::Stuck);
        }
        if rules
            .off_track_limit
            .is_some_and(|limit| frame.track_pos.abs() > limit)
        {
            return Some(EndReason::LeftTrack);
        }
        if rules.max_steps.is_some_and(|max| steps >= max) {
            return Some(EndReason::StepLimit);
        }
        None
    }

    fn update_stuck(&mut self, rule: Option<&StuckRule>, frame: &SensorFrame) -> bool {
        let Some(rule) = rule else { return false };
        if frame.track_pos.abs() <= 1.0 {
            self.off_track_distances.clear();
            return false;
        }
        let window = rule.window_steps.max(1) as usize;
        self.off_track_distances.push_back(frame.dist_raced);
        if self.off_track_distances.len() > window + 1 {
            self.off_track_distances.pop_front();
        }
        self.off_track_distances.len() > window
            && frame.dist_raced - self.off_track_distances[0] < rule.min_progress_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(speed_x: f64, angle: f64, track_pos: f64, dist_raced: f64) -> SensorFrame {
        SensorFrame {
            speed_x,
            angle,
            track_pos,
            dist_raced,
            ..SensorFrame::default()
        }
    }

    #[test]
    fn slow_is_allowed_during_grace_only() {
        let rules = Termination::thesis();
        let mut check = TerminationCheck::default();
        let slow = frame(1.0, 0.0, 0.0, 0.0);
        assert_eq!(check.check(&rules, &slow, 100, 0), None);
        assert_eq!(check.check(&rules, &slow, 101, 0), Some(EndReason::TooSlow));
    }

    #[test]
    fn facing_or_rolling_backwards_terminates() {
        let rules = Termination::thesis();
        let mut check = TerminationCheck::default();
        assert_eq!(
            check.check(&rules, &frame(50.0, 2.0, 0.0, 0.0), 1, 0),
            Some(EndReason::Backwards)
        );
        assert_eq!(
            check.check(&rules, &frame(-6.0, 0.0, 0.0, 0.0), 1, 0),
            Some(EndReason::Backwards)
        );
        assert_eq!(check.check(&rules, &frame(-4.0, 0.0, 0.0, 0.0), 1, 0), None);
    }

    #[test]
    fn step_limit_truncates_and_none_disables_it() {
        let mut rules = Termination::thesis();
        let mut check = TerminationCheck::default();
        let fine = frame(100.0, 0.0, 0.0, 0.0);
        assert_eq!(check.check(&rules, &fine, 999, 0), None);
        let end = check.check(&rules, &fine, 1000, 0).unwrap();
        assert_eq!(end, EndReason::StepLimit);
        assert!(end.is_truncation());
        rules.max_steps = None;
        assert_eq!(check.check(&rules, &fine, 1_000_000, 0), None);
    }

    #[test]
    fn stuck_needs_a_whole_window_off_track_without_progress() {
        let rules = Termination {
            stuck: Some(StuckRule {
                window_steps: 3,
                min_progress_m: 2.0,
            }),
            ..Termination::evaluation_lap()
        };
        let mut check = TerminationCheck::default();
        // Off track but moving 1 m per step: not stuck.
        for i in 0..10 {
            let f = frame(10.0, 0.0, 1.5, i as f64);
            assert_eq!(check.check(&rules, &f, i + 1, 0), None);
        }
        // Back on track, then off and still: stuck after 3 more steps.
        assert_eq!(
            check.check(&rules, &frame(10.0, 0.0, 0.5, 10.0), 11, 0),
            None
        );
        for i in 0..3 {
            let f = frame(0.0, 0.0, 1.5, 10.5);
            assert_eq!(check.check(&rules, &f, 12 + i, 0), None, "step {i}");
        }
        let f = frame(0.0, 0.0, 1.5, 10.5);
        assert_eq!(check.check(&rules, &f, 15, 0), Some(EndReason::Stuck));
    }

    #[test]
    fn off_track_limit_ends_at_once_and_is_off_in_the_thesis() {
        let mut check = TerminationCheck::default();
        let off = frame(100.0, 0.0, -1.2, 0.0);
        assert_eq!(check.check(&Termination::thesis(), &off, 5, 0), None);
        let rules = Termination {
            off_track_limit: Some(1.0),
            ..Termination::thesis()
        };
        let edge = frame(100.0, 0.0, 1.0, 0.0);
        assert_eq!(check.check(&rules, &edge, 5, 0), None);
        assert_eq!(check.check(&rules, &off, 6, 0), Some(EndReason::LeftTrack));
        assert!(!EndReason::LeftTrack.is_truncation());
    }

    #[test]
    fn evaluation_lap_ends_after_one_timed_lap() {
        let rules = Termination::evaluation_lap();
        let mut check = TerminationCheck::default();
        let f = frame(100.0, 0.0, 0.0, 0.0);
        assert_eq!(check.check(&rules, &f, 5000, 0), None);
        assert_eq!(
            check.check(&rules, &f, 5001, 1),
            Some(EndReason::LapsCompleted)
        );
    }
}
