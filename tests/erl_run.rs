//! Short ERL runs end to end: the stages share one run directory and one episode log,
//! an interrupted run resumes to exactly the run it would have been, and the saved agent
//! drives as the trained one does.

use std::panic::{AssertUnwindSafe, catch_unwind};

use ddpg_burn::FrozenActor;
use erl_racing::episode_log::{EpisodeLog, EpisodeRecord};
use erl_racing::run_dir::RunDir;
use erl_racing::run_dir::files::EVALUATIONS;
use erl_racing::saved_agent::{Pick, SavedAgent};
use erl_racing::train::erl::{ErlExperiment, train};
use erl_racing::train::iterative::{self, IterativeExperiment};

fn short_erl(seed: u64) -> ErlExperiment {
    // One generation of 30 genomes, then 30 DDPG episodes, 60 steps at most.
    let mut exp = ErlExperiment::thesis(seed).with_episodes(60).unwrap();
    exp.experiment.env.termination.max_steps = Some(60);
    exp.checkpoint_every = 10;
    exp
}

/// Everything of a row but the wall clock, which no two runs share.
fn without_clock(rows: &[EpisodeRecord]) -> Vec<EpisodeRecord> {
    rows.iter()
        .map(|r| EpisodeRecord {
            wall_clock_s: 0.0,
            ..r.clone()
        })
        .collect()
}

#[test]
fn erl_logs_both_stages_and_an_interrupted_run_resumes_to_the_same_run() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = short_erl(4);
    assert_eq!((exp.generations, exp.experiment.episodes), (1, 60));

    let whole = tmp.path().join("whole");
    let (dir, exp) = RunDir::open(&whole, "erl", 4, exp, false).unwrap();
    let result = train(&dir, &exp, |_| {}).unwrap();
    let rows = EpisodeLog::read(&dir.file("episodes.csv")).unwrap();
    let phases: Vec<&str> = rows.iter().map(|r| r.phase.as_str()).collect();
    assert_eq!(phases, [vec!["neat"; 30], vec!["ddpg"; 30]].concat());
    assert_eq!(
        rows.iter().map(|r| r.episode).collect::<Vec<_>>(),
        (0..60).collect::<Vec<_>>()
    );
    let best_neat = rows[..30]
        .iter()
        .map(|r| r.episode_return)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(
        result.evolved.fitness,
        Some(best_neat),
        "DDPG starts from NEAT's best"
    );
    let described = std::fs::read_to_string(dir.file("actor.txt")).unwrap();
    assert!(!described.is_empty());
    assert!(
        std::fs::read_to_string(dir.file("actor.dot"))
            .unwrap()
            .starts_with("digraph")
    );

    // The saved agent drives exactly as the trained actor does.
    let saved = SavedAgent::open_pick(&whole, Pick::Last).unwrap();
    assert_eq!(saved.label(), "ERL");
    let mut policy = saved.policy().unwrap();
    let mut trained = result.agent.actor().to_frozen();
    for k in 0..20 {
        let obs: Vec<f32> = (0..12).map(|i| ((i * 7 + k) as f32 * 0.37).sin()).collect();
        let mut want = [0.0_f32; 2];
        trained.act(&obs, &mut want);
        assert_eq!(policy.act(&obs), want, "observation {k}");
    }

    // The same run, interrupted in the DDPG stage after episode 45 (checkpoint at 40).
    let broken = tmp.path().join("broken");
    let (dir, exp) = RunDir::open(&broken, "erl", 4, short_erl(4), false).unwrap();
    let interrupted = catch_unwind(AssertUnwindSafe(|| {
        train(&dir, &exp, |row| assert!(row.episode < 45, "interrupted"))
    }));
    assert!(interrupted.is_err());
    assert_eq!(
        EpisodeLog::read(&dir.file("episodes.csv")).unwrap().len(),
        46
    );
    let (dir, exp) = RunDir::open(&broken, "erl", 4, short_erl(99), true).unwrap();
    let mut replayed = Vec::new();
    train(&dir, &exp, |row| replayed.push(row.episode)).unwrap();
    assert_eq!(
        replayed,
        (40..60).collect::<Vec<_>>(),
        "from the last checkpoint on"
    );
    let resumed = EpisodeLog::read(&dir.file("episodes.csv")).unwrap();
    assert_eq!(without_clock(&resumed), without_clock(&rows));

    // A selection lap at every DDPG checkpoint (30 NEAT episodes + 10, 20, 30), the same
    // laps in the resumed run: the laps read the agent and change nothing.
    let laps = |run: &std::path::Path| std::fs::read_to_string(run.join(EVALUATIONS)).unwrap();
    let whole_laps = laps(&whole);
    let episodes: Vec<&str> = whole_laps
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(episodes, ["40", "50", "60"], "{whole_laps}");
    assert_eq!(laps(&broken), whole_laps);
}

#[test]
fn iterative_erl_runs_its_rounds_and_a_finished_run_resumes_to_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let mut exp = IterativeExperiment::thesis(2).with_episodes(120).unwrap();
    exp.experiment.env.termination.max_steps = Some(40);
    let path = tmp.path().join("iter");
    let (dir, exp) = RunDir::open(&path, "erl-iterative", 2, exp, false).unwrap();
    iterative::train(&dir, &exp, |_| {}).unwrap();
    let rows = EpisodeLog::read(&dir.file("episodes.csv")).unwrap();
    let mut phases: Vec<(String, usize)> = Vec::new();
    for row in &rows {
        match phases.last_mut() {
            Some((phase, n)) if *phase == row.phase => *n += 1,
            _ => phases.push((row.phase.clone(), 1)),
        }
    }
    // From the second round on, the trained genome joins the next generation (30 + 1).
    let expected: Vec<(String, usize)> = (1..=3)
        .flat_map(|r| {
            let neat = if r == 1 { 30 } else { 31 };
            [(format!("neat-r{r}"), neat), (format!("ddpg-r{r}"), 10)]
        })
        .collect();
    assert_eq!(phases, expected);
    for r in 1..=3 {
        assert!(dir.file(&format!("round-{r}-trained.json")).exists());
    }
    assert_eq!(SavedAgent::open(&path).unwrap().label(), "ERL-iter");
    // One selection lap per round, logged after the round's episodes.
    let laps = std::fs::read_to_string(dir.file(EVALUATIONS)).unwrap();
    let after: Vec<u64> = laps
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(after.len(), 3, "{laps}");
    assert_eq!(*after.last().unwrap(), rows.len() as u64);

    let (dir, exp) = RunDir::open(&path, "erl-iterative", 2, exp, true).unwrap();
    iterative::train(&dir, &exp, |_| panic!("a finished run has no episode left")).unwrap();
    assert_eq!(EpisodeLog::read(&dir.file("episodes.csv")).unwrap(), rows);
}
