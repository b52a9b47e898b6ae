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

/// `policy` deciding every `every` calls and holding its action in between: how an agent
/// trained with `--action-repeat` drives a lap that is stepped tick by tick.
pub struct Held<'a> {
    policy: &'a mut dyn Policy,
    every: u32,
    left: u32,
    action: [f32; 2],
}

impl std::fmt::Debug for Held<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Held")
            .field("every", &self.every)
            .field("left", &self.left)
            .finish_non_exhaustive()
    }
}

impl<'a> Held<'a> {
    /// `policy`, deciding at its first call and every `every` calls after (`0` as `1`).
    pub fn new(policy: &'a mut dyn Policy, every: u32) -> Self {
        Self {
            policy,
            every: every.max(1),
            left: 0,
            action: [0.0; 2],
        }
    }
}

impl Policy for Held<'_> {
    fn act(&mut self, obs: &[f32]) -> [f32; 2] {
        if self.left == 0 {
            self.action = self.policy.act(obs);
            self.left = self.every;
        }
        self.left -= 1;
        self.action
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_policy_decides_every_nth_call_and_repeats_in_between() {
        let mut calls = Vec::new();
        let mut counting = |obs: &[f32]| {
            calls.push(obs[0]);
            [obs[0], -obs[0]]
        };
        let actions: Vec<[f32; 2]> = {
            let mut held = Held::new(&mut counting, 3);
            (0..7).map(|i| held.act(&[i as f32])).collect()
        };
        assert_eq!(
            actions.iter().map(|a| a[0]).collect::<Vec<_>>(),
            [0.0, 0.0, 0.0, 3.0, 3.0, 3.0, 6.0]
        );
        assert_eq!(calls, [0.0, 3.0, 6.0]);
        let mut every = |obs: &[f32]| [obs[0], 0.0];
        let mut once = Held::new(&mut every, 0);
        assert_eq!(
            [once.act(&[1.0])[0], once.act(&[2.0])[0]],
            [1.0, 2.0],
            "0 acts as 1"
        );
    }
}
