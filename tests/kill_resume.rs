//! Runs killed anywhere resume to the run they would have been: short NEAT, DDPG and ERL
//! runs (and an iterative ERL run) of the `erl-racing` binary are stopped at about 20
//! moments spread over each run, as abruptly as `kill -9` (the injected fault of
//! `erl_racing::fault`, which also leaves a torn CSV row when it hits one), then resumed
//! with `--resume`; every file of each resumed run equals the uninterrupted run's, wall
//! clocks and the manifest's session count aside.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};
use ddpg_burn::Ddpg;
use erl_bridge::GenomeActor;
use erl_racing::episode_log::{EpisodeLog, EpisodeRecord};
use erl_racing::fault::{EXIT_AT_WRITE, EXIT_CODE};
use erl_racing::genome_file;
use erl_racing::run_dir::{RunDir, files};
use erl_racing::task::TaskPreset;
use erl_racing::train::Experiment;
use erl_racing::train::collapse::{CollapseGuard, Verdict};
use erl_racing::train::ddpg::DdpgExperiment;
use erl_racing::train::erl::ErlExperiment;
use erl_racing::train::iterative::IterativeExperiment;
use erl_racing::train::neat::NeatExperiment;
use serde::Serialize;
use serde::de::DeserializeOwned;

const MAX_STEPS: u32 = 40;

fn small_population(ini: &str, pop: usize) -> String {
    ini.lines()
        .map(|line| {
            if line.trim_start().starts_with("pop_size") {
                format!("pop_size = {pop}")
            } else {
                line.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn small_ddpg(ddpg: &mut ddpg_burn::DdpgConfig) {
    ddpg.hidden = [16, 16];
    ddpg.batch_size = 16;
    ddpg.learning_starts = 32;
}

fn neat() -> NeatExperiment {
    let mut exp = NeatExperiment::thesis(5);
    exp.neat_ini = small_population(&exp.neat_ini, 6);
    exp.experiment.episodes = 18; // three generations of six
    exp.experiment.env.termination.max_steps = Some(MAX_STEPS);
    exp
}

fn ddpg() -> DdpgExperiment {
    let mut exp = DdpgExperiment::thesis(6);
    small_ddpg(&mut exp.ddpg);
    exp.experiment.episodes = 12;
    exp.checkpoint_every = 4;
    exp.experiment.env.termination.max_steps = Some(MAX_STEPS);
    exp
}

fn erl() -> ErlExperiment {
    let mut exp = ErlExperiment::thesis(7);
    exp.neat_ini = small_population(&exp.neat_ini, 6);
    exp.generations = 2;
    exp.experiment.episodes = 12 + 8;
    small_ddpg(&mut exp.ddpg);
    exp.checkpoint_every = 3;
    exp.experiment.env.termination.max_steps = Some(MAX_STEPS);
    exp
}

fn iterative() -> IterativeExperiment {
    let mut exp = IterativeExperiment::thesis(8);
    exp.neat_ini = small_population(&exp.neat_ini, 6);
    let exp = exp.with_episodes(100).unwrap();
    let mut exp = exp;
    for round in &mut exp.rounds {
        round.generations = 1;
        round.ddpg_episodes = 3;
    }
    exp.experiment.episodes = 3 * (6 + 3);
    small_ddpg(&mut exp.ddpg);
    exp.experiment.env.termination.max_steps = Some(MAX_STEPS);
    exp
}

/// `exp`'s experiment under the `laps` task (scaled DDPG rewards, step-based checkpoints,
/// the collapse guard and its `good.ddpg`), its episodes still cut at [`MAX_STEPS`].
fn laps(experiment: &mut Experiment) {
    experiment.set_task(TaskPreset::Laps);
    experiment.env.termination.max_steps = Some(MAX_STEPS);
}

/// A fresh run directory holding `exp`, for the binary to `--resume`.
fn prepare<C: Serialize + DeserializeOwned>(path: &Path, algorithm: &str, seed: u64, exp: C) {
    RunDir::open(path, algorithm, seed, exp, false).unwrap();
}

/// One session of the binary on the run in `path`; `exit_at` arms the fault. Returns
/// whether the session was killed.
fn session(path: &Path, algorithm: &str, exit_at: Option<u64>) -> bool {
    let mut command = Command::new(env!("CARGO_BIN_EXE_erl-racing"));
    command
        .args(["train", algorithm, "--resume", "--quiet", "--out"])
        .arg(path);
    if let Some(n) = exit_at {
        command.env(EXIT_AT_WRITE, n.to_string());
    }
    let out = command.output().unwrap();
    match out.status.code() {
        Some(0) => false,
        Some(EXIT_CODE) if exit_at.is_some() => true,
        other => panic!(
            "session of {} (exit at {exit_at:?}) ended with {other:?}:\n{}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        ),
    }
}

/// What a DDPG agent file holds as far as training can tell: its counters, buffer size
/// and the values of its networks' parameters. Its bytes cannot be compared: burn draws
/// parameter ids afresh in every process and writes the optimizer states in hash order.
fn agent_file(dir: &Path, file: &Path) -> String {
    let (manifest, config): (_, toml::Value) = RunDir::read(dir).unwrap();
    fn describe<A: ddpg_burn::Actor>(mut agent: Ddpg<A>, file: &Path) -> String {
        agent.load(file).unwrap();
        format!(
            "{} {} {} {:?} {:?} {:?}",
            agent.env_steps(),
            agent.updates(),
            agent.buffer().len(),
            params(agent.actor()),
            params(agent.critic()),
            params(agent.target_actor()),
        )
    }
    match manifest.algorithm.as_str() {
        "ddpg" => {
            let exp: DdpgExperiment = config.try_into().unwrap();
            let agent = Ddpg::mlp(
                exp.experiment.env.observation.len(),
                scr_env::ACTION_SIZE,
                exp.ddpg,
                &Device::flex(),
            );
            describe(agent, file)
        }
        "erl" => {
            let exp: ErlExperiment = config.try_into().unwrap();
            let genome = genome_file::read(&dir.join(files::BEST_GENOME)).unwrap();
            let neat = neat_core::Config::from_str(&exp.neat_ini).unwrap();
            let genome =
                erl_bridge::widen(&genome, &neat.genome, &exp.widen, exp.experiment.seed).unwrap();
            let actor =
                GenomeActor::from_genome(&genome, &neat.genome, exp.convert, &Device::flex())
                    .unwrap();
            describe(Ddpg::new(actor, exp.ddpg), file)
        }
        other => panic!("{other} writes no DDPG agent file"),
    }
}

/// Every parameter of `module`, in order.
fn params<M: Module>(module: &M) -> Vec<u32> {
    struct All(Vec<u32>);
    impl ModuleVisitor for All {
        fn visit_float<const D: usize>(&mut self, p: &Param<Tensor<D>>) {
            let values = p.val().into_data().try_into_vec::<f32>().unwrap();
            self.0.extend(values.iter().map(|v| v.to_bits()));
        }
    }
    let mut all = All(Vec::new());
    module.visit(&mut all);
    all.0
}

/// A run directory's files as they must agree: wall clocks zeroed, the manifest and the
/// pictures left out, DDPG agent files by what they hold ([`agent_file`]).
fn contents(path: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(path).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let file = path.join(&name);
        let text = match name.as_str() {
            files::MANIFEST => continue,
            _ if name.ends_with(".png") || name.ends_with(".svg") => continue,
            _ if name.ends_with(".ddpg") => agent_file(path, &file),
            files::EPISODES => format!(
                "{:?}",
                EpisodeLog::read(&file)
                    .unwrap()
                    .into_iter()
                    .map(|r| EpisodeRecord {
                        wall_clock_s: 0.0,
                        ..r
                    })
                    .collect::<Vec<_>>()
            ),
            _ if name.starts_with("progress-") => std::fs::read_to_string(&file)
                .unwrap()
                .lines()
                .filter(|l| !l.starts_with("wall_clock_s"))
                .collect::<Vec<_>>()
                .join("\n"),
            _ => {
                let bytes = std::fs::read(&file).unwrap();
                String::from_utf8(bytes.clone()).unwrap_or_else(|_| format!("{bytes:?}"))
            }
        };
        out.insert(name, text);
    }
    out
}

/// Kills the run `exp` at `kills` moments spread over it (one fresh directory each),
/// resumes each, and compares every resumed run with the uninterrupted one, which must
/// have written `expected` besides the logs every run writes.
fn killed_runs_resume_to_the_whole_run<C: Serialize + DeserializeOwned + Clone>(
    algorithm: &str,
    seed: u64,
    exp: C,
    kills: u64,
    expected: &[&str],
) {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    prepare(&whole, algorithm, seed, exp.clone());
    assert!(!session(&whole, algorithm, None));
    let want = contents(&whole);
    for name in want.keys() {
        assert!(
            files::is_listed(name),
            "{name} is not in run_dir::files::ALL"
        );
    }
    for &name in [files::EPISODES, files::EVALUATIONS, files::LAPTIMES_CSV]
        .iter()
        .chain(expected)
    {
        assert!(want.contains_key(name), "{algorithm} wrote no {name}");
    }
    // The writes every run makes for certain (manifest, rows, laps, checkpoints, progress,
    // lap tables): the kills are spread over them.
    let rows = EpisodeLog::read(&whole.join(files::EPISODES))
        .unwrap()
        .len() as u64;
    let laps = std::fs::read_to_string(whole.join(files::EVALUATIONS))
        .unwrap()
        .lines()
        .count() as u64
        - 1;
    let writes = 1 + rows + 3 * laps + 3;
    let mut killed = 0;
    for k in 1..=kills {
        let at = (k * writes / (kills + 1)).max(1);
        let path = tmp.path().join(format!("killed-at-{at}"));
        prepare(&path, algorithm, seed, exp.clone());
        killed += u64::from(session(&path, algorithm, Some(at)));
        assert!(
            !session(&path, algorithm, None),
            "the resumed session is killed"
        );
        let got = contents(&path);
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            want.keys().collect::<Vec<_>>(),
            "{algorithm} killed at write {at} of about {writes}: the files"
        );
        for (name, text) in &want {
            assert!(
                &got[name] == text,
                "{algorithm} killed at write {at} of about {writes}: {name} differs"
            );
        }
    }
    assert_eq!(killed, kills, "every planned kill hit the run");
}

#[test]
fn neat_killed_anywhere_resumes_to_the_same_run() {
    killed_runs_resume_to_the_whole_run("neat", 5, neat(), 20, &[]);
}

#[test]
fn ddpg_killed_anywhere_resumes_to_the_same_run() {
    killed_runs_resume_to_the_whole_run("ddpg", 6, ddpg(), 20, &[]);
}

#[test]
fn erl_killed_anywhere_resumes_to_the_same_run() {
    killed_runs_resume_to_the_whole_run("erl", 7, erl(), 20, &[]);
}

#[test]
fn iterative_erl_killed_anywhere_resumes_to_the_same_run() {
    killed_runs_resume_to_the_whole_run("erl-iterative", 8, iterative(), 10, &[]);
}

#[test]
fn erl_under_laps_killed_anywhere_resumes_to_the_same_run() {
    let mut exp = erl();
    laps(&mut exp.experiment);
    killed_runs_resume_to_the_whole_run("erl", 7, exp, 6, &[files::GOOD_DDPG]);
}

/// The widened actor is drawn from the run's seed, so a resumed run rebuilds the actor
/// its checkpoint's weights belong to.
#[test]
fn widened_erl_killed_anywhere_resumes_to_the_same_run() {
    let mut exp = erl();
    laps(&mut exp.experiment);
    exp.widen = vec![8, 4];
    killed_runs_resume_to_the_whole_run("erl", 7, exp, 5, &[files::ACTOR_TXT]);
}

/// A laps DDPG run whose returns collapse: the guard restores `good.ddpg` at its third
/// checkpoint (of four), and a run killed after that resumes only if the agent's count of
/// transitions still matches `episodes.csv` (it did not while the restore rewound it).
#[test]
fn ddpg_restored_after_a_collapse_resumes_to_the_same_run() {
    let mut exp = ddpg();
    exp.experiment.seed = 10;
    exp.ddpg = exp.ddpg.with_seed(10);
    exp.experiment.episodes = 16;
    laps(&mut exp.experiment);
    exp.experiment.env.termination.max_steps = Some(200);
    // Seed 10 collapses when it decides every tick (`laps` before held actions).
    exp.experiment.env.action_repeat = 1;
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    prepare(&whole, "ddpg", 10, exp.clone());
    assert!(!session(&whole, "ddpg", None));
    // Checkpoints fall every 4 episodes here (4 × 200 steps is below the step-based
    // interval), so the guard's windows are the rows 4 by 4.
    let rows = EpisodeLog::read(&whole.join(files::EPISODES)).unwrap();
    let mut guard = CollapseGuard::new(TaskPreset::Laps.collapse_rule().unwrap());
    let restores = rows
        .chunks(4)
        .map(|w| guard.window(&w.iter().map(|r| r.episode_return).collect::<Vec<_>>()))
        .filter(|v| *v == Verdict::Restore)
        .count();
    assert_eq!(restores, 1, "the run collapses and is restored once");
    killed_runs_resume_to_the_whole_run("ddpg", 10, exp, 8, &[files::GOOD_DDPG]);
}

/// Held actions and several updates per step: the checkpoint counts one transition per
/// decision while `episodes.csv` counts ticks, and a resumed run must tell the two apart
/// (40-tick episodes held 3 ticks at a time end on a cut-short hold).
#[test]
fn ddpg_with_held_actions_and_more_updates_resumes_to_the_same_run() {
    let mut exp = ddpg();
    exp.experiment.env.action_repeat = 3;
    exp.ddpg.updates_per_step = 2;
    killed_runs_resume_to_the_whole_run("ddpg", 6, exp, 8, &[]);
}

/// The bot's demonstrations (and whether they are cloned) are not in the checkpoint: a
/// resumed stage drives them again and learns from the same transitions, so it resumes
/// to the run that was not killed, and that run is not the run without them.
#[test]
fn ddpg_with_demonstrations_resumes_to_the_same_run() {
    let mut exp = ddpg();
    exp.experiment.demonstrations = 2;
    exp.experiment.demonstration_cloning = Some(2.5);
    let tmp = tempfile::tempdir().unwrap();
    let (shown, plain) = (tmp.path().join("shown"), tmp.path().join("plain"));
    prepare(&shown, "ddpg", 6, exp.clone());
    prepare(&plain, "ddpg", 6, ddpg());
    assert!(!session(&shown, "ddpg", None));
    assert!(!session(&plain, "ddpg", None));
    // These episodes are too short to move the car, so the rows agree; the networks not.
    assert!(
        contents(&shown)[files::CHECKPOINT_DDPG] != contents(&plain)[files::CHECKPOINT_DDPG],
        "the demonstrations change what the agent learns"
    );
    killed_runs_resume_to_the_whole_run("ddpg", 6, exp, 8, &[]);
}

/// TD3's second critic, its target and its Adam state are in the checkpoint, and its
/// smoothing noise comes from the minibatch generator whose position is saved: a killed
/// TD3 run resumes to the run that was not killed.
#[test]
fn ddpg_with_td3_resumes_to_the_same_run() {
    let mut exp = ddpg();
    exp.ddpg.td3 = Some(ddpg_burn::Td3::paper());
    killed_runs_resume_to_the_whole_run("ddpg", 6, exp, 8, &[]);
}
