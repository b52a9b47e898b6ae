//! The training progress bar: learner, stage, episode, best return, ETA (indicatif);
//! `--quiet` prints log lines instead.
//!
//! A run may have stages of very different cost (ERL: NEAT episodes race a small network,
//! DDPG episodes also train two networks, about a hundred times slower), so the bar counts
//! one stage at a time and its ETA comes from that stage's own rate: at the switch to DDPG
//! the bar starts again, and the NEAT stage's pace never predicts DDPG's.

use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

use crate::episode_log::EpisodeRecord;
use crate::laptimes::format_lap_time;
use crate::plot::format_number;

/// One stage of a run, as its episodes are logged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stage {
    /// The `phase` of the stage's rows in `episodes.csv` (`neat`, `ddpg`, `neat-r2`, …).
    pub phase: String,
    /// The name shown, e.g. `NEAT`.
    pub name: String,
    /// Episodes planned for it (the last stage takes whatever the run has left).
    pub episodes: u64,
}

impl Stage {
    /// A stage whose rows carry `phase`, shown as `name`, of `episodes` episodes.
    pub fn new(phase: &str, name: &str, episodes: u64) -> Self {
        Self {
            phase: phase.to_owned(),
            name: name.to_owned(),
            episodes,
        }
    }
}

/// Shows training progress on the terminal, or one log line every `quiet_every` episodes.
#[derive(Debug)]
pub struct TrainingProgress {
    bar: Option<ProgressBar>,
    label: String,
    /// Episodes of the whole run.
    total: u64,
    stages: Vec<Stage>,
    /// The stage being run, an index into `stages`.
    stage: usize,
    /// Run episode at which the current stage started.
    stage_start: u64,
    /// When this process first logged an episode of the current stage, and how many of the
    /// stage's episodes were done then (the quiet lines' ETA).
    stage_clock: Option<(Instant, u64)>,
    /// Run episodes done when this process started (a resume counts them as done).
    resumed_at: u64,
    best: f64,
    quiet_every: u64,
}

impl TrainingProgress {
    /// A bar in `bars` over `episodes` episodes, starting at `done`; `quiet` prints log
    /// lines instead. The run is one stage named `label` until [`Self::with_stages`].
    pub fn new(bars: &MultiProgress, label: &str, episodes: u64, done: u64, quiet: bool) -> Self {
        let bar = (!quiet).then(|| {
            let bar = bars.add(ProgressBar::new(episodes).with_position(done));
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:30}] {pos}/{len} episodes, {msg}, stage ETA {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        });
        let mut progress = Self {
            bar,
            label: label.to_owned(),
            total: episodes,
            stages: Vec::new(),
            stage: 0,
            stage_start: 0,
            stage_clock: None,
            resumed_at: done,
            best: f64::NEG_INFINITY,
            quiet_every: 50,
        };
        progress.set_stages(Vec::new(), done);
        progress
    }

    /// The run's stages in order (e.g. ERL: NEAT, then DDPG). The stage `done` episodes
    /// fall in is found from the planned counts, and corrected by the phase of the first
    /// row logged.
    pub fn with_stages(mut self, stages: Vec<Stage>) -> Self {
        self.set_stages(stages, self.resumed_at);
        self
    }

    fn set_stages(&mut self, stages: Vec<Stage>, done: u64) {
        self.stages = if stages.is_empty() {
            vec![Stage::new("", "", self.total)]
        } else {
            stages
        };
        let mut start = 0;
        let mut stage = 0;
        while stage + 1 < self.stages.len() && done >= start + self.stages[stage].episodes {
            start += self.stages[stage].episodes;
            stage += 1;
        }
        self.enter(stage, start, done);
    }

    /// Makes `stage`, started at run episode `start`, the current one, `done` episodes of
    /// the run being done.
    fn enter(&mut self, stage: usize, start: u64, done: u64) {
        self.stage = stage;
        self.stage_start = start;
        self.stage_clock = None;
        let length = self.stage_length();
        let prefix = self.prefix();
        if let Some(bar) = &self.bar {
            bar.reset();
            bar.set_prefix(prefix);
            bar.set_length(length);
            bar.set_position(done.saturating_sub(start).min(length));
            // The episodes done before count as done, not as this process's pace.
            bar.reset_eta();
        }
    }

    /// Episodes of the current stage: planned, the last stage's the run's remainder.
    fn stage_length(&self) -> u64 {
        if self.stage + 1 == self.stages.len() {
            self.total.saturating_sub(self.stage_start)
        } else {
            self.stages[self.stage].episodes
        }
    }

    /// `ERL · DDPG (2/2)`, or the learner alone when the run has one stage.
    fn prefix(&self) -> String {
        let stage = &self.stages[self.stage];
        if self.stages.len() == 1 {
            self.label.clone()
        } else {
            format!(
                "{} · {} ({}/{})",
                self.label,
                stage.name,
                self.stage + 1,
                self.stages.len()
            )
        }
    }

    /// Records a finished episode.
    pub fn episode(&mut self, row: &EpisodeRecord) {
        self.follow_phase(row);
        self.best = self.best.max(row.episode_return);
        let done_in_stage = (row.episode + 1).saturating_sub(self.stage_start);
        let clock = *self
            .stage_clock
            .get_or_insert((Instant::now(), done_in_stage.saturating_sub(1)));
        let lap = row
            .best_lap_s
            .map_or(String::new(), |t| format!(", lap {}", format_lap_time(t)));
        let later = self
            .stages
            .get(self.stage + 1)
            .map_or(String::new(), |next| format!(", then {}", next.name));
        match &self.bar {
            Some(bar) => {
                bar.set_message(format!(
                    "best return {}, last {}{lap}{later}",
                    format_number(self.best, 0),
                    format_number(row.episode_return, 0),
                ));
                bar.set_position(done_in_stage.min(self.stage_length()));
            }
            None if (row.episode + 1).is_multiple_of(self.quiet_every) => {
                let eta = stage_eta(clock, done_in_stage, self.stage_length())
                    .map_or(String::new(), |s| {
                        format!(", stage ETA {}", format_duration(s))
                    });
                eprintln!(
                    "{} episode {}/{}: return {} (best {}), {} steps{lap}{eta}{later}",
                    self.prefix(),
                    format_number((row.episode + 1) as f64, 0),
                    format_number(self.total as f64, 0),
                    format_number(row.episode_return, 0),
                    format_number(self.best, 0),
                    format_number(f64::from(row.steps), 0),
                )
            }
            None => {}
        }
    }

    /// Moves to the stage whose phase `row` carries, if it is a later one.
    fn follow_phase(&mut self, row: &EpisodeRecord) {
        if self.stages[self.stage].phase == row.phase {
            return;
        }
        let Some(offset) = self.stages[self.stage + 1..]
            .iter()
            .position(|s| s.phase == row.phase)
        else {
            return;
        };
        self.enter(self.stage + 1 + offset, row.episode, row.episode);
        if self.bar.is_none() {
            eprintln!(
                "{} starts at episode {}",
                self.prefix(),
                format_number((row.episode + 1) as f64, 0)
            );
        }
    }

    /// Closes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }

    /// The name of the stage being run (the learner's label when it has one stage).
    pub fn stage_name(&self) -> &str {
        match self.stages.len() {
            1 => &self.label,
            _ => &self.stages[self.stage].name,
        }
    }
}

/// Seconds left in a stage of `length` episodes with `done` done, at the pace since
/// `clock` (when `clock.1` were done); `None` before the pace is known.
fn stage_eta(clock: (Instant, u64), done: u64, length: u64) -> Option<f64> {
    let run = done.checked_sub(clock.1).filter(|&n| n > 0)?;
    let per_episode = clock.0.elapsed().as_secs_f64() / run as f64;
    Some(per_episode * length.saturating_sub(done) as f64)
}

/// `45s`, `12m 05s`, `2h 03m`.
fn format_duration(seconds: f64) -> String {
    let s = seconds.round() as u64;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m {:02}s", s / 60, s % 60),
        _ => format!("{}h {:02}m", s / 3600, (s / 60) % 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(episode: u64, phase: &str) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            phase: phase.into(),
            episode_return: episode as f64,
            steps: 10,
            distance_m: 0.0,
            laps: 0,
            best_lap_s: None,
            wall_contacts: 0,
            off_track_s: 0.0,
            end_reason: String::new(),
            wall_clock_s: 0.0,
        }
    }

    fn hidden() -> MultiProgress {
        MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden())
    }

    fn erl(done: u64) -> TrainingProgress {
        TrainingProgress::new(&hidden(), "ERL", 2500, done, false).with_stages(vec![
            Stage::new("neat", "NEAT", 900),
            Stage::new("ddpg", "DDPG", 1600),
        ])
    }

    #[test]
    fn the_bar_counts_one_stage_at_a_time_and_names_it() {
        let mut progress = erl(0);
        let bar = progress.bar.clone().unwrap();
        assert_eq!(bar.prefix(), "ERL · NEAT (1/2)");
        assert_eq!(bar.length(), Some(900));
        for e in 0..908 {
            progress.episode(&row(e, "neat"));
        }
        assert_eq!(progress.stage_name(), "NEAT");
        assert_eq!(bar.position(), 900);
        // NEAT ran 908 episodes; DDPG takes the 1592 left, its bar starting from zero.
        progress.episode(&row(908, "ddpg"));
        assert_eq!(progress.stage_name(), "DDPG");
        assert_eq!(bar.prefix(), "ERL · DDPG (2/2)");
        assert_eq!(bar.length(), Some(1592));
        assert_eq!(bar.position(), 1);
    }

    #[test]
    fn a_resumed_run_starts_in_the_stage_it_stopped_in() {
        let progress = erl(1000);
        let bar = progress.bar.clone().unwrap();
        assert_eq!(bar.prefix(), "ERL · DDPG (2/2)");
        assert_eq!((bar.position(), bar.length()), (100, Some(1600)));
        let single = TrainingProgress::new(&hidden(), "NEAT", 2500, 40, false);
        let bar = single.bar.clone().unwrap();
        assert_eq!(bar.prefix(), "NEAT");
        assert_eq!((bar.position(), bar.length()), (40, Some(2500)));
    }

    #[test]
    fn the_eta_follows_the_stage_pace() {
        let start = Instant::now() - std::time::Duration::from_secs(10);
        // 10 episodes in 10 s: 90 left take 90 s.
        let eta = stage_eta((start, 0), 10, 100).unwrap();
        assert!((89.0..92.0).contains(&eta), "{eta}");
        assert_eq!(stage_eta((start, 10), 10, 100), None);
        assert_eq!(format_duration(45.0), "45s");
        assert_eq!(format_duration(725.0), "12m 05s");
        assert_eq!(format_duration(7380.0), "2h 03m");
    }
}
