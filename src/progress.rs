//! The training progress bar: episode, best return, ETA (indicatif); `--quiet` for logs.

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

use crate::episode_log::EpisodeRecord;

/// Shows training progress on the terminal, or one log line every `quiet_every` episodes.
#[derive(Debug)]
pub struct TrainingProgress {
    bar: Option<ProgressBar>,
    best: f64,
    quiet_every: u64,
}

impl TrainingProgress {
    /// A bar in `bars` over `episodes` episodes, starting at `done`; `quiet` prints log
    /// lines instead.
    pub fn new(bars: &MultiProgress, label: &str, episodes: u64, done: u64, quiet: bool) -> Self {
        let bar = (!quiet).then(|| {
            let bar = bars.add(
                ProgressBar::new(episodes)
                    .with_position(done)
                    .with_prefix(label.to_owned()),
            );
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix:>5} [{bar:30}] {pos}/{len} episodes, {msg}, ETA {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        });
        Self {
            bar,
            best: f64::NEG_INFINITY,
            quiet_every: 50,
        }
    }

    /// Records a finished episode.
    pub fn episode(&mut self, row: &EpisodeRecord) {
        self.best = self.best.max(row.episode_return);
        let lap = row.best_lap_s.map_or(String::new(), |t| {
            format!(", lap {}", crate::laptimes::format_lap_time(t))
        });
        match &self.bar {
            Some(bar) => {
                bar.set_message(format!(
                    "best return {:.0}, last {:.0}{lap}",
                    self.best, row.episode_return
                ));
                bar.inc(1);
            }
            None if (row.episode + 1).is_multiple_of(self.quiet_every) => eprintln!(
                "{} episode {}: return {:.0} (best {:.0}), {} steps{lap}",
                row.phase,
                row.episode + 1,
                row.episode_return,
                self.best,
                row.steps
            ),
            None => {}
        }
    }

    /// Closes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
}
