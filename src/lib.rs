//! erl-racing: the experiment harness over the workspace's crates.
//!
//! - [`episode_log`]: `episodes.csv`, one flushed row per training episode.
//! - [`laptimes`]: the lap-time table (thesis Table 5) as Markdown and CSV.
//! - [`plot`]: learning curves as PNG (thesis Figures 16, 18, 22, 23).
//! - [`run`]: one experiment end to end (the examples and `erl-racing train`).
//! - [`study`]: many seeds of several learners, aggregated per learner and track.
//! - [`task`]: the racing task as a named preset (`thesis-text`, `laps`).
//! - [`gearbox`]: the automatic gearbox the learners drive with (`--gearbox`).
//! - [`train`]: NEAT, DDPG, ERL and iterative ERL training runs on the racing task.
//! - [`run_dir`]: a run's directory: config, manifest, log, checkpoints, results.
//! - [`saved_agent`]: a trained agent read back from its run directory.
//! - [`evaluate`]: the thesis's evaluation lap on each track.
//! - [`selection`]: a selection lap at every checkpoint; the fastest names the best agent.
//! - [`policy`]: what drives the car (a genome's network, an actor, a closure).
//! - [`genome_file`]: genomes as JSON files (`best-genome.json`).
//! - [`drawing`]: genome drawings as DOT, and SVG/PNG where Graphviz is installed.
//! - [`link`]: where a run drives (`embedded` or `udp://HOST:PORT`).
//! - [`server_pool`]: several SCR servers, one persistent client each.
//! - [`racing_task`]: the racing environment as the learners' environment trait.
//! - [`progress`]: the progress bar, a stage at a time.
//! - [`trace`]: one lap step by step, as CSV and as a driving picture.
//! - [`track_source`]: a track by built-in name, TORCS XML or `import-track` JSON.
//! - [`drive`]: the reference bot's races (`erl-racing drive`).
//! - [`atomic`]: writes that must not be lost.
//! - [`fault`]: the injected crash the kill-and-resume tests use.

pub mod atomic;
pub mod drawing;
pub mod drive;
pub mod episode_log;
pub mod evaluate;
pub mod fault;
pub mod gearbox;
pub mod genome_file;
pub mod laptimes;
pub mod link;
pub mod plot;
pub mod policy;
pub mod progress;
pub mod racing_task;
pub mod run;
pub mod run_dir;
pub mod saved_agent;
pub mod selection;
pub mod server_pool;
pub mod study;
pub mod task;
pub mod trace;
pub mod track_source;
pub mod train;
