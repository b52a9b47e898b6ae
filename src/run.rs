//! One experiment end to end, as the examples and `erl-racing train` run it: open the run
//! directory, train with progress, evaluate the saved agent on the thesis's tracks, write
//! the lap-time table and the learning curve. [`compare`] runs all four learners.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use indicatif::MultiProgress;
use scr_env::UdpLink;

use crate::episode_log::{EpisodeLog, EpisodeRecord};
use crate::evaluate::{THESIS_TRACKS, bot_lap, evaluation_lap, lap_on};
use crate::laptimes::{self, LapResult};
use crate::link::LinkSpec;
use crate::plot::{Curve, learning_curves};
use crate::progress::TrainingProgress;
use crate::run_dir::{RunDir, files};
use crate::saved_agent::{Pick, SavedAgent, driver, run_label, stored_experiment};
use crate::task::TaskPreset;
use crate::train::ddpg::DdpgExperiment;
use crate::train::erl::ErlExperiment;
use crate::train::iterative::IterativeExperiment;
use crate::train::learner::{Algorithm, Learner, Setting};
use crate::train::neat::NeatExperiment;

/// The flags every training run takes; the defaults are the thesis's. A flag left out
/// takes the run's stored value on `--resume` and the thesis's default otherwise; a flag
/// given with `--resume` must agree with `config.toml`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RunArgs {
    /// Training episodes [default: 2500, the thesis's for every learner; ERL keeps the
    /// thesis's 900 : 1600 split of NEAT and DDPG].
    #[arg(long)]
    pub episodes: Option<u64>,
    /// Master seed: the same seed gives the same run [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// The task: `laps` (episodes that hold a lap, grid starts, scaled DDPG rewards, a
    /// step budget and a collapse guard) or `thesis-text` (the thesis's text literally:
    /// 1000-step episodes from random starts at rest). docs/reproducing.md says why
    /// [default: laps].
    #[arg(long, value_enum)]
    pub task: Option<TaskPreset>,
    /// Run directory (default: runs/<algorithm>-seed<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in --out from its last checkpoint, with its stored config.
    #[arg(long)]
    pub resume: bool,
    /// Train against an SCR server (`udp://HOST:PORT`: real TORCS with scr_server, or
    /// `erl-racing serve`) instead of the embedded simulator, from the server's own track
    /// and start; name that track with --track. Repeat for a pool of servers: NEAT races
    /// a generation across them, one genome per server at a time; DDPG uses the first
    /// [default: embedded].
    #[arg(long)]
    pub link: Vec<LinkSpec>,
    /// Start the process behind each SCR server with this command line (split as a shell
    /// splits words; `{port}` becomes the server's port), e.g. a TORCS with the SCR patch
    /// (docs/torcs.md).
    #[arg(long, value_name = "COMMAND")]
    pub torcs_command: Option<String>,
    /// With --torcs-command: start a fresh process every this many episodes, as
    /// gym_torcs does for TORCS's memory leak [default: only when it exited].
    #[arg(long, value_name = "EPISODES", requires = "torcs_command")]
    pub torcs_relaunch_every: Option<u32>,
    /// The training track: a built-in name, a TORCS track XML file or the JSON
    /// `import-track` writes [default: e-track-2, the thesis's].
    #[arg(long, value_name = "TRACK")]
    pub track: Option<String>,
    /// A track of the evaluation laps after training, named as --track; repeat for
    /// several [default: e-track-2, e-track-5, alpine-1, forza, the thesis's].
    #[arg(long = "eval-track", value_name = "TRACK")]
    pub eval_tracks: Vec<String>,
    /// Start the episodes away from the grid under way, at a random share of the
    /// reference bot's speed there, instead of at rest (laps only; beyond the thesis,
    /// docs/tasks.md).
    #[arg(long)]
    pub rolling_starts: bool,
    /// Hold each action for this many 20-ms ticks, for every learner and for the
    /// agent's laps (the thesis's text decides every tick; docs/tasks.md) [default: the
    /// task's, 5 for laps, 1 for thesis-text].
    #[arg(long, value_name = "TICKS")]
    pub action_repeat: Option<u32>,
    /// The automatic gearbox: `championship` (the SCR championship's SimpleDriver, up at
    /// 5000-7000 rpm) or `limiter` (up just under the limiter, as the reference bot
    /// shifts; beyond the thesis, which names no shift points; docs/tasks.md), for
    /// training and for the agent's laps [default: championship].
    #[arg(long, value_enum, value_name = "GEARBOX")]
    pub gearbox: Option<crate::gearbox::Gearbox>,
    /// DDPG updates per environment step, for the DDPG stages (beyond the thesis, which
    /// makes one; with --action-repeat K, K keeps its updates per tick; docs/tasks.md)
    /// [default: 1].
    #[arg(long, value_name = "N")]
    pub updates_per_step: Option<u32>,
    /// TD3's update in the DDPG stages: a second critic whose smaller target is taken,
    /// smoothed target actions, the actor moved every second update (Fujimoto et al.
    /// 2018, the paper's values; beyond the thesis, whose DDPG has none; docs/ddpg.md)
    /// [default: off].
    #[arg(long)]
    pub td3: bool,
    /// DDPG updates at the start of each DDPG stage that train the critic alone, the actor
    /// held as it started (beyond the thesis; for ERL, the evolved genome waits for a
    /// critic that can judge it; docs/tasks.md) [default: 0].
    #[arg(long, value_name = "UPDATES")]
    pub critic_warmup: Option<u64>,
    /// Ticks each DDPG stage may drive per episode of its count: a stage of E episodes
    /// ends after E × TICKS ticks if its episodes have not ended it (ddpg, erl,
    /// erl-iterative; docs/tasks.md) [default: the task's, 1060 for laps, no limit for
    /// thesis-text].
    #[arg(long, value_name = "TICKS")]
    pub ddpg_ticks_per_episode: Option<u64>,
    /// Episodes the reference bot drives before each DDPG stage, from the task's starts;
    /// the stage samples their transitions beside its own replay buffer, never
    /// overwriting them (DDPG from demonstrations; ddpg, erl, erl-iterative; beyond the
    /// thesis, docs/tasks.md) [default: 0].
    #[arg(long, value_name = "EPISODES")]
    pub demonstrations: Option<u64>,
    /// With --demonstrations: the actor also regresses on the bot's actions where the
    /// critic rates them above its own (Q-filtered behaviour cloning), weighted by
    /// TD3+BC's ALPHA (2.5 in its paper; smaller clones more) [default: no cloning].
    #[arg(long, value_name = "ALPHA")]
    pub clone_demonstrations: Option<f32>,
    /// With --demonstrations: σ of Ornstein–Uhlenbeck noise (Appendix B's θ) on the bot's
    /// actions, so that its episodes show recoveries from where a learner strays
    /// [default: none].
    #[arg(long, value_name = "SIGMA")]
    pub demonstration_noise: Option<f32>,
    /// Hidden layers of new nodes added to the genome ERL hands to DDPG, as widths, e.g.
    /// 150,300 (the thesis's DDPG actor); their weights into the outputs start at 0, so
    /// the actor starts as the evolved policy, with DDPG's capacity (beyond the thesis;
    /// docs/tasks.md) [default: none].
    #[arg(long, value_name = "WIDTHS", value_delimiter = ',')]
    pub widen_actor: Option<Vec<usize>>,
    /// Steps an episode may last at most [default: the task's, 8000 for laps, 1000 for
    /// thesis-text].
    #[arg(long, value_name = "STEPS")]
    pub max_steps: Option<u32>,
    /// NEAT config in neat-python's INI format (neat, erl, erl-iterative) [default: the
    /// thesis's Appendix A, or C for ERL, crates/neat-core/configs/].
    #[arg(long, value_name = "FILE.ini")]
    pub neat_config: Option<PathBuf>,
    /// DDPG hyperparameters as TOML, any subset of the `[ddpg]` keys a run's config.toml
    /// lists, bare or under `[ddpg]` (ddpg, erl, erl-iterative); the others keep Appendix
    /// B's values; `action_gradient = "Inverted"` opts into inverting gradients.
    #[arg(long, value_name = "FILE.toml")]
    pub ddpg_config: Option<PathBuf>,
    /// Log a line every 50 episodes instead of drawing a progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Where progress bars are drawn (several runs at once share one).
    #[arg(skip)]
    pub bars: MultiProgress,
}

/// The seed a run takes when `--seed` is not given.
pub const DEFAULT_SEED: u64 = 1;

/// The task a new run takes when `--task` is not given.
pub const DEFAULT_TASK: TaskPreset = TaskPreset::Laps;

impl RunArgs {
    /// The thesis's defaults with `seed`, as the command line gives them.
    pub fn thesis(seed: u64) -> Self {
        Self {
            seed: Some(seed),
            ..Self::default()
        }
    }

    /// The master seed.
    pub fn seed(&self) -> u64 {
        self.seed.unwrap_or(DEFAULT_SEED)
    }

    /// The evaluation tracks given, or the thesis's four.
    fn eval_tracks(&self) -> Vec<String> {
        if self.eval_tracks.is_empty() {
            THESIS_TRACKS.map(str::to_owned).to_vec()
        } else {
            self.eval_tracks.clone()
        }
    }

    /// The training track given, or the thesis's.
    fn track(&self) -> &str {
        self.track.as_deref().unwrap_or(THESIS_TRACKS[0])
    }

    /// The settings given on the command line, each with its flag as typed: the one list
    /// a new config flag joins.
    pub fn settings(&self) -> Result<Vec<(String, Setting)>> {
        let mut given = Vec::new();
        // The task first: it sets the environment the other settings may refine.
        if let Some(task) = self.task {
            given.push((format!("--task {}", task.name()), Setting::Task(task)));
        }
        if let Some(path) = &self.neat_config {
            let ini = std::fs::read_to_string(path)
                .with_context(|| format!("--neat-config {}", path.display()))?;
            neat_core::Config::from_str(&ini)
                .with_context(|| format!("--neat-config {}", path.display()))?;
            given.push((
                format!("--neat-config {}", path.display()),
                Setting::NeatIni(ini),
            ));
        }
        if let Some(path) = &self.ddpg_config {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("--ddpg-config {}", path.display()))?;
            let mut table: toml::Table = text
                .parse()
                .with_context(|| format!("--ddpg-config {}", path.display()))?;
            // The keys as they stand in a run's config.toml, under `[ddpg]`, or bare.
            if let (1, Some(toml::Value::Table(ddpg))) = (table.len(), table.get("ddpg")) {
                table = ddpg.clone();
            }
            given.push((
                format!("--ddpg-config {}", path.display()),
                Setting::Ddpg(table),
            ));
        }
        if let Some(track) = &self.track {
            given.push((format!("--track {track}"), Setting::Track(track.clone())));
        }
        if !self.eval_tracks.is_empty() {
            let flags: Vec<String> = self
                .eval_tracks
                .iter()
                .map(|t| format!("--eval-track {t}"))
                .collect();
            given.push((
                flags.join(" "),
                Setting::EvalTracks(self.eval_tracks.clone()),
            ));
        }
        if let Some(ticks) = self.action_repeat {
            given.push((
                format!("--action-repeat {ticks}"),
                Setting::ActionRepeat(ticks),
            ));
        }
        if let Some(gearbox) = self.gearbox {
            given.push((
                format!("--gearbox {}", gearbox.name()),
                Setting::Gearbox(gearbox),
            ));
        }
        if let Some(updates) = self.updates_per_step {
            given.push((
                format!("--updates-per-step {updates}"),
                Setting::UpdatesPerStep(updates),
            ));
        }
        if self.td3 {
            given.push(("--td3".to_owned(), Setting::Td3));
        }
        if let Some(updates) = self.critic_warmup {
            given.push((
                format!("--critic-warmup {updates}"),
                Setting::CriticWarmup(updates),
            ));
        }
        if let Some(ticks) = self.ddpg_ticks_per_episode {
            given.push((
                format!("--ddpg-ticks-per-episode {ticks}"),
                Setting::DdpgTicksPerEpisode(ticks),
            ));
        }
        if let Some(episodes) = self.demonstrations {
            given.push((
                format!("--demonstrations {episodes}"),
                Setting::Demonstrations(episodes),
            ));
        }
        if let Some(alpha) = self.clone_demonstrations {
            given.push((
                format!("--clone-demonstrations {alpha}"),
                Setting::CloneDemonstrations(alpha),
            ));
        }
        if let Some(sigma) = self.demonstration_noise {
            given.push((
                format!("--demonstration-noise {sigma}"),
                Setting::DemonstrationNoise(sigma),
            ));
        }
        if let Some(widths) = &self.widen_actor {
            let shown: Vec<String> = widths.iter().map(usize::to_string).collect();
            given.push((
                format!("--widen-actor {}", shown.join(",")),
                Setting::WidenActor(widths.clone()),
            ));
        }
        if self.rolling_starts {
            given.push(("--rolling-starts".to_owned(), Setting::RollingStarts));
        }
        if let Some(steps) = self.max_steps {
            given.push((format!("--max-steps {steps}"), Setting::MaxSteps(steps)));
        }
        if let Some(episodes) = self.episodes {
            given.push((
                format!("--episodes {episodes}"),
                Setting::Episodes(episodes),
            ));
        }
        if !self.link.is_empty() {
            let udp = self.link.iter().any(|l| matches!(l, LinkSpec::Udp(_)));
            if udp && self.track.is_none() && !self.resume {
                bail!(
                    "training against {}: say which track the server races with --track \
                     NAME (the run records it; selection laps drive it on the embedded \
                     simulator)",
                    self.link[0]
                );
            }
            let flags: Vec<String> = self.link.iter().map(|l| format!("--link {l}")).collect();
            given.push((flags.join(" "), Setting::Links(self.link.clone())));
        }
        if let Some(line) = &self.torcs_command {
            let torcs = crate::server_pool::TorcsCommand {
                line: line.clone(),
                relaunch_every: self.torcs_relaunch_every,
            };
            given.push((format!("--torcs-command {line}"), Setting::Torcs(torcs)));
        }
        Ok(given)
    }

    fn dir(&self, algorithm: Algorithm) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            PathBuf::from(format!("runs/{}-seed{}", algorithm.name(), self.seed()))
        })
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

    /// The experiment to run in `path`: the thesis's with the flags given, or on
    /// `--resume` the stored one, which the flags given must agree with.
    fn experiment<L: Learner>(&self, path: &Path) -> Result<L> {
        if !self.resume {
            let mut exp = L::thesis(self.seed());
            if self.task.is_none() {
                exp.apply(&Setting::Task(DEFAULT_TASK))?;
            }
            for (flag, setting) in self.settings()? {
                exp.apply(&setting).with_context(|| flag.clone())?;
            }
            return Ok(exp);
        }
        let (manifest, stored): (_, toml::Value) = RunDir::read(path)?;
        if manifest.algorithm != L::ALGORITHM.name() {
            bail!(
                "{} holds a {} run (manifest.toml), not {}; resume it with `train {}`",
                path.display(),
                manifest.algorithm,
                L::ALGORITHM.name(),
                manifest.algorithm
            );
        }
        let stored: L = stored
            .try_into()
            .with_context(|| format!("{}", path.join(files::CONFIG).display()))?;
        let mut contradicting = Vec::new();
        if let Some(seed) = self.seed
            && seed != manifest.seed
        {
            contradicting.push(format!("--seed {seed} (the run's is {})", manifest.seed));
        }
        // A `laps` run written before the DDPG budget was recorded holds 530 ticks per
        // episode without saying so: a flag naming that value agrees with it.
        let mut effective = stored.clone();
        if effective.ddpg_mut().is_some() {
            let exp = effective.experiment_mut();
            exp.ddpg_ticks_per_episode = exp.ddpg_ticks();
        }
        for (flag, setting) in self.settings()? {
            let mut changed = effective.clone();
            if changed.apply(&setting).is_err() || changed != effective {
                contradicting.push(flag);
            }
        }
        if !contradicting.is_empty() {
            bail!(
                "{}: {} contradict{} the stored run; resume without {}",
                path.join(files::CONFIG).display(),
                contradicting.join(", "),
                if contradicting.len() == 1 { "s" } else { "" },
                if contradicting.len() == 1 {
                    "it"
                } else {
                    "them"
                },
            );
        }
        Ok(stored)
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

/// Trains the learner `L` with `args` in its run directory, then evaluates the saved
/// agent (DDPG and ERL acting without exploration) and writes the lap times and the
/// learning curve.
pub fn train<L: Learner>(args: &RunArgs) -> Result<Trained> {
    let algorithm = L::ALGORITHM;
    let path = args.dir(algorithm);
    let wanted: L = args.experiment(&path)?;
    let seed = wanted.experiment().seed;
    let (mut dir, exp) = RunDir::open(&path, algorithm.name(), seed, wanted, args.resume)?;
    let mut progress = args
        .progress(algorithm.label(), exp.experiment().episodes, &dir)?
        .with_stages(exp.stages()?);
    exp.train(&dir, &mut |row| progress.episode(row))?;
    progress.finish();
    finish(&mut dir)
}

/// Checks the settings of a run of `algorithm` with `args` without starting it.
fn check(algorithm: Algorithm, args: &RunArgs) -> Result<()> {
    let path = args.dir(algorithm);
    match algorithm {
        Algorithm::Neat => args.experiment::<NeatExperiment>(&path).map(drop),
        Algorithm::Ddpg => args.experiment::<DdpgExperiment>(&path).map(drop),
        Algorithm::Erl => args.experiment::<ErlExperiment>(&path).map(drop),
        Algorithm::ErlIterative => args.experiment::<IterativeExperiment>(&path).map(drop),
    }
}

/// Trains `algorithm` ([`train`] of its experiment type).
pub fn train_algorithm(algorithm: Algorithm, args: &RunArgs) -> Result<Trained> {
    match algorithm {
        Algorithm::Neat => train::<NeatExperiment>(args),
        Algorithm::Ddpg => train::<DdpgExperiment>(args),
        Algorithm::Erl => train::<ErlExperiment>(args),
        Algorithm::ErlIterative => train::<IterativeExperiment>(args),
    }
}

/// Evaluates the agent `pick` names of the run in `run`: on the embedded simulator, one
/// lap of each of the run's evaluation tracks (the thesis's four unless `--eval-track`
/// said otherwise); over UDP, one lap of the server's track (named `track` in the table).
pub fn evaluate_run(
    run: &Path,
    pick: Pick,
    link: &LinkSpec,
    track: &str,
) -> Result<Vec<LapResult>> {
    let agent = SavedAgent::open_pick(run, pick)?;
    let stored = stored_experiment(run)?;
    let label = agent.label();
    let driver = driver(run, pick)?;
    let laps: Vec<LapResult> = match link {
        LinkSpec::Embedded => stored
            .eval_tracks
            .iter()
            .map(|spec| {
                let track = crate::track_source::load(spec)?;
                let mut policy = agent.policy()?;
                Ok(evaluation_lap(label, &track, &stored.env, policy.as_mut())?)
            })
            .collect::<Result<_>>()?,
        LinkSpec::Udp(host_port) => {
            let udp = UdpLink::connect(crate::link::udp_config(host_port)?)?;
            let mut policy = agent.policy()?;
            let lap = lap_on(label, track, udp, &stored.env, policy.as_mut())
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
    let rows = EpisodeLog::read(&dir.join(files::EPISODES))?;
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

/// Evaluates the run's best agent, then writes what must not be lost (the lap table, the
/// manifest's end) before the learning curve, whose failure is only a warning.
fn finish(dir: &mut RunDir) -> Result<Trained> {
    let laps = evaluate_run(dir.path(), Pick::Best, &LinkSpec::Embedded, "")?;
    laptimes::write(dir.path(), &laps)
        .with_context(|| format!("cannot write the lap times in {}", dir.path().display()))?;
    dir.finish()?;
    let label = run_label(dir.path())?;
    let curve = dir.file(files::LEARNING_CURVE);
    let track = crate::track_source::load(&stored_experiment(dir.path())?.track)?;
    let drawn = run_curve(&label, dir.path()).and_then(|c| {
        learning_curves(&curve, &format!("{label} on {}", track.name()), &[c])
            .map_err(|e| anyhow::anyhow!("{e}"))
    });
    if let Err(e) = drawn {
        eprintln!("warning: cannot draw {}: {e:#}", curve.display());
    }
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
        .unwrap_or_else(|| PathBuf::from(format!("runs/compare-seed{}", args.seed())));
    // Every learner's settings are checked before any directory is made or run started.
    for algorithm in Algorithm::ALL {
        let mut args = args.clone();
        args.out = Some(out.join(algorithm.name()));
        check(algorithm, &args).with_context(|| format!("the {} run", algorithm.name()))?;
    }
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let trained: Vec<Result<Trained>> = std::thread::scope(|scope| {
        let handles: Vec<_> = Algorithm::ALL
            .into_iter()
            .map(|algorithm| {
                let mut args = args.clone();
                args.out = Some(out.join(algorithm.name()));
                scope.spawn(move || {
                    train_algorithm(algorithm, &args)
                        .with_context(|| format!("the {} run", algorithm.name()))
                })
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
    for spec in args.eval_tracks() {
        laps.push(bot_lap(&*crate::track_source::load(&spec)?));
    }
    let mut curves = Vec::new();
    for run in &trained {
        laps.extend(run.laps.iter().cloned());
        match run_label(&run.dir).and_then(|label| run_curve(&label, &run.dir)) {
            Ok(curve) => curves.push(curve),
            Err(e) => eprintln!("warning: no curve for {}: {e:#}", run.dir.display()),
        }
    }
    laptimes::write(&out, &laps)?;
    let chart = out.join(files::LEARNING_CURVES);
    let track = crate::track_source::load(args.track())?;
    if let Err(e) = learning_curves(
        &chart,
        &format!("NEAT, DDPG, ERL and iterative ERL on {}", track.name()),
        &curves,
    ) {
        eprintln!("warning: cannot draw {}: {e}", chart.display());
    }
    Ok(laps)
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
    learners: &[Algorithm],
    jobs: usize,
) -> Result<Vec<crate::study::AggregateRow>> {
    use crate::study::{SeedRun, aggregate, run_in_parallel};
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs/study"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let work: Vec<(Algorithm, u64)> = seeds
        .iter()
        .flat_map(|&s| learners.iter().map(move |&l| (l, s)))
        .collect();
    let results = run_in_parallel(work, jobs, |(learner, seed)| -> Result<SeedRun> {
        let dir = out.join(format!("{}-seed{seed}", learner.name()));
        let manifest = dir.join(files::MANIFEST);
        let finished = manifest.exists()
            && RunDir::read::<toml::Value>(&dir).is_ok_and(|(m, _)| m.finished.is_some());
        if !finished {
            let mut run = args.clone();
            run.seed = Some(seed);
            run.out = Some(dir.clone());
            run.resume = manifest.exists();
            train_algorithm(learner, &run)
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
    for spec in args.eval_tracks() {
        let bot = bot_lap(&*crate::track_source::load(&spec)?);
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
    let path = out.join(files::LEARNING_CURVES);
    let title = format!("{} seeds, mean and range", seeds.len());
    if let Err(e) = crate::plot::seed_bands(&path, &title, &learners, crate::plot::Band::MinMax) {
        eprintln!("erl-racing: warning: cannot draw {}: {e}", path.display());
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn config_files_and_max_steps_reach_the_experiment() {
        let tmp = tempfile::tempdir().unwrap();
        let ini = neat_core::config::THESIS_ERL_INI
            .replace("pop_size              = 30", "pop_size              = 20");
        assert_ne!(ini, neat_core::config::THESIS_ERL_INI);
        let args = RunArgs {
            max_steps: Some(300),
            neat_config: Some(write(tmp.path(), "erl.ini", &ini)),
            ddpg_config: Some(write(
                tmp.path(),
                "ddpg.toml",
                "[ddpg]\nbatch_size = 64\ntau = 0.005\naction_gradient = \"Inverted\"\n",
            )),
            ..RunArgs::default()
        };
        let exp: ErlExperiment = args.experiment(&tmp.path().join("run")).unwrap();
        assert_eq!(exp.experiment.env.termination.max_steps, Some(300));
        assert_eq!(exp.neat_ini, ini);
        assert_eq!(exp.generations, 45, "900 NEAT episodes of 20 genomes");
        assert_eq!(exp.ddpg.batch_size, 64);
        assert_eq!(exp.ddpg.tau, 0.005);
        assert_eq!(
            exp.ddpg.action_gradient,
            ddpg_burn::ActionGradient::Inverted
        );
        let thesis = ddpg_burn::DdpgConfig::thesis();
        assert_eq!(exp.ddpg.gamma, thesis.gamma);
        assert_eq!(exp.ddpg.hidden, thesis.hidden);
    }

    #[test]
    fn action_repeat_is_recorded_and_0_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let held: NeatExperiment = RunArgs {
            action_repeat: Some(3),
            ..RunArgs::default()
        }
        .experiment(&tmp.path().join("run"))
        .unwrap();
        assert_eq!(held.experiment.env.action_repeat, 3);
        assert!(
            toml::to_string(&held)
                .unwrap()
                .contains("action_repeat = 3")
        );
        let held_for = |args: RunArgs, dir: &str| -> u32 {
            let exp: NeatExperiment = args.experiment(&tmp.path().join(dir)).unwrap();
            exp.experiment.env.action_repeat
        };
        assert_eq!(held_for(RunArgs::default(), "laps"), 5, "laps holds for 5");
        let per_tick = RunArgs {
            action_repeat: Some(1),
            ..RunArgs::default()
        };
        assert_eq!(held_for(per_tick, "per-tick"), 1);
        let text = RunArgs {
            task: Some(TaskPreset::ThesisText),
            ..RunArgs::default()
        };
        assert_eq!(held_for(text, "text"), 1, "the thesis's text");
        let zero = RunArgs {
            action_repeat: Some(0),
            ..RunArgs::default()
        };
        let err = zero.experiment::<NeatExperiment>(&tmp.path().join("run"));
        assert!(format!("{:#}", err.expect_err("refused")).contains("--action-repeat 0"));
    }

    #[test]
    fn the_gearbox_is_recorded_for_every_task_and_the_championship_one_is_the_default() {
        use crate::gearbox::Gearbox;
        let tmp = tempfile::tempdir().unwrap();
        for task in [TaskPreset::Laps, TaskPreset::ThesisText] {
            let shifted = |gearbox: Option<Gearbox>| -> scr_env::GearShifter {
                let exp: DdpgExperiment = RunArgs {
                    task: Some(task),
                    gearbox,
                    ..RunArgs::default()
                }
                .experiment(&tmp.path().join("run"))
                .unwrap();
                let back: DdpgExperiment = toml::from_str(&toml::to_string(&exp).unwrap()).unwrap();
                back.experiment.env.action.gears
            };
            assert_eq!(shifted(None), scr_env::GearShifter::championship());
            assert_eq!(
                shifted(Some(Gearbox::Championship)),
                scr_env::GearShifter::championship()
            );
            assert_eq!(
                shifted(Some(Gearbox::Limiter)),
                scr_env::GearShifter::at_the_limiter()
            );
        }
    }

    #[test]
    fn updates_per_step_is_recorded_for_ddpg_stages_and_0_or_neat_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let erl: ErlExperiment = RunArgs {
            updates_per_step: Some(5),
            ..RunArgs::default()
        }
        .experiment(&run)
        .unwrap();
        assert_eq!(erl.ddpg.updates_per_step, 5);
        assert!(
            toml::to_string(&erl)
                .unwrap()
                .contains("updates_per_step = 5")
        );
        let plain: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(plain.ddpg.updates_per_step, 1, "the thesis's one update");
        let refusal = |updates: u32, neat: bool| -> String {
            let args = RunArgs {
                updates_per_step: Some(updates),
                ..RunArgs::default()
            };
            let err = if neat {
                args.experiment::<NeatExperiment>(&run).map(drop)
            } else {
                args.experiment::<DdpgExperiment>(&run).map(drop)
            };
            format!("{:#}", err.expect_err("refused"))
        };
        let zero = refusal(0, false);
        assert!(
            zero.contains("--updates-per-step 0") && zero.contains("at least 1 update"),
            "{zero}"
        );
        assert!(refusal(3, true).contains("neat has no DDPG stage"));
    }

    #[test]
    fn demonstrations_are_recorded_for_ddpg_stages_and_refused_for_neat() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let args = RunArgs {
            demonstrations: Some(20),
            ..RunArgs::default()
        };
        let erl: ErlExperiment = args.experiment(&run).unwrap();
        assert_eq!(erl.experiment.demonstrations, 20);
        let stored = toml::to_string(&erl).unwrap();
        assert!(stored.contains("demonstrations = 20"), "{stored}");
        let back: ErlExperiment = toml::from_str(&stored).unwrap();
        assert_eq!(back, erl);
        let plain: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(
            plain.experiment.demonstrations, 0,
            "the thesis's DDPG has none"
        );
        assert!(!toml::to_string(&plain).unwrap().contains("demonstrations"));
        let neat = args.experiment::<NeatExperiment>(&run).map(drop);
        let err = format!("{:#}", neat.expect_err("refused"));
        assert!(
            err.contains("--demonstrations") && err.contains("neat has no DDPG stage"),
            "{err}"
        );
        let cloning = RunArgs {
            clone_demonstrations: Some(2.5),
            ..args.clone()
        };
        let ddpg: DdpgExperiment = RunArgs {
            demonstration_noise: Some(0.1),
            ..cloning.clone()
        }
        .experiment(&run)
        .unwrap();
        assert_eq!(ddpg.experiment.demonstration_cloning, Some(2.5));
        assert_eq!(ddpg.experiment.demonstration_noise, Some(0.1));
        assert!(
            toml::to_string(&ddpg)
                .unwrap()
                .contains("demonstration_cloning = 2.5")
        );
        for (bad, why) in [
            (
                RunArgs {
                    clone_demonstrations: Some(2.5),
                    ..RunArgs::default()
                },
                "add --demonstrations",
            ),
            (
                RunArgs {
                    clone_demonstrations: Some(0.0),
                    ..args.clone()
                },
                "positive number",
            ),
            (
                RunArgs {
                    demonstration_noise: Some(0.1),
                    ..RunArgs::default()
                },
                "add --demonstrations",
            ),
        ] {
            let err = bad.experiment::<DdpgExperiment>(&run).map(drop);
            let err = format!("{:#}", err.expect_err("refused"));
            assert!(err.contains(why), "{err}");
        }
    }

    #[test]
    fn td3_is_recorded_for_ddpg_stages_checked_and_refused_for_neat() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let args = RunArgs {
            td3: true,
            ..RunArgs::default()
        };
        let erl: ErlExperiment = args.experiment(&run).unwrap();
        assert_eq!(erl.ddpg.td3, Some(ddpg_burn::Td3::paper()));
        let stored = toml::to_string(&erl).unwrap();
        assert!(
            stored.contains("[ddpg.td3]") && stored.contains("policy_delay = 2"),
            "{stored}"
        );
        let back: ErlExperiment = toml::from_str(&stored).unwrap();
        assert_eq!(back, erl);
        let plain: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(plain.ddpg.td3, None, "the thesis's DDPG has none");
        assert!(!toml::to_string(&plain).unwrap().contains("td3"));
        let neat = args.experiment::<NeatExperiment>(&run).map(drop);
        let err = format!("{:#}", neat.expect_err("refused"));
        assert!(
            err.contains("--td3") && err.contains("neat has no DDPG stage"),
            "{err}"
        );
        let delay = write(tmp.path(), "delay.toml", "[td3]\npolicy_delay = 0\n");
        let err = RunArgs {
            ddpg_config: Some(delay),
            ..RunArgs::default()
        }
        .experiment::<DdpgExperiment>(&run)
        .map(drop)
        .expect_err("refused");
        let err = format!("{err:#}");
        assert!(err.contains("policy_delay = 0"), "{err}");
        // A `[td3]` table names what it changes; the rest are the paper's values.
        let delay = write(tmp.path(), "delay3.toml", "[td3]\npolicy_delay = 3\n");
        let three: DdpgExperiment = RunArgs {
            ddpg_config: Some(delay),
            ..RunArgs::default()
        }
        .experiment(&run)
        .unwrap();
        let want = ddpg_burn::Td3 {
            policy_delay: 3,
            ..ddpg_burn::Td3::paper()
        };
        assert_eq!(three.ddpg.td3, Some(want));
    }

    #[test]
    fn the_critic_warm_up_is_recorded_for_ddpg_stages_and_refused_for_neat() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let args = RunArgs {
            critic_warmup: Some(20_000),
            ..RunArgs::default()
        };
        let erl: ErlExperiment = args.experiment(&run).unwrap();
        assert_eq!(erl.ddpg.critic_warmup_updates, 20_000);
        assert!(
            toml::to_string(&erl)
                .unwrap()
                .contains("critic_warmup_updates = 20000")
        );
        let plain: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(plain.ddpg.critic_warmup_updates, 0, "the thesis has none");
        let neat = args.experiment::<NeatExperiment>(&run).map(drop);
        let err = format!("{:#}", neat.expect_err("refused"));
        assert!(
            err.contains("--critic-warmup 20000") && err.contains("neat has no DDPG stage"),
            "{err}"
        );
    }

    #[test]
    fn the_ddpg_budget_is_recorded_and_runs_that_record_none_keep_theirs() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let laps: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(laps.experiment.ddpg_step_budget(), Some(2500 * 1060));
        let stored = toml::to_string(&laps).unwrap();
        assert!(stored.contains("ddpg_ticks_per_episode = 1060"), "{stored}");
        // A `laps` run written before the budget was recorded took 530 ticks an episode.
        let unrecorded = stored.replace("ddpg_ticks_per_episode = 1060\n", "");
        assert_ne!(unrecorded, stored);
        let old: DdpgExperiment = toml::from_str(&unrecorded).unwrap();
        assert_eq!(old.experiment.ddpg_step_budget(), Some(2500 * 530));
        let text: DdpgExperiment = RunArgs {
            task: Some(TaskPreset::ThesisText),
            ..RunArgs::default()
        }
        .experiment(&run)
        .unwrap();
        assert_eq!(
            text.experiment.ddpg_step_budget(),
            None,
            "the thesis has none"
        );
        let args = RunArgs {
            ddpg_ticks_per_episode: Some(800),
            ..RunArgs::default()
        };
        let erl: ErlExperiment = args.experiment(&run).unwrap();
        assert_eq!(
            erl.ddpg_stage(900).experiment.ddpg_step_budget(),
            Some(1600 * 800)
        );
        let neat: NeatExperiment = RunArgs::default().experiment(&run).unwrap();
        assert_eq!(
            neat.experiment.ddpg_ticks_per_episode, None,
            "no DDPG stage"
        );
        let neat = args.experiment::<NeatExperiment>(&run).map(drop);
        let err = format!("{:#}", neat.expect_err("refused"));
        assert!(
            err.contains("--ddpg-ticks-per-episode 800") && err.contains("neat has no DDPG stage"),
            "{err}"
        );
        let zero = RunArgs {
            ddpg_ticks_per_episode: Some(0),
            ..RunArgs::default()
        };
        let err = format!(
            "{:#}",
            zero.experiment::<DdpgExperiment>(&run).expect_err("0")
        );
        assert!(err.contains("at least 1 tick"), "{err}");
    }

    #[test]
    fn a_run_that_records_no_budget_resumes_with_its_own_named() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let mut old: DdpgExperiment = RunArgs::default().experiment(&run).unwrap();
        old.experiment.ddpg_ticks_per_episode = None;
        RunDir::open(&run, "ddpg", 1, old.clone(), false).unwrap();
        let resume = |ticks: u64| {
            RunArgs {
                resume: true,
                ddpg_ticks_per_episode: Some(ticks),
                ..RunArgs::default()
            }
            .experiment::<DdpgExperiment>(&run)
        };
        assert_eq!(resume(530).unwrap(), old, "the stored config, unchanged");
        let err = format!("{:#}", resume(1060).expect_err("not the run's budget"));
        assert!(
            err.contains("--ddpg-ticks-per-episode 1060") && err.contains("contradicts"),
            "{err}"
        );
    }

    #[test]
    fn the_widening_is_recorded_for_erl_and_refused_where_no_genome_is_handed_over() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let args = RunArgs {
            widen_actor: Some(vec![150, 300]),
            ..RunArgs::default()
        };
        let erl: ErlExperiment = args.experiment(&run).unwrap();
        assert_eq!(erl.widen, [150, 300]);
        let stored = toml::to_string(&erl).unwrap();
        assert!(stored.contains("widen = [150, 300]"), "{stored}");
        assert_eq!(toml::from_str::<ErlExperiment>(&stored).unwrap(), erl);
        let plain: ErlExperiment = RunArgs::default().experiment(&run).unwrap();
        assert!(
            plain.widen.is_empty(),
            "the thesis trains the genome as it is"
        );
        assert!(!toml::to_string(&plain).unwrap().contains("widen"));
        for err in [
            args.experiment::<DdpgExperiment>(&run).map(drop),
            args.experiment::<NeatExperiment>(&run).map(drop),
        ] {
            let err = format!("{:#}", err.expect_err("refused"));
            assert!(
                err.contains("--widen-actor 150,300") && err.contains("is for erl"),
                "{err}"
            );
        }
        let empty = RunArgs {
            widen_actor: Some(vec![150, 0]),
            ..RunArgs::default()
        };
        let err = format!(
            "{:#}",
            empty.experiment::<ErlExperiment>(&run).expect_err("0")
        );
        assert!(err.contains("at least 1 node"), "{err}");
    }

    #[test]
    fn rolling_starts_are_recorded_for_laps_and_refused_for_thesis_text() {
        let tmp = tempfile::tempdir().unwrap();
        let args = RunArgs {
            rolling_starts: true,
            ..RunArgs::default()
        };
        let exp: NeatExperiment = args.experiment(&tmp.path().join("run")).unwrap();
        assert!(exp.experiment.rolling_starts);
        let stored = toml::to_string(&exp).unwrap();
        assert!(stored.contains("rolling_starts = true"), "{stored}");
        let plain: NeatExperiment = RunArgs::default()
            .experiment(&tmp.path().join("run"))
            .unwrap();
        assert!(!toml::to_string(&plain).unwrap().contains("rolling_starts"));
        let err = RunArgs {
            task: Some(TaskPreset::ThesisText),
            ..args
        }
        .experiment::<NeatExperiment>(&tmp.path().join("run"))
        .map(drop)
        .expect_err("refused");
        let err = format!("{err:#}");
        assert!(
            err.contains("--rolling-starts") && err.contains("--task laps"),
            "{err}"
        );
    }

    #[test]
    fn wrong_config_files_are_refused_naming_what_is_wrong() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        let refusal = |args: RunArgs, neat: bool| -> String {
            let err = if neat {
                args.experiment::<NeatExperiment>(&run).map(drop)
            } else {
                args.experiment::<DdpgExperiment>(&run).map(drop)
            };
            format!("{:#}", err.expect_err("refused"))
        };
        let unknown = write(tmp.path(), "unknown.toml", "batchsize = 64\n");
        let err = refusal(
            RunArgs {
                ddpg_config: Some(unknown.clone()),
                ..RunArgs::default()
            },
            false,
        );
        assert!(
            err.contains("unknown DDPG key `batchsize`") && err.contains("batch_size"),
            "{err}"
        );
        let typed = write(tmp.path(), "typed.toml", "batch_size = \"many\"\n");
        let err = refusal(
            RunArgs {
                ddpg_config: Some(typed),
                ..RunArgs::default()
            },
            false,
        );
        assert!(
            err.contains("--ddpg-config") && err.contains("batch_size"),
            "{err}"
        );
        let err = refusal(
            RunArgs {
                ddpg_config: Some(unknown),
                ..RunArgs::default()
            },
            true,
        );
        assert!(err.contains("neat has no DDPG stage"), "{err}");
        let broken = write(tmp.path(), "broken.ini", "[NEAT]\npop_size = many\n");
        let err = refusal(
            RunArgs {
                neat_config: Some(broken),
                ..RunArgs::default()
            },
            true,
        );
        assert!(
            err.contains("--neat-config") && err.contains("broken.ini"),
            "{err}"
        );
        let ini = write(tmp.path(), "ok.ini", neat_core::config::THESIS_NEAT_INI);
        let err = refusal(
            RunArgs {
                neat_config: Some(ini),
                ..RunArgs::default()
            },
            false,
        );
        assert!(err.contains("ddpg has no NEAT stage"), "{err}");
        let err = refusal(
            RunArgs {
                max_steps: Some(0),
                ..RunArgs::default()
            },
            true,
        );
        assert!(
            err.contains("--max-steps 0") && err.contains("at least 1 step"),
            "{err}"
        );
    }
}
