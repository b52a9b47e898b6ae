//! Gymnasium's Pendulum-v1 (swing-up), dynamics and reward exactly, as a test task.

use std::convert::Infallible;
use std::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::train::{ContinuousEnv, Step};

const MAX_SPEED: f64 = 8.0;
const MAX_TORQUE: f64 = 2.0;
const DT: f64 = 0.05;
const G: f64 = 10.0;
const M: f64 = 1.0;
const L: f64 = 1.0;

/// Pendulum-v1 with Gymnasium's 200-step time limit (reported as truncation).
///
/// Observation `[cos θ, sin θ, θ̇]`; the action in [−1, 1] is scaled to a torque in
/// [−2, 2] N·m, as stable-baselines3 does for the `Box(−2, 2)` action space. Reward
/// `−(norm(θ)² + 0.1 θ̇² + 0.001 u²)`. State is kept in f64 as Gymnasium does.
#[derive(Debug, Clone)]
pub struct Pendulum {
    theta: f64,
    theta_dot: f64,
    steps: usize,
    max_steps: usize,
}

impl Default for Pendulum {
    fn default() -> Self {
        Self::new()
    }
}

impl Pendulum {
    /// Gymnasium's time limit for Pendulum-v1.
    pub const MAX_EPISODE_STEPS: usize = 200;

    /// A pendulum hanging at rest; call [`ContinuousEnv::reset`] before stepping.
    pub fn new() -> Self {
        Self {
            theta: PI,
            theta_dot: 0.0,
            steps: 0,
            max_steps: Self::MAX_EPISODE_STEPS,
        }
    }

    /// Put the pendulum in a given state (angle from upright, angular velocity).
    pub fn set_state(&mut self, theta: f64, theta_dot: f64) {
        self.theta = theta;
        self.theta_dot = theta_dot;
        self.steps = 0;
    }

    fn obs(&self) -> Vec<f32> {
        vec![
            self.theta.cos() as f32,
            self.theta.sin() as f32,
            self.theta_dot as f32,
        ]
    }
}

/// Angle wrapped to [−π, π), like Gymnasium's `angle_normalize` (Python's floor modulo).
fn angle_normalize(x: f64) -> f64 {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

impl ContinuousEnv for Pendulum {
    type Error = Infallible;

    fn obs_dim(&self) -> usize {
        3
    }

    fn act_dim(&self) -> usize {
        1
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f32>, Infallible> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.theta = rng.random_range(-PI..PI);
        self.theta_dot = rng.random_range(-1.0..1.0);
        self.steps = 0;
        Ok(self.obs())
    }

    fn step(&mut self, action: &[f32]) -> Result<Step, Infallible> {
        let u = (f64::from(action[0]) * MAX_TORQUE).clamp(-MAX_TORQUE, MAX_TORQUE);
        let (th, thdot) = (self.theta, self.theta_dot);
        let cost = angle_normalize(th).powi(2) + 0.1 * thdot * thdot + 0.001 * u * u;
        let new_thdot = (thdot + (3.0 * G / (2.0 * L) * th.sin() + 3.0 / (M * L * L) * u) * DT)
            .clamp(-MAX_SPEED, MAX_SPEED);
        self.theta = th + new_thdot * DT;
        self.theta_dot = new_thdot;
        self.steps += 1;
        Ok(Step {
            obs: self.obs(),
            reward: -cost as f32,
            terminated: false,
            truncated: self.steps >= self.max_steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_gymnasium_step_by_hand() {
        // θ = 1, θ̇ = 0.5, a = 0.5 → u = 1:
        // cost = 1 + 0.025 + 0.001; θ̇' = 0.5 + (15 sin 1 + 3)·0.05; θ' = 1 + θ̇'·0.05.
        let mut env = Pendulum::new();
        env.set_state(1.0, 0.5);
        let s = env.step(&[0.5]).unwrap();
        let thdot = 0.5 + (15.0 * 1.0_f64.sin() + 3.0) * 0.05;
        let th = 1.0 + thdot * 0.05;
        assert!((f64::from(s.reward) + 1.026).abs() < 1e-6);
        assert!((f64::from(s.obs[2]) - thdot).abs() < 1e-6);
        assert!((f64::from(s.obs[0]) - th.cos()).abs() < 1e-6);
        assert!((f64::from(s.obs[1]) - th.sin()).abs() < 1e-6);
    }

    #[test]
    fn clips_torque_and_speed_and_wraps_angle() {
        let mut env = Pendulum::new();
        env.set_state(3.0 * PI, 7.9);
        let s = env.step(&[5.0]).unwrap();
        assert_eq!(s.obs[2], 8.0, "speed is clipped to 8");
        // norm(3π) = −π → cost π² + 0.1·7.9² + 0.001·2².
        let cost = PI * PI + 0.1 * 7.9 * 7.9 + 0.004;
        assert!((f64::from(s.reward) + cost).abs() < 1e-5);
    }

    #[test]
    fn truncates_after_200_steps_and_never_terminates() {
        let mut env = Pendulum::new();
        env.reset(3).unwrap();
        for k in 1..=200 {
            let s = env.step(&[0.0]).unwrap();
            assert!(!s.terminated);
            assert_eq!(s.truncated, k == 200);
        }
    }
}
