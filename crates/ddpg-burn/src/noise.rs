//! Ornstein–Uhlenbeck exploration noise with a linearly decaying scale (thesis §2.2.3).

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::rng::RngState;

/// A real OU process per action dimension, discretised with dt = 1:
/// `x ← x + θ(μ − x) + σ·N(0, 1)`.
///
/// The noise it returns is `scale · x`, with `scale` falling linearly from 1 to 0 over
/// `decay_steps` calls to [`sample`](Self::sample). Unlike the widely copied Keras TORCS
/// code, the process has its own state and never looks at the action.
#[derive(Debug, Clone)]
pub struct OuNoise {
    mu: f32,
    theta: f32,
    sigma: f32,
    decay_steps: u64,
    steps: u64,
    x: Vec<f32>,
    rng: ChaCha8Rng,
}

/// Everything needed to resume an [`OuNoise`] exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OuNoiseState {
    steps: u64,
    x: Vec<f32>,
    rng: RngState,
}

impl OuNoise {
    /// A process of `dim` dimensions starting at μ.
    pub fn new(
        dim: usize,
        mu: f32,
        theta: f32,
        sigma: f32,
        decay_steps: u64,
        rng: ChaCha8Rng,
    ) -> Self {
        Self {
            mu,
            theta,
            sigma,
            decay_steps,
            steps: 0,
            x: vec![mu; dim],
            rng,
        }
    }

    /// Current multiplier on the process (1 at the start, 0 after `decay_steps`).
    pub fn scale(&self) -> f32 {
        if self.decay_steps == 0 {
            return 1.0;
        }
        let left = self.decay_steps.saturating_sub(self.steps) as f64;
        (left / self.decay_steps as f64) as f32
    }

    /// Advance the process one step and write the scaled noise into `out`.
    pub fn sample(&mut self, out: &mut [f32]) {
        let scale = self.scale();
        for (x, o) in self.x.iter_mut().zip(out.iter_mut()) {
            let n: f64 = StandardNormal.sample(&mut self.rng);
            *x += self.theta * (self.mu - *x) + self.sigma * n as f32;
            *o = scale * *x;
        }
        self.steps += 1;
    }

    /// Start a new episode: the process returns to μ; the decay schedule and RNG go on.
    pub fn reset(&mut self) {
        self.x.fill(self.mu);
    }

    /// Snapshot for checkpoints.
    pub fn state(&self) -> OuNoiseState {
        OuNoiseState {
            steps: self.steps,
            x: self.x.clone(),
            rng: RngState::of(&self.rng),
        }
    }

    /// Restore a snapshot taken by [`state`](Self::state).
    pub fn set_state(&mut self, state: &OuNoiseState) {
        self.steps = state.steps;
        self.x.clone_from(&state.x);
        self.rng = state.rng.restore();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded;

    #[test]
    fn mean_reverts_without_volatility() {
        let mut noise = OuNoise::new(1, 0.0, 0.6, 0.0, 0, seeded(1, 0));
        noise.x[0] = 1.0;
        let mut out = [0.0];
        noise.sample(&mut out);
        assert!(
            (out[0] - 0.4).abs() < 1e-6,
            "x ← x + θ(μ − x) = 0.4, got {}",
            out[0]
        );
    }

    #[test]
    fn stationary_variance_matches_discrete_ou() {
        // x_{t+1} = (1 − θ) x_t + σ ε has variance σ² / (1 − (1 − θ)²).
        let (theta, sigma) = (0.6_f32, 0.3_f32);
        let mut noise = OuNoise::new(1, 0.0, theta, sigma, 0, seeded(7, 0));
        let mut out = [0.0];
        let n = 200_000;
        let mut sum_sq = 0.0_f64;
        for _ in 0..n {
            noise.sample(&mut out);
            sum_sq += f64::from(out[0]).powi(2);
        }
        let expected = f64::from(sigma * sigma) / (1.0 - f64::from((1.0 - theta).powi(2)));
        let got = sum_sq / n as f64;
        assert!(
            (got - expected).abs() / expected < 0.03,
            "variance {got} vs {expected}"
        );
    }

    #[test]
    fn scale_decays_linearly_to_zero() {
        let mut noise = OuNoise::new(2, 0.0, 0.6, 0.3, 4, seeded(1, 0));
        let mut out = [0.0; 2];
        let mut scales = vec![];
        for _ in 0..6 {
            scales.push(noise.scale());
            noise.sample(&mut out);
        }
        assert_eq!(scales, [1.0, 0.75, 0.5, 0.25, 0.0, 0.0]);
        assert_eq!(out, [0.0, 0.0]);
    }

    #[test]
    fn state_round_trip_continues_the_same_sequence() {
        let mut a = OuNoise::new(2, 0.0, 0.6, 0.3, 100, seeded(3, 0));
        let mut out = [0.0; 2];
        for _ in 0..10 {
            a.sample(&mut out);
        }
        let saved = a.state();
        let mut b = OuNoise::new(2, 0.0, 0.6, 0.3, 100, seeded(99, 0));
        b.set_state(&saved);
        let (mut oa, mut ob) = ([0.0; 2], [0.0; 2]);
        for _ in 0..10 {
            a.sample(&mut oa);
            b.sample(&mut ob);
            assert_eq!(oa, ob);
        }
    }
}
