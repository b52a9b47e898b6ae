//! DDPG on the racing task (thesis §3.4, Appendix B): act with OU exploration, store the
//! transition, one update per environment step after the warm-up.

use std::time::Instant;

use anyhow::{Context, Result};
use burn::tensor::Device;
use ddpg_burn::{Actor, Ddpg, DdpgConfig, DdpgError, MlpActor, Transition};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::episode_log::{EpisodeLog, EpisodeRecord};
use crate::run_dir::RunDir;
use crate::train::{Experiment, episode_seed, record};

/// A DDPG experiment: the shared setup plus the hyperparameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DdpgExperiment {
    /// Track, episodes, seed, task.
    pub experiment: Experiment,
    /// Hyperparameters (the thesis's Appendix B by default).
    pub ddpg: DdpgConfig,
    /// Episodes between checkpoints (with the replay buffer, so a resume is exact).
    pub checkpoint_every: u64,
}

impl DdpgExperiment {
    /// The thesis's DDPG run: 2500 episodes, Appendix B.
    pub fn thesis(seed: u64) -> Self {
        Self {
            experiment: Experiment::thesis(seed),
            ddpg: DdpgConfig::thesis().with_seed(seed),
            checkpoint_every: 50,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Progress {
    episodes_done: u64,
    wall_clock_s: f64,
}

const CHECKPOINT: &str = "checkpoint.ddpg";
const PROGRESS: &str = "progress.toml";

/// Runs (or resumes) DDPG with the standard 150/300 MLP actor in `dir`.
pub fn train(
    dir: &RunDir,
    exp: &DdpgExperiment,
    on_episode: impl FnMut(&EpisodeRecord),
) -> Result<Ddpg<MlpActor>> {
    let obs_dim = exp.experiment.env.observation.len();
    let agent = Ddpg::mlp(
        obs_dim,
        scr_env::ACTION_SIZE,
        exp.ddpg.clone(),
        &Device::flex(),
    );
    train_actor(dir, exp, agent, "ddpg", on_episode)
}

/// Runs (or resumes) DDPG on any actor (ERL passes a converted genome); `phase` names the
/// rows in `episodes.csv`.
pub fn train_actor<A: Actor>(
    dir: &RunDir,
    exp: &DdpgExperiment,
    mut agent: Ddpg<A>,
    phase: &str,
    mut on_episode: impl FnMut(&EpisodeRecord),
) -> Result<Ddpg<A>> {
    let mut progress = match std::fs::read_to_string(dir.file(PROGRESS)) {
        Ok(text) => {
            let progress: Progress = toml::from_str(&text)
                .with_context(|| format!("{}", dir.file(PROGRESS).display()))?;
            EpisodeLog::truncate(&dir.file("episodes.csv"), progress.episodes_done as usize)?;
            agent
                .load(dir.file(CHECKPOINT))
                .context("cannot resume from the DDPG checkpoint")?;
            progress
        }
        Err(_) => Progress {
            episodes_done: 0,
            wall_clock_s: 0.0,
        },
    };
    let mut env = exp.experiment.make_env()?;
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    for k in progress.episodes_done..exp.experiment.episodes {
        let mut obs = env.reset(episode_seed(exp.experiment.seed, k))?;
        agent.begin_episode();
        let stats = loop {
            let action = agent.act(&obs, true);
            let step = env.step([action[0], action[1]])?;
            agent.observe(&Transition {
                obs: &obs,
                action: &action,
                reward: step.reward as f32,
                next_obs: &step.observation,
                terminated: step.terminated,
            })?;
            match agent.update() {
                Ok(_) => {}
                // A diverged update is rolled back to the last good checkpoint in memory.
                Err(DdpgError::Diverged(d)) => {
                    eprintln!("ddpg: {d}; rolling back to the last good parameters");
                    agent.rollback()?;
                }
                Err(e) => return Err(e.into()),
            }
            if let Some(stats) = step.info.episode {
                break stats;
            }
            obs = step.observation;
        };
        let row = record(k, phase, &stats, started, progress.wall_clock_s);
        log.append(&row)?;
        on_episode(&row);
        if (k + 1) % exp.checkpoint_every.max(1) == 0 || k + 1 == exp.experiment.episodes {
            agent.checkpoint_if_finite()?;
            agent.save(dir.file(CHECKPOINT), true)?;
            progress = Progress {
                episodes_done: k + 1,
                ..progress
            };
            let now = Progress {
                wall_clock_s: progress.wall_clock_s + started.elapsed().as_secs_f64(),
                ..progress
            };
            write_atomic(&dir.file(PROGRESS), toml::to_string(&now)?.as_bytes())?;
        }
    }
    Ok(agent)
}
