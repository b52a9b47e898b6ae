//! The small environment interface the training loop runs on.

/// The outcome of one environment step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Observation after the step.
    pub obs: Vec<f32>,
    /// Reward for the step.
    pub reward: f32,
    /// The episode ended in a terminal state: nothing follows, no bootstrap.
    pub terminated: bool,
    /// The episode was cut short (time limit, ...): the next state still has a value.
    pub truncated: bool,
}

/// A continuous-control environment with actions in [−1, 1] (Gymnasium-style).
pub trait ContinuousEnv {
    /// What can go wrong talking to the environment (`Infallible` for simulations).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Observation width.
    fn obs_dim(&self) -> usize;
    /// Action width.
    fn act_dim(&self) -> usize;
    /// Start an episode, seeding the environment's own randomness; returns the first observation.
    fn reset(&mut self, seed: u64) -> Result<Vec<f32>, Self::Error>;
    /// Apply `action` (each component in [−1, 1]) for one step.
    fn step(&mut self, action: &[f32]) -> Result<Step, Self::Error>;
}
