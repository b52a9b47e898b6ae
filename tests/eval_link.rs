//! A saved agent drives the same lap against an SCR server over UDP as on the embedded
//! simulator: what `erl-racing eval --link udp://…` relies on to check, in real TORCS, an
//! agent trained on scr-sim.

use std::time::Duration;

use erl_racing::link::LinkSpec;
use erl_racing::run::evaluate_run;
use erl_racing::run_dir::RunDir;
use erl_racing::saved_agent::Pick;
use erl_racing::train::neat::{NeatExperiment, train};
use scr_sim::server::{Server, ServerOptions};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;

#[test]
fn a_saved_agent_laps_a_udp_server_as_it_laps_the_embedded_simulator() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("neat");
    let mut exp = NeatExperiment::thesis(8);
    exp.experiment.episodes = 30;
    exp.experiment.env.termination.max_steps = Some(100);
    let (dir, exp) = RunDir::open(&path, "neat", 8, exp, false).unwrap();
    train(&dir, &exp, |_| {}).unwrap();

    let embedded = evaluate_run(&path, Pick::Best, &LinkSpec::Embedded, "").unwrap();
    let on_oval = embedded
        .iter()
        .find(|r| r.track == "e-track-5")
        .unwrap()
        .clone();

    let options = ServerOptions {
        // Lockstep: the server waits for every action, so timing cannot differ.
        timeout: Duration::from_secs(1),
        sim: SimConfig::default(),
        ..ServerOptions::default()
    };
    let server = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap();
    let port = server.ports()[0];
    let stop = server.handle();
    let serving = std::thread::spawn(move || server.run());
    let link = LinkSpec::Udp(format!("127.0.0.1:{port}"));
    let over_udp = evaluate_run(&path, Pick::Best, &link, "e-track-5").unwrap();
    stop.shutdown();
    serving.join().unwrap().unwrap();

    assert_eq!(over_udp, vec![on_oval]);
}
