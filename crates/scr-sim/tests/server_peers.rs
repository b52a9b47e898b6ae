//! Who the server listens to: only the client that identified. Strangers' datagrams
//! are counted and dropped, a silent client loses its race to the next one, and
//! options that make no server are refused. Loopback (127.0.0.1) only.

use std::net::{IpAddr, Ipv4Addr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use scr_proto::{Action, SensorFrame, Strictness};
use scr_sim::bot::SimpleDriver;
use scr_sim::server::{Server, ServerError, ServerHandle, ServerOptions, SessionReport};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;

const INIT: &[u8] = b"SCR(init -90 -75 -60 -45 -30 -20 -15 -10 -5 0 5 10 15 20 30 45 60 75 90)";

fn client(port: u16) -> UdpSocket {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    s.connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s
}

fn recv(s: &UdpSocket) -> Vec<u8> {
    let mut buf = [0u8; 2048];
    let n = s.recv(&mut buf).expect("no datagram from the server");
    buf[..n].to_vec()
}

fn send(s: &UdpSocket, a: &Action) {
    let mut out = Vec::new();
    a.encode_into(&mut out);
    s.send(&out).unwrap();
}

fn start(
    options: ServerOptions,
) -> (
    u16,
    ServerHandle,
    std::thread::JoinHandle<Vec<SessionReport>>,
) {
    let server = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap();
    let port = server.ports()[0];
    let handle = server.handle();
    (
        port,
        handle,
        std::thread::spawn(move || server.run().unwrap()),
    )
}

/// One lap of the oval with the simple driver; every datagram the client received.
/// `identified` runs once the server has answered the identification.
fn lap(port: u16, identified: impl FnOnce()) -> Vec<Vec<u8>> {
    let c = client(port);
    c.send(INIT).unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    identified();
    let mut driver = SimpleDriver::new();
    let mut received = Vec::new();
    loop {
        let msg = recv(&c);
        received.push(msg.clone());
        if msg == b"***shutdown***\0" {
            return received;
        }
        let frame = SensorFrame::parse(&msg[..msg.len() - 1], Strictness::Strict)
            .unwrap_or_else(|e| panic!("{e}: {:?}", String::from_utf8_lossy(&msg)));
        send(&c, &driver.drive(&frame));
        assert!(received.len() < 20_000, "no end of race after 20000 ticks");
    }
}

fn one_lap_race() -> ServerOptions {
    ServerOptions {
        // Lockstep: a tick waits for its action, so timing cannot change the lap.
        timeout: Duration::from_secs(2),
        sim: SimConfig {
            laps: Some(1),
            ..SimConfig::default()
        },
        ..ServerOptions::default()
    }
}

#[test]
fn a_stranger_flooding_actions_and_meta_1_changes_nothing_and_is_counted() {
    let (port, _, server) = start(one_lap_race());
    let undisturbed = lap(port, || {});
    let quiet = server.join().unwrap();
    assert_eq!(quiet[0].counts.foreign, 0);

    let (port, handle, server) = start(one_lap_race());
    let flooding = Arc::new(AtomicBool::new(true));
    let mut stranger = None;
    // The flood starts once the client owns the race (first come, first served).
    let disturbed = lap(port, || {
        let flooding = Arc::clone(&flooding);
        stranger = Some(std::thread::spawn(move || {
            let s = UdpSocket::bind("127.0.0.1:0").unwrap();
            let junk: [&[u8]; 3] = [b"(accel 0)(brake 1)(steer 1)(gear 1)", b"(meta 1)", INIT];
            let mut sent = 0u64;
            while flooding.load(Ordering::SeqCst) {
                s.send_to(junk[(sent % 3) as usize], ("127.0.0.1", port))
                    .unwrap();
                sent += 1;
                std::thread::sleep(Duration::from_micros(200));
            }
            sent
        }));
        // Give the stranger a head start on the client's first action.
        std::thread::sleep(Duration::from_millis(5));
    });
    let live = handle.counts()[0];
    flooding.store(false, Ordering::SeqCst);
    let sent = stranger.unwrap().join().unwrap();
    let reports = server.join().unwrap();

    assert_eq!(disturbed.len(), undisturbed.len());
    assert!(disturbed == undisturbed, "the flood changed the lap");
    assert_eq!(reports[0].lap_times, quiet[0].lap_times);
    let counts = reports[0].counts;
    assert_eq!(counts.races, 1);
    assert_eq!(
        counts.ticks, quiet[0].counts.ticks,
        "a dropped datagram is no tick"
    );
    assert!(
        live.foreign > 0,
        "the counts are visible while it runs: {live:?}"
    );
    // Stranger datagrams after the race are ignored as non-identifications.
    assert!(counts.foreign > 100, "{counts:?} of {sent} sent");
    assert!(
        counts.foreign + counts.ignored <= sent,
        "{counts:?} of {sent} sent"
    );
}

#[test]
fn a_silent_client_loses_its_race_and_the_next_client_is_served() {
    let (port, handle, server) = start(ServerOptions {
        timeout: Duration::from_millis(5),
        silence_limit: Some(Duration::from_millis(200)),
        ..ServerOptions::default()
    });
    let first = client(port);
    first.send(INIT).unwrap();
    assert_eq!(recv(&first), b"***identified***\0");
    for _ in 0..10 {
        recv(&first);
        send(
            &first,
            &Action {
                accel: 1.0,
                ..Action::default()
            },
        );
    }
    // Silence: the server keeps ticking, then gives the race up.
    let mut frames = 0;
    loop {
        let msg = recv(&first);
        if msg == b"***shutdown***\0" {
            break;
        }
        frames += 1;
        assert!(frames < 1000, "still racing a silent client");
    }
    // ≈ 200 ms of 5 ms timeouts; a loaded machine only makes ticks rarer.
    assert!(frames >= 10, "{frames}");

    let second = client(port);
    second.send(b"SCR").unwrap();
    assert_eq!(recv(&second), b"***identified***\0");
    let msg = recv(&second);
    let f = SensorFrame::parse(&msg[..msg.len() - 1], Strictness::Strict).unwrap();
    assert_eq!(f.cur_lap_time, -0.982, "a new race from the start");
    assert_eq!(f.dist_raced, 0.0);
    let counts = handle.counts()[0];
    assert_eq!((counts.races, counts.abandoned), (2, 1), "{counts:?}");

    handle.shutdown();
    send(&second, &Action::default());
    server.join().unwrap();
}

#[test]
fn the_server_listens_on_the_address_it_is_given() {
    let options = ServerOptions {
        address: IpAddr::V4(Ipv4Addr::LOCALHOST),
        ..ServerOptions::default()
    };
    let server = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap();
    let addr = server.local_addrs()[0];
    assert_eq!(addr.ip(), IpAddr::V4(Ipv4Addr::LOCALHOST));
    drop(server);

    // 192.0.2.1 is TEST-NET-1: no interface of this machine has it.
    let options = ServerOptions {
        address: "192.0.2.1".parse().unwrap(),
        ..ServerOptions::default()
    };
    let err = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap_err();
    assert!(matches!(err, ServerError::Bind { .. }), "{err}");
    assert!(err.to_string().contains("192.0.2.1"), "{err}");
}

#[test]
fn options_that_make_no_server_are_refused_naming_the_option() {
    let track = Track::builtin("e-track-5").unwrap();
    let refused = |port: u16, options: ServerOptions| {
        Server::bind(track.clone(), port, options)
            .unwrap_err()
            .to_string()
    };
    let err = refused(
        65535,
        ServerOptions {
            clients: 3,
            ..ServerOptions::default()
        },
    );
    assert!(err.contains("port") && err.contains("65535"), "{err}");
    let err = refused(
        0,
        ServerOptions {
            clients: 0,
            ..ServerOptions::default()
        },
    );
    assert!(err.contains("clients = 0"), "{err}");
    let err = refused(
        0,
        ServerOptions {
            sim: SimConfig {
                laps: Some(0),
                ..SimConfig::default()
            },
            ..ServerOptions::default()
        },
    );
    assert!(err.contains("laps = 0"), "{err}");
}
