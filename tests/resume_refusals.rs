//! A damaged or edited run directory is refused on resume, naming the file, instead of
//! resuming into another run; a torn last row is repaired.

use std::path::Path;

use erl_racing::run_dir::{RunDir, files};
use erl_racing::train::ddpg::{self, DdpgExperiment};
use erl_racing::train::neat::{self, NeatExperiment};

fn small_neat() -> NeatExperiment {
    let mut exp = NeatExperiment::thesis(11);
    exp.neat_ini = exp
        .neat_ini
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("pop_size") {
                "pop_size = 6".to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    exp.experiment.episodes = 12;
    exp.experiment.env.termination.max_steps = Some(30);
    exp
}

fn small_ddpg() -> DdpgExperiment {
    let mut exp = DdpgExperiment::thesis(12);
    exp.ddpg.hidden = [16, 16];
    exp.ddpg.batch_size = 16;
    exp.ddpg.learning_starts = 32;
    exp.experiment.episodes = 6;
    exp.checkpoint_every = 3;
    exp.experiment.env.termination.max_steps = Some(30);
    exp
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
}

/// Resumes NEAT in a copy of `run` damaged by `damage`; returns the error's text.
fn neat_refusal(run: &Path, name: &str, damage: impl FnOnce(&Path)) -> String {
    let copy = run.with_file_name(name);
    copy_dir(run, &copy);
    damage(&copy);
    let (dir, exp) = RunDir::open(&copy, "neat", 11, small_neat(), true).unwrap();
    let err = neat::train(&dir, &exp, |_| {}).expect_err("the damaged run is refused");
    format!("{err:#}")
}

fn replace_in(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{}: {text}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

#[test]
fn damaged_neat_runs_are_refused_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let (dir, exp) = RunDir::open(&run, "neat", 11, small_neat(), false).unwrap();
    neat::train(&dir, &exp, |_| {}).unwrap();
    // Finished and untouched: resumes to nothing.
    let (dir, exp) = RunDir::open(&run, "neat", 11, small_neat(), true).unwrap();
    neat::train(&dir, &exp, |_| panic!("nothing left to run")).unwrap();

    let err = neat_refusal(&run, "no-log", |d| {
        std::fs::remove_file(d.join(files::EPISODES)).unwrap()
    });
    assert!(
        err.contains("episodes.csv") && err.contains("holds 0 episodes"),
        "{err}"
    );

    let err = neat_refusal(&run, "short-log", |d| {
        let path = d.join(files::EPISODES);
        let text = std::fs::read_to_string(&path).unwrap();
        let kept: Vec<&str> = text.lines().take(8).collect();
        std::fs::write(&path, kept.join("\n") + "\n").unwrap();
    });
    assert!(
        err.contains("episodes.csv") && err.contains("holds 7"),
        "{err}"
    );

    let err = neat_refusal(&run, "edited-progress", |d| {
        replace_in(
            &d.join(files::PROGRESS_NEAT),
            "episodes_done = 12",
            "episodes_done = 9999",
        )
    });
    assert!(
        err.contains("episodes.csv") && err.contains(files::PROGRESS_NEAT) && err.contains("9999"),
        "{err}"
    );

    let err = neat_refusal(&run, "other-generation", |d| {
        replace_in(
            &d.join(files::PROGRESS_NEAT),
            "checkpoint_step = 2",
            "checkpoint_step = 7",
        )
    });
    assert!(
        err.contains(files::PROGRESS_NEAT) && err.contains(files::CHECKPOINT_NEAT),
        "{err}"
    );

    let err = neat_refusal(&run, "no-checkpoint", |d| {
        std::fs::remove_file(d.join(files::CHECKPOINT_NEAT)).unwrap()
    });
    assert!(err.contains("checkpoint.neat: is missing"), "{err}");

    let err = neat_refusal(&run, "no-laps", |d| {
        std::fs::remove_file(d.join(files::EVALUATIONS)).unwrap()
    });
    assert!(err.contains("evaluations.csv"), "{err}");

    let err = neat_refusal(&run, "renumbered", |d| {
        replace_in(&d.join(files::EPISODES), "\n3,neat,", "\n30,neat,")
    });
    assert!(err.contains("episodes.csv: row 4 is episode 30"), "{err}");

    if run.join(files::BEST_LAP).exists() {
        let err = neat_refusal(&run, "no-best-agent", |d| {
            std::fs::remove_file(d.join(files::BEST_LAP_GENOME)).unwrap()
        });
        assert!(err.contains("best-lap-genome.json: is missing"), "{err}");
    }
}

#[test]
fn a_torn_last_row_is_dropped_and_run_again() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let (dir, exp) = RunDir::open(&whole, "ddpg", 12, small_ddpg(), false).unwrap();
    ddpg::train(&dir, &exp, |_| {}).unwrap();
    let want = std::fs::read_to_string(whole.join(files::EVALUATIONS)).unwrap();

    // Stopped after episode 4 (checkpoint at 3), its last row cut in half.
    let torn = tmp.path().join("torn");
    let (dir, exp) = RunDir::open(&torn, "ddpg", 12, small_ddpg(), false).unwrap();
    let stopped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        ddpg::train(&dir, &exp, |row| assert!(row.episode < 4, "stopped"))
    }));
    assert!(stopped.is_err());
    let path = torn.join(files::EPISODES);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, &text[..text.len() - 20]).unwrap();

    let (dir, exp) = RunDir::open(&torn, "ddpg", 12, small_ddpg(), true).unwrap();
    let mut again = Vec::new();
    ddpg::train(&dir, &exp, |row| again.push(row.episode)).unwrap();
    assert_eq!(again, [3, 4, 5], "from the checkpoint at 3 on");
    let rows = erl_racing::episode_log::EpisodeLog::read(&path).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.episode).collect::<Vec<_>>(),
        (0..6).collect::<Vec<_>>()
    );
    assert_eq!(
        std::fs::read_to_string(torn.join(files::EVALUATIONS)).unwrap(),
        want
    );

    // A progress file that does not match its checkpoint's transitions is refused.
    replace_in(
        &torn.join(files::PROGRESS_DDPG),
        "checkpoint_step = ",
        "checkpoint_step = 1",
    );
    let (dir, exp) = RunDir::open(&torn, "ddpg", 12, small_ddpg(), true).unwrap();
    let err = format!("{:#}", ddpg::train(&dir, &exp, |_| {}).unwrap_err());
    assert!(
        err.contains(files::PROGRESS_DDPG) && err.contains(files::CHECKPOINT_DDPG),
        "{err}"
    );
}
