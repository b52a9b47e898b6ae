//! The same episode over UDP against scr-sim's server on loopback gives the same
//! observations and rewards as in process, bit for bit, restart included.
#![cfg(feature = "embedded")]

mod common;

use std::time::Duration;

use scr_env::{EnvConfig, RacingEnv, SimLink, Starts, UdpConfig, UdpLink, VecEnv};
use scr_sim::server::{Server, ServerOptions};
use scr_sim::world::SimConfig;

fn driver(obs: &[f32]) -> [f32; 2] {
    let (angle, front, track_pos, speed) = (obs[0], obs[4], obs[8], obs[9] * 300.0);
    let steer = angle * 10.0 - track_pos * 0.3;
    [
        steer,
        ((60.0 + 190.0 * front - speed) / 20.0).clamp(-1.0, 1.0),
    ]
}

/// Observations and rewards of one episode of at most `limit` steps.
fn episode<L: scr_env::Link>(env: &mut RacingEnv<L>, limit: usize) -> (Vec<Vec<f32>>, Vec<f64>) {
    let mut obs = env.reset(0).unwrap();
    let (mut observations, mut rewards) = (vec![obs.clone()], Vec::new());
    for _ in 0..limit {
        let step = env.step(driver(&obs)).unwrap();
        obs = step.observation.clone();
        observations.push(step.observation.clone());
        rewards.push(step.reward);
        if step.done() {
            break;
        }
    }
    (observations, rewards)
}

#[test]
fn udp_and_in_process_episodes_are_identical() {
    let options = ServerOptions {
        // Lockstep: the server waits for every action, so timing cannot differ.
        timeout: Duration::from_secs(1),
        sim: SimConfig::default(),
        ..ServerOptions::default()
    };
    let server = Server::bind(common::oval(), 0, options).unwrap();
    let port = server.ports()[0];
    let stop = server.handle();
    let serving = std::thread::spawn(move || server.run());

    let mut config = EnvConfig::thesis();
    config.termination.max_steps = Some(600);
    // A slow retry: on a loaded machine a 5 ms retry can deliver a second
    // identification, which the server reads as an all-default first action.
    let udp_config = UdpConfig {
        identify_retry: Duration::from_millis(500),
        ..UdpConfig::localhost(port)
    };
    let mut udp = RacingEnv::new(UdpLink::connect(udp_config).unwrap(), config.clone()).unwrap();
    let link = SimLink::new(common::oval(), SimConfig::default(), Starts::Configured);
    let mut local = RacingEnv::new(link, config).unwrap();

    for episode_index in 0..2 {
        let over_udp = episode(&mut udp, 600);
        let in_process = episode(&mut local, 600);
        assert_eq!(
            over_udp.0.len(),
            601,
            "episode {episode_index} ran its 600 steps"
        );
        assert_eq!(over_udp, in_process, "episode {episode_index}");
        assert_eq!(udp.stats(), local.stats());
    }
    // The second episode came after a meta-1 restart and a new identification.
    assert_eq!(udp.link().counters().races, 2);
    assert_eq!(udp.stats().late_answers, 0);

    stop.shutdown();
    let reports = serving.join().unwrap().unwrap();
    assert_eq!(reports[0].counts.races, 2);
    // Only the tick after our last step went unanswered: the episode ended on our side.
    assert!(reports[0].counts.timeouts <= 1, "{:?}", reports[0]);
}

#[test]
fn a_vector_of_embedded_envs_steps_in_parallel_like_each_alone() {
    let config = EnvConfig::thesis();
    let mut vector = VecEnv::embedded(
        common::oval(),
        &SimConfig::default(),
        Starts::Random,
        3,
        &config,
    )
    .unwrap();
    let seeds = [1, 2, 3];
    let mut obs = vector.reset(&seeds).unwrap();
    let mut rewards = vec![Vec::new(); 3];
    for _ in 0..300 {
        let actions: Vec<[f32; 2]> = obs.iter().map(|o| driver(o)).collect();
        let steps = vector.step(&actions).unwrap();
        for (i, step) in steps.into_iter().enumerate() {
            let step = step.unwrap();
            rewards[i].push(step.reward);
            obs[i] = if step.done() {
                vector.reset_one(i, seeds[i] + 100).unwrap()
            } else {
                step.observation
            };
        }
    }
    for (i, &seed) in seeds.iter().enumerate() {
        let link = SimLink::new(common::oval(), SimConfig::default(), Starts::Random);
        let mut alone = RacingEnv::new(link, config.clone()).unwrap();
        let mut o = alone.reset(seed).unwrap();
        for (k, &r) in rewards[i].iter().enumerate() {
            let step = alone.step(driver(&o)).unwrap();
            assert_eq!(step.reward, r, "env {i} step {k}");
            o = if step.done() {
                alone.reset(seed + 100).unwrap()
            } else {
                step.observation
            };
        }
    }
    assert!(
        vector.step(&[[0.0, 0.0]]).is_err(),
        "one action per environment"
    );
}
