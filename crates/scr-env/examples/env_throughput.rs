//! Steps per second of the environment over each link, as a Markdown table: per
//! wall-clock second and per CPU second of this process (Linux `/proc/self/stat`),
//! which stays meaningful on a machine shared with other work.
//! Run: `cargo run --release -p scr-env --example env_throughput [track-name | track.xml] [steps]`.
use std::time::{Duration, Instant};

use scr_env::{EnvConfig, Link, RacingEnv, SimLink, Starts, UdpConfig, UdpLink, VecEnv};
use scr_sim::server::{Server, ServerOptions};
use scr_sim::track::Track;
use scr_sim::world::SimConfig;

fn driver(obs: &[f32]) -> [f32; 2] {
    let steer = obs[0] * 10.0 - obs[8] * 0.3;
    [
        steer,
        ((60.0 + 190.0 * obs[4] - obs[9] * 300.0) / 20.0).clamp(-1.0, 1.0),
    ]
}

/// CPU seconds this process has used (user + system), from `/proc/self/stat`.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses): utime is the 12th, stime the 13th.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let ticks: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|v| v.parse().ok())
        .collect();
    ticks.iter().sum::<f64>() / 100.0 // USER_HZ is 100 on Linux
}

/// (steps per wall second, steps per CPU second) of `run`, which returns its step count.
fn measure(mut run: impl FnMut() -> u32) -> (f64, f64) {
    let (wall, cpu) = (Instant::now(), cpu_seconds());
    let steps = f64::from(run());
    (
        steps / wall.elapsed().as_secs_f64(),
        steps / (cpu_seconds() - cpu).max(0.01),
    )
}

/// Steps `env` for `steps` steps (resetting with new seeds as episodes end).
fn rate<L: Link>(env: &mut RacingEnv<L>, steps: u32) -> (f64, f64) {
    let mut seed = 0;
    let mut obs = env.reset(seed).unwrap();
    measure(|| {
        for _ in 0..steps {
            let step = env.step(driver(&obs)).unwrap();
            obs = if step.done() {
                seed += 1;
                env.reset(seed).unwrap()
            } else {
                step.observation
            };
        }
        steps
    })
}

/// Median of five runs, for each of the two rates.
fn median(mut f: impl FnMut() -> (f64, f64)) -> (f64, f64) {
    let runs: Vec<(f64, f64)> = (0..5).map(|_| f()).collect();
    let mid = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[2]
    };
    (
        mid(runs.iter().map(|r| r.0).collect()),
        mid(runs.iter().map(|r| r.1).collect()),
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "e-track-2".into());
    let steps: u32 = std::env::args().nth(2).map_or(Ok(5000), |s| s.parse())?;
    let track = if arg.ends_with(".xml") {
        Track::from_torcs_xml(&arg)?
    } else {
        Track::builtin(&arg)?
    };
    let sim = SimConfig::default();
    let config = EnvConfig::thesis();
    let local = |wire| {
        let link = SimLink::new(track.clone(), sim.clone(), Starts::Random).with_wire_exact(wire);
        RacingEnv::new(link, config.clone()).unwrap()
    };
    let exact = median(|| rate(&mut local(true), steps));
    let raw = median(|| rate(&mut local(false), steps));

    let options = ServerOptions {
        timeout: Duration::from_secs(1),
        sim: sim.clone(),
        ..ServerOptions::default()
    };
    let server = Server::bind(track.clone(), 0, options)?;
    let (port, stop) = (server.ports()[0], server.handle());
    let serving = std::thread::spawn(move || server.run());
    let mut udp_env = RacingEnv::new(
        UdpLink::connect(UdpConfig::localhost(port))?,
        config.clone(),
    )?;
    let udp = median(|| rate(&mut udp_env, steps));
    stop.shutdown();
    drop(udp_env);
    serving.join().expect("server thread").ok();

    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut vector = VecEnv::embedded(track.clone(), &sim, Starts::Random, threads, &config)?;
    let vec_rate = median(|| {
        let seeds: Vec<u64> = (0..threads as u64).collect();
        let mut obs = vector.reset(&seeds).unwrap();
        measure(|| {
            for _ in 0..steps / threads as u32 {
                let actions: Vec<[f32; 2]> = obs.iter().map(|o| driver(o)).collect();
                for (i, step) in vector.step(&actions).unwrap().into_iter().enumerate() {
                    let step = step.unwrap();
                    obs[i] = if step.done() {
                        vector.reset_one(i, 1000 + i as u64).unwrap()
                    } else {
                        step.observation
                    };
                }
            }
            steps / threads as u32 * threads as u32
        })
    });

    println!(
        "| link ({}, {steps} steps, median of 5) | steps/s (wall) | steps/CPU-s | CPU-s ratio vs SimLink wire-exact |",
        track.name()
    );
    println!("| --- | --- | --- | --- |");
    for (name, r) in [
        ("SimLink, wire-exact (default)", exact),
        ("SimLink, raw f64", raw),
        ("UdpLink → scr-sim server, loopback", udp),
        (&*format!("VecEnv of {threads} SimLinks (total)"), vec_rate),
    ] {
        println!(
            "| {name} | {:.0} | {:.0} | {:.2} |",
            r.0,
            r.1,
            r.1 / exact.1
        );
    }
    Ok(())
}
