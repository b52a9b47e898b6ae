//! Hyperparameters, named as in the DDPG paper and the thesis's Appendix B.

use serde::{Deserialize, Serialize};

use crate::networks::{CriticAction, OutputInit};

/// Batch size stated in the thesis text (§3.4); Appendix B's code uses 32.
pub const THESIS_TEXT_BATCH_SIZE: usize = 64;

/// Every DDPG hyperparameter in one place (CleanRL style).
///
/// [`DdpgConfig::thesis`] is the preset the thesis trained with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DdpgConfig {
    /// Hidden layer widths of both actor and critic (thesis §3.4: 150 then 300, ReLU).
    pub hidden: [usize; 2],
    /// Replay buffer capacity (`BUFFER_SIZE`).
    pub buffer_size: usize,
    /// Minibatch size (`BATCH_SIZE`).
    pub batch_size: usize,
    /// Discount factor γ (`GAMMA`).
    pub gamma: f32,
    /// Soft target update rate τ: `θ' ← τθ + (1 − τ)θ'` (`TAU`).
    pub tau: f32,
    /// Actor learning rate α (`LRA`).
    pub lr_actor: f64,
    /// Critic learning rate β (`LRC`).
    pub lr_critic: f64,
    /// Environment steps collected before the first update; one update per step afterwards.
    pub learning_starts: usize,
    /// Ornstein–Uhlenbeck mean μ (`OU_mu`).
    pub ou_mu: f32,
    /// Ornstein–Uhlenbeck mean-reversion rate θ (`OU_theta`).
    pub ou_theta: f32,
    /// Ornstein–Uhlenbeck volatility σ (`OU_sigma`).
    pub ou_sigma: f32,
    /// Steps over which the noise scale decays linearly from 1 to 0 (`OU_steps`);
    /// `0` keeps the scale at 1 forever.
    pub ou_steps: u64,
    /// Updates between automatic in-memory "last good" checkpoints used by rollback;
    /// `0` disables them.
    pub checkpoint_every: u64,
    /// Seed of every random draw the agent makes (weights, noise, sampling).
    pub seed: u64,
    /// Where the critic takes the action (the thesis does not say).
    #[serde(default)]
    pub critic_action: CriticAction,
    /// Output-layer initialisation of actor and critic (the thesis does not say).
    #[serde(default)]
    pub output_init: OutputInit,
    /// How the actor follows the critic's ∂Q/∂a; the thesis's is [`ActionGradient::Plain`].
    #[serde(default)]
    pub action_gradient: ActionGradient,
    /// Gradient steps per environment step (the update-to-data ratio); the thesis's is 1.
    /// Beyond the thesis, opt-in: an environment that holds each action for K ticks gives
    /// one transition per K ticks, and K updates per step keep the thesis's updates per
    /// tick of driving.
    #[serde(default = "one_update_per_step")]
    pub updates_per_step: u32,
    /// Updates at the start of training that regress the critic alone, leaving the actor
    /// and its target where they are; the thesis's is 0. Beyond the thesis, opt-in: an
    /// actor that starts from an evolved genome (ERL) is otherwise moved at once along an
    /// untrained critic's gradient, away from the driving it was handed.
    #[serde(default)]
    pub critic_warmup_updates: u64,
    /// TD3's changes to the update ([`Td3`]); the thesis's DDPG has none (`None`). Beyond
    /// the thesis, opt-in.
    #[serde(default)]
    pub td3: Option<Td3>,
}

/// TD3's three changes to DDPG's update (Fujimoto, van Hoof & Meger 2018, "Addressing
/// Function Approximation Error in Actor-Critic Methods"), named and valued as the paper's.
///
/// * clipped double Q: a second critic Q₂ learns beside Q₁, and the critic target takes
///   the smaller of the two target critics, `y = r + γ(1 − done)·min(Q'₁, Q'₂)(s', ã)`;
/// * target policy smoothing: `ã = clip(μ'(s') + clip(ε, −c, c), −1, 1)`, ε ~ N(0, σ̃);
/// * delayed policy updates: the actor and the three targets move on every d-th update
///   only; the critics on every one.
///
/// Exploration stays the config's Ornstein–Uhlenbeck noise (the paper explores with
/// Gaussian noise), so that TD3 and the thesis's DDPG differ in the update alone.
///
/// In a config file a `[td3]` table may name only the values it changes; the others are
/// the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Td3 {
    /// σ̃: the standard deviation of the target smoothing noise ε (paper: 0.2).
    pub target_noise: f32,
    /// c: ε is clipped to [−c, c] (paper: 0.5).
    pub target_noise_clip: f32,
    /// d: updates per update of the actor and the targets (paper: 2).
    pub policy_delay: u32,
}

impl Td3 {
    /// The paper's values (its Table 3): σ̃ = 0.2, c = 0.5, d = 2.
    pub fn paper() -> Self {
        Self {
            target_noise: 0.2,
            target_noise_clip: 0.5,
            policy_delay: 2,
        }
    }

    /// Whether update number `update` (counted from 0) moves the actor and the targets.
    pub fn moves_actor(&self, update: u64) -> bool {
        (update + 1).is_multiple_of(u64::from(self.policy_delay.max(1)))
    }
}

impl Default for Td3 {
    fn default() -> Self {
        Self::paper()
    }
}

/// The thesis's update-to-data ratio, for configs written before the field existed.
fn one_update_per_step() -> u32 {
    1
}

/// How the actor update uses the critic's action gradient ∂Q/∂a.
///
/// Beyond the thesis, opt-in: an actor whose tanh outputs saturate gets almost no gradient
/// back from them (1 − tanh² → 0), so a saturated throttle or steering lock stays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ActionGradient {
    /// ∂Q/∂a as it is (Lillicrap et al. 2015; the thesis).
    #[default]
    Plain,
    /// Hausknecht & Stone (2016), "inverting gradients": each component of ∂Q/∂a is scaled
    /// by the room left towards the bound it points to, `(1 − a)/2` upwards and `(a + 1)/2`
    /// downwards, so the update slows before a bound instead of pushing into saturation.
    Inverted,
}

impl ActionGradient {
    /// The update-direction scale for `gradient` at the action `action`, both in [−1, 1] space.
    pub fn scale(self, action: f32, gradient: f32) -> f32 {
        match self {
            ActionGradient::Plain => 1.0,
            ActionGradient::Inverted if gradient > 0.0 => (1.0 - action) / 2.0,
            ActionGradient::Inverted => (action + 1.0) / 2.0,
        }
    }
}

impl DdpgConfig {
    /// The thesis configuration (§3.4 and Appendix B), with Appendix B's batch size 32.
    ///
    /// The text's batch size is [`THESIS_TEXT_BATCH_SIZE`] (64). Appendix B's `EXPLORE`
    /// (100 000) is unused there; its `OU_steps` (200 000) sets the noise decay.
    pub fn thesis() -> Self {
        Self {
            hidden: [150, 300],
            buffer_size: 100_000,
            batch_size: 32,
            gamma: 0.99,
            tau: 0.001,
            lr_actor: 1e-4,
            lr_critic: 1e-3,
            learning_starts: 100,
            ou_mu: 0.0,
            ou_theta: 0.6,
            ou_sigma: 0.3,
            ou_steps: 200_000,
            checkpoint_every: 1_000,
            seed: 0,
            critic_action: CriticAction::default(),
            output_init: OutputInit::default(),
            action_gradient: ActionGradient::Plain,
            updates_per_step: 1,
            critic_warmup_updates: 0,
            td3: None,
        }
    }

    /// Same configuration with another seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

impl Default for DdpgConfig {
    fn default() -> Self {
        Self::thesis()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverted_gradients_shrink_towards_the_bound_they_point_to() {
        let inverted = ActionGradient::Inverted;
        assert_eq!(inverted.scale(1.0, 0.5), 0.0, "no push past +1");
        assert_eq!(inverted.scale(1.0, -0.5), 1.0, "full pull back from +1");
        assert_eq!(inverted.scale(-1.0, -0.5), 0.0, "no push past -1");
        assert_eq!(inverted.scale(0.0, 0.5), 0.5);
        assert_eq!(inverted.scale(0.5, 0.5), 0.25);
        assert_eq!(ActionGradient::Plain.scale(1.0, 0.5), 1.0);
    }

    #[test]
    fn td3_moves_the_actor_on_every_dth_update() {
        let moved: Vec<u64> = (0..7).filter(|&u| Td3::paper().moves_actor(u)).collect();
        assert_eq!(moved, [1, 3, 5], "d = 2: the second update of each pair");
        let every = Td3 {
            policy_delay: 1,
            ..Td3::paper()
        };
        assert!(
            (0..4).all(|u| every.moves_actor(u)),
            "d = 1 is DDPG's timing"
        );
    }
}
