//! NEAT over UDP: one persistent client per SCR server for the whole run, and a
//! generation's genomes raced across a pool of servers, one genome per server at a
//! time. scr-sim's server with `clients: N` (`erl-racing serve --clients N`) is the
//! pool's double. Loopback only.

use std::time::Duration;

use erl_racing::episode_log::EpisodeLog;
use erl_racing::link::LinkSpec;
use erl_racing::run_dir::RunDir;
use erl_racing::train::neat::{NeatExperiment, train};
use scr_sim::server::{Server, ServerHandle, ServerOptions, SessionReport};
use scr_sim::track::Track;

type Serving = std::thread::JoinHandle<Result<Vec<SessionReport>, scr_sim::server::ServerError>>;

fn serve(clients: usize) -> (Vec<LinkSpec>, ServerHandle, Serving) {
    let options = ServerOptions {
        clients,
        // Lockstep: the server waits for every action.
        timeout: Duration::from_secs(1),
        ..ServerOptions::default()
    };
    let server = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap();
    let links = server
        .ports()
        .into_iter()
        .map(|p| LinkSpec::Udp(format!("127.0.0.1:{p}")))
        .collect();
    let handle = server.handle();
    (links, handle, std::thread::spawn(move || server.run()))
}

fn neat_over(
    links: &[LinkSpec],
    path: &std::path::Path,
) -> Vec<erl_racing::episode_log::EpisodeRecord> {
    let mut exp = NeatExperiment::thesis(5);
    exp.experiment.episodes = 60;
    exp.experiment.env.termination.max_steps = Some(150);
    // What `--link … --link … --track e-track-5` sets.
    exp.experiment.link = links[0].clone();
    exp.experiment.pool = links[1..].to_vec();
    exp.experiment.track = "e-track-5".to_owned();
    let (dir, exp) = RunDir::open(path, "neat", 5, exp, false).unwrap();
    train(&dir, &exp, |_| {}).unwrap();
    EpisodeLog::read(&dir.file("episodes.csv")).unwrap()
}

#[test]
fn neat_trains_60_episodes_over_one_udp_link_with_one_client() {
    let (links, stop, serving) = serve(1);
    let tmp = tempfile::tempdir().unwrap();
    let rows = neat_over(&links, &tmp.path().join("neat"));
    stop.shutdown();
    let reports = serving.join().unwrap().unwrap();
    assert_eq!(rows.len(), 60);
    let counts = reports[0].counts;
    // One race per episode, all for the run's one client: nothing was dropped.
    assert_eq!(counts.races, 60, "{counts:?}");
    assert_eq!(counts.foreign, 0, "{counts:?}");
    let config = std::fs::read_to_string(tmp.path().join("neat/config.toml")).unwrap();
    assert!(config.contains("track = \"e-track-5\""), "{config}");
}

#[test]
fn two_links_to_a_two_client_server_share_each_generation_and_change_no_result() {
    let (links, stop, serving) = serve(2);
    let tmp = tempfile::tempdir().unwrap();
    let pooled = neat_over(&links, &tmp.path().join("pooled"));
    stop.shutdown();
    let reports = serving.join().unwrap().unwrap();
    assert_eq!(pooled.len(), 60);
    let races: Vec<u64> = reports.iter().map(|r| r.counts.races).collect();
    assert_eq!(races.iter().sum::<u64>(), 60, "{races:?}");
    assert!(
        races.iter().all(|&r| r > 0),
        "both servers raced: {races:?}"
    );
    assert!(reports.iter().all(|r| r.counts.foreign == 0), "{reports:?}");

    // Every server starts every race on the grid and ticks in lockstep, so which one
    // raced a genome changes nothing: the same run as on one server.
    let (links, stop, serving) = serve(1);
    let single = neat_over(&links, &tmp.path().join("single"));
    stop.shutdown();
    serving.join().unwrap().unwrap();
    let outcome = |rows: &[erl_racing::episode_log::EpisodeRecord]| {
        rows.iter()
            .map(|r| (r.episode, r.episode_return, r.steps, r.end_reason.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(outcome(&pooled), outcome(&single));
}

/// A free loopback port for a server the test starts (the OS picks one; it is free again
/// once dropped).
fn free_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn the_cli_trains_neat_against_erl_racing_serve_and_a_second_client_follows() {
    let exe = env!("CARGO_BIN_EXE_erl-racing");
    let port = free_port();
    let mut server = std::process::Command::new(exe)
        .args(["serve", "--track", "e-track-5", "--timeout-ms", "1000"])
        .args(["--port", &port.to_string()])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let link = format!("udp://127.0.0.1:{port}");
    let run = |out: &str| {
        std::process::Command::new(exe)
            .args([
                "train",
                "neat",
                "--episodes",
                "30",
                "--quiet",
                "--track",
                "e-track-5",
            ])
            .args(["--link", &link, "--out"])
            .arg(tmp.path().join(out))
            .output()
            .unwrap()
    };
    let first = run("first");
    // The first run's client said meta 1 when it finished: the server takes the next.
    let second = run("second");
    let _ = server.kill();
    let _ = server.wait();
    for (name, out) in [("first", &first), ("second", &second)] {
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let rows = EpisodeLog::read(&tmp.path().join(name).join("episodes.csv")).unwrap();
        assert_eq!(rows.len(), 30, "{name}");
    }
}

#[test]
fn the_cli_launches_its_server_with_torcs_command_and_relaunches_it() {
    // `erl-racing serve` stands in for TORCS: the launcher starts it before the first
    // episode and starts a fresh one every 10 episodes; the link identifies afresh.
    let exe = env!("CARGO_BIN_EXE_erl-racing");
    let port = free_port();
    let tmp = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "train",
            "neat",
            "--episodes",
            "30",
            "--quiet",
            "--track",
            "e-track-5",
        ])
        .args(["--link", &format!("udp://127.0.0.1:{port}")])
        .args([
            "--torcs-command",
            &format!("'{exe}' serve --track e-track-5 --timeout-ms 1000 --port {{port}}"),
            "--torcs-relaunch-every",
            "10",
            "--out",
        ])
        .arg(tmp.path().join("run"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = EpisodeLog::read(&tmp.path().join("run/episodes.csv")).unwrap();
    assert_eq!(rows.len(), 30);
    // The run is over, so is its server: the port is free again.
    assert!(std::net::UdpSocket::bind(("127.0.0.1", port)).is_ok());
}

#[test]
fn the_bot_drives_on_an_scr_server_as_on_the_embedded_simulator() {
    let (links, stop, serving) = serve(1);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_erl-racing"))
        .args(["drive", "--bot", "--track", "e-track-5", "--laps", "1"])
        .args(["--link", &links[0].to_string()])
        .output()
        .unwrap();
    stop.shutdown();
    let reports = serving.join().unwrap().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    // Lockstep ticks from the grid through the SCR text format: the same lap as the
    // bot driving the embedded simulator through that format.
    let track = Track::builtin("e-track-5").unwrap();
    let config = scr_sim::world::SimConfig::default();
    let link = scr_env::SimLink::new(track.clone(), config, scr_env::Starts::Configured);
    let embedded = erl_racing::drive::bot_race_on(link, &track, 1).unwrap();
    let lap = erl_racing::laptimes::format_lap_time(embedded.lap_times[0]);
    assert!(table.contains(&lap), "{lap} not in\n{table}");
    assert_eq!(reports[0].counts.races, 1, "{:?}", reports[0].counts);
}
