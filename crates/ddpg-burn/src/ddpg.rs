//! The DDPG agent: acting, storing transitions and one update, top to bottom.

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};
use rand_chacha::ChaCha8Rng;

use crate::actor::{Actor, MlpActor};
use crate::config::DdpgConfig;
use crate::critic::Critic;
use crate::error::{DdpgError, Divergence};
use crate::finite::first_non_finite;
use crate::fused_adam::FusedAdam;
use crate::noise::OuNoise;
use crate::replay::{Batch, ReplayBuffer, Transition};
use crate::rng::{seeded, stream};
use crate::soft_update::{detached_copy, soft_update};

/// Losses of one update, read back from the device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Losses {
    /// Mean squared TD error of the critic.
    pub critic: f32,
    /// `−mean Q(s, μ(s))`.
    pub actor: f32,
}

/// A DDPG agent whose actor is any [`Actor`].
#[derive(Debug)]
pub struct Ddpg<A: Actor> {
    pub(crate) config: DdpgConfig,
    /// Autodiff device of the online networks.
    pub(crate) device: Device,
    pub(crate) actor: A,
    pub(crate) critic: Critic,
    /// Targets live on the plain device: they are never differentiated.
    pub(crate) target_actor: A,
    pub(crate) target_critic: Critic,
    pub(crate) actor_optim: OptimizerSlot,
    pub(crate) critic_optim: OptimizerSlot,
    pub(crate) buffer: ReplayBuffer,
    pub(crate) noise: OuNoise,
    /// Draws minibatch indices.
    pub(crate) sampling: ChaCha8Rng,
    pub(crate) batch: Batch,
    pub(crate) env_steps: u64,
    pub(crate) updates: u64,
    pub(crate) last_good: Option<crate::checkpoint::Snapshot<A>>,
}

/// burn's `ModuleOptimizer` is not `Debug`; this wrapper is.
#[derive(Clone)]
pub(crate) struct OptimizerSlot(pub(crate) ModuleOptimizer);

impl std::fmt::Debug for OptimizerSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ModuleOptimizer(Adam)")
    }
}

/// Adam as PyTorch and stable-baselines3 configure it (ε = 1e-8; burn's default is 1e-5),
/// fused: burn's arithmetic in one pass per parameter.
pub(crate) fn adam() -> ModuleOptimizer {
    FusedAdam::new(0.9, 0.999, 1e-8).init()
}

impl Ddpg<MlpActor> {
    /// An agent with the standard MLP actor (`config.hidden` wide) on `device`
    /// (e.g. `Device::flex()`).
    pub fn mlp(obs_dim: usize, act_dim: usize, config: DdpgConfig, device: &Device) -> Self {
        let mut rng = seeded(config.seed, stream::WEIGHTS);
        let actor = MlpActor::with_output_init(
            obs_dim,
            config.hidden,
            act_dim,
            config.output_init,
            &mut rng,
            device,
        );
        Self::new(actor, config)
    }
}

impl<A: Actor> Ddpg<A> {
    /// An agent training `actor`; the critic, targets, noise and buffer follow `config`.
    ///
    /// The actor may be built on a plain or an autodiff device; training uses autodiff.
    pub fn new(actor: A, config: DdpgConfig) -> Self {
        let plain = actor
            .devices()
            .first()
            .cloned()
            .unwrap_or_else(Device::flex)
            .inner();
        let device = plain.clone().autodiff();
        let (obs_dim, act_dim) = (actor.obs_dim(), actor.act_dim());
        let actor = actor.train();
        let mut critic_rng = seeded(config.seed, stream::CRITIC_WEIGHTS);
        let critic = Critic::new(
            obs_dim,
            act_dim,
            config.hidden,
            config.critic_action,
            config.output_init,
            &mut critic_rng,
            &plain,
        )
        .train();
        let noise = OuNoise::new(
            act_dim,
            config.ou_mu,
            config.ou_theta,
            config.ou_sigma,
            config.ou_steps,
            seeded(config.seed, stream::NOISE),
        );
        Self {
            target_actor: detached_copy(&actor),
            target_critic: detached_copy(&critic),
            actor,
            critic,
            device,
            actor_optim: OptimizerSlot(adam()),
            critic_optim: OptimizerSlot(adam()),
            buffer: ReplayBuffer::new(config.buffer_size, obs_dim, act_dim),
            noise,
            sampling: seeded(config.seed, stream::SAMPLING),
            batch: Batch::default(),
            env_steps: 0,
            updates: 0,
            last_good: None,
            config,
        }
    }

    /// The hyperparameters.
    pub fn config(&self) -> &DdpgConfig {
        &self.config
    }

    /// The online actor (on the autodiff device).
    pub fn actor(&self) -> &A {
        &self.actor
    }

    /// The online critic (on the autodiff device).
    pub fn critic(&self) -> &Critic {
        &self.critic
    }

    /// The target actor μ'.
    pub fn target_actor(&self) -> &A {
        &self.target_actor
    }

    /// The replay buffer.
    pub fn buffer(&self) -> &ReplayBuffer {
        &self.buffer
    }

    /// Transitions observed so far.
    pub fn env_steps(&self) -> u64 {
        self.env_steps
    }

    /// Updates performed so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// Current exploration noise scale (1 → 0 over `ou_steps`).
    pub fn noise_scale(&self) -> f32 {
        self.noise.scale()
    }

    /// Action for one observation, without gradients: `μ(s)`, plus OU noise when
    /// `explore`, clipped to [−1, 1].
    ///
    /// For fast repeated inference on a fixed policy, freeze the actor instead
    /// (e.g. [`MlpActor::freeze`]).
    pub fn act(&mut self, obs: &[f32], explore: bool) -> Vec<f32> {
        let plain = self.device.clone().inner();
        let obs = Tensor::<2>::from_data(TensorData::new(obs.to_vec(), [1, obs.len()]), &plain);
        let mut action = self
            .actor
            .valid()
            .forward(obs)
            .into_data()
            .try_into_vec::<f32>()
            .expect("f32 actions");
        if explore {
            let mut noise = vec![0.0; action.len()];
            self.noise.sample(&mut noise);
            for (a, n) in action.iter_mut().zip(noise) {
                *a = (*a + n).clamp(-1.0, 1.0);
            }
        }
        action
    }

    /// Start a new episode: the OU process returns to μ.
    pub fn begin_episode(&mut self) {
        self.noise.reset();
    }

    /// Store a transition; rejects wrong widths and non-finite values.
    pub fn observe(&mut self, t: &Transition<'_>) -> Result<(), DdpgError> {
        let (o, a) = (self.actor.obs_dim(), self.actor.act_dim());
        check_input("observation", t.obs, o)?;
        check_input("next observation", t.next_obs, o)?;
        check_input("action", t.action, a)?;
        check_input("reward", &[t.reward], 1)?;
        self.buffer.push(t);
        self.env_steps += 1;
        Ok(())
    }

    /// One DDPG update, or `None` during warm-up (fewer than `learning_starts`
    /// transitions, or fewer than a batch).
    ///
    /// A non-finite loss is reported as [`DdpgError::Diverged`] before it reaches the
    /// networks; [`rollback`](Self::rollback) then restores the last good checkpoint.
    pub fn update(&mut self) -> Result<Option<Losses>, DdpgError> {
        let n = self.config.batch_size;
        if self.buffer.len() < self.config.learning_starts.max(n) {
            return Ok(None);
        }
        self.buffer
            .sample_into(n, &mut self.sampling, &mut self.batch);
        let (od, ad) = (self.actor.obs_dim(), self.actor.act_dim());
        let plain = self.device.clone().inner();
        let b = &self.batch;
        let tensor = |v: &[f32], cols: usize, dev: &Device| {
            Tensor::<2>::from_data(TensorData::new(v.to_vec(), [n, cols]), dev)
        };
        let obs = tensor(&b.obs, od, &self.device);
        let action = tensor(&b.action, ad, &self.device);
        let reward = tensor(&b.reward, 1, &plain);
        let not_done = tensor(&b.done, 1, &plain).neg().add_scalar(1.0);
        let next_obs = tensor(&b.next_obs, od, &plain);

        // Critic: regress Q(s, a) on y = r + γ(1 − done)·Q'(s', μ'(s')).
        // A truncated episode has done = 0, so it still bootstraps.
        let next_action = self.target_actor.forward(next_obs.clone());
        let q_next = self.target_critic.forward(next_obs, next_action);
        let y = reward + not_done * q_next.mul_scalar(self.config.gamma);
        let q = self.critic.forward(obs.clone(), action);
        let critic_loss = (q - y).square().mean();
        let critic_value = self.finite(critic_loss.clone(), "critic loss")?;
        let grads = GradientsParams::from_grads(critic_loss.backward(), &self.critic);
        let (optim, lr) = (&mut self.critic_optim.0, self.config.lr_critic);
        in_place(&mut self.critic, |critic| optim.step(lr, critic, grads));

        // Actor: ascend Q(s, μ(s)) through the freshly updated critic. The critic's own
        // weights need no gradient here, only the path through its input.
        let frozen_critic = self.critic.clone().no_grad();
        let actor_loss = frozen_critic
            .forward(obs.clone(), self.actor.forward(obs))
            .mean()
            .neg();
        let actor_value = self.finite(actor_loss.clone(), "actor loss")?;
        let grads = GradientsParams::from_grads(actor_loss.backward(), &self.actor);
        let (optim, lr) = (&mut self.actor_optim.0, self.config.lr_actor);
        in_place(&mut self.actor, |actor| {
            optim.step(lr, actor, grads).after_step()
        });

        // Targets follow slowly.
        let (actor, critic, tau) = (&self.actor, &self.critic, self.config.tau);
        in_place(&mut self.target_actor, |target| {
            soft_update(target, actor, tau)
        });
        in_place(&mut self.target_critic, |target| {
            soft_update(target, critic, tau)
        });
        self.updates += 1;

        if self.config.checkpoint_every > 0
            && self.updates.is_multiple_of(self.config.checkpoint_every)
        {
            self.checkpoint_if_finite()?;
        }
        Ok(Some(Losses {
            critic: critic_value,
            actor: actor_value,
        }))
    }

    /// Install `actor` as the new online actor, keeping everything the critic has learnt.
    ///
    /// Iterative ERL hands DDPG a new topology each round; throwing away the critic and the
    /// replay buffer with the old actor would waste the experience they hold. The target
    /// actor becomes a copy of `actor` and the actor's Adam state starts afresh (its moments
    /// belong to the old parameters); the critic, target critic, critic optimizer, buffer,
    /// noise, minibatch RNG and step counters are kept. The rollback snapshot, if any, takes
    /// the new actor too, so a rollback never brings the old topology back.
    ///
    /// `actor` may be on a plain or an autodiff device; it is moved to this agent's device.
    /// Fails, changing nothing, if its widths differ from this agent's or a parameter is
    /// not finite.
    pub fn replace_actor(&mut self, actor: A) -> Result<(), DdpgError> {
        let (obs, act) = (self.actor.obs_dim(), self.actor.act_dim());
        let (new_obs, new_act) = (actor.obs_dim(), actor.act_dim());
        if (new_obs, new_act) != (obs, act) {
            return Err(DdpgError::ActorShape {
                new_obs,
                new_act,
                obs,
                act,
            });
        }
        if let Some(value) = first_non_finite(&actor) {
            return Err(DdpgError::BadInput {
                what: "replacement actor",
                detail: format!("a parameter is {value}"),
            });
        }
        let plain = self.device.clone().inner();
        let actor = actor.fork(&plain).train();
        let target_actor = detached_copy(&actor);
        let actor_optim = OptimizerSlot(adam());
        if let Some(snap) = &mut self.last_good {
            snap.set_actor(actor.clone(), target_actor.clone(), actor_optim.clone());
        }
        self.actor = actor;
        self.target_actor = target_actor;
        self.actor_optim = actor_optim;
        Ok(())
    }

    /// Read a scalar loss back, failing on NaN or infinity.
    fn finite(&self, loss: Tensor<1>, what: &str) -> Result<f32, Divergence> {
        let value: f32 = loss.into_scalar();
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Divergence {
                what: what.to_string(),
                value,
                update: self.updates,
            })
        }
    }

    /// The first non-finite parameter of any network, if any.
    pub fn check_parameters(&self) -> Result<(), Divergence> {
        let nets: [(&str, Option<f32>); 4] = [
            ("actor", first_non_finite(&self.actor)),
            ("critic", first_non_finite(&self.critic)),
            ("target actor", first_non_finite(&self.target_actor)),
            ("target critic", first_non_finite(&self.target_critic)),
        ];
        for (name, bad) in nets {
            if let Some(value) = bad {
                return Err(Divergence {
                    what: format!("a parameter of the {name}"),
                    value,
                    update: self.updates,
                });
            }
        }
        Ok(())
    }
}

/// Replaces `module` by `step(module)`, handing the step the only reference to its tensors.
///
/// Stepping a clone (`module.clone()`) leaves every parameter buffer shared, so the
/// optimizer and the soft update copy each one before writing it (two copies in burn-flex:
/// 4 % of an update). A panic inside `step` aborts the process: the module has been moved
/// out and there is nothing sound to put back. Only burn's invariant checks can panic there.
fn in_place<M>(module: &mut M, step: impl FnOnce(M) -> M) {
    replace_with::replace_with_or_abort(module, step);
}

fn check_input(what: &'static str, values: &[f32], width: usize) -> Result<(), DdpgError> {
    if values.len() != width {
        return Err(DdpgError::BadInput {
            what,
            detail: format!("{} values, expected {width}", values.len()),
        });
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(DdpgError::BadInput {
            what,
            detail: format!("component {i} is {v}"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frozen::FrozenActor;
    use burn::module::{ModuleMapper, Param};

    use crate::finite::parameter_values as flat;

    fn trained_agent() -> Ddpg<MlpActor> {
        let config = DdpgConfig {
            hidden: [8, 8],
            batch_size: 4,
            learning_starts: 4,
            ..DdpgConfig::thesis()
        };
        let mut agent = Ddpg::mlp(2, 1, config, &Device::flex());
        for k in 0..8 {
            let x = k as f32 / 8.0;
            agent
                .observe(&Transition {
                    obs: &[x, -x],
                    action: &[x],
                    reward: x,
                    next_obs: &[-x, x],
                    terminated: false,
                })
                .unwrap();
        }
        for _ in 0..3 {
            agent.update().unwrap().unwrap();
        }
        agent.checkpoint_if_finite().unwrap();
        agent
    }

    #[test]
    fn replace_actor_swaps_the_actor_and_keeps_the_critic_and_experience() {
        let mut agent = trained_agent();
        // Another topology (5/7 hidden instead of 8/8), built on the plain device.
        let new = MlpActor::new(2, [5, 7], 1, &mut seeded(9, 0), &Device::flex());
        let new_params = flat(&new);
        // `MlpActor::freeze(&new)`, not `new.freeze()`: on an owned value that is burn's `Module::freeze`.
        let mut expected = MlpActor::freeze(&new);
        let critic_before = flat(agent.critic());
        let target_critic_before = flat(&agent.target_critic);
        let (len, steps, updates) = (agent.buffer().len(), agent.env_steps(), agent.updates());
        let noise = agent.noise.state();

        agent.replace_actor(new).unwrap();

        assert_eq!(flat(agent.actor()), new_params);
        assert_eq!(flat(agent.target_actor()), new_params);
        for obs in [[0.3f32, -0.2], [-1.0, 0.5]] {
            let mut want = [0.0f32];
            expected.act(&obs, &mut want);
            let got = agent.act(&obs, false);
            assert!((got[0] - want[0]).abs() < 1e-6, "{got:?} vs {want:?}");
        }
        assert_eq!(flat(agent.critic()), critic_before);
        assert_eq!(flat(&agent.target_critic), target_critic_before);
        assert_eq!(agent.buffer().len(), len);
        assert_eq!(agent.env_steps(), steps);
        assert_eq!(agent.updates(), updates);
        assert_eq!(agent.noise.state(), noise);

        // The new actor trains (Adam knows its parameters) and its target follows.
        assert!(agent.update().unwrap().is_some());
        assert_ne!(flat(agent.actor()), new_params);
        assert_ne!(flat(agent.target_actor()), new_params);
        assert_eq!(flat(agent.target_actor()).len(), new_params.len());

        // A rollback restores the new topology, not the old one.
        agent.rollback().unwrap();
        assert_eq!(flat(agent.actor()), new_params);
        assert_eq!(flat(agent.target_actor()), new_params);
        assert!(agent.update().unwrap().is_some());
    }

    #[test]
    fn replace_actor_rejects_other_widths_and_non_finite_weights() {
        let mut agent = trained_agent();
        let before = flat(agent.actor());
        let wide = MlpActor::new(3, [8, 8], 1, &mut seeded(9, 0), &Device::flex());
        let err = agent.replace_actor(wide).unwrap_err();
        assert!(
            matches!(
                err,
                DdpgError::ActorShape {
                    new_obs: 3,
                    new_act: 1,
                    obs: 2,
                    act: 1
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("obs_dim 3"), "{err}");

        struct Poison;
        impl ModuleMapper for Poison {
            fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
                p.map(|t| t.mul_scalar(f32::NAN))
            }
        }
        let nan = MlpActor::new(2, [8, 8], 1, &mut seeded(9, 0), &Device::flex()).map(&mut Poison);
        let err = agent.replace_actor(nan).unwrap_err().to_string();
        assert!(
            err.contains("replacement actor") && err.contains("NaN"),
            "{err}"
        );
        assert_eq!(
            flat(agent.actor()),
            before,
            "a refused actor changes nothing"
        );
    }
}
