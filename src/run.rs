//! One experiment end to end, as the examples and `erl-racing train` run it: open the run
//! directory, train with progress, evaluate the saved agent on the thesis's tracks, write
//! the lap-time table and the learning curve. [`compare`] runs all four learners.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use indicatif::MultiProgress;
use scr_env::UdpLink;
use scr_sim::track::Track;

use crate::episode_log::{EpisodeLog, EpisodeRecord};
use crate::evaluate::{THESIS_TRACKS, bot_lap, evaluation_lap, lap_on};
use crate::laptimes::{self, LapResult};
use crate::link::LinkSpec;
use crate::plot::{Curve, learning_curves};
use crate::progress::{Stage, TrainingProgress};
use crate::run_dir::RunDir;
use crate::saved_agent::{Pick, SavedAgent, run_label};
use crate::task::TaskPreset;
use crate::train::ddpg::DdpgExperiment;
use crate::train::erl::ErlExperiment;
use crate::train::iterative::IterativeExperiment;
use crate::train::neat::NeatExperiment;

/// The flags every training run takes; the defaults are the thesis's.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Training episodes (the thesis: 2500 for every learner).
    #[arg(long, default_value_t = 2500)]
    pub episodes: u64,
    /// Master seed: the same seed gives the same run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The task: `laps` (episodes that hold a lap, grid starts, scaled DDPG rewards, a
    /// step budget and a collapse guard) or `thesis-text` (the thesis's text literally:
    /// 1000-step episodes from random starts at rest). docs/reproducing.md says why.
    #[arg(long, value_enum, default_value_t = TaskPreset::Laps)]
    pub task: TaskPreset,
    /// Run directory (default: runs/<algorithm>-seed<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in --out from its last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Train against an SCR server (`udp://HOST:PORT`: real TORCS with scr_server, or
    /// `erl-racing serve`) instead of the embedded simulator; episodes then run one at a
    /// time, from the server's own track and start.
    #[arg(long, default_value = "embedded")]
    pub link: LinkSpec,
    /// Log a line every 50 episodes instead of drawing a progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Where progress bars are drawn (several runs at once share one).
    #[arg(skip)]
    pub bars: MultiProgress,
}

impl RunArgs {
    /// The thesis's defaults with `seed`, as the command line gives them.
    pub fn thesis(seed: u64) -> Self {
        Self {
            episodes: 2500,
            seed,
            task: TaskPreset::Laps,
            out: None,
            resume: false,
            link: LinkSpec::Embedded,
            quiet: false,
            bars: MultiProgress::new(),
        }
    }

    fn dir(&self, algorithm: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("runs/{algorithm}-seed{}", self.seed)))
    }

    fn progress(&self, label: &str, episodes: u64, dir: &RunDir) -> Result<TrainingProgress> {
        Ok(TrainingProgress::new(
            &self.bars,
            label,
            episodes,
            dir.episode_log()?.len(),
            self.quiet,
        ))
    }
}

/// What a finished training run leaves: its directory and its evaluation.
#[derive(Debug, Clone)]
pub struct Trained {
    /// The run directory.
    pub dir: PathBuf,
    /// The evaluation laps (thesis tracks on the embedded simulator).
    pub laps: Vec<LapResult>,
}

/// Trains NEAT (Appendix A) and evaluates its best genome.
pub fn neat(args: &RunArgs) -> Result<Trained> {
    let mut wanted = NeatExperiment::thesis(args.seed);
    wanted.experiment.set_task(args.task);
    wanted.neat_ini = args.task.neat_ini(&wanted.neat_ini);
    wanted.experiment.episodes = args.episodes;
    wanted.experiment.link = args.link.clone();
    let (mut dir, exp) = RunDir::open(args.dir("neat"), "neat", args.seed, wanted, args.resume)?;
    let mut progress = args.progress("NEAT", exp.experiment.episodes, &dir)?;
    crate::train::neat::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir)
}

/// Trains DDPG (Appendix B) and evaluates its actor, acting without exploration.
pub fn ddpg(args: &RunArgs) -> Result<Trained> {
    let mut wanted = DdpgExperiment::thesis(args.seed);
    wanted.experiment.set_task(args.task);
    wanted.experiment.episodes = args.episodes;
    wanted.experiment.link = args.link.clone();
    let (mut dir, exp) = RunDir::open(args.dir("ddpg"), "ddpg", args.seed, wanted, args.resume)?;
    let mut progress = args.progress("DDPG", exp.experiment.episodes, &dir)?;
    crate::train::ddpg::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir)
}

/// Trains sequential ERL (Appendix C NEAT, conversion, Appendix B DDPG) and evaluates
/// the trained actor.
pub fn erl(args: &RunArgs) -> Result<Trained> {
    let mut wanted = ErlExperiment::thesis(args.seed).with_episodes(args.episodes)?;
    wanted.experiment.set_task(args.task);
    wanted.neat_ini = args.task.neat_ini(&wanted.neat_ini);
    wanted.experiment.link = args.link.clone();
    let (mut dir, exp) = RunDir::open(args.dir("erl"), "erl", args.seed, wanted, args.resume)?;
    let neat_episodes = exp.neat_stage()?.experiment.episodes;
    let stages = vec![
        Stage::new("neat", "NEAT", neat_episodes),
        Stage::new(
            "ddpg",
            "DDPG",
            exp.experiment.episodes.saturating_sub(neat_episodes),
        ),
    ];
    let mut progress = args
        .progress("ERL", exp.experiment.episodes, &dir)?
        .with_stages(stages);
    crate::train::erl::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir)
}

/// Trains iterative ERL (three rounds of NEAT → DDPG) and evaluates the last actor.
pub fn erl_iterative(args: &RunArgs) -> Result<Trained> {
    let mut wanted = IterativeExperiment::thesis(args.seed).with_episodes(args.episodes);
    wanted.experiment.set_task(args.task);
    wanted.neat_ini = args.task.neat_ini(&wanted.neat_ini);
    wanted.experiment.link = args.link.clone();
    let (mut dir, exp) = RunDir::open(
        args.dir("erl-iterative"),
        "erl-iterative",
        args.seed,
        wanted,
        args.resume,
    )?;
    let mut progress = args.progress("ERL-i", exp.experiment.episodes, &dir)?;
    crate::train::iterative::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir)
}

/// Evaluates the agent `pick` names of the run in `run`: on the embedded simulator, one
/// lap of each of the thesis's tracks; over UDP, one lap of the server's track (named
/// `track` in the table).
pub fn evaluate_run(
    run: &Path,
    pick: Pick,
    link: &LinkSpec,
    track: &str,
) -> Result<Vec<LapResult>> {
    let agent = SavedAgent::open_pick(run, pick)?;
    let label = agent.label();
    let driver = laptimes::driver(run, pick)?;
    let laps: Vec<LapResult> = match link {
        LinkSpec::Embedded => THESIS_TRACKS
            .iter()
            .map(|name| {
                let track = Track::builtin(name)?;
                Ok(evaluation_lap(label, &track, agent.policy()?.as_mut())?)
            })
            .collect::<Result<_>>()?,
        LinkSpec::Udp(host_port) => {
            let udp = UdpLink::connect(crate::train::udp_config(host_port)?)?;
            let lap = lap_on(label, track, udp, agent.policy()?.as_mut())
                .with_context(|| format!("evaluation lap against {link}"))?;
            vec![lap]
        }
    };
    Ok(laps
        .into_iter()
        .map(|l| l.driven_by(driver.clone()))
        .collect())
}

/// The curve of the run in `dir`: its `episodes.csv`, a mark where the phase changes and
/// a dot for each finished selection lap.
pub fn run_curve(label: &str, dir: &Path) -> Result<Curve> {
    let rows = EpisodeLog::read(&dir.join("episodes.csv"))?;
    let mut curve = curve(label, &rows);
    curve.laps = crate::selection::finished_laps(dir)?
        .into_iter()
        .map(|(episode, seconds)| (episode as usize, seconds))
        .collect();
    Ok(curve)
}

/// The curve of a run's `episodes.csv`, with a mark where the phase changes.
pub fn curve(label: &str, rows: &[EpisodeRecord]) -> Curve {
    let marks = rows
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].phase != w[1].phase)
        .map(|(i, w)| (i + 1, format!("{} → {}", w[0].phase, w[1].phase)))
        .collect();
    Curve {
        label: label.to_owned(),
        rewards: rows.iter().map(|r| r.episode_return).collect(),
        marks,
        laps: Vec::new(),
    }
}

fn finish(dir: &mut RunDir) -> Result<Trained> {
    let laps = evaluate_run(dir.path(), Pick::Best, &LinkSpec::Embedded, "")?;
    laptimes::write(dir.path(), &laps)
        .with_context(|| format!("cannot write the lap times in {}", dir.path().display()))?;
    let label = run_label(dir.path())?;
    learning_curves(
        &dir.file("learning-curve.png"),
        &format!("{label} on e-track-2"),
        &[run_curve(&label, dir.path())?],
    )
    .map_err(|e| anyhow::anyhow!("cannot draw the learning curve: {e}"))?;
    dir.finish()?;
    Ok(Trained {
        dir: dir.path().to_owned(),
        laps,
    })
}

/// The thesis's whole comparison (§4, Table 5, Figure 23) plus iterative ERL: the four
/// learners trained side by side (threads; NEAT also races its genomes in parallel) in
/// `<out>/<algorithm>`, the reference bot, one lap per agent and track, the curves on
/// one chart. Writes `<out>/laptimes.md`, `laptimes.csv`, `learning-curves.png`.
pub fn compare(args: &RunArgs) -> Result<Vec<LapResult>> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("runs/compare-seed{}", args.seed)));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    type Learner = fn(&RunArgs) -> Result<Trained>;
    let learners: [(&str, Learner); 4] = [
        ("neat", neat),
        ("ddpg", ddpg),
        ("erl", erl),
        ("erl-iterative", erl_iterative),
    ];
    let trained: Vec<Result<Trained>> = std::thread::scope(|scope| {
        let handles: Vec<_> = learners
            .iter()
            .map(|&(name, learner)| {
                let mut args = args.clone();
                args.out = Some(out.join(name));
                scope.spawn(move || learner(&args).with_context(|| format!("the {name} run")))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("a run panicked")))
            })
            .collect()
    });
    let trained = trained.into_iter().collect::<Result<Vec<_>>>()?;
    let mut laps: Vec<LapResult> = Vec::new();
    for name in THESIS_TRACKS {
        laps.push(bot_lap(&Track::builtin(name)?));
    }
    let mut curves = Vec::new();
    for run in &trained {
        laps.extend(run.laps.iter().cloned());
        curves.push(run_curve(&run_label(&run.dir)?, &run.dir)?);
    }
    laptimes::write(&out, &laps)?;
    learning_curves(
        &out.join("learning-curves.png"),
        "NEAT, DDPG, ERL and iterative ERL on e-track-2",
        &curves,
    )
    .map_err(|e| anyhow::anyhow!("cannot draw the learning curves: {e}"))?;
    Ok(laps)
}

/// The learners a study (`compare --seeds`) can train, by their `--learners` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LearnerKind {
    /// NEAT (Appendix A).
    Neat,
    /// DDPG (Appendix B).
    Ddpg,
    /// Sequential ERL (Appendix C, then B).
    Erl,
    /// Iterative ERL (rounds of NEAT → DDPG).
    ErlIterative,
}

impl LearnerKind {
    /// The name of its run directories (`<name>-seed<S>`).
    pub fn name(self) -> &'static str {
        match self {
            LearnerKind::Neat => "neat",
            LearnerKind::Ddpg => "ddpg",
            LearnerKind::Erl => "erl",
            LearnerKind::ErlIterative => "erl-iterative",
        }
    }

    /// Trains it with `args`.
    pub fn train(self, args: &RunArgs) -> Result<Trained> {
        match self {
            LearnerKind::Neat => neat(args),
            LearnerKind::Ddpg => ddpg(args),
            LearnerKind::Erl => erl(args),
            LearnerKind::ErlIterative => erl_iterative(args),
        }
    }
}

/// Many seeds of several learners: each `(learner, seed)` trained in
/// `<out>/<learner>-seed<S>` (`out` defaults to `runs/study`), `jobs` runs at a time. A run
/// directory that holds a finished run is read, not trained again, and an unfinished one
/// is resumed, so an interrupted study continues where it stopped. Writes
/// `<out>/aggregate.md` and `aggregate.csv` ([`crate::study`]) over the runs that
/// finished, with the bot's laps beside them, and returns the rows.
pub fn study(
    args: &RunArgs,
    seeds: &[u64],
    learners: &[LearnerKind],
    jobs: usize,
) -> Result<Vec<crate::study::AggregateRow>> {
    use crate::study::{SeedRun, aggregate, run_in_parallel};
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs/study"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let work: Vec<(LearnerKind, u64)> = seeds
        .iter()
        .flat_map(|&s| learners.iter().map(move |&l| (l, s)))
        .collect();
    let results = run_in_parallel(work, jobs, |(learner, seed)| -> Result<SeedRun> {
        let dir = out.join(format!("{}-seed{seed}", learner.name()));
        let manifest = dir.join("manifest.toml");
        let finished = manifest.exists()
            && RunDir::read::<toml::Value>(&dir).is_ok_and(|(m, _)| m.finished.is_some());
        if !finished {
            let mut run = args.clone();
            run.seed = seed;
            run.out = Some(dir.clone());
            run.resume = manifest.exists();
            learner
                .train(&run)
                .with_context(|| format!("the {} run of seed {seed}", learner.name()))?;
        }
        Ok(SeedRun {
            learner: run_label(&dir)?,
            seed,
            dir,
        })
    });
    let mut runs = Vec::new();
    for result in results {
        match result {
            Ok(run) => runs.push(run),
            Err(e) => eprintln!("erl-racing: {e:#}"),
        }
    }
    if runs.is_empty() {
        anyhow::bail!("no run of the study finished");
    }
    let mut rows = aggregate(&runs)?;
    for name in THESIS_TRACKS {
        let bot = bot_lap(&Track::builtin(name)?);
        rows.push(crate::study::AggregateRow {
            learner: bot.agent.clone(),
            track: bot.track.clone(),
            seeds: 1,
            finished: usize::from(bot.lap_time_s.is_some()),
            median_s: bot.lap_time_s,
            best_s: bot.lap_time_s,
            q1_s: bot.lap_time_s,
            q3_s: bot.lap_time_s,
            first_lap_episode: None,
            seeds_with_selection_lap: 0,
            wall_clock_s: None,
        });
    }
    crate::study::write(&out, &rows)?;
    // The learning curves of each learner's seeds as a mean and a band; a plot that fails
    // is a warning, the aggregate is written already.
    let mut learners: Vec<crate::plot::SeedCurves> = Vec::new();
    for run in &runs {
        let curve = run_curve(&run.learner, &run.dir)?;
        match learners.iter_mut().find(|l| l.label == run.learner) {
            Some(l) => l.seeds.push(curve.rewards),
            None => learners.push(crate::plot::SeedCurves {
                label: run.learner.clone(),
                seeds: vec![curve.rewards],
                marks: curve.marks,
            }),
        }
    }
    let path = out.join("learning-curves.png");
    let title = format!("{} seeds, mean and range", seeds.len());
    if let Err(e) = crate::plot::seed_bands(&path, &title, &learners, crate::plot::Band::MinMax) {
        eprintln!("erl-racing: warning: cannot draw {}: {e}", path.display());
    }
    Ok(rows)
}
