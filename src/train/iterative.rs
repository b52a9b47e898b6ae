//! Iterative ERL on the racing task (the thesis's §5.5 future work, our fourth learner):
//! rounds of NEAT → convert → DDPG, each trained actor put back into the population as a
//! genome, over the thesis's 2500 episodes (900 NEAT, 1600 DDPG, split into rounds).
//!
//! The schedule itself is erl-bridge's [`IterativeErl`]; this module logs its episodes,
//! checkpoints at round boundaries (`checkpoint.iterative`, `round-<r>-evolved.json`,
//! `round-<r>-trained.json`, `progress-iterative.toml`) and resumes from the last
//! finished round. Episodes run in one simulator, one after another.

use std::time::Instant;

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use ddpg_burn::DdpgConfig;
use erl_bridge::schedule::iterative::{IterativeConfig, IterativeErl, Round, RoundOutcome};
use erl_bridge::schedule::{EpisodeReport, Stall};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, Genome, Population};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::episode_log::EpisodeRecord;
use crate::genome_file;
use crate::policy::FrozenPolicy;
use crate::racing_task::RacingTask;
use crate::run_dir::resume::{check_episodes, check_laps, logged_rows, sync_logs};
use crate::run_dir::{RunDir, RunDirError, files};
use crate::selection::selection_lap;
use crate::train::learner::{Algorithm, Learner, learner_by_fields};
use crate::train::{Experiment, record};

/// An iterative ERL experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterativeExperiment {
    /// Track, episodes (the sum of the rounds), seed, task.
    pub experiment: Experiment,
    /// The NEAT config (Appendix C by default).
    pub neat_ini: String,
    /// DDPG hyperparameters (Appendix B; round `r` seeds with `seed + r`).
    pub ddpg: DdpgConfig,
    /// The rounds: generations of NEAT, then episodes of DDPG.
    pub rounds: Vec<Round>,
    /// End a round's DDPG early when returns stall.
    pub stall: Option<Stall>,
    /// How genomes become actors.
    pub convert: ConvertOptions,
    /// Hand each round's actor to the previous round's agent (critic, replay buffer)
    /// instead of a new one. Off by default: a resume starts at a round boundary with a
    /// new agent, so only with this off is a resumed run the same as an uninterrupted one.
    #[serde(default)]
    pub keep_critic: bool,
}

impl IterativeExperiment {
    /// Three rounds of 10 generations × 30 genomes and 533–534 DDPG episodes: the
    /// thesis's 900 + 1600 episodes.
    pub fn thesis(seed: u64) -> Self {
        Self {
            experiment: Experiment::thesis(seed),
            neat_ini: neat_core::config::THESIS_ERL_INI.to_owned(),
            ddpg: DdpgConfig::thesis().with_seed(seed),
            rounds: vec![],
            stall: None,
            convert: ConvertOptions::default(),
            keep_critic: false,
        }
        .with_rounds(2500)
    }

    /// Three rounds over `episodes` in all, 900/2500 of them NEAT (at least a generation
    /// per round). The trained genome joins the next round's first generation, so a run
    /// has one NEAT episode more per round after the first. Fails when the episodes
    /// leave a round no DDPG episode.
    pub fn with_episodes(self, episodes: u64) -> Result<Self> {
        let pop = self.pop_size();
        let least = (pop + 1) * ROUNDS;
        if episodes < least {
            bail!(
                "erl-iterative needs at least {least} episodes ({ROUNDS} rounds of one NEAT generation of {pop} genomes and a DDPG episode); got {episodes}"
            );
        }
        Ok(self.with_rounds(episodes))
    }

    fn pop_size(&self) -> u64 {
        Config::from_str(&self.neat_ini)
            .map(|c| c.neat.pop_size as u64)
            .unwrap_or(30)
            .max(1)
    }

    fn with_rounds(mut self, episodes: u64) -> Self {
        let pop = self.pop_size();
        let generations = (episodes * 900 / 2500 / ROUNDS / pop).max(1);
        let ddpg = episodes.saturating_sub(generations * pop * ROUNDS);
        self.rounds = (0..ROUNDS)
            .map(|r| Round {
                generations: generations as usize,
                // The last round takes what the division leaves.
                ddpg_episodes: (ddpg / ROUNDS + if r + 1 == ROUNDS { ddpg % ROUNDS } else { 0 })
                    as usize,
            })
            .collect();
        self.experiment.episodes = generations * pop * ROUNDS + ddpg;
        self
    }

    fn schedule(&self) -> Result<IterativeConfig> {
        Ok(IterativeConfig {
            neat: Config::from_str(&self.neat_ini).context("the iterative ERL NEAT config")?,
            ddpg: self.ddpg.clone(),
            rounds: self.rounds.clone(),
            stall: self.stall,
            convert: self.convert,
            seed: self.experiment.seed,
            keep_critic: self.keep_critic,
        })
    }
}

/// Rounds of NEAT → DDPG.
const ROUNDS: u64 = 3;

impl Learner for IterativeExperiment {
    const ALGORITHM: Algorithm = Algorithm::ErlIterative;

    learner_by_fields!();

    fn neat_ini_mut(&mut self) -> Option<&mut String> {
        Some(&mut self.neat_ini)
    }

    fn ddpg_mut(&mut self) -> Option<&mut DdpgConfig> {
        Some(&mut self.ddpg)
    }

    fn set_episodes(&mut self, episodes: u64) -> Result<()> {
        *self = self.clone().with_episodes(episodes)?;
        Ok(())
    }
}

/// Progress at the last finished round: the run's commit point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct IterativeProgress {
    /// DDPG episodes each finished round ran.
    ddpg_episodes: Vec<usize>,
    episodes_done: u64,
    wall_clock_s: f64,
    /// The checkpoint's generation (absent in progress files of older runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    generation: Option<u64>,
}

impl IterativeProgress {
    const START: Self = Self {
        ddpg_episodes: Vec::new(),
        episodes_done: 0,
        wall_clock_s: 0.0,
        generation: Some(0),
    };

    /// Writes the progress atomically, adding the time this process ran.
    fn save(&self, dir: &RunDir, session: Instant) -> Result<()> {
        let now = Self {
            wall_clock_s: self.wall_clock_s + session.elapsed().as_secs_f64(),
            ..self.clone()
        };
        write_atomic(&dir.file(PROGRESS), toml::to_string(&now)?.as_bytes())?;
        Ok(())
    }
}

const CHECKPOINT: &str = files::CHECKPOINT_ITERATIVE;
const PROGRESS: &str = files::PROGRESS_ITERATIVE;

/// The progress to go on from. A checkpoint ahead of its progress file (the run was
/// killed between the two writes) is taken with its round: the round's files and rows,
/// all written before it.
fn resume(dir: &RunDir) -> Result<IterativeProgress> {
    let path = dir.file(PROGRESS);
    let mut progress = match std::fs::read_to_string(&path) {
        Ok(text) => toml::from_str(&text).with_context(|| format!("{}", path.display()))?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => IterativeProgress::START,
        Err(e) => return Err(anyhow::Error::new(e).context(format!("{}", path.display()))),
    };
    let checkpoint = dir.file(CHECKPOINT);
    if !checkpoint.exists() {
        if progress.ddpg_episodes.is_empty() {
            return Ok(progress);
        }
        return Err(RunDirError::Disagree {
            path: checkpoint,
            problem: format!("is missing, but {PROGRESS} counts finished rounds"),
        }
        .into());
    }
    let Some(step) = progress.generation else {
        return Ok(progress);
    };
    let generation = Population::restore_checkpoint(&checkpoint)
        .with_context(|| format!("cannot resume from {}", checkpoint.display()))?
        .generation() as u64;
    if generation == step {
        return Ok(progress);
    }
    let round = progress.ddpg_episodes.len() + 1;
    let rows = logged_rows(dir)?;
    let new = &rows[(progress.episodes_done as usize).min(rows.len())..];
    let in_round = |r: &EpisodeRecord| {
        r.phase == format!("neat-r{round}") || r.phase == format!("ddpg-r{round}")
    };
    if generation < step
        || new.is_empty()
        || !new.iter().all(in_round)
        || !dir.file(&files::round_trained(round)).exists()
    {
        return Err(RunDirError::Disagree {
            path: path.clone(),
            problem: format!(
                "records the checkpoint at generation {step}, but {CHECKPOINT} is at generation {generation}"
            ),
        }
        .into());
    }
    let ddpg = new
        .iter()
        .filter(|r| r.phase == format!("ddpg-r{round}"))
        .count();
    progress.ddpg_episodes.push(ddpg);
    progress.episodes_done = rows.len() as u64;
    progress.wall_clock_s = new.last().map_or(progress.wall_clock_s, |r| r.wall_clock_s);
    progress.generation = Some(generation);
    progress.save(dir, Instant::now())?;
    Ok(progress)
}

/// Runs (or resumes) every round in `dir`; returns the last round's trained genome
/// (unclamped, as the actor is), also written as `trained-genome.json`.
pub fn train(
    dir: &RunDir,
    exp: &IterativeExperiment,
    mut on_episode: impl FnMut(&EpisodeRecord),
) -> Result<Genome> {
    let config = exp.schedule()?;
    let neat = Config::from_str(&exp.neat_ini)?;
    let track = crate::track_source::load(&exp.experiment.track)?;
    let device = Device::flex();
    let progress = resume(dir)?;
    check_episodes(dir, progress.episodes_done, PROGRESS, true)?;
    check_laps(
        dir,
        0,
        progress.episodes_done,
        progress.ddpg_episodes.len() as u64,
        files::BEST_TRAINED_GENOME,
        false,
    )?;
    let mut erl = if progress.ddpg_episodes.is_empty() && !dir.file(CHECKPOINT).exists() {
        IterativeErl::new(config, device.clone())
    } else {
        let population = Population::restore_checkpoint(dir.file(CHECKPOINT))
            .context("cannot resume from the iterative ERL checkpoint")?;
        let rounds = progress
            .ddpg_episodes
            .iter()
            .enumerate()
            .map(|(r, &ddpg_episodes)| {
                Ok(RoundOutcome {
                    evolved: genome_file::read(&dir.file(&files::round_evolved(r + 1)))?,
                    trained: genome_file::read(&dir.file(&files::round_trained(r + 1)))?,
                    ddpg_episodes,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        IterativeErl::from_parts(
            config,
            population,
            None,
            rounds,
            progress.episodes_done as usize,
            device.clone(),
        )
    };
    let mut progress = progress;
    let mut env = RacingTask::new(exp.experiment.make_env()?)
        .with_reward_scale(exp.experiment.task.reward_scale());
    let finished = env.finished_episodes();
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    loop {
        let mut failure: Option<anyhow::Error> = None;
        let mut log_episode = |report: &EpisodeReport| {
            if failure.is_some() {
                return;
            }
            let Some(stats) = finished.take() else {
                failure = Some(anyhow::anyhow!(
                    "episode {} ended without its statistics",
                    report.index
                ));
                return;
            };
            let phase = format!("{}-r{}", report.phase.name(), report.round + 1);
            let row = record(
                report.index as u64,
                &phase,
                &stats,
                started,
                progress.wall_clock_s,
            );
            match log.append(&row) {
                Ok(()) => on_episode(&row),
                Err(e) => failure = Some(e.into()),
            }
        };
        let round = erl.run_round(&mut env, &mut log_episode);
        if let Some(e) = failure {
            return Err(e);
        }
        let Some(outcome) = round.context("iterative ERL stopped")?.cloned() else {
            break;
        };
        let r = progress.ddpg_episodes.len();
        genome_file::write(&dir.file(&files::round_evolved(r + 1)), &outcome.evolved)?;
        genome_file::write(&dir.file(&files::round_trained(r + 1)), &outcome.trained)?;
        // Selection at round ends: the round's trained actor drives a lap from the grid.
        let actor = GenomeActor::from_genome(&outcome.trained, &neat.genome, exp.convert, &device)
            .context("cannot convert the round's trained genome")?;
        let mut policy = FrozenPolicy(actor.to_frozen());
        let episodes = erl.episodes_done() as u64;
        selection_lap(
            dir,
            &track,
            episodes,
            &mut policy,
            &exp.experiment.env,
            || {
                Ok(genome_file::write(
                    &dir.file(files::BEST_TRAINED_GENOME),
                    &outcome.trained,
                )?)
            },
        )?;
        if let Some(agent) = erl.agent() {
            genome_file::write(
                &dir.file(files::TRAINED_GENOME),
                &agent.actor().to_genome()?,
            )?;
        }
        sync_logs(dir)?;
        crate::fault::before_foreign_write();
        erl.population().save_checkpoint(dir.file(CHECKPOINT))?;
        progress.ddpg_episodes.push(outcome.ddpg_episodes);
        progress.episodes_done = erl.episodes_done() as u64;
        progress.generation = Some(erl.population().generation() as u64);
        progress.save(dir, started)?;
    }
    // Written at the end of every round, so also there when resumed after the last.
    let trained = genome_file::read(&dir.file(files::TRAINED_GENOME))?;
    Ok(trained)
}
