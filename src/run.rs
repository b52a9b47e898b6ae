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
use crate::progress::TrainingProgress;
use crate::run_dir::RunDir;
use crate::saved_agent::{Pick, SavedAgent, run_label};
use crate::server_pool::set_links;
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
    /// Run directory (default: runs/<algorithm>-seed<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in --out from its last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Train against an SCR server (`udp://HOST:PORT`: real TORCS with scr_server, or
    /// `erl-racing serve`) instead of the embedded simulator, from the server's own track
    /// and start. Repeat for a pool of servers: NEAT races one genome per server at a
    /// time; DDPG uses the first (docs/torcs.md). Default: embedded.
    #[arg(long)]
    pub link: Vec<LinkSpec>,
    /// The track: the embedded simulator's (default e-track-2), or the one the SCR
    /// server races, which the run records (required with --link udp://…).
    #[arg(long)]
    pub track: Option<String>,
    /// Start each SCR server's process with this command line (e.g. `"torcs -r
    /// ~/races/race-{port}.xml -nofuel"`; `{port}` is the server's port), and start it
    /// again when it exited (docs/torcs.md).
    #[arg(long, requires = "link")]
    pub torcs_command: Option<String>,
    /// With --torcs-command: also start a fresh process every N episodes (TORCS grows
    /// with every restart; gym_torcs relaunches every few episodes).
    #[arg(long, requires = "torcs_command")]
    pub torcs_relaunch_every: Option<u32>,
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
            out: None,
            resume: false,
            link: Vec::new(),
            track: None,
            torcs_command: None,
            torcs_relaunch_every: None,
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
    wanted.experiment.episodes = args.episodes;
    set_links(&mut wanted.experiment, args)?;
    let (mut dir, exp) = RunDir::open(args.dir("neat"), "neat", args.seed, wanted, args.resume)?;
    let mut progress = args.progress("NEAT", exp.experiment.episodes, &dir)?;
    crate::train::neat::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir, &exp.experiment.track)
}

/// Trains DDPG (Appendix B) and evaluates its actor, acting without exploration.
pub fn ddpg(args: &RunArgs) -> Result<Trained> {
    let mut wanted = DdpgExperiment::thesis(args.seed);
    wanted.experiment.episodes = args.episodes;
    set_links(&mut wanted.experiment, args)?;
    let (mut dir, exp) = RunDir::open(args.dir("ddpg"), "ddpg", args.seed, wanted, args.resume)?;
    let mut progress = args.progress("DDPG", exp.experiment.episodes, &dir)?;
    crate::train::ddpg::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir, &exp.experiment.track)
}

/// Trains sequential ERL (Appendix C NEAT, conversion, Appendix B DDPG) and evaluates
/// the trained actor.
pub fn erl(args: &RunArgs) -> Result<Trained> {
    let mut wanted = ErlExperiment::thesis(args.seed).with_episodes(args.episodes)?;
    set_links(&mut wanted.experiment, args)?;
    let (mut dir, exp) = RunDir::open(args.dir("erl"), "erl", args.seed, wanted, args.resume)?;
    let mut progress = args.progress("ERL", exp.experiment.episodes, &dir)?;
    crate::train::erl::train(&dir, &exp, |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir, &exp.experiment.track)
}

/// Trains iterative ERL (three rounds of NEAT → DDPG) and evaluates the last actor.
pub fn erl_iterative(args: &RunArgs) -> Result<Trained> {
    let mut wanted = IterativeExperiment::thesis(args.seed).with_episodes(args.episodes);
    set_links(&mut wanted.experiment, args)?;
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
    finish(&mut dir, &exp.experiment.track)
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
    match link {
        LinkSpec::Embedded => THESIS_TRACKS
            .iter()
            .map(|name| {
                let track = Track::builtin(name)?;
                Ok(evaluation_lap(label, &track, agent.policy()?.as_mut())?)
            })
            .collect(),
        LinkSpec::Udp(host_port) => {
            let udp = UdpLink::connect(crate::train::udp_config(host_port)?)?;
            let lap = lap_on(label, track, udp, agent.policy()?.as_mut())
                .with_context(|| format!("evaluation lap against {link}"))?;
            Ok(vec![lap])
        }
    }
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

/// Evaluates the run in `dir`, trained on `track`, and writes its lap times and curve.
fn finish(dir: &mut RunDir, track: &str) -> Result<Trained> {
    let laps = evaluate_run(dir.path(), Pick::Best, &LinkSpec::Embedded, "")?;
    laptimes::write(dir.path(), &laps)
        .with_context(|| format!("cannot write the lap times in {}", dir.path().display()))?;
    let label = run_label(dir.path())?;
    learning_curves(
        &dir.file("learning-curve.png"),
        &format!("{label} on {track}"),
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
