//! A short NEAT run writes a complete run directory, and `--resume` of a finished run
//! adds nothing and loses nothing.

use erl_racing::episode_log::EpisodeLog;
use erl_racing::run_dir::RunDir;
use erl_racing::run_dir::files::EVALUATIONS;
use erl_racing::train::neat::{NeatExperiment, train};

#[test]
fn two_generations_write_the_run_directory_and_resume_keeps_it() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("neat");
    let mut exp = NeatExperiment::thesis(3);
    exp.experiment.episodes = 60; // two generations of the thesis's 30 genomes
    exp.experiment.env.termination.max_steps = Some(200);

    let (dir, exp) = RunDir::open(&path, "neat", 3, exp, false).unwrap();
    let mut seen = 0;
    let best = train(&dir, &exp, |_| seen += 1).unwrap();
    assert_eq!(seen, 60);
    let rows = EpisodeLog::read(&dir.file("episodes.csv")).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.episode).collect::<Vec<_>>(),
        (0..60).collect::<Vec<_>>()
    );
    let best_return = rows
        .iter()
        .map(|r| r.episode_return)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(
        best.fitness,
        Some(best_return),
        "the best genome is the best episode's"
    );

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.file("best-genome.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["connections"].as_array().unwrap().len(),
        best.connections.len()
    );
    assert!(
        std::fs::read_to_string(dir.file("best-genome.dot"))
            .unwrap()
            .starts_with("digraph")
    );

    // Each generation's best genome drove a selection lap from the grid.
    let laps = std::fs::read_to_string(dir.file(EVALUATIONS)).unwrap();
    let after: Vec<&str> = laps
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(after, ["30", "60"], "{laps}");

    let (dir, exp) = RunDir::open(&path, "neat", 3, NeatExperiment::thesis(99), true).unwrap();
    assert_eq!(exp.experiment.seed, 3, "resume keeps the stored config");
    train(&dir, &exp, |_| panic!("a finished run has no episode left")).unwrap();
    assert_eq!(EpisodeLog::read(&dir.file("episodes.csv")).unwrap(), rows);
    assert_eq!(
        std::fs::read_to_string(dir.file(EVALUATIONS)).unwrap(),
        laps,
        "and no selection lap"
    );
}
