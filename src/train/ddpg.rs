//! DDPG on the racing task (thesis §3.4, Appendix B): act with OU exploration, store the
//! transition, one update per environment step after the warm-up.

use std::time::Instant;

use anyhow::{Context, Result};
use burn::tensor::Device;
use ddpg_burn::{Actor, Ddpg, DdpgConfig, DdpgError, MlpActor, Transition};
use scr_sim::track::Track;
use serde::{Deserialize, Serialize};

use crate::episode_log::EpisodeLog;
use crate::episode_log::EpisodeRecord;
use crate::run_dir::RunDir;
use crate::saved_agent::FrozenPolicy;
use crate::selection::selection_lap;
use crate::train::collapse::{CollapseGuard, Verdict};
use crate::train::{Experiment, StageProgress, episode_seed, keep_logged, record};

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

pub(crate) const STAGE: &str = "ddpg";
const CHECKPOINT: &str = "checkpoint.ddpg";
/// The agent at the best window of returns so far, which the collapse guard restores.
pub const GOOD: &str = "good.ddpg";
/// The agent of the run's fastest selection lap ([`crate::selection`]), without its buffer.
pub const BEST: &str = "best.ddpg";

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
        on_episode,
        |agent, episode| {
            let mut policy = FrozenPolicy(MlpActor::freeze(agent.actor()));
            if selection_lap(dir, &track, episode, &mut policy)? {
                agent.save(dir.file(BEST), false)?;
            }
            Ok(())
        },
    )
}

/// Runs (or resumes) DDPG for `exp.experiment.episodes` episodes on any actor (ERL passes
/// a converted genome), logging them after the episodes of earlier stages. After each
/// checkpoint it calls `on_checkpoint(agent, episodes logged so far)`: the callers drive
/// a selection lap there with the frozen actor evaluation uses ([`crate::selection`]) and
/// save the agent if it was the fastest; ERL also writes the actor as a genome every
/// time, so an unfinished run can be evaluated.
pub fn train_actor<A: Actor>(
    dir: &RunDir,
    exp: &DdpgExperiment,
    mut agent: Ddpg<A>,
    after: After,
    mut on_episode: impl FnMut(&EpisodeRecord),
    mut on_checkpoint: impl FnMut(&Ddpg<A>, u64) -> Result<()>,
) -> Result<Ddpg<A>> {
    let mut progress = match StageProgress::load(dir, STAGE)? {
        Some(progress) => {
            agent
                .load(dir.file(CHECKPOINT))
                .context("cannot resume from the DDPG checkpoint")?;
            progress
        }
        None => StageProgress {
            episodes_done: 0,
            steps_done: 0,
            wall_clock_s: 0.0,
        },
    };
    keep_logged(dir, after.episodes + progress.episodes_done)?;
    let task = exp.experiment.task;
    let reward_scale = task.reward_scale();
    let budget = task.ddpg_step_budget(exp.experiment.episodes);
    let schedule = Checkpoints::of(exp);
    let mut guard = guard_after(dir, exp, after, progress.episodes_done)?;
    let mut window: Vec<f64> = Vec::new();
    let mut since_checkpoint = 0_u64;
    let mut env = exp.experiment.make_env()?;
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    for local in progress.episodes_done..exp.experiment.episodes {
        if budget.is_some_and(|b| progress.steps_done >= b) {
            break;
        }
        let k = after.episodes + local;
        let mut obs = env.reset(episode_seed(exp.experiment.seed, k))?;
        agent.begin_episode();
        let stats = loop {
            let action = agent.act(&obs, true);
            let step = env.step([action[0], action[1]])?;
            agent.observe(&Transition {
                obs: &obs,
                action: &action,
                reward: step.reward as f32 * reward_scale,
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
        let row = record(k, STAGE, &stats, started, clock);
        log.append(&row)?;
        on_episode(&row);
        progress.steps_done += u64::from(stats.steps);
        since_checkpoint += u64::from(stats.steps);
        window.push(stats.episode_return);
        let done = local + 1;
        if schedule.due(done, since_checkpoint, progress.steps_done) {
            since_checkpoint = 0;
            if let Some(guard) = guard.as_mut() {
                match guard.window(&window) {
                    Verdict::NewBest => agent.save(dir.file(GOOD), false)?,
                    Verdict::Restore => {
                        eprintln!(
                            "ddpg: returns collapsed after episode {}; restoring the agent of \
                             the best window ({GOOD})",
                            after.episodes + done
                        );
                        agent.load(dir.file(GOOD))?;
                    }
                    Verdict::Carry => {}
                }
            }
            window.clear();
            agent.checkpoint_if_finite()?;
            agent.save(dir.file(CHECKPOINT), true)?;
            progress.episodes_done = done;
            progress.save(dir, STAGE, started)?;
            on_checkpoint(&agent, after.episodes + done)?;
        }
    }
    Ok(agent)
}

/// When a DDPG stage checkpoints (and drives a selection lap): every `checkpoint_every`
/// episodes, at its last episode, when its step budget runs out, and, under a task with
/// long episodes, after as many steps as `checkpoint_every` episodes of 530 steps take,
/// so that a stage of few long episodes is still selected from and guarded often.
#[derive(Debug, Clone, Copy)]
struct Checkpoints {
    every: u64,
    episodes: u64,
    budget: Option<u64>,
    every_steps: Option<u64>,
}

impl Checkpoints {
    fn of(exp: &DdpgExperiment) -> Self {
        let every = exp.checkpoint_every.max(1);
        let task = exp.experiment.task;
        Self {
            every,
            episodes: exp.experiment.episodes,
            budget: task.ddpg_step_budget(exp.experiment.episodes),
            every_steps: task.ddpg_step_budget(every),
        }
    }

    /// Whether the stage checkpoints after `done` episodes, `since` steps after the last
    /// checkpoint and `total` steps in all.
    fn due(&self, done: u64, since: u64, total: u64) -> bool {
        done.is_multiple_of(self.every)
            || done == self.episodes
            || self.budget.is_some_and(|b| total >= b)
            || self.every_steps.is_some_and(|s| since >= s)
    }
}

/// The collapse guard of the task (none for the thesis's text), brought to where a
/// resumed stage stands by replaying its logged episodes through the same checkpoints.
fn guard_after(
    dir: &RunDir,
    exp: &DdpgExperiment,
    after: After,
    episodes_done: u64,
) -> Result<Option<CollapseGuard>> {
    let Some(rule) = exp.experiment.task.collapse_rule() else {
        return Ok(None);
    };
    let mut guard = CollapseGuard::new(rule);
    if episodes_done > 0 {
        let rows = EpisodeLog::read(&dir.file("episodes.csv"))?;
        let first = after.episodes as usize;
        let stage = rows
            .get(first..first + episodes_done as usize)
            .context("episodes.csv holds fewer rows than progress-ddpg.toml says")?;
        let schedule = Checkpoints::of(exp);
        let (mut window, mut since, mut total) = (Vec::new(), 0, 0);
        for (i, row) in stage.iter().enumerate() {
            since += u64::from(row.steps);
            total += u64::from(row.steps);
            window.push(row.episode_return);
            if schedule.due(i as u64 + 1, since, total) {
                guard.window(&window);
                window.clear();
                since = 0;
            }
        }
    }
    Ok(Some(guard))
}
