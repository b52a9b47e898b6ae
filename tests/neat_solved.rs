//! A NEAT run whose fitness criterion is met ends there, as neat-python's `run` does,
//! instead of evaluating the solved generation again and again.

use erl_racing::episode_log::EpisodeLog;
use erl_racing::run_dir::RunDir;
use erl_racing::train::neat::{NeatExperiment, train};

#[test]
fn a_met_fitness_threshold_ends_the_run_and_resume_adds_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("neat");
    let mut exp = NeatExperiment::thesis(3);
    exp.experiment.episodes = 90; // three generations of 30, if nothing stops them
    exp.experiment.env.termination.max_steps = Some(200);
    exp.selection_laps = false;
    // Any genome that drives forward at all meets this criterion in generation 0.
    exp.neat_ini = exp.neat_ini.replace(
        "fitness_threshold     = 200000",
        "fitness_threshold     = 1",
    );
    assert!(exp.neat_ini.contains("fitness_threshold     = 1\n"));

    let (dir, exp) = RunDir::open(&path, "neat", 3, exp, false).unwrap();
    let best = train(&dir, &exp, |_| {}).unwrap();
    assert!(best.fitness.unwrap() >= 1.0);
    let rows = EpisodeLog::read(&dir.file("episodes.csv")).unwrap();
    assert_eq!(rows.len(), 30, "only the solved generation ran");

    let (dir, exp) = RunDir::open(&path, "neat", 3, NeatExperiment::thesis(3), true).unwrap();
    train(&dir, &exp, |_| panic!("a solved run has no episode left")).unwrap();
    assert_eq!(
        EpisodeLog::read(&dir.file("episodes.csv")).unwrap().len(),
        30
    );
}
