//! Fault tests: the UDP link against small fake servers on loopback.
//! Every failure must be a clear error (or correct handling), never a hang or a panic.

mod common;

use std::net::UdpSocket;
use std::thread;
use std::time::{Duration, Instant};

use common::{FakeServer, frame_at};
use scr_env::{EndReason, EnvConfig, EnvError, RacingEnv, UdpLink};

fn env_for(server: &FakeServer) -> RacingEnv<UdpLink> {
    let link = UdpLink::connect(server.client_config()).unwrap();
    RacingEnv::new(link, EnvConfig::thesis()).unwrap()
}

#[test]
fn identification_asks_for_the_observation_angles_and_first_frame_is_observed() {
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        let id = server.accept();
        server.send_frame(&frame_at(-0.982, 0.0, 0.0));
        id
    });
    let obs = env.reset(0).unwrap();
    let id = String::from_utf8(handle.join().unwrap()).unwrap();
    assert_eq!(
        id,
        "SCR(init -90 -75 -60 -45 -30 -20 -15 -10 -5 0 5 10 15 20 30 45 60 75 90)"
    );
    assert_eq!(obs.len(), 12);
    assert!((obs[1] - 0.25).abs() < 1e-6, "track 50 m / 200 m: {obs:?}");
}

#[test]
fn a_server_that_goes_silent_mid_episode_is_an_error_not_a_hang() {
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        for k in 1..=3 {
            server.recv_action();
            server.send_frame(&frame_at(1.0 + 0.02 * k as f64, 50.0, k as f64));
        }
        server.recv_action(); // ...and never answers again.
        server
    });
    env.reset(0).unwrap();
    for _ in 0..3 {
        env.step([0.0, 1.0]).unwrap();
    }
    let started = Instant::now();
    let err = env.step([0.0, 1.0]).unwrap_err();
    let waited = started.elapsed();
    assert!(matches!(err, EnvError::ServerSilent { .. }), "{err}");
    assert!(err.to_string().contains("after an action"), "{err}");
    assert!(
        waited >= Duration::from_millis(290) && waited < Duration::from_secs(3),
        "{waited:?}"
    );
    drop(handle.join().unwrap());
}

#[test]
fn nobody_listening_is_an_identification_timeout() {
    // Take a free port and close it again: nobody listens there.
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let mut config = scr_env::UdpConfig::localhost(port);
    config.identify_timeout = Duration::from_millis(200);
    let mut env = RacingEnv::new(UdpLink::connect(config).unwrap(), EnvConfig::thesis()).unwrap();
    let started = Instant::now();
    let err = env.reset(0).unwrap_err();
    assert!(matches!(err, EnvError::ServerSilent { .. }), "{err}");
    assert!(err.to_string().contains("identifying"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(2));
    assert!(
        env.link().counters().identifications_sent >= 3,
        "retries every 5 ms (≈ 40 in 200 ms; a loaded machine sleeps longer)"
    );
}

#[test]
fn garbage_from_the_server_is_a_garbled_error_naming_the_bytes() {
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        server.recv_action();
        server.send_raw(b"(angle 0.1)(speedX zzz\0");
        server
    });
    env.reset(0).unwrap();
    let err = env.step([0.0, 1.0]).unwrap_err();
    assert!(matches!(err, EnvError::Garbled { .. }), "{err}");
    assert!(err.to_string().contains("(angle 0.1)"), "{err}");
    drop(handle.join().unwrap());
}

#[test]
fn restart_sends_meta_1_then_identifies_again_on_the_reopened_port() {
    let mut server = FakeServer::bind();
    let addr = server.addr();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(5.0, 80.0, 300.0));
        let action = server.recv_action();
        assert_eq!(action.meta, 0);
        server.send_frame(&frame_at(5.02, 80.0, 301.0));
        // The client resets: it must ask for a restart.
        let restart = server.recv_action();
        assert!(restart.is_restart(), "{restart:?}");
        server.send_raw(b"***restart***\0");
        // Like TORCS: close the port, reload, open it again; meanwhile tries are lost.
        drop(server);
        thread::sleep(Duration::from_millis(30));
        let mut server = FakeServer::bind_at(addr);
        server.accept();
        server.send_frame(&frame_at(-0.982, 0.0, 0.0));
    });
    env.reset(0).unwrap();
    env.step([0.0, 1.0]).unwrap();
    let sent_before = env.link().counters().identifications_sent;
    env.reset(1).unwrap();
    handle.join().unwrap();
    assert_eq!(env.frame().cur_lap_time, -0.982);
    assert_eq!(env.link().counters().races, 2);
    assert!(
        env.link().counters().identifications_sent - sent_before >= 2,
        "the tries while the port was closed are lost and retried"
    );
}

#[test]
fn shutdown_ends_the_episode_and_the_next_reset_waits_for_a_new_race() {
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(3.0, 100.0, 10.0));
        server.recv_action();
        server.send_raw(b"***shutdown***\0");
        // A launcher starts a new race on the same port: identify afresh, no meta 1.
        let id = server.accept();
        assert!(id.starts_with(b"SCR(init"));
        server.send_frame(&frame_at(-0.982, 0.0, 0.0));
    });
    env.reset(0).unwrap();
    let step = env.step([0.0, 1.0]).unwrap();
    assert!(step.truncated && !step.terminated);
    assert_eq!(step.info.end_reason, Some(EndReason::RaceOver));
    assert_eq!(step.reward, 0.0);
    assert!(matches!(
        env.step([0.0, 1.0]),
        Err(EnvError::EpisodeOver(EndReason::RaceOver))
    ));
    env.reset(1).unwrap();
    handle.join().unwrap();
    assert_eq!(env.frame().cur_lap_time, -0.982);
}

#[test]
fn datagrams_from_a_foreign_socket_are_ignored() {
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let client_addr = env.link().local_addr().unwrap();
    let handle = thread::spawn(move || {
        let stranger = UdpSocket::bind("127.0.0.1:0").unwrap();
        let mut bogus = Vec::new();
        frame_at(9.0, 250.0, 999.0).encode_into(&mut bogus);
        server.accept();
        stranger.send_to(&bogus, client_addr).unwrap();
        thread::sleep(Duration::from_millis(10));
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        server.recv_action();
        stranger.send_to(b"***shutdown***\0", client_addr).unwrap();
        stranger.send_to(&bogus, client_addr).unwrap();
        thread::sleep(Duration::from_millis(10));
        server.send_frame(&frame_at(1.02, 60.0, 1.0));
    });
    env.reset(0).unwrap();
    assert_eq!(env.frame().speed_x, 50.0);
    let step = env.step([0.0, 1.0]).unwrap();
    handle.join().unwrap();
    assert_eq!(step.info.frame.speed_x, 60.0);
    assert!(!step.done());
}

#[test]
fn late_answers_are_counted_from_curlaptime_jumps_and_stale_frames_skipped() {
    use std::sync::mpsc::channel;
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let (policy_is_slow, slow) = channel::<()>();
    let (frames_queued, queued) = channel::<()>();
    let (step_done, done) = channel::<()>();
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        // Our policy is thinking; TORCS times out and runs two ticks without us.
        slow.recv().unwrap();
        server.send_frame(&frame_at(1.02, 50.0, 1.0));
        server.send_frame(&frame_at(1.042, 50.0, 2.0));
        frames_queued.send(()).unwrap();
        server.recv_action();
        // Answer only after the client has looked at its queue.
        done.recv().unwrap();
        server.send_frame(&frame_at(1.062, 50.0, 3.0));
        // Stay bound until the client's next action arrives: an action sent to a closed
        // port comes back as ICMP "port unreachable", which Linux reports on the client's
        // next receive before the frame already queued (a flaky ConnectionRefused).
        server.recv_action();
    });
    env.reset(0).unwrap();
    policy_is_slow.send(()).unwrap();
    queued.recv().unwrap();
    // Loopback delivery is immediate, but give the kernel a moment on a busy machine.
    thread::sleep(Duration::from_millis(20));
    let first = env.step([0.0, 1.0]).unwrap();
    step_done.send(()).unwrap();
    assert_eq!(
        first.info.frame.cur_lap_time, 1.042,
        "the newest queued frame is used"
    );
    assert_eq!(first.info.late_ticks, 1);
    let second = env.step([0.0, 1.0]).unwrap();
    handle.join().unwrap();
    assert_eq!(second.info.frame.cur_lap_time, 1.062);
    assert_eq!(second.info.late_ticks, 0);
    assert_eq!(env.stats().late_answers, 1);
    assert_eq!(env.link().counters().stale_frames, 1);
}

#[test]
fn a_restart_that_never_comes_falls_back_to_identifying_afresh() {
    // A server that gave the race up (its ***shutdown*** lost) waits for an
    // identification and reads meta 1 as nothing: the reset identifies anyway.
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        // The meta 1 arrives; this server ignores it.
        assert!(server.recv_action().is_restart());
        server.accept();
        server.send_frame(&frame_at(-0.982, 0.0, 0.0));
    });
    env.reset(0).unwrap();
    let started = Instant::now();
    env.reset(1).unwrap();
    let waited = started.elapsed();
    handle.join().unwrap();
    assert_eq!(env.frame().cur_lap_time, -0.982);
    assert!(
        waited >= Duration::from_secs(2) && waited < Duration::from_secs(5),
        "restart_timeout is 2 s: {waited:?}"
    );
    assert_eq!(env.link().counters().restarts_unanswered, 1);
    assert_eq!(env.link().counters().races, 2);
}

#[test]
fn a_server_that_gave_the_race_up_is_not_asked_to_restart() {
    // Between episodes the server ticked on without answers and then sent
    // ***shutdown*** (erl-racing serve's silence limit): all of it waits in the queue.
    let mut server = FakeServer::bind();
    let mut env = env_for(&server);
    let (queued, is_queued) = std::sync::mpsc::channel::<()>();
    let (reset_done, episode_over) = std::sync::mpsc::channel::<()>();
    let handle = thread::spawn(move || {
        server.accept();
        server.send_frame(&frame_at(1.0, 50.0, 0.0));
        episode_over.recv().unwrap();
        for k in 1..=5 {
            server.send_frame(&frame_at(1.0 + 0.02 * f64::from(k), 50.0, 0.0));
        }
        server.send_raw(b"***shutdown***\0");
        queued.send(()).unwrap();
        // The next datagram is the new identification, not a meta 1.
        let next = server.recv();
        assert!(
            next.starts_with(b"SCR(init"),
            "{:?}",
            String::from_utf8_lossy(&next)
        );
        server.send_raw(b"***identified***\0");
        server.send_frame(&frame_at(-0.982, 0.0, 0.0));
    });
    env.reset(0).unwrap();
    reset_done.send(()).unwrap();
    is_queued.recv().unwrap();
    thread::sleep(Duration::from_millis(20));
    let started = Instant::now();
    env.reset(1).unwrap();
    handle.join().unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(1),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(env.frame().cur_lap_time, -0.982);
    assert_eq!(env.link().counters().restarts_unanswered, 0);
}
