//! What drives the car: anything that maps an observation to the two thesis actions, and
//! the adapters that make a genome's network or a frozen actor one.

use ddpg_burn::FrozenActor;
use neat_core::{Config, FeedForwardNetwork, Genome, NetworkError};

/// A driving policy: observation in, `[steer, throttle/brake]` in [−1, 1] out.
pub trait Policy {
    /// The action for `obs`.
    fn act(&mut self, obs: &[f32]) -> [f32; 2];
}

impl<F: FnMut(&[f32]) -> [f32; 2]> Policy for F {
    fn act(&mut self, obs: &[f32]) -> [f32; 2] {
        self(obs)
    }
}

/// A NEAT genome's feed-forward network as a policy (f64 inside, as neat-python).
#[derive(Debug)]
pub struct NetworkPolicy {
    network: FeedForwardNetwork,
    inputs: Vec<f64>,
    outputs: [f64; 2],
}

impl NetworkPolicy {
    /// The network of `genome`; fails when the genome's network cannot be built.
    pub fn new(genome: &Genome, config: &Config) -> Result<Self, NetworkError> {
        let network = FeedForwardNetwork::create(genome, config)?;
        Ok(Self {
            inputs: vec![0.0; network.num_inputs()],
            network,
            outputs: [0.0; 2],
        })
    }
}

impl Policy for NetworkPolicy {
    fn act(&mut self, obs: &[f32]) -> [f32; 2] {
        for (i, o) in self.inputs.iter_mut().zip(obs) {
            *i = f64::from(*o);
        }
        // Sizes were fixed at construction from the same config the env uses; a mismatch
        // is a programming error surfaced as a stopped car rather than a panic.
        if self
            .network
            .activate(&self.inputs, &mut self.outputs)
            .is_err()
        {
            return [0.0, -1.0];
        }
        [self.outputs[0] as f32, self.outputs[1] as f32]
    }
}

/// Any frozen actor as a policy.
#[derive(Debug, Clone)]
pub struct FrozenPolicy<F>(pub F);

impl<F: FrozenActor> Policy for FrozenPolicy<F> {
    fn act(&mut self, obs: &[f32]) -> [f32; 2] {
        let mut action = [0.0_f32; 2];
        self.0.act(obs, &mut action);
        action
    }
}
