//! Episodes on the embedded simulator with scripted drivers: reward, termination
//! and lap timing behave as `docs/environment.md` specifies.
#![cfg(feature = "embedded")]

mod common;

use scr_env::reward::{longitudinal_speed, progress};
use scr_env::{
    Action, EndReason, EnvConfig, Link, Penalty, RacingEnv, SensorFrame, SimLink, Starts, Step,
    Tick,
};
use scr_sim::world::SimConfig;

/// The capture's test client, on the normalised observation: steer along the axis
/// and back to it, faster when the road ahead is free.
fn follow_the_axis(obs: &[f32]) -> [f32; 2] {
    let (angle, front, track_pos, speed) = (obs[0], obs[4], obs[8], obs[9] * 300.0);
    let steer = angle * 10.0 - track_pos * 0.3;
    let target = 60.0 + 190.0 * front;
    [steer, ((target - speed) / 20.0).clamp(-1.0, 1.0)]
}

fn grid_env(config: EnvConfig) -> RacingEnv<SimLink> {
    let link = SimLink::new(common::oval(), SimConfig::default(), Starts::Configured);
    RacingEnv::new(link, config).unwrap()
}

/// Runs `policy` until the episode ends; returns every step.
fn run(env: &mut RacingEnv<SimLink>, seed: u64, policy: impl Fn(&[f32]) -> [f32; 2]) -> Vec<Step> {
    let mut obs = env.reset(seed).unwrap();
    let mut steps = Vec::new();
    loop {
        let step = env.step(policy(&obs)).unwrap();
        obs = step.observation.clone();
        let done = step.done();
        steps.push(step);
        if done {
            return steps;
        }
        assert!(steps.len() < 20_000, "episode never ended");
    }
}

/// The reward the thesis formula gives for a step's frame.
fn expected_reward(step: &Step) -> f64 {
    let f = &step.info.frame;
    let penalty = Penalty::thesis().value(f.track_pos, step.info.damage_delta > 0.0);
    progress(f.speed_x, f.angle, penalty)
}

#[test]
fn the_scripted_driver_completes_a_timed_lap_from_the_grid() {
    let mut env = grid_env(EnvConfig::evaluation_lap());
    let steps = run(&mut env, 0, follow_the_axis);
    let last = steps.last().unwrap();
    assert!(last.terminated && !last.truncated);
    assert_eq!(last.info.end_reason, Some(EndReason::LapsCompleted));
    let stats = last.info.episode.as_ref().unwrap();
    // The grid is 25 m before the line: the first crossing records no time, the
    // second records the lap including the grid run.
    assert_eq!(stats.line_crossings, 2);
    assert_eq!(stats.lap_times.len(), 1);
    let lap = stats.lap_times[0];
    assert!((20.0..80.0).contains(&lap), "lap time {lap}");
    assert_eq!(last.info.frame.last_lap_time, lap);
    // The lap took as long as its ticks (20 or 22 ms each), countdown excluded.
    let racing_ticks = steps
        .iter()
        .filter(|s| s.info.frame.cur_lap_time > 0.0)
        .count() as f64;
    assert!(
        (racing_ticks * 0.02..=racing_ticks * 0.022 + 0.5).contains(&lap),
        "{racing_ticks} ticks, {lap} s"
    );
    assert!(
        stats.distance_m > 877.0 && stats.distance_m < 950.0,
        "{}",
        stats.distance_m
    );
    assert_eq!(stats.wall_contacts, 0);
    for step in &steps {
        assert_eq!(step.reward, expected_reward(step));
    }
    let total: f64 = steps.iter().map(|s| s.reward).sum();
    assert!((stats.episode_return - total).abs() < 1e-6 * total.abs());
    assert!(stats.episode_return > 0.0);
}

#[test]
fn driving_into_the_wall_is_penalised_and_ends_the_episode() {
    let mut env = grid_env(EnvConfig::thesis());
    // Full throttle, full left lock: into the left wall, 4 m of grass away.
    let steps = run(&mut env, 0, |_| [1.0, 1.0]);
    let last = steps.last().unwrap();
    assert!(last.terminated, "{:?}", last.info.end_reason);
    assert!(matches!(
        last.info.end_reason,
        Some(EndReason::TooSlow | EndReason::Backwards | EndReason::Stuck)
    ));
    let stats = last.info.episode.as_ref().unwrap();
    assert!(stats.wall_contacts >= 1, "{stats:?}");
    assert!(stats.off_track_steps > 0);
    let hit = steps
        .iter()
        .find(|s| s.info.damage_delta > 0.0)
        .expect("some step raised the damage");
    let f = &hit.info.frame;
    // Off the track and colliding: penalty = |trackPos| + 5 + 5.
    assert!(f.track_pos.abs() > 1.0);
    assert!((hit.info.penalty - (f.track_pos.abs() + 10.0)).abs() < 1e-12);
    assert_eq!(
        hit.reward,
        (1.0 - hit.info.penalty) * longitudinal_speed(f.speed_x, f.angle)
    );
    for step in &steps {
        assert_eq!(step.reward, expected_reward(step));
    }
}

/// A link that puts the car in reverse: the thesis's actions never do, so this
/// is how a test drives backwards through the real simulator.
struct Reverse(SimLink);

impl Link for Reverse {
    fn set_angles(&mut self, angles: [f64; 19]) {
        self.0.set_angles(angles)
    }
    fn reset(&mut self, seed: u64, frame: &mut SensorFrame) -> Result<(), scr_env::EnvError> {
        self.0.reset(seed, frame)
    }
    fn step(
        &mut self,
        action: &Action,
        frame: &mut SensorFrame,
    ) -> Result<Tick, scr_env::EnvError> {
        self.0.step(
            &Action {
                gear: -1,
                ..*action
            },
            frame,
        )
    }
}

#[test]
fn reversing_terminates_as_driving_backwards() {
    let link = Reverse(SimLink::new(
        common::oval(),
        SimConfig::default(),
        Starts::Configured,
    ));
    let mut env = RacingEnv::new(link, EnvConfig::thesis()).unwrap();
    env.reset(0).unwrap();
    let mut last = None;
    for _ in 0..200 {
        let step = env.step([0.0, 1.0]).unwrap();
        if step.done() {
            last = Some(step);
            break;
        }
    }
    let last = last.expect("reversing for 4 s ends the episode");
    assert_eq!(last.info.end_reason, Some(EndReason::Backwards));
    assert!(last.terminated);
    // Still within the grace period: it is the backwards rule, not the speed rule.
    assert!(env.stats().steps <= 100, "{}", env.stats().steps);
    assert!(longitudinal_speed(last.info.frame.speed_x, last.info.frame.angle) < -5.0);
}

#[test]
fn thesis_episodes_are_truncated_at_1000_steps() {
    let mut env = grid_env(EnvConfig::thesis());
    let steps = run(&mut env, 0, follow_the_axis);
    assert_eq!(steps.len(), 1000);
    let last = steps.last().unwrap();
    assert!(last.truncated && !last.terminated);
    assert_eq!(last.info.end_reason, Some(EndReason::StepLimit));
    assert!(steps[..999].iter().all(|s| !s.done()));
    assert!(matches!(
        env.step([0.0, 0.0]),
        Err(scr_env::EnvError::EpisodeOver(EndReason::StepLimit))
    ));
}

#[test]
fn standing_still_ends_right_after_the_grace_period() {
    let mut env = grid_env(EnvConfig::thesis());
    let steps = run(&mut env, 0, |_| [0.0, 0.0]);
    assert_eq!(steps.len(), 101);
    assert_eq!(
        steps.last().unwrap().info.end_reason,
        Some(EndReason::TooSlow)
    );
}

#[test]
fn random_starts_are_seeded() {
    let link = SimLink::new(common::oval(), SimConfig::default(), Starts::Random);
    let mut env = RacingEnv::new(link, EnvConfig::thesis()).unwrap();
    let a: Vec<Vec<f32>> = run(&mut env, 42, follow_the_axis)
        .into_iter()
        .map(|s| s.observation)
        .collect();
    let start_a = env.stats().distance_m;
    let b: Vec<Vec<f32>> = run(&mut env, 42, follow_the_axis)
        .into_iter()
        .map(|s| s.observation)
        .collect();
    assert_eq!(a, b, "same seed, same episode, bit for bit");
    assert_eq!(env.stats().distance_m, start_a);
    let first_a = env.reset(42).unwrap();
    let d42 = env.frame().dist_from_start;
    let first_c = env.reset(43).unwrap();
    assert_ne!(first_a, first_c);
    assert_ne!(d42, env.frame().dist_from_start);
}

#[test]
fn step_before_reset_is_an_error() {
    let mut env = grid_env(EnvConfig::thesis());
    assert!(matches!(
        env.step([0.0, 0.0]),
        Err(scr_env::EnvError::NotReset)
    ));
}

#[test]
fn a_held_action_runs_its_ticks_and_sums_their_rewards() {
    // The same decisions, taken every third tick: once through `action_repeat = 3`, once
    // by hand on a tick-by-tick environment.
    let decide = |obs: &[f32]| follow_the_axis(obs);
    let mut held = grid_env(EnvConfig {
        action_repeat: 3,
        ..EnvConfig::thesis()
    });
    let mut ticks = grid_env(EnvConfig::thesis());
    let mut obs = held.reset(0).unwrap();
    let mut tick_obs = ticks.reset(0).unwrap();
    for decision in 0..200 {
        let action = decide(&obs);
        assert_eq!(action, decide(&tick_obs), "decision {decision}");
        let step = held.step(action).unwrap();
        let mut reward = 0.0;
        let mut last = None;
        for _ in 0..3 {
            let tick = ticks.step(action).unwrap();
            reward += tick.reward;
            let done = tick.done();
            last = Some(tick);
            if done {
                break;
            }
        }
        let last = last.unwrap();
        assert_eq!(step.reward, reward, "decision {decision}");
        assert_eq!(step.observation, last.observation, "decision {decision}");
        assert_eq!(step.info.frame.cur_lap_time, last.info.frame.cur_lap_time);
        assert_eq!(
            held.stats().steps,
            ticks.stats().steps,
            "ticks counted alike"
        );
        assert_eq!(step.done(), last.done());
        if step.done() {
            return;
        }
        obs = step.observation;
        tick_obs = last.observation;
    }
    assert_eq!(held.stats().steps, 600, "200 decisions of 3 ticks");
}
