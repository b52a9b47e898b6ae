//! Iterative ERL on the racing task (the thesis's §5.5 future work, our fourth learner):
//! rounds of NEAT → convert → DDPG, each trained actor put back into the population as a
//! genome, over the thesis's 2500 episodes (900 NEAT, 1600 DDPG, split into rounds).
//!
//! The schedule itself is erl-bridge's [`IterativeErl`]; this module logs its episodes,
//! checkpoints at round boundaries (`checkpoint.iterative`, `round-<r>-evolved.json`,
//! `round-<r>-trained.json`, `progress-iterative.toml`) and resumes from the last
//! finished round. Episodes run in one simulator, one after another.

use std::time::Instant;

use anyhow::{Context, Result};
use burn::tensor::Device;
use ddpg_burn::DdpgConfig;
use erl_bridge::schedule::iterative::{IterativeConfig, IterativeErl, Round, RoundOutcome};
use erl_bridge::schedule::{EpisodeReport, Stall};
use erl_bridge::{ConvertOptions, GenomeActor};
use neat_core::{Config, Genome, Population};
use scr_sim::track::Track;
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::episode_log::EpisodeRecord;
use crate::genome_file;
use crate::racing_task::RacingTask;
use crate::run_dir::RunDir;
use crate::saved_agent::FrozenPolicy;
use crate::selection::selection_lap;
use crate::train::erl::BEST_TRAINED;
use crate::train::{Experiment, keep_logged, record};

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
        .with_episodes(2500)
    }

    /// Three rounds over `episodes` in all, 900/2500 of them NEAT (at least a generation
    /// per round). The trained genome joins the next round's first generation, so a run
    /// has one NEAT episode more per round after the first.
    pub fn with_episodes(mut self, episodes: u64) -> Self {
        const ROUNDS: u64 = 3;
        let pop = Config::from_str(&self.neat_ini)
            .map(|c| c.neat.pop_size as u64)
            .unwrap_or(30)
            .max(1);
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

/// Progress at the last finished round.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct IterativeProgress {
    /// DDPG episodes each finished round ran.
    ddpg_episodes: Vec<usize>,
    episodes_done: u64,
    wall_clock_s: f64,
}

const CHECKPOINT: &str = "checkpoint.iterative";
const PROGRESS: &str = "progress-iterative.toml";

/// Runs (or resumes) every round in `dir`; returns the last round's trained genome
/// (unclamped, as the actor is), also written as `trained-genome.json`.
pub fn train(
    dir: &RunDir,
    exp: &IterativeExperiment,
    mut on_episode: impl FnMut(&EpisodeRecord),
) -> Result<Genome> {
    let config = exp.schedule()?;
    let neat = Config::from_str(&exp.neat_ini)?;
    let track = Track::builtin(&exp.experiment.track)?;
    let device = Device::flex();
    let (mut erl, mut progress) = match std::fs::read_to_string(dir.file(PROGRESS)) {
        Ok(text) => {
            let progress: IterativeProgress = toml::from_str(&text)
                .with_context(|| format!("{}", dir.file(PROGRESS).display()))?;
            let population = Population::restore_checkpoint(dir.file(CHECKPOINT))
                .context("cannot resume from the iterative ERL checkpoint")?;
            let rounds = progress
                .ddpg_episodes
                .iter()
                .enumerate()
                .map(|(r, &ddpg_episodes)| {
                    Ok(RoundOutcome {
                        evolved: genome_file::read(&dir.file(&round_file(r, "evolved")))?,
                        trained: genome_file::read(&dir.file(&round_file(r, "trained")))?,
                        ddpg_episodes,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let episodes = progress.episodes_done as usize;
            let erl = IterativeErl::from_parts(
                config,
                population,
                None,
                rounds,
                episodes,
                device.clone(),
            );
            (erl, progress)
        }
        Err(_) => (
            IterativeErl::new(config, device.clone()),
            IterativeProgress {
                ddpg_episodes: vec![],
                episodes_done: 0,
                wall_clock_s: 0.0,
            },
        ),
    };
    keep_logged(dir, progress.episodes_done)?;
    let mut env = RacingTask::new(exp.experiment.make_env()?)
        .with_reward_scale(exp.experiment.task.reward_scale());
    let finished = env.finished_episodes();
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    let mut last_trained = None;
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
        genome_file::write(&dir.file(&round_file(r, "evolved")), &outcome.evolved)?;
        genome_file::write(&dir.file(&round_file(r, "trained")), &outcome.trained)?;
        // Selection at round ends: the round's trained actor drives a lap from the grid.
        let actor = GenomeActor::from_genome(&outcome.trained, &neat.genome, exp.convert, &device)
            .context("cannot convert the round's trained genome")?;
        let mut policy = FrozenPolicy(actor.to_frozen());
        let episodes = erl.episodes_done() as u64;
        if selection_lap(dir, &track, episodes, &mut policy)? {
            genome_file::write(&dir.file(BEST_TRAINED), &outcome.trained)?;
        }
        if let Some(agent) = erl.agent() {
            last_trained = Some(agent.actor().to_genome()?);
        }
        erl.population().save_checkpoint(dir.file(CHECKPOINT))?;
        progress.ddpg_episodes.push(outcome.ddpg_episodes);
        progress.episodes_done = erl.episodes_done() as u64;
        let now = IterativeProgress {
            wall_clock_s: progress.wall_clock_s + started.elapsed().as_secs_f64(),
            ..progress.clone()
        };
        write_atomic(&dir.file(PROGRESS), toml::to_string(&now)?.as_bytes())?;
    }
    let path = dir.file("trained-genome.json");
    let trained = match last_trained {
        Some(genome) => {
            genome_file::write(&path, &genome)?;
            genome
        }
        // Resumed after the last round: the genome was written when it ended.
        None => genome_file::read(&path)?,
    };
    Ok(trained)
}

fn round_file(r: usize, what: &str) -> String {
    format!("round-{}-{what}.json", r + 1)
}
