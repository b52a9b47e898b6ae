//! NEAT on the racing task: each genome drives one episode; its return is its fitness
//! (thesis §3.3, §3.8). Genomes of a generation race in parallel, each on its own
//! simulator, with results identical to a serial run.

use std::time::Instant;

use anyhow::{Context, Result, bail};
use neat_core::{Config, Genome, Population};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::drawing::write_drawing;
use crate::episode_log::EpisodeRecord;
use crate::genome_file;
use crate::policy::{NetworkPolicy, Policy};
use crate::run_dir::resume::{check_episodes, check_laps, logged_rows, sync_logs};
use crate::run_dir::{RunDir, files};
use crate::selection::selection_lap;
use crate::train::learner::{Algorithm, Learner, learner_by_fields};
use crate::train::{
    Experiment, NEAT_STAGE as STAGE, StageOnDisk, StageProgress, episode_seed, mismatch, record,
};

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

impl Learner for NeatExperiment {
    const ALGORITHM: Algorithm = Algorithm::Neat;

    learner_by_fields!();

    fn neat_ini_mut(&mut self) -> Option<&mut String> {
        Some(&mut self.neat_ini)
    }

    fn set_episodes(&mut self, episodes: u64) -> Result<()> {
        let pop = Config::from_str(&self.neat_ini)
            .context("the NEAT config")?
            .neat
            .pop_size as u64;
        if episodes < pop {
            bail!(
                "neat needs at least {pop} episodes (one generation of {pop} genomes); got {episodes}"
            );
        }
        self.experiment.episodes = episodes;
        Ok(())
    }
}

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
    let (mut population, mut progress) = resume(dir, &config, exp.experiment.seed)?;
    // Generations evaluated: a solved one is evaluated without being counted.
    let done = population.generation() as u64 + u64::from(population.solved_at().is_some());
    // Rows after the checkpoint are run again; once the stage is over, the rows after it
    // belong to a later stage (ERL's DDPG) and stay.
    let unfinished = unfinished_stage(&population, generations);
    check_episodes(dir, progress.episodes_done, STAGE.progress, unfinished)?;
    if exp.selection_laps {
        // A finished stage's laps may be followed by a later stage's (ERL's DDPG).
        let best = files::BEST_LAP_GENOME;
        check_laps(dir, 0, progress.episodes_done, done, best, !unfinished)?;
    }
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    let mut best: Option<Genome> = population.best_genome().cloned();
    let track = crate::track_source::load(&exp.experiment.track)?;
    // Over UDP: one client per server for the whole run, the genomes across the pool.
    let pool = exp.experiment.server_pool()?;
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
                // A server has one car: over UDP each server races one genome at a time.
                let results: Vec<Result<scr_env::EpisodeStats>> = match &pool {
                    None => genomes.par_iter().enumerate().map(race_one).collect(),
                    Some(pool) => {
                        let genomes = &*genomes;
                        pool.run(genomes.len(), |i, env| {
                            let seed = episode_seed(exp.experiment.seed, base + i as u64);
                            race_on(env, &genomes[i].1, config, seed)
                        })
                    }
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
            let row = record(*episode, STAGE.name, stats, started, progress.wall_clock_s);
            log.append(&row)?;
            on_episode(&row);
        }
        progress.episodes_done = base + finished.len() as u64;
        if let Some(champion) = population.best_genome()
            && best.as_ref().is_none_or(|b| champion.fitness > b.fitness)
        {
            best = Some(champion.clone());
            genome_file::write(&dir.file(files::BEST_GENOME), champion)?;
            let dot = neat_core::dot::to_dot(champion, &config.genome, &Default::default());
            write_drawing(&dir.file(files::BEST_GENOME_DOT), &dot)?;
        }
        // The selection lap before the checkpoint: a run killed in between drives it
        // again on resume, so no lap is lost.
        if exp.selection_laps
            && let Some(genome) = &generation_best
        {
            let mut policy = NetworkPolicy::new(genome, &config)?;
            selection_lap(
                dir,
                &track,
                progress.episodes_done,
                &mut policy,
                &exp.experiment.env,
                || {
                    genome_file::write(&dir.file(files::BEST_LAP_GENOME), genome)?;
                    let dot = neat_core::dot::to_dot(genome, &config.genome, &Default::default());
                    write_drawing(&dir.file(files::BEST_LAP_GENOME_DOT), &dot)?;
                    Ok(())
                },
            )?;
        }
        sync_logs(dir)?;
        crate::fault::before_foreign_write();
        population.save_checkpoint(dir.file(STAGE.checkpoint))?;
        progress.checkpoint_step = Some(population.generation() as u64);
        progress.save(dir, STAGE, started)?;
    }
    best.context("no generation was evaluated: --episodes is smaller than the population size")
}

/// The population and progress to go on from: a new population, or the checkpoint with
/// its progress. A checkpoint one generation ahead of its progress file (the run was killed
/// between the two writes) is taken with the rows of that generation, all logged before it.
fn resume(dir: &RunDir, config: &Config, seed: u64) -> Result<(Population, StageProgress)> {
    let stored = match StageOnDisk::read(dir, STAGE)? {
        StageOnDisk::Fresh => {
            return Ok((Population::new(config.clone(), seed), StageProgress::START));
        }
        StageOnDisk::Checkpoint(stored) => stored,
    };
    let checkpoint = dir.file(STAGE.checkpoint);
    let population = Population::restore_checkpoint(&checkpoint)
        .with_context(|| format!("cannot resume from {}", checkpoint.display()))?;
    let generation = population.generation() as u64;
    let mut progress = stored.unwrap_or(StageProgress::START);
    match progress.checkpoint_step {
        // Written by an older version, without the step: trusted as it is.
        None => {}
        Some(step) if step == generation => {}
        Some(step) if step + 1 == generation => {
            let rows = logged_rows(dir)?;
            let new = &rows[(progress.episodes_done as usize).min(rows.len())..];
            if new.is_empty() || new.iter().any(|r| r.phase != STAGE.name) {
                return Err(mismatch(dir, STAGE, generation, step, "generation"));
            }
            progress.episodes_done = rows.len() as u64;
            progress.wall_clock_s = new.last().map_or(progress.wall_clock_s, |r| r.wall_clock_s);
            progress.checkpoint_step = Some(generation);
            progress.save(dir, STAGE, Instant::now())?;
        }
        Some(step) => return Err(mismatch(dir, STAGE, generation, step, "generation")),
    }
    Ok((population, progress))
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
    race_on(
        &mut env,
        genome,
        config,
        episode_seed(exp.experiment.seed, k),
    )
}

/// One episode of `genome` on `env`, started with `seed`.
fn race_on<L: scr_env::Link>(
    env: &mut scr_env::RacingEnv<L>,
    genome: &Genome,
    config: &Config,
    seed: u64,
) -> Result<scr_env::EpisodeStats> {
    let mut policy = NetworkPolicy::new(genome, config)?;
    let mut obs = env.reset(seed)?;
    loop {
        let step = env.step(policy.act(&obs))?;
        if let Some(stats) = step.info.episode {
            return Ok(stats);
        }
        obs = step.observation;
    }
}
