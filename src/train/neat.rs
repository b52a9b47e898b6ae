//! NEAT on the racing task: each genome drives one episode; its return is its fitness
//! (thesis §3.3, §3.8). Genomes of a generation race in parallel, each on its own
//! simulator, with results identical to a serial run.

use std::time::Instant;

use anyhow::{Context, Result};
use neat_core::{Config, Genome, Population};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::drawing::write_drawing;
use crate::episode_log::EpisodeRecord;
use crate::genome_file;
use crate::policy::{NetworkPolicy, Policy};
use crate::run_dir::RunDir;
use crate::selection::selection_lap;
use crate::train::{Experiment, StageProgress, episode_seed, keep_logged, record};

/// A NEAT experiment: the shared setup plus the neat-python INI config, stored verbatim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NeatExperiment {
    /// Track, episodes, seed, task.
    pub experiment: Experiment,
    /// The neat-python config file's text (the thesis's Appendix A by default).
    pub neat_ini: String,
    /// Whether each generation's best genome drives a selection lap from the grid
    /// ([`crate::selection`]); the fastest is written as `best-lap-genome.json`. ERL's
    /// NEAT stage does not: its DDPG stage selects.
    #[serde(default)]
    pub selection_laps: bool,
}

impl NeatExperiment {
    /// The thesis's NEAT run (Appendix A): 2500 episodes = 83 generations of 30.
    pub fn thesis(seed: u64) -> Self {
        Self {
            experiment: Experiment::thesis(seed),
            neat_ini: neat_core::config::THESIS_NEAT_INI.to_owned(),
            selection_laps: true,
        }
    }
}

/// The stage's name: its rows' phase, `checkpoint.neat`, `progress-neat.toml`.
pub(crate) const STAGE: &str = "neat";
const CHECKPOINT: &str = "checkpoint.neat";
/// The genome of the run's fastest selection lap.
pub const BEST_LAP: &str = "best-lap-genome.json";

/// Runs (or resumes) NEAT in `dir`; calls `on_episode` for every logged episode; returns
/// the best genome found. Writes `best-genome.json` and `best-genome.dot` as it improves.
pub fn train(
    dir: &RunDir,
    exp: &NeatExperiment,
    mut on_episode: impl FnMut(&EpisodeRecord),
) -> Result<Genome> {
    let config = Config::from_str(&exp.neat_ini).context("the NEAT config in config.toml")?;
    let pop_size = config.neat.pop_size as u64;
    let generations = exp.experiment.episodes / pop_size.max(1);
    let (mut population, mut progress) = match StageProgress::load(dir, STAGE)? {
        Some(progress) => (
            Population::restore_checkpoint(dir.file(CHECKPOINT))
                .context("cannot resume from the NEAT checkpoint")?,
            progress,
        ),
        None => (
            Population::new(config.clone(), exp.experiment.seed),
            StageProgress {
                episodes_done: 0,
                steps_done: 0,
                wall_clock_s: 0.0,
            },
        ),
    };
    // Rows after the checkpoint are run again; once the stage is over, the rows after it
    // belong to a later stage (ERL's DDPG) and stay.
    if unfinished_stage(&population, generations) {
        keep_logged(dir, progress.episodes_done)?;
    }
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    let mut best: Option<Genome> = population.best_genome().cloned();
    let track = scr_sim::track::Track::builtin(&exp.experiment.track)?;
    while unfinished_stage(&population, generations) {
        let base = progress.episodes_done;
        let mut finished: Vec<(u64, scr_env::EpisodeStats)> = Vec::new();
        let mut generation_best: Option<Genome> = None;
        let mut failure: Option<anyhow::Error> = None;
        population.run(
            |genomes, config| {
                let race_one = |(i, (_, genome)): (usize, &(u64, Genome))| {
                    race(exp, genome, config, base + i as u64)
                };
                // A server has one car: over UDP the genomes race one after another.
                let results: Vec<Result<scr_env::EpisodeStats>> = if exp.experiment.parallel() {
                    genomes.par_iter().enumerate().map(race_one).collect()
                } else {
                    genomes.iter().enumerate().map(race_one).collect()
                };
                for (i, ((_, genome), result)) in genomes.iter_mut().zip(results).enumerate() {
                    match result {
                        Ok(stats) => {
                            genome.fitness = Some(stats.episode_return);
                            finished.push((base + i as u64, stats));
                        }
                        Err(e) => {
                            genome.fitness = Some(f64::NEG_INFINITY);
                            failure.get_or_insert(e);
                        }
                    }
                }
                generation_best = genomes
                    .iter()
                    .map(|(_, g)| g)
                    .max_by(|a, b| {
                        a.fitness
                            .unwrap_or(f64::MIN)
                            .total_cmp(&b.fitness.unwrap_or(f64::MIN))
                    })
                    .cloned();
            },
            1,
        )?;
        if let Some(e) = failure {
            return Err(e.context("a NEAT episode failed"));
        }
        for (episode, stats) in &finished {
            let row = record(*episode, STAGE, stats, started, progress.wall_clock_s);
            log.append(&row)?;
            on_episode(&row);
        }
        progress.episodes_done = base + finished.len() as u64;
        if let Some(champion) = population.best_genome()
            && best.as_ref().is_none_or(|b| champion.fitness > b.fitness)
        {
            best = Some(champion.clone());
            genome_file::write(&dir.file("best-genome.json"), champion)?;
            let dot = neat_core::dot::to_dot(champion, &config.genome, &Default::default());
            write_drawing(&dir.file("best-genome.dot"), &dot)?;
        }
        population.save_checkpoint(dir.file(CHECKPOINT))?;
        progress.save(dir, STAGE, started)?;
        if exp.selection_laps
            && let Some(genome) = &generation_best
        {
            let mut policy = NetworkPolicy::new(genome, &config)?;
            if selection_lap(dir, &track, progress.episodes_done, &mut policy)? {
                genome_file::write(&dir.file(BEST_LAP), genome)?;
                let dot = neat_core::dot::to_dot(genome, &config.genome, &Default::default());
                write_drawing(&dir.file("best-lap-genome.dot"), &dot)?;
            }
        }
    }
    best.context("no generation was evaluated: --episodes is smaller than the population size")
}

/// Whether generations remain: neat-python's `run` also ends when the fitness criterion
/// is met, and `generation()` then stays put, so `solved_at` ends the stage too.
fn unfinished_stage(population: &Population, generations: u64) -> bool {
    (population.generation() as u64) < generations && population.solved_at().is_none()
}

/// One episode of `genome` with the start position of episode `k`.
fn race(
    exp: &NeatExperiment,
    genome: &Genome,
    config: &Config,
    k: u64,
) -> Result<scr_env::EpisodeStats> {
    let mut env = exp.experiment.make_env()?;
    let mut policy = NetworkPolicy::new(genome, config)?;
    let mut obs = env.reset(episode_seed(exp.experiment.seed, k))?;
    loop {
        let step = env.step(policy.act(&obs))?;
        if let Some(stats) = step.info.episode {
            return Ok(stats);
        }
        obs = step.observation;
    }
}
