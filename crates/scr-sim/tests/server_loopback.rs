//! The SCR UDP server on loopback, driven by a plain client written here with
//! std's UdpSocket and scr-proto: handshake, one message per tick, timeouts,
//! bad datagrams, restart, end of race, shutdown on request, several ports.

use std::net::UdpSocket;
use std::time::Duration;

use scr_proto::{Action, SensorFrame, Strictness};
use scr_sim::bot::SimpleDriver;
use scr_sim::server::{Server, ServerOptions};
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

/// Receives one sensor message and checks the NUL terminator.
fn recv_frame(s: &UdpSocket) -> SensorFrame {
    let msg = recv(s);
    assert_eq!(
        msg.last(),
        Some(&0),
        "datagram does not end with NUL: {:?}",
        String::from_utf8_lossy(&msg)
    );
    SensorFrame::parse(&msg[..msg.len() - 1], Strictness::Strict)
        .unwrap_or_else(|e| panic!("{e}: {:?}", String::from_utf8_lossy(&msg)))
}

fn send(s: &UdpSocket, a: &Action) {
    let mut out = Vec::new();
    a.encode_into(&mut out);
    s.send(&out).unwrap();
}

fn start(
    options: ServerOptions,
) -> (
    Vec<u16>,
    scr_sim::server::ServerHandle,
    std::thread::JoinHandle<Vec<scr_sim::server::SessionReport>>,
) {
    let track = Track::builtin("e-track-5").unwrap();
    let server = Server::bind(track, 0, options).unwrap();
    let ports = server.ports();
    let handle = server.handle();
    (
        ports,
        handle,
        std::thread::spawn(move || server.run().unwrap()),
    )
}

#[test]
fn handshake_ticks_bad_datagrams_restart_and_shutdown() {
    let (ports, handle, server) = start(ServerOptions {
        timeout: Duration::from_secs(2),
        ..ServerOptions::default()
    });
    let c = client(ports[0]);

    // Junk before identification gets no answer.
    c.send(b"hello").unwrap();
    c.set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    let mut buf = [0u8; 64];
    assert!(c.recv(&mut buf).is_err(), "the server answered junk");
    c.set_read_timeout(Some(Duration::from_secs(5))).unwrap();

    c.send(INIT).unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    let mut driver = SimpleDriver::new();
    let mut f = recv_frame(&c);
    assert!((f.cur_lap_time + 0.982).abs() < 1e-9);
    // The client's angles were taken: ±90° rays read the edges, ±75° are longer.
    assert!((f.track[0] + f.track[18] - 20.0).abs() < 0.01);
    for k in 0..200 {
        if k == 100 {
            // Not an action at all: TORCS reads it as all defaults, and so do we.
            c.send(&[0xff, 0xfe, b'(', b'(', 0x80]).unwrap();
            c.send(&vec![b'x'; 1500]).unwrap();
            let _ = recv_frame(&c);
            f = recv_frame(&c);
            continue;
        }
        send(&c, &driver.drive(&f));
        let next = recv_frame(&c);
        let dt = next.cur_lap_time - f.cur_lap_time;
        assert!(
            (dt - 0.02).abs() < 1e-6
                || (dt - 0.022).abs() < 1e-6
                || (f.cur_lap_time < 0.0 && next.cur_lap_time > 0.0),
            "tick {k}: {} -> {}",
            f.cur_lap_time,
            next.cur_lap_time
        );
        f = next;
    }
    assert!(f.speed_x > 30.0, "{}", f.speed_x);

    send(&c, &Action::restart());
    assert_eq!(recv(&c), b"***restart***\0");
    c.send(b"SCR").unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    let f = recv_frame(&c);
    assert!((f.cur_lap_time + 0.982).abs() < 1e-9 && f.dist_raced == 0.0);
    // Plain "SCR" means the server's default angles, −90…90 by 10°.
    assert!((f.track[9] - 200.0).abs() < 1e-9 || f.track[9] > 100.0);

    handle.shutdown();
    send(&c, &Action::default());
    loop {
        let msg = recv(&c);
        if msg == b"***shutdown***\0" {
            break;
        }
        assert!(
            msg.starts_with(b"(angle "),
            "{:?}",
            String::from_utf8_lossy(&msg)
        );
        send(&c, &Action::default());
    }
    let reports = server.join().unwrap();
    assert_eq!(reports[0].counts.races, 2);
    assert_eq!(reports[0].counts.ignored, 1);
}

#[test]
fn a_silent_client_gets_one_message_per_timeout_with_the_last_action() {
    let (ports, handle, server) = start(ServerOptions {
        timeout: Duration::from_millis(5),
        ..ServerOptions::default()
    });
    let c = client(ports[0]);
    c.send(INIT).unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    let first = recv_frame(&c);
    let mut last = first.cur_lap_time;
    for _ in 0..20 {
        let f = recv_frame(&c);
        let dt = f.cur_lap_time - last;
        assert!(
            (dt - 0.02).abs() < 1e-6 || (dt - 0.022).abs() < 1e-6,
            "{dt}"
        );
        last = f.cur_lap_time;
    }
    handle.shutdown();
    let reports = server.join().unwrap();
    assert!(reports[0].counts.timeouts >= 20, "{:?}", reports[0]);
}

#[test]
fn the_race_ends_with_shutdown_after_the_last_lap() {
    // One lap of the oval from the grid: the line 25 m ahead starts lap 1, the next
    // crossing ends the race (about 2000 ticks).
    let options = ServerOptions {
        timeout: Duration::from_secs(2),
        sim: SimConfig {
            laps: Some(1),
            ..SimConfig::default()
        },
        ..ServerOptions::default()
    };
    let (ports, _handle, server) = start(options);
    let c = client(ports[0]);
    c.send(INIT).unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    let mut driver = SimpleDriver::new();
    let mut last = None;
    let mut shut_down = false;
    for _ in 0..20_000 {
        let msg = recv(&c);
        if msg == b"***shutdown***\0" {
            shut_down = true;
            break;
        }
        let f = SensorFrame::parse(&msg[..msg.len() - 1], Strictness::Strict).unwrap();
        send(&c, &driver.drive(&f));
        last = Some(f);
    }
    assert!(shut_down, "no ***shutdown*** after 20000 ticks");
    let f = last.unwrap();
    // It crossed the line (distFromStart wrapped) and the batch ran out within 2 s.
    assert!(f.dist_from_start < 100.0, "{}", f.dist_from_start);
    assert!(f.cur_lap_time < 10.0, "{}", f.cur_lap_time);
    assert!(f.last_lap_time > 20.0, "{}", f.last_lap_time);
    let reports = server.join().unwrap();
    assert_eq!(reports[0].lap_times.len(), 1);
}

#[test]
fn several_clients_get_consecutive_ports_and_their_own_race() {
    let track = Track::builtin("e-track-5").unwrap();
    let options = ServerOptions {
        clients: 2,
        timeout: Duration::from_secs(2),
        ..ServerOptions::default()
    };
    // Find two free consecutive ports near a base; skip if the machine has none.
    let Some(server) = (34_000..34_200)
        .step_by(2)
        .find_map(|p| Server::bind(track.clone(), p, options.clone()).ok())
    else {
        eprintln!("skipping: no two consecutive free ports");
        return;
    };
    let ports = server.ports();
    assert_eq!(ports[1], ports[0] + 1);
    let handle = server.handle();
    let t = std::thread::spawn(move || server.run().unwrap());
    let a = client(ports[0]);
    let b = client(ports[1]);
    a.send(INIT).unwrap();
    b.send(b"SCR").unwrap();
    assert_eq!(recv(&a), b"***identified***\0");
    assert_eq!(recv(&b), b"***identified***\0");
    let (fa, fb) = (recv_frame(&a), recv_frame(&b));
    assert_eq!((fa.race_pos, fb.race_pos), (1, 1));
    for _ in 0..60 {
        send(
            &a,
            &Action {
                accel: 1.0,
                ..Action::default()
            },
        );
        send(&b, &Action::default());
        recv_frame(&a);
        recv_frame(&b);
    }
    handle.shutdown();
    send(&a, &Action::default());
    send(&b, &Action::default());
    let reports = t.join().unwrap();
    assert_eq!(reports.len(), 2);
    assert!(reports.iter().all(|r| r.counts.races == 1));
}

#[test]
fn real_time_mode_paces_ticks_to_the_wall_clock() {
    let options = ServerOptions {
        real_time: true,
        timeout: Duration::from_secs(2),
        ..ServerOptions::default()
    };
    let (ports, handle, server) = start(options);
    let c = client(ports[0]);
    c.send(INIT).unwrap();
    assert_eq!(recv(&c), b"***identified***\0");
    let first = recv_frame(&c);
    let t0 = std::time::Instant::now();
    let mut last = first;
    for _ in 0..25 {
        send(&c, &Action::default());
        last = recv_frame(&c);
    }
    let simulated = last.cur_lap_time - first.cur_lap_time;
    assert!(simulated > 0.49, "{simulated}");
    // Never ahead of the wall clock (a loaded machine may only make it slower).
    assert!(
        t0.elapsed().as_secs_f64() >= simulated - 0.03,
        "{:?} for {simulated} s",
        t0.elapsed()
    );
    handle.shutdown();
    send(&c, &Action::default());
    server.join().unwrap();
}
