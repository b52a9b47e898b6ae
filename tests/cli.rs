//! The command line refuses what it cannot run before it makes a directory, says what
//! was wrong in one line, and never loses results to a plot.

use std::path::Path;
use std::process::{Command, Output};

use erl_racing::run_dir::{Manifest, RunDir, files};
use erl_racing::train::neat::NeatExperiment;

fn erl_racing(args: &[&str], out: Option<&Path>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_erl-racing"));
    command.args(args);
    if let Some(out) = out {
        command.arg("--out").arg(out);
    }
    command.output().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn too_few_episodes_are_refused_before_a_directory_is_made() {
    let tmp = tempfile::tempdir().unwrap();
    for (algorithm, episodes, least) in [
        ("neat", "0", "at least 30"),
        ("ddpg", "0", "at least 1"),
        ("erl", "1", "at least 31"),
        ("erl-iterative", "60", "at least 93"),
    ] {
        let dir = tmp.path().join(algorithm);
        let out = erl_racing(&["train", algorithm, "--episodes", episodes], Some(&dir));
        assert!(!out.status.success());
        let message = stderr(&out);
        assert!(message.contains(least), "{algorithm}: {message}");
        assert_eq!(message.lines().count(), 1, "{message}");
        assert!(!dir.exists(), "{algorithm} made {}", dir.display());
    }
}

fn small_neat_run(path: &Path) {
    let mut exp = NeatExperiment::thesis(3);
    exp.experiment.episodes = 30;
    exp.experiment.env.termination.max_steps = Some(30);
    RunDir::open(path, "neat", 3, exp, false).unwrap();
}

#[test]
fn resume_refuses_another_algorithm_and_contradicting_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    small_neat_run(&run);
    let out = erl_racing(&["train", "ddpg", "--resume"], Some(&run));
    let message = stderr(&out);
    assert!(!out.status.success());
    assert!(
        message.contains("holds a neat run") && message.contains("manifest.toml"),
        "{message}"
    );
    let out = erl_racing(
        &[
            "train",
            "neat",
            "--resume",
            "--episodes",
            "90",
            "--seed",
            "4",
            "--task",
            "laps",
        ],
        Some(&run),
    );
    let message = stderr(&out);
    assert!(!out.status.success());
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("config.toml")
            && message.contains("--episodes 90")
            && message.contains("--seed 4")
            && message.contains("--task laps"),
        "{message}"
    );
    // The stored values themselves agree.
    let out = erl_racing(
        &[
            "train",
            "neat",
            "--resume",
            "--quiet",
            "--episodes",
            "30",
            "--seed",
            "3",
            "--task",
            "thesis-text",
        ],
        Some(&run),
    );
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn a_plot_that_fails_is_a_warning_after_the_results_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    small_neat_run(&run);
    // A directory where the picture should go: drawing it must fail.
    std::fs::create_dir_all(run.join(files::LEARNING_CURVE).join("in-the-way")).unwrap();
    let out = erl_racing(&["train", "neat", "--resume", "--quiet"], Some(&run));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: cannot draw"),
        "{}",
        stderr(&out)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("| Track |"));
    assert!(run.join(files::LAPTIMES_MD).exists());
    let (manifest, _): (Manifest, toml::Value) = RunDir::read(&run).unwrap();
    assert!(
        manifest.finished.is_some(),
        "the manifest is marked finished"
    );
}

#[test]
fn drive_checks_its_tracks_before_the_table_and_says_so_once() {
    let out = erl_racing(&["drive", "--bot", "--track", "nowhere"], None);
    assert!(!out.status.success());
    assert!(out.stdout.is_empty(), "no table header before the error");
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert_eq!(message.matches("nowhere").count(), 1, "{message}");
}

#[test]
fn an_os_error_is_printed_once_and_a_failed_import_writes_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    let json = tmp.path().join("track.json");
    let missing = tmp.path().join("missing.xml");
    let out = erl_racing(&["import-track", missing.to_str().unwrap()], Some(&json));
    assert!(!out.status.success());
    let message = stderr(&out);
    assert_eq!(message.matches("os error 2").count(), 1, "{message}");
    assert!(!json.exists(), "a failed import leaves no output file");
}

#[test]
fn trace_refuses_a_picture_that_is_not_a_png_before_driving() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("trace");
    let run = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results/laps/neat-seed5");
    let result = erl_racing(&["trace", "--agent", run.to_str().unwrap()], Some(&out));
    assert!(!result.status.success());
    let message = stderr(&result);
    assert!(message.contains("FILE.png"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        !out.with_extension("csv").exists(),
        "no CSV before the refusal"
    );
}

#[test]
fn track_and_eval_tracks_take_names_and_files_and_are_recorded() {
    let tmp = tempfile::tempdir().unwrap();
    let json = tmp.path().join("my-forza.json");
    let forza = scr_sim::track::Track::builtin("forza").unwrap();
    std::fs::write(&json, forza.data().to_json()).unwrap();
    let json = json.to_str().unwrap();

    let refused = tmp.path().join("refused");
    let out = erl_racing(&["train", "neat", "--track", "e-track-9"], Some(&refused));
    assert!(!out.status.success());
    let message = stderr(&out);
    assert!(
        message.contains("--track e-track-9") && message.contains("e-track-2"),
        "{message}"
    );
    assert!(!refused.exists());

    let run = tmp.path().join("run");
    #[rustfmt::skip]
    let args = [
        "train", "neat", "--quiet", "--task", "thesis-text", "--episodes", "30",
        "--max-steps", "30", "--track", "e-track-5", "--eval-track", "e-track-5",
        "--eval-track", json,
    ];
    let out = erl_racing(&args, Some(&run));
    assert!(out.status.success(), "{}", stderr(&out));
    let (_, config): (Manifest, toml::Value) = RunDir::read(&run).unwrap();
    assert_eq!(config["experiment"]["track"].as_str(), Some("e-track-5"));
    let eval: Vec<&str> = config["experiment"]["eval_tracks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert_eq!(eval, ["e-track-5", json]);
    let table = std::fs::read_to_string(run.join(files::LAPTIMES_CSV)).unwrap();
    let tracks: Vec<&str> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(tracks, ["e-track-5", "forza"], "{table}");
}

#[test]
fn serve_refuses_a_silence_that_is_not_a_duration_and_a_port_range_that_wraps() {
    for silence in ["--silence-s=-1", "--silence-s=NaN", "--silence-s=inf"] {
        let out = erl_racing(&["serve", silence], None);
        assert!(!out.status.success());
        let message = stderr(&out);
        assert!(message.contains("--silence-s"), "{silence}: {message}");
    }
    let out = erl_racing(&["serve", "--port", "65535", "--clients", "3"], None);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("65535"), "{}", stderr(&out));
}

#[test]
fn a_run_over_udp_names_its_track_and_links_are_checked_before_a_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    for (args, says) in [
        (vec!["--link", "udp://127.0.0.1:3001"], "--track"),
        (
            vec![
                "--track",
                "e-track-5",
                "--link",
                "udp://127.0.0.1:3001",
                "--link",
                "udp://127.0.0.1:3001",
            ],
            "given twice",
        ),
        (
            vec![
                "--track",
                "e-track-5",
                "--link",
                "embedded",
                "--link",
                "udp://127.0.0.1:3001",
            ],
            "mixed",
        ),
    ] {
        let mut all = vec!["train", "neat"];
        all.extend(args);
        let out = erl_racing(&all, Some(&run));
        assert!(!out.status.success());
        let message = stderr(&out);
        assert!(message.contains(says), "{all:?}: {message}");
        assert!(!run.exists());
    }
}
