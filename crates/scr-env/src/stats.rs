//! Episode statistics: what a training log or a lap-time table needs per episode.

use serde::{Deserialize, Serialize};

use crate::laps::{LapEvent, TickTiming};
use crate::termination::EndReason;

/// Totals of one episode, updated every step.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeStats {
    /// Sum of rewards.
    pub episode_return: f64,
    /// Steps taken (actions sent).
    pub steps: u32,
    /// Metres driven along the track (`distRaced` now minus at reset).
    pub distance_m: f64,
    /// Simulated seconds since reset, from `curLapTime` (nominal ticks across laps).
    pub sim_time_s: f64,
    /// Net start-line crossings (forward minus backward).
    pub line_crossings: i32,
    /// Lap times recorded by the server, in seconds, in order.
    pub lap_times: Vec<f64>,
    /// Wall contacts: runs of consecutive steps in which `damage` rose.
    pub wall_contacts: u32,
    /// Damage gained during the episode.
    pub damage: f64,
    /// Steps that ended off the track (`|trackPos| > 1`).
    pub off_track_steps: u32,
    /// Simulated seconds spent off the track.
    pub off_track_s: f64,
    /// Ticks the server had to run on our previous action because our answer was late
    /// (UDP only; always 0 in process).
    pub late_answers: u32,
    /// Why the episode ended, once it has.
    pub end_reason: Option<EndReason>,
}

impl EpisodeStats {
    /// Number of laps the server timed.
    pub fn laps(&self) -> usize {
        self.lap_times.len()
    }

    /// The fastest recorded lap, if any.
    pub fn best_lap(&self) -> Option<f64> {
        self.lap_times.iter().copied().reduce(f64::min)
    }

    /// Adds one step.
    pub(crate) fn record(&mut self, step: StepRecord<'_>) {
        self.episode_return += step.reward;
        self.steps += 1;
        self.distance_m = step.distance_m;
        self.sim_time_s += step.timing.dt;
        self.late_answers += step.timing.late_ticks;
        for event in &step.timing.events {
            match *event {
                LapEvent::LineCrossed { forward } => {
                    self.line_crossings += if forward { 1 } else { -1 }
                }
                LapEvent::LapCompleted { lap_time } => self.lap_times.push(lap_time),
            }
        }
        if step.damage_delta > 0.0 {
            self.damage += step.damage_delta;
            if !step.collided_before {
                self.wall_contacts += 1;
            }
        }
        if step.off_track {
            self.off_track_steps += 1;
            self.off_track_s += step.timing.dt;
        }
    }
}

/// The facts of one step that the statistics need.
#[derive(Debug)]
pub(crate) struct StepRecord<'a> {
    pub reward: f64,
    pub distance_m: f64,
    pub timing: &'a TickTiming,
    pub damage_delta: f64,
    /// Whether damage also rose in the previous step (same contact).
    pub collided_before: bool,
    pub off_track: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tick(events: Vec<LapEvent>) -> TickTiming {
        TickTiming {
            dt: 0.02,
            late_ticks: 0,
            events,
        }
    }

    #[test]
    fn consecutive_damage_steps_are_one_contact() {
        let mut stats = EpisodeStats::default();
        let t = tick(vec![]);
        for (delta, before) in [(10.0, false), (5.0, true), (0.0, true), (3.0, false)] {
            stats.record(StepRecord {
                reward: 1.0,
                distance_m: 0.0,
                timing: &t,
                damage_delta: delta,
                collided_before: before,
                off_track: delta > 0.0,
            });
        }
        assert_eq!(stats.wall_contacts, 2);
        assert_eq!(stats.damage, 18.0);
        assert_eq!(stats.off_track_steps, 3);
        assert!((stats.off_track_s - 0.06).abs() < 1e-12);
        assert_eq!(stats.steps, 4);
        assert_eq!(stats.episode_return, 4.0);
    }

    #[test]
    fn lap_events_fill_crossings_and_times() {
        let mut stats = EpisodeStats::default();
        for events in [
            vec![LapEvent::LineCrossed { forward: true }],
            vec![
                LapEvent::LineCrossed { forward: true },
                LapEvent::LapCompleted { lap_time: 101.5 },
            ],
            vec![LapEvent::LapCompleted { lap_time: 99.0 }],
        ] {
            let t = tick(events);
            stats.record(StepRecord {
                reward: 0.0,
                distance_m: 0.0,
                timing: &t,
                damage_delta: 0.0,
                collided_before: false,
                off_track: false,
            });
        }
        assert_eq!(stats.line_crossings, 2);
        assert_eq!(stats.laps(), 2);
        assert_eq!(stats.best_lap(), Some(99.0));
    }
}
