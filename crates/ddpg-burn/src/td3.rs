//! What TD3 (Fujimoto et al. 2018) adds to the agent: a second critic with its target and
//! optimizer, and the noise that smooths the target policy. The update that uses them is
//! [`Ddpg::update`](crate::Ddpg::update), read top to bottom in `ddpg.rs`.

use burn::module::Module;
use burn::tensor::{Device, Tensor, TensorData};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::config::{DdpgConfig, Td3};
use crate::ddpg::fresh_critic;
use crate::fused_adam::{OptimizerSlot, adam};
use crate::networks::Critic;
use crate::rng::stream;

/// TD3's Q₂: the second critic, its target Q'₂ and its Adam state.
#[derive(Debug, Clone)]
pub(crate) struct TwinCritic {
    /// Q₂, on the autodiff device.
    pub(crate) critic: Critic,
    /// Q'₂, on the plain device.
    pub(crate) target: Critic,
    pub(crate) optim: OptimizerSlot,
}

impl TwinCritic {
    /// A freshly initialised Q₂ of Q₁'s shape, from its own seeded stream, so that the two
    /// critics start apart (the paper's two independently initialised networks).
    pub(crate) fn new(obs_dim: usize, act_dim: usize, config: &DdpgConfig, plain: &Device) -> Self {
        let critic = fresh_critic(obs_dim, act_dim, config, stream::TWIN_CRITIC_WEIGHTS, plain);
        Self {
            target: critic.valid(),
            critic,
            optim: OptimizerSlot(adam()),
        }
    }
}

/// Target policy smoothing: `clip(a + clip(ε, −c, c), −1, 1)` for target actions `a`
/// `[n, act_dim]`, ε ~ N(0, σ̃) per component, drawn from `rng`.
pub(crate) fn smoothed(actions: Tensor<2>, td3: &Td3, rng: &mut ChaCha8Rng) -> Tensor<2> {
    let dims = actions.dims();
    let c = td3.target_noise_clip;
    let eps: Vec<f32> = (0..dims[0] * dims[1])
        .map(|_| {
            let n: f64 = StandardNormal.sample(rng);
            (td3.target_noise * n as f32).clamp(-c, c)
        })
        .collect();
    let eps = Tensor::<2>::from_data(TensorData::new(eps, dims), &actions.device());
    (actions + eps).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded;

    #[test]
    fn smoothing_noise_is_clipped_and_the_actions_stay_in_bounds() {
        let device = Device::flex();
        let td3 = Td3 {
            target_noise: 10.0,
            target_noise_clip: 0.5,
            policy_delay: 2,
        };
        let n = 400;
        let base: Vec<f32> = (0..n).map(|i| if i % 2 == 0 { 0.0 } else { 0.9 }).collect();
        let actions = Tensor::<2>::from_data(TensorData::new(base.clone(), [n / 2, 2]), &device);
        let out = smoothed(actions, &td3, &mut seeded(7, 0))
            .into_data()
            .try_into_vec::<f32>()
            .unwrap();
        // σ̃ = 10 with c = 0.5: nearly every draw is clipped to ±0.5.
        let centre: Vec<f32> = out.iter().step_by(2).copied().collect();
        assert!(centre.iter().all(|a| a.abs() <= 0.5 + 1e-6), "{centre:?}");
        assert!(centre.iter().any(|a| *a > 0.49) && centre.iter().any(|a| *a < -0.49));
        let edge: Vec<f32> = out.iter().skip(1).step_by(2).copied().collect();
        assert!(
            edge.iter().all(|a| (0.4 - 1e-6..=1.0).contains(a)),
            "{edge:?}"
        );
        assert!(edge.contains(&1.0), "clipped to the action bound");
    }

    #[test]
    fn smoothing_is_the_seeds_and_zero_noise_changes_nothing() {
        let device = Device::flex();
        let actions = || Tensor::<2>::from_data(TensorData::new(vec![0.25f32; 6], [3, 2]), &device);
        let draw = |td3: &Td3, seed| {
            smoothed(actions(), td3, &mut seeded(seed, 0))
                .into_data()
                .try_into_vec::<f32>()
                .unwrap()
        };
        assert_eq!(draw(&Td3::paper(), 3), draw(&Td3::paper(), 3));
        assert_ne!(draw(&Td3::paper(), 3), draw(&Td3::paper(), 4));
        let still = Td3 {
            target_noise: 0.0,
            ..Td3::paper()
        };
        assert_eq!(draw(&still, 3), vec![0.25f32; 6]);
    }
}
