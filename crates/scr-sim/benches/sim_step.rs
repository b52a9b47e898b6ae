//! Control steps per second: in process (one 20/22 ms SCR tick of 500 Hz
//! physics, every sensor including the 19 range finders, and the simple
//! driver's control law), and over UDP on loopback (one sensor message out,
//! one action back, through the SCR server).

use std::net::UdpSocket;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use scr_proto::{SensorFrame, Strictness};
use scr_sim::bot::SimpleDriver;
use scr_sim::server::{Server, ServerOptions};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// A simulation past the countdown, with the simple driver at speed.
fn running(track: &str) -> (Simulation, SimpleDriver) {
    let config = SimConfig {
        countdown: false,
        lap_time_limit: false,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(Track::builtin(track).unwrap(), config);
    sim.set_angles(SimpleDriver::ANGLES);
    let mut driver = SimpleDriver::new();
    let mut f = SensorFrame::default();
    for _ in 0..500 {
        sim.sensors_into(&mut f);
        sim.step(&driver.drive(&f));
    }
    (sim, driver)
}

fn in_process(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_step");
    group.throughput(Throughput::Elements(1));
    for track in ["e-track-5", "e-track-2"] {
        let (mut sim, mut driver) = running(track);
        let mut f = SensorFrame::default();
        group.bench_function(format!("{track}/tick+sensors+driver"), |b| {
            b.iter(|| {
                sim.sensors_into(&mut f);
                let o = sim.step(&driver.drive(&f));
                if o.race_over {
                    sim.restart();
                }
            })
        });
        let (sim, _) = running(track);
        group.bench_function(format!("{track}/sensors only"), |b| {
            b.iter(|| sim.sensors_into(&mut f))
        });
    }
    group.finish();
}

fn over_udp(c: &mut Criterion) {
    let options = ServerOptions {
        timeout: Duration::from_secs(1),
        sim: SimConfig {
            lap_time_limit: false,
            ..SimConfig::default()
        },
        ..ServerOptions::default()
    };
    let server = Server::bind(Track::builtin("e-track-5").unwrap(), 0, options).unwrap();
    let port = server.ports()[0];
    let handle = server.handle();
    let thread = std::thread::spawn(move || server.run());
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.connect(("127.0.0.1", port)).unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    sock.send(b"SCR(init -90 -75 -60 -45 -30 -20 -15 -10 -5 0 5 10 15 20 30 45 60 75 90)")
        .unwrap();
    let mut buf = [0u8; 2048];
    let _identified = sock.recv(&mut buf).unwrap();
    let mut n = sock.recv(&mut buf).unwrap();
    let mut driver = SimpleDriver::new();
    let mut f = SensorFrame::default();
    let mut out = Vec::with_capacity(128);
    let mut group = c.benchmark_group("udp_step");
    group.throughput(Throughput::Elements(1));
    group.bench_function("e-track-5/round trip", |b| {
        b.iter(|| {
            let _ = f.parse_into(&buf[..n.saturating_sub(1)], Strictness::Lenient);
            out.clear();
            driver.drive(&f).encode_into(&mut out);
            sock.send(&out).unwrap();
            n = sock.recv(&mut buf).unwrap();
        })
    });
    group.finish();
    handle.shutdown();
    let _ = sock.send(b"(meta 0)");
    let _ = thread.join();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(5)).sample_size(30);
    targets = in_process, over_udp
}
criterion_main!(benches);
