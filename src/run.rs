//! One experiment end to end, as the examples and `erl-racing train` run it: open the run
//! directory, train with progress, evaluate on the thesis's tracks, write the lap-time
//! table and the learning curve.

use std::path::PathBuf;

use anyhow::{Context, Result};
use scr_sim::track::Track;

use crate::episode_log::EpisodeLog;
use crate::evaluate::{THESIS_TRACKS, evaluation_lap};
use crate::laptimes::{self, LapResult};
use crate::plot::{Curve, learning_curves};
use crate::policy::{NetworkPolicy, Policy};
use crate::progress::TrainingProgress;
use crate::run_dir::RunDir;
use crate::train::{ddpg::DdpgExperiment, neat::NeatExperiment};

/// The flags every training run takes; the defaults are the thesis's.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Training episodes (the thesis: 2500).
    #[arg(long, default_value_t = 2500)]
    pub episodes: u64,
    /// Master seed: the same seed gives the same run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run directory (default: runs/<algorithm>-seed<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in --out from its last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Log lines instead of a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl RunArgs {
    fn dir(&self, algorithm: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("runs/{algorithm}-seed{}", self.seed)))
    }
}

/// Trains NEAT (Appendix A) and evaluates its best genome.
pub fn neat(args: &RunArgs) -> Result<Vec<LapResult>> {
    let mut wanted = NeatExperiment::thesis(args.seed);
    wanted.experiment.episodes = args.episodes;
    let (mut dir, exp) = RunDir::open(args.dir("neat"), "neat", args.seed, wanted, args.resume)?;
    let mut progress = TrainingProgress::new(
        "NEAT",
        exp.experiment.episodes,
        dir.episode_log()?.len(),
        args.quiet,
    );
    let best = crate::train::neat::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    let config = neat_core::Config::from_str(&exp.neat_ini)?;
    let results = evaluate_all("NEAT", || {
        Ok(Box::new(NetworkPolicy::new(&best, &config)?) as Box<dyn Policy>)
    })?;
    finish(&mut dir, "NEAT", &results)?;
    Ok(results)
}

/// Trains DDPG (Appendix B) and evaluates its actor, acting without exploration.
pub fn ddpg(args: &RunArgs) -> Result<Vec<LapResult>> {
    let mut wanted = DdpgExperiment::thesis(args.seed);
    wanted.experiment.episodes = args.episodes;
    let (mut dir, exp) = RunDir::open(args.dir("ddpg"), "ddpg", args.seed, wanted, args.resume)?;
    let mut progress = TrainingProgress::new(
        "DDPG",
        exp.experiment.episodes,
        dir.episode_log()?.len(),
        args.quiet,
    );
    let agent = crate::train::ddpg::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    let frozen = agent.actor().freeze();
    let results = evaluate_all("DDPG", || {
        let mut frozen = frozen.clone();
        Ok(Box::new(move |obs: &[f32]| {
            let mut action = [0.0_f32; 2];
            ddpg_burn::FrozenActor::act(&mut frozen, obs, &mut action);
            action
        }) as Box<dyn Policy>)
    })?;
    finish(&mut dir, "DDPG", &results)?;
    Ok(results)
}

fn evaluate_all(
    agent: &str,
    mut policy: impl FnMut() -> Result<Box<dyn Policy>>,
) -> Result<Vec<LapResult>> {
    THESIS_TRACKS
        .iter()
        .map(|name| {
            let track = Track::builtin(name)?;
            Ok(evaluation_lap(agent, &track, policy()?.as_mut())?)
        })
        .collect()
}

fn finish(dir: &mut RunDir, label: &str, results: &[LapResult]) -> Result<()> {
    laptimes::write(dir.path(), results)
        .with_context(|| format!("cannot write the lap times in {}", dir.path().display()))?;
    let rows = EpisodeLog::read(&dir.file("episodes.csv"))?;
    let curve = Curve {
        label: label.to_owned(),
        rewards: rows.iter().map(|r| r.episode_return).collect(),
        marks: vec![],
    };
    learning_curves(
        &dir.file("learning-curve.png"),
        &format!("{label} on e-track-2"),
        &[curve],
    )
    .map_err(|e| anyhow::anyhow!("cannot draw the learning curve: {e}"))?;
    dir.finish()?;
    print!("{}", laptimes::markdown_table(results));
    Ok(())
}
