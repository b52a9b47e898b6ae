//! DDPG on the racing task (thesis §3.4, Appendix B): act with OU exploration, store the
//! transition, one update per environment step after the warm-up.

use std::time::Instant;

use anyhow::{Context, Result, bail};
use burn::tensor::Device;
use ddpg_burn::{Actor, Ddpg, DdpgConfig, DdpgError, MlpActor, Transition};
use serde::{Deserialize, Serialize};

use crate::episode_log::EpisodeRecord;
use crate::policy::FrozenPolicy;
use crate::run_dir::resume::{check_episodes, check_laps, logged_rows, sync_logs};
use crate::run_dir::{RunDir, RunDirError, files};
use crate::selection::selection_lap;
use crate::train::collapse::{CollapseGuard, Verdict};
use crate::train::demonstrations::demonstrate;
use crate::train::learner::{Algorithm, Learner, learner_by_fields};
use crate::train::{
    DDPG_STAGE as STAGE, Experiment, StageOnDisk, StageProgress, episode_seed, mismatch, record,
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

    learner_by_fields!();

    fn ddpg_mut(&mut self) -> Option<&mut DdpgConfig> {
        Some(&mut self.ddpg)
    }

    fn set_episodes(&mut self, episodes: u64) -> Result<()> {
        if episodes == 0 {
            bail!("ddpg needs at least 1 episode");
        }
        self.experiment.episodes = episodes;
        Ok(())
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
    let track = crate::track_source::load(&exp.experiment.track)?;
    train_actor(
        dir,
        exp,
        agent,
        After::NOTHING,
        files::BEST_DDPG,
        on_episode,
        |agent, episode| {
            let mut policy = FrozenPolicy(MlpActor::freeze(agent.actor()));
            selection_lap(
                dir,
                &track,
                episode,
                &mut policy,
                &exp.experiment.env,
                || {
                    crate::fault::before_foreign_write();
                    Ok(agent.save(dir.file(files::BEST_DDPG), false)?)
                },
            )?;
            Ok(())
        },
    )
}

/// Runs (or resumes) DDPG for `exp.experiment.episodes` episodes on any actor (ERL passes
/// a converted genome), logging them after the episodes of earlier stages. At each
/// checkpoint the collapse guard of the task (if any) judges the episodes since the last
/// one, saving the agent as `good.ddpg` at a new best window and restoring its networks
/// after a collapse; then `on_checkpoint(agent, episodes logged so far)` runs: the callers
/// drive a selection lap there with the frozen actor evaluation uses
/// ([`crate::selection`]) and save the agent as `best_agent` if it was the fastest; ERL
/// also writes the actor as a genome every time, so an unfinished run can be evaluated.
/// Then the checkpoint and the progress file are written, in that order: whatever is
/// killed, a resume redoes exactly what the last progress file does not count.
pub fn train_actor<A: Actor>(
    dir: &RunDir,
    exp: &DdpgExperiment,
    mut agent: Ddpg<A>,
    after: After,
    best_agent: &str,
    mut on_episode: impl FnMut(&EpisodeRecord),
    mut on_checkpoint: impl FnMut(&Ddpg<A>, u64) -> Result<()>,
) -> Result<Ddpg<A>> {
    let schedule = Checkpoints::of(exp);
    let repeat = exp.experiment.env.action_repeat;
    let mut progress = resume(dir, &mut agent, after, &schedule, repeat)?;
    let done = progress.episodes_done;
    let rows = check_episodes(dir, after.episodes + done, STAGE.progress, true)?;
    let stage_rows = &rows[after.episodes as usize..];
    let steps: u64 = stage_rows.iter().map(|r| u64::from(r.steps)).sum();
    let transitions = transitions_of(stage_rows, repeat);
    if progress.checkpoint_step.is_some_and(|s| s != transitions) {
        return Err(RunDirError::Disagree {
            path: dir.file(files::EPISODES),
            problem: format!(
                "its DDPG rows took {transitions} transitions ({steps} ticks), but {} \
                 observed {}",
                STAGE.checkpoint,
                agent.env_steps()
            ),
        }
        .into());
    }
    // The rows are the count the step budget goes by (progress files of runs from before
    // the budget do not hold it).
    progress.steps_done = steps;
    let laps = schedule.checkpoints_in(stage_rows).len() as u64;
    check_laps(
        dir,
        after.episodes,
        after.episodes + done,
        laps,
        best_agent,
        false,
    )?;
    let mut guard = guard_after(exp, stage_rows);
    let task = exp.experiment.task;
    let reward_scale = task.reward_scale();
    let budget = exp.experiment.ddpg_step_budget();
    // A saved agent holds no demonstrations: they are driven again on every (re)start
    // that has episodes left to train.
    agent.set_demonstration_cloning(exp.experiment.demonstration_cloning);
    let left = done < exp.experiment.episodes && budget.is_none_or(|b| progress.steps_done < b);
    if left && exp.experiment.demonstrations > 0 && agent.demonstrations().is_empty() {
        let shown = demonstrate(&exp.experiment, &mut agent)?;
        eprintln!(
            "ddpg: learning beside {} transitions of the bot's {} demonstration episodes",
            shown.transitions, shown.episodes
        );
    }
    let mut window: Vec<f64> = Vec::new();
    let mut since_checkpoint = 0_u64;
    let mut env = exp.experiment.make_env()?;
    let mut log = dir.episode_log()?;
    let started = Instant::now();
    for local in done..exp.experiment.episodes {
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
        let row = record(k, STAGE.name, &stats, started, clock);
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
                    Verdict::NewBest => {
                        crate::fault::before_foreign_write();
                        agent.save(dir.file(files::GOOD_DDPG), false)?;
                    }
                    Verdict::Restore => {
                        eprintln!(
                            "ddpg: returns collapsed after episode {}; restoring the networks \
                             of the best window ({})",
                            after.episodes + done,
                            files::GOOD_DDPG
                        );
                        agent.restore_networks(dir.file(files::GOOD_DDPG))?;
                    }
                    Verdict::Carry => {}
                }
            }
            window.clear();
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
            budget: exp.experiment.ddpg_step_budget(),
            every_steps: task.checkpoint_ticks(every),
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

    /// The checkpoints a stage whose logged rows are `rows` (from its first) went through:
    /// for each, the index of the row it followed.
    fn checkpoints_in(&self, rows: &[EpisodeRecord]) -> Vec<usize> {
        let (mut since, mut total) = (0, 0);
        let mut at = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            since += u64::from(row.steps);
            total += u64::from(row.steps);
            if self.due(i as u64 + 1, since, total) {
                at.push(i);
                since = 0;
            }
        }
        at
    }
}

/// The collapse guard of the task (none for the thesis's text), brought to where a
/// resumed stage stands by replaying its logged rows `stage_rows` through the same
/// checkpoints.
fn guard_after(exp: &DdpgExperiment, stage_rows: &[EpisodeRecord]) -> Option<CollapseGuard> {
    let mut guard = CollapseGuard::new(exp.experiment.task.collapse_rule()?);
    let mut first = 0;
    for last in Checkpoints::of(exp).checkpoints_in(stage_rows) {
        let window: Vec<f64> = stage_rows[first..=last]
            .iter()
            .map(|r| r.episode_return)
            .collect();
        guard.window(&window);
        first = last + 1;
    }
    Some(guard)
}

/// The transitions the agent observed in `rows`: one per decision, and an episode of
/// `steps` ticks with each action held for `action_repeat` of them (the last hold cut
/// short when the episode ends) makes ⌈steps / action_repeat⌉ decisions.
fn transitions_of(rows: &[EpisodeRecord], action_repeat: u32) -> u64 {
    let repeat = u64::from(action_repeat.max(1));
    rows.iter()
        .map(|r| u64::from(r.steps).div_ceil(repeat))
        .sum()
}

/// Loads the checkpoint into `agent` and returns the progress to go on from. A
/// checkpoint ahead of its progress file (the run was killed between the two writes) is
/// taken when the rows logged up to the next checkpoint took exactly the transitions it
/// observed (the collapse guard restores networks only, so the agent's count of
/// transitions never goes back).
fn resume<A: Actor>(
    dir: &RunDir,
    agent: &mut Ddpg<A>,
    after: After,
    schedule: &Checkpoints,
    action_repeat: u32,
) -> Result<StageProgress> {
    let stored = match StageOnDisk::read(dir, STAGE)? {
        StageOnDisk::Fresh => return Ok(StageProgress::START),
        StageOnDisk::Checkpoint(stored) => stored,
    };
    let checkpoint = dir.file(STAGE.checkpoint);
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
            let stage_rows: Vec<EpisodeRecord> = rows
                .iter()
                .skip(after.episodes as usize)
                .take_while(|r| r.phase == STAGE.name)
                .cloned()
                .collect();
            let next = schedule
                .checkpoints_in(&stage_rows)
                .into_iter()
                .find(|&i| i as u64 >= progress.episodes_done);
            let Some(last) = next else {
                return Err(mismatch(dir, STAGE, observed, step, "transition"));
            };
            let steps: u64 = stage_rows[..=last].iter().map(|r| u64::from(r.steps)).sum();
            if transitions_of(&stage_rows[..=last], action_repeat) != observed {
                return Err(mismatch(dir, STAGE, observed, step, "transition"));
            }
            progress.episodes_done = last as u64 + 1;
            progress.steps_done = steps;
            progress.wall_clock_s = stage_rows[last].wall_clock_s - after.wall_clock_s;
            progress.checkpoint_step = Some(observed);
            progress.save(dir, STAGE, Instant::now())?;
        }
        Some(step) => return Err(mismatch(dir, STAGE, observed, step, "transition")),
    }
    Ok(progress)
}
