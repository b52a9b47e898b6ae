//! DDPG on the racing task (thesis §3.4, Appendix B): act with OU exploration, store the
//! transition, one update per environment step after the warm-up.

use std::time::Instant;

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use ddpg_burn::{Actor, Ddpg, DdpgConfig, DdpgError, MlpActor, Transition};
use scr_sim::track::Track;
use serde::{Deserialize, Serialize};

use crate::episode_log::EpisodeRecord;
use crate::policy::FrozenPolicy;
use crate::run_dir::resume::{check_episodes, check_laps, logged_rows, sync_logs};
use crate::run_dir::{RunDir, RunDirError, files};
use crate::selection::selection_lap;
use crate::train::learner::{Algorithm, Learner};
use crate::train::{
    DDPG_STAGE as STAGE, Experiment, StageProgress, episode_seed, mismatch, record,
};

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

impl Learner for DdpgExperiment {
    const ALGORITHM: Algorithm = Algorithm::Ddpg;

    fn thesis(seed: u64) -> Self {
        Self::thesis(seed)
    }

    fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    fn experiment_mut(&mut self) -> &mut Experiment {
        &mut self.experiment
    }

    fn set_episodes(&mut self, episodes: u64) -> Result<()> {
        if episodes == 0 {
            bail!("ddpg needs at least 1 episode");
        }
        self.experiment.episodes = episodes;
        Ok(())
    }

    fn train(&self, dir: &RunDir, on_episode: &mut dyn FnMut(&EpisodeRecord)) -> Result<()> {
        train(dir, self, on_episode).map(drop)
    }
}

/// Where a DDPG stage sits in its run: ERL trains after a NEAT stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct After {
    /// Episodes logged before this stage (its first row of `episodes.csv` is this index).
    pub episodes: u64,
    /// Wall-clock seconds spent before this stage.
    pub wall_clock_s: f64,
}

impl After {
    /// A run that starts with DDPG.
    pub const NOTHING: After = After {
        episodes: 0,
        wall_clock_s: 0.0,
    };
}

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
    let track = Track::builtin(&exp.experiment.track)?;
    train_actor(
        dir,
        exp,
        agent,
        After::NOTHING,
        files::BEST_DDPG,
        on_episode,
        |agent, episode| {
            let mut policy = FrozenPolicy(MlpActor::freeze(agent.actor()));
            selection_lap(dir, &track, episode, &mut policy, || {
                crate::fault::before_foreign_write();
                Ok(agent.save(dir.file(files::BEST_DDPG), false)?)
            })?;
            Ok(())
        },
    )
}

/// Runs (or resumes) DDPG for `exp.experiment.episodes` episodes on any actor (ERL passes
/// a converted genome), logging them after the episodes of earlier stages. At each
/// checkpoint it first calls `on_checkpoint(agent, episodes logged so far)`: the callers
/// drive a selection lap there with the frozen actor evaluation uses ([`crate::selection`])
/// and save the agent as `best_agent` if it was the fastest; ERL also writes the actor as a
/// genome every time, so an unfinished run can be evaluated. Then the checkpoint and the
/// progress file are written, in that order: whatever is killed, a resume redoes exactly
/// what the last progress file does not count.
pub fn train_actor<A: Actor>(
    dir: &RunDir,
    exp: &DdpgExperiment,
    mut agent: Ddpg<A>,
    after: After,
    best_agent: &str,
    mut on_episode: impl FnMut(&EpisodeRecord),
    mut on_checkpoint: impl FnMut(&Ddpg<A>, u64) -> Result<()>,
) -> Result<Ddpg<A>> {
    let every = exp.checkpoint_every.max(1);
    let episodes = exp.experiment.episodes;
    let is_checkpoint = |done: u64| done % every == 0 || done == episodes;
    let progress = resume(dir, &mut agent, after, &is_checkpoint)?;
    let done = progress.episodes_done;
    let rows = check_episodes(dir, after.episodes + done, STAGE.progress, true)?;
    let steps: u64 = rows[after.episodes as usize..]
        .iter()
        .map(|r| u64::from(r.steps))
        .sum();
    if progress.checkpoint_step.is_some_and(|s| s != steps) {
        return Err(RunDirError::Disagree {
            path: dir.file(files::EPISODES),
            problem: format!(
                "its DDPG rows took {steps} steps, but {} observed {}",
                STAGE.checkpoint,
                agent.env_steps()
            ),
        }
        .into());
    }
    let laps = (1..=done).filter(|&d| is_checkpoint(d)).count() as u64;
    check_laps(dir, after.episodes + done, laps, best_agent)?;
    let mut progress = progress;
    let mut env = exp.experiment.make_env()?;
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    for local in done..episodes {
        let k = after.episodes + local;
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
        let clock = after.wall_clock_s + progress.wall_clock_s;
        let row = record(k, STAGE.name, &stats, started, clock);
        log.append(&row)?;
        on_episode(&row);
        let done = local + 1;
        if is_checkpoint(done) {
            agent.checkpoint_if_finite()?;
            on_checkpoint(&agent, after.episodes + done)?;
            sync_logs(dir)?;
            crate::fault::before_foreign_write();
            agent.save(dir.file(STAGE.checkpoint), true)?;
            progress.episodes_done = done;
            progress.checkpoint_step = Some(agent.env_steps());
            progress.save(dir, STAGE, started)?;
        }
    }
    Ok(agent)
}

/// Loads the checkpoint into `agent` and returns the progress to go on from. A
/// checkpoint ahead of its progress file (the run was killed between the two writes) is
/// taken when the rows logged before it took exactly the transitions it observed.
fn resume<A: Actor>(
    dir: &RunDir,
    agent: &mut Ddpg<A>,
    after: After,
    is_checkpoint: &dyn Fn(u64) -> bool,
) -> Result<StageProgress> {
    let stored = StageProgress::load(dir, STAGE)?;
    let checkpoint = dir.file(STAGE.checkpoint);
    if !checkpoint.exists() {
        if let Some(progress) = stored {
            return Err(RunDirError::Disagree {
                path: checkpoint,
                problem: format!(
                    "is missing, but {} says {} episodes are done",
                    STAGE.progress, progress.episodes_done
                ),
            }
            .into());
        }
        return Ok(StageProgress::START);
    }
    agent
        .load(&checkpoint)
        .with_context(|| format!("cannot resume from {}", checkpoint.display()))?;
    let observed = agent.env_steps();
    let mut progress = stored.unwrap_or(StageProgress::START);
    match progress.checkpoint_step {
        None => {}
        Some(step) if step == observed => {}
        Some(step) if step < observed => {
            // The rows up to the next checkpoint must account for the difference.
            let rows = logged_rows(dir)?;
            let first = (after.episodes + progress.episodes_done) as usize;
            let mut steps = step;
            let mut done = progress.episodes_done;
            for row in rows.iter().skip(first) {
                if row.phase != STAGE.name {
                    break;
                }
                steps += u64::from(row.steps);
                done += 1;
                if is_checkpoint(done) {
                    break;
                }
            }
            if steps != observed || !is_checkpoint(done) {
                return Err(mismatch(dir, STAGE, observed, step, "transition"));
            }
            let last = &rows[first + (done - progress.episodes_done) as usize - 1];
            progress.episodes_done = done;
            progress.wall_clock_s = last.wall_clock_s - after.wall_clock_s;
            progress.checkpoint_step = Some(observed);
            progress.save(dir, STAGE, Instant::now())?;
        }
        Some(step) => return Err(mismatch(dir, STAGE, observed, step, "transition")),
    }
    Ok(progress)
}
