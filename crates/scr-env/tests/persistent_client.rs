//! One UDP client per server for a whole run, against a double of TORCS's one-car
//! scr_server (`common::scr_server`, built from `scr-captures/`): episodes are
//! separated by `meta 1` and `***restart***` on one socket, and a finished client
//! leaves the server free for the next. Loopback only.

mod common;

use std::time::{Duration, Instant};

use common::scr_server::{Event, ScrServerDouble};
use scr_env::{EnvConfig, EnvError, Link, RacingEnv, UdpLink};

fn env_for(server: &ScrServerDouble) -> RacingEnv<UdpLink> {
    let link = UdpLink::connect(server.client_config()).unwrap();
    RacingEnv::new(link, EnvConfig::thesis()).unwrap()
}

fn drive(env: &mut RacingEnv<UdpLink>, steps: usize) {
    for _ in 0..steps {
        let step = env.step([0.0, 0.5]).unwrap();
        assert!(!step.done(), "{:?}", step.info.end_reason);
    }
}

#[test]
fn one_link_races_episode_after_episode_from_one_socket_and_closes_with_meta_1() {
    let server = ScrServerDouble::start();
    let mut env = env_for(&server);
    let me = env.link().local_addr().unwrap();
    for seed in 0..3 {
        env.reset(seed).unwrap();
        assert_eq!(
            env.frame().cur_lap_time,
            -0.982,
            "episode {seed} starts a race"
        );
        drive(&mut env, 20);
    }
    env.link_mut().close().unwrap();
    assert_eq!(env.link().counters().races, 3);
    assert_eq!(env.link().counters().restarts_unanswered, 0);
    let events = server.stop();
    use Event::{Identified, Restarted};
    assert_eq!(
        events,
        [
            Identified(me),
            Restarted(me),
            Identified(me),
            Restarted(me),
            Identified(me),
            Restarted(me),
        ]
    );
}

#[test]
fn a_dropped_client_leaves_the_server_to_the_next_one() {
    let server = ScrServerDouble::start();
    let mut first = env_for(&server);
    first.reset(0).unwrap();
    drive(&mut first, 10);
    let first_addr = first.link().local_addr().unwrap();
    drop(first);

    let mut second = env_for(&server);
    second.reset(1).unwrap();
    assert_eq!(second.frame().cur_lap_time, -0.982);
    drive(&mut second, 10);
    let second_addr = second.link().local_addr().unwrap();
    second.link_mut().close().unwrap();
    let events = server.stop();
    assert_eq!(
        &events[..3],
        [
            Event::Identified(first_addr),
            Event::Restarted(first_addr),
            Event::Identified(second_addr),
        ]
    );
}

#[test]
fn a_second_client_while_a_race_runs_is_never_identified_and_disturbs_the_race() {
    // Why a run keeps one client per server: a one-car scr_server serves one client.
    let server = ScrServerDouble::start();
    let mut racing = env_for(&server);
    racing.reset(0).unwrap();
    let mut late = env_for(&server);
    let started = Instant::now();
    let err = late.reset(0).unwrap_err();
    assert!(matches!(err, EnvError::ServerSilent { .. }), "{err}");
    assert!(err.to_string().contains("identifying"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(3));
    // Its identifications reached the race as all-default actions, as in TORCS.
    racing.step([0.0, 0.5]).unwrap();
    racing.link_mut().close().unwrap();
    // Once the first client is done, the same late client gets a race.
    late.reset(1).unwrap();
    assert_eq!(late.frame().cur_lap_time, -0.982);
    let late_addr = late.link().local_addr().unwrap();
    late.link_mut().close().unwrap();
    let events = server.stop();
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::ActionFromStranger(from, head)
                if *from == late_addr && head.starts_with("SCR(init"))),
        "{events:?}"
    );
    assert!(events.contains(&Event::Identified(late_addr)), "{events:?}");
}

#[test]
fn close_without_a_race_sends_nothing() {
    let server = ScrServerDouble::start();
    let mut link = UdpLink::connect(server.client_config()).unwrap();
    link.close().unwrap();
    Link::close(&mut link).unwrap();
    drop(link);
    assert_eq!(server.stop(), []);
}
