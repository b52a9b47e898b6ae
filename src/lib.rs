//! erl-racing: the experiment harness over the workspace's crates.
//!
//! - [`episode_log`]: `episodes.csv`, one flushed row per training episode.
//! - [`laptimes`]: the lap-time table (thesis Table 5) as Markdown and CSV.
//! - [`plot`]: learning curves as PNG (thesis Figures 16, 18, 22, 23).
//! - [`atomic`]: writes that must not be lost.

pub mod atomic;
pub mod episode_log;
pub mod laptimes;
pub mod plot;
