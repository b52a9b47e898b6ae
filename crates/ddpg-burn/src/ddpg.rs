//! The DDPG algorithm (Lillicrap et al. 2015, Algorithm 1), in the order a reader follows
//! one update, as CleanRL's `ddpg_continuous_action.py` reads:
//!
//! 1. act: `a = clip(μ(s) + N)` with Ornstein–Uhlenbeck noise N ([`Ddpg::act`]);
//! 2. store `(s, a, r, s', done)` in the replay buffer ([`Ddpg::observe`]);
//! 3. [`Ddpg::update`] on a minibatch:
//!    * critic target `y = r + γ(1 − done)·Q'(s', μ'(s'))`,
//!    * critic loss `mean (Q(s, a) − y)²`, one Adam step on Q,
//!    * actor loss `−mean Q(s, μ(s))` through the updated critic, one Adam step on μ,
//!    * soft update of both targets `θ' ← τθ + (1 − τ)θ'` ([`soft_update`], below);
//!    * with [`Td3`](crate::Td3) (opt-in): a second critic, the smaller target of the
//!      two, smoothed target actions, and the actor and targets moved on every d-th update;
//! 4. guard: a non-finite loss stops the update before it reaches the networks, and
//!    [`Ddpg::rollback`] restores the last good copy ([`crate::rollback`]).
//!
//! Every hyperparameter is a field of [`DdpgConfig`]. The networks are in `networks.rs`,
//! the noise, buffer and optimizer in their own files; saving to disk is `checkpoint.rs`.

use std::collections::HashMap;

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::optim::GradientsParams;
use burn::tensor::{DType, Device, Tensor, TensorData};
use rand_chacha::ChaCha8Rng;

use crate::config::{ActionGradient, DdpgConfig};
use crate::error::{DdpgError, Divergence};
use crate::fused_adam::{OptimizerSlot, adam};
use crate::host::{f32_buffer, f32s, f32s_mut};
use crate::networks::{Actor, Critic, MlpActor};
use crate::noise::OuNoise;
use crate::replay::{Batch, ReplayBuffer, Transition, sample_union_into};
use crate::rng::{seeded, stream};
use crate::rollback::{Snapshot, first_non_finite};
use crate::td3::{TwinCritic, smoothed};

/// The `source` of a minibatch row drawn from the demonstrations (they are sampled first).
const DEMONSTRATED: usize = 0;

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
    /// TD3's second critic, when `config.td3` is set.
    pub(crate) twin: Option<TwinCritic>,
    pub(crate) buffer: ReplayBuffer,
    /// Transitions of another driver, sampled beside the buffer and never overwritten
    /// ([`Ddpg::demonstrate`]); not part of a saved agent.
    pub(crate) demonstrations: ReplayBuffer,
    /// TD3+BC's α for cloning the demonstrations, when on
    /// ([`Ddpg::set_demonstration_cloning`]); not part of a saved agent.
    pub(crate) cloning: Option<f32>,
    pub(crate) noise: OuNoise,
    /// Draws minibatch indices.
    pub(crate) sampling: ChaCha8Rng,
    pub(crate) batch: Batch,
    pub(crate) env_steps: u64,
    pub(crate) updates: u64,
    pub(crate) last_good: Option<Snapshot<A>>,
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
        let critic = fresh_critic(obs_dim, act_dim, &config, stream::CRITIC_WEIGHTS, &plain);
        let noise = OuNoise::new(
            act_dim,
            config.ou_mu,
            config.ou_theta,
            config.ou_sigma,
            config.ou_steps,
            seeded(config.seed, stream::NOISE),
        );
        let twin = config
            .td3
            .is_some()
            .then(|| TwinCritic::new(obs_dim, act_dim, &config, &plain));
        Self {
            twin,
            target_actor: detached_copy(&actor),
            target_critic: detached_copy(&critic),
            actor,
            critic,
            device,
            actor_optim: OptimizerSlot(adam()),
            critic_optim: OptimizerSlot(adam()),
            buffer: ReplayBuffer::new(config.buffer_size, obs_dim, act_dim),
            demonstrations: ReplayBuffer::new(usize::MAX, obs_dim, act_dim),
            cloning: None,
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

    /// Whether (and how strongly) the actor also regresses on the demonstrated actions:
    /// with `Some(α)` its loss gains the Q-filtered behaviour cloning of Nair et al. 2018,
    /// on the minibatch's demonstrated rows whose action the critic rates above the
    /// actor's own, weighted as TD3+BC weighs it (Fujimoto & Gu 2021, α = 2.5 there):
    ///
    /// `−mean Q(s, μ(s)) + (mean |Q(s, μ(s))| / α) · (1/n) Σ_D 1[Q(s, a) > Q(s, μ(s))] ‖μ(s) − a‖²`
    ///
    /// so that the two terms keep their ratio whatever the scale of the returns. `None`
    /// (the default) is DDPG's actor loss. Like the demonstrations it is not saved with
    /// the agent.
    pub fn set_demonstration_cloning(&mut self, alpha: Option<f32>) {
        self.cloning = alpha;
    }

    /// The demonstrations stored with [`demonstrate`](Self::demonstrate).
    pub fn demonstrations(&self) -> &ReplayBuffer {
        &self.demonstrations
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
        self.check_transition(t, ["observation", "next observation", "action", "reward"])?;
        self.buffer.push(t);
        self.env_steps += 1;
        Ok(())
    }

    /// Store a transition another driver made (a demonstration, as in DDPG from
    /// demonstrations, Večerík et al. 2017): minibatches draw from the demonstrations and
    /// the replay buffer as from one store, and demonstrations are never overwritten. They
    /// count as no step of the agent's (no noise decay, no step count) and are not saved
    /// with it: whoever resumes a saved agent stores them again first. Rejects wrong widths
    /// and non-finite values.
    pub fn demonstrate(&mut self, t: &Transition<'_>) -> Result<(), DdpgError> {
        self.check_transition(
            t,
            [
                "demonstrated observation",
                "demonstrated next observation",
                "demonstrated action",
                "demonstrated reward",
            ],
        )?;
        self.demonstrations.push(t);
        Ok(())
    }

    /// Refuses a transition of the wrong widths or with a non-finite value, naming its
    /// part by `names` (observation, next observation, action, reward).
    fn check_transition(
        &self,
        t: &Transition<'_>,
        names: [&'static str; 4],
    ) -> Result<(), DdpgError> {
        let (o, a) = (self.actor.obs_dim(), self.actor.act_dim());
        check_input(names[0], t.obs, o)?;
        check_input(names[1], t.next_obs, o)?;
        check_input(names[2], t.action, a)?;
        check_input(names[3], &[t.reward], 1)
    }

    /// The updates of one environment step: `updates_per_step` DDPG updates (the
    /// thesis: one), returning the last one's losses, or `None` during warm-up (fewer
    /// than `learning_starts` transitions stored, demonstrations included, or fewer than a
    /// batch).
    ///
    /// A non-finite loss is reported as [`DdpgError::Diverged`] before it reaches the
    /// networks, and the step's remaining updates are not made;
    /// [`rollback`](Self::rollback) then restores the last good checkpoint.
    pub fn update(&mut self) -> Result<Option<Losses>, DdpgError> {
        let mut losses = None;
        for _ in 0..self.config.updates_per_step {
            losses = self.update_once()?;
        }
        Ok(losses)
    }

    /// One DDPG update: a minibatch, the critic's regression step, the actor's ascent
    /// step and both soft target updates.
    fn update_once(&mut self) -> Result<Option<Losses>, DdpgError> {
        let n = self.config.batch_size;
        if self.buffer.len() + self.demonstrations.len() < self.config.learning_starts.max(n) {
            return Ok(None);
        }
        // The demonstrations first: a row's `source` is `DEMONSTRATED` when it is one.
        sample_union_into(
            &[&self.demonstrations, &self.buffer],
            n,
            &mut self.sampling,
            &mut self.batch,
        );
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
        let y = self.critic_target(reward, not_done, next_obs);
        let q = self.critic.forward(obs.clone(), action.clone());
        let critic_loss = (q - y.clone()).square().mean();
        let critic_value = self.finite(critic_loss.clone(), "critic loss")?;
        let twin_loss = match &self.twin {
            Some(twin) => {
                let loss = (twin.critic.forward(obs.clone(), action) - y)
                    .square()
                    .mean();
                self.finite(loss.clone(), "second critic loss")?;
                Some(loss)
            }
            None => None,
        };
        let grads = GradientsParams::from_grads(critic_loss.backward(), &self.critic);
        let (optim, lr) = (&mut self.critic_optim.0, self.config.lr_critic);
        in_place(&mut self.critic, |critic| optim.step(lr, critic, grads));
        if let (Some(twin), Some(loss)) = (&mut self.twin, twin_loss) {
            let grads = GradientsParams::from_grads(loss.backward(), &twin.critic);
            let optim = &mut twin.optim.0;
            in_place(&mut twin.critic, |critic| optim.step(lr, critic, grads));
        }

        // During the critic's warm-up the actor and its target stay as they are; the
        // actor's objective is still reported.
        if self.updates < self.config.critic_warmup_updates {
            let actor_value = self.actor_objective(obs)?;
            self.follow_critics();
            return self.count_update(critic_value, actor_value);
        }
        // TD3's delayed policy updates: between its d-th updates the actor and all three
        // targets wait.
        if let Some(td3) = &self.config.td3
            && !td3.moves_actor(self.updates)
        {
            let actor_value = self.actor_objective(obs)?;
            return self.count_update(critic_value, actor_value);
        }

        // Actor: ascend Q(s, μ(s)) through the freshly updated critic. The critic's own
        // weights need no gradient here, only the path through its input.
        let frozen_critic = self.critic.clone().no_grad();
        let action = self.actor.forward(obs.clone());
        let cloning = match self.cloning {
            Some(alpha) => self.cloning_loss(alpha, obs.clone(), action.clone()),
            None => None,
        };
        let (actor_loss, actor_value) = match self.config.action_gradient {
            ActionGradient::Plain => {
                let loss = frozen_critic.forward(obs, action).mean().neg();
                let value = self.finite(loss.clone(), "actor loss")?;
                (loss, value)
            }
            ActionGradient::Inverted => {
                // ∂Q/∂a at a leaf copy of the actions, scaled per component as
                // `ActionGradient::scale`, then pushed through the actor as the constant
                // of a surrogate loss −Σ a·g, whose parameter gradient is −Σ g·∂a/∂θ.
                let leaf = action.clone().detach().require_grad();
                let q = frozen_critic.forward(obs, leaf.clone()).mean();
                let value = self.finite(q.clone().neg(), "actor loss")?;
                let dq = leaf
                    .grad(&q.backward())
                    .expect("the action leaf keeps its gradient");
                let a = action.clone().inner();
                let upwards = dq.clone().greater_elem(0.0);
                let room = a
                    .clone()
                    .add_scalar(1.0)
                    .mask_where(upwards, a.neg().add_scalar(1.0))
                    .div_scalar(2.0);
                ((action * (dq * room)).sum().neg(), value)
            }
        };
        let actor_loss = match cloning {
            Some(cloning) => {
                self.finite(cloning.clone(), "demonstration cloning loss")?;
                actor_loss + cloning
            }
            None => actor_loss,
        };
        let grads = GradientsParams::from_grads(actor_loss.backward(), &self.actor);
        let (optim, lr) = (&mut self.actor_optim.0, self.config.lr_actor);
        in_place(&mut self.actor, |actor| {
            optim.step(lr, actor, grads).after_step()
        });

        // Targets follow slowly.
        let (actor, tau) = (&self.actor, self.config.tau);
        in_place(&mut self.target_actor, |target| {
            soft_update(target, actor, tau)
        });
        self.follow_critics();
        self.count_update(critic_value, actor_value)
    }

    /// The critics' regression target `y = r + γ(1 − done)·Q'(s', μ'(s'))`; with TD3,
    /// `y = r + γ(1 − done)·min(Q'₁, Q'₂)(s', ã)` with the smoothed target action ã. A
    /// truncated episode has done = 0, so it still bootstraps.
    fn critic_target(
        &mut self,
        reward: Tensor<2>,
        not_done: Tensor<2>,
        next_obs: Tensor<2>,
    ) -> Tensor<2> {
        let mut next_action = self.target_actor.forward(next_obs.clone());
        if let Some(td3) = &self.config.td3 {
            next_action = smoothed(next_action, td3, &mut self.sampling);
        }
        let mut q_next = self
            .target_critic
            .forward(next_obs.clone(), next_action.clone());
        if let Some(twin) = &self.twin {
            q_next = q_next.min_pair(twin.target.forward(next_obs, next_action));
        }
        reward + not_done * q_next.mul_scalar(self.config.gamma)
    }

    /// The behaviour-cloning term of [`set_demonstration_cloning`](Self::set_demonstration_cloning)
    /// for the minibatch in `self.batch`, whose observations are `obs` and the actor's
    /// actions for them `action` (on the graph); `None` when no demonstrated row passes
    /// the Q filter. The filter and the weight are computed off the graph: only
    /// `‖μ(s) − a‖²` is differentiated.
    fn cloning_loss(&self, alpha: f32, obs: Tensor<2>, action: Tensor<2>) -> Option<Tensor<1>> {
        let b = &self.batch;
        let (n, ad) = (b.len, self.actor.act_dim());
        let shown =
            Tensor::<2>::from_data(TensorData::new(b.action.clone(), [n, ad]), &self.device);
        let critic = self.critic.valid();
        let obs = obs.inner();
        let q_shown = critic
            .forward(obs.clone(), shown.clone().inner())
            .into_data();
        let q_own = critic.forward(obs, action.clone().inner()).into_data();
        let (q_shown, q_own) = (f32s(&q_shown), f32s(&q_own));
        let filter: Vec<f32> = (0..n)
            .map(|i| {
                f32::from(u8::from(
                    b.source[i] == DEMONSTRATED && q_shown[i] > q_own[i],
                ))
            })
            .collect();
        if filter.iter().all(|&f| f == 0.0) {
            return None;
        }
        let weight = q_own.iter().map(|q| q.abs()).sum::<f32>() / n as f32 / alpha;
        let filter = Tensor::<2>::from_data(TensorData::new(filter, [n, 1]), &self.device);
        let squared = (action - shown).square().sum_dim(1);
        Some((squared * filter).sum().mul_scalar(weight / n as f32))
    }

    /// `−mean Q(s, μ(s))`, computed off the autodiff graph, for updates that leave the
    /// actor alone (a graph through the actor's parameters that is never differentiated
    /// is never freed).
    fn actor_objective(&self, obs: Tensor<2>) -> Result<f32, Divergence> {
        let obs = obs.inner();
        let action = self.actor.valid().forward(obs.clone());
        let objective = self.critic.valid().forward(obs, action);
        self.finite(objective.mean().neg(), "actor loss")
    }

    /// The soft update of the target critics (both, with TD3).
    fn follow_critics(&mut self) {
        let (critic, tau) = (&self.critic, self.config.tau);
        in_place(&mut self.target_critic, |target| {
            soft_update(target, critic, tau)
        });
        if let Some(twin) = &mut self.twin {
            let online = &twin.critic;
            in_place(&mut twin.target, |target| soft_update(target, online, tau));
        }
    }

    /// Counts an update made, taking the periodic last-good checkpoint when it is due.
    fn count_update(
        &mut self,
        critic_value: f32,
        actor_value: f32,
    ) -> Result<Option<Losses>, DdpgError> {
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

    /// Remember the current networks and optimizers as the last good state, if all
    /// parameters are finite.
    pub fn checkpoint_if_finite(&mut self) -> Result<(), DdpgError> {
        self.check_parameters()?;
        self.last_good = Some(Snapshot {
            actor: self.actor.clone(),
            critic: self.critic.clone(),
            target_actor: self.target_actor.clone(),
            target_critic: self.target_critic.clone(),
            actor_optim: self.actor_optim.clone(),
            critic_optim: self.critic_optim.clone(),
            twin: self.twin.clone(),
            updates: self.updates,
        });
        Ok(())
    }

    /// Restore the last good networks and optimizer states; returns the update count
    /// they were taken at. The replay buffer, noise and minibatch RNG carry on, so the
    /// retried updates see different minibatches.
    pub fn rollback(&mut self) -> Result<u64, DdpgError> {
        let snap = self.last_good.clone().ok_or(DdpgError::NoCheckpoint {
            checkpoint_every: self.config.checkpoint_every,
        })?;
        self.actor = snap.actor;
        self.critic = snap.critic;
        self.target_actor = snap.target_actor;
        self.target_critic = snap.target_critic;
        self.actor_optim = snap.actor_optim;
        self.critic_optim = snap.critic_optim;
        self.twin = snap.twin;
        self.updates = snap.updates;
        Ok(snap.updates)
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
        let twin = self.twin.as_ref();
        let nets: [(&str, Option<f32>); 6] = [
            ("actor", first_non_finite(&self.actor)),
            ("critic", first_non_finite(&self.critic)),
            ("target actor", first_non_finite(&self.target_actor)),
            ("target critic", first_non_finite(&self.target_critic)),
            (
                "second critic",
                twin.and_then(|t| first_non_finite(&t.critic)),
            ),
            (
                "second target critic",
                twin.and_then(|t| first_non_finite(&t.target)),
            ),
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

/// A critic for `config`'s widths, layout and initialisation, drawn from the seeded
/// `stream`, on the autodiff side of `plain`.
pub(crate) fn fresh_critic(
    obs_dim: usize,
    act_dim: usize,
    config: &DdpgConfig,
    stream: u64,
    plain: &Device,
) -> Critic {
    Critic::new(
        obs_dim,
        act_dim,
        config.hidden,
        config.critic_action,
        config.output_init,
        &mut seeded(config.seed, stream),
        plain,
    )
    .train()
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

// Polyak averaging of target networks, `θ' ← τθ + (1 − τ)θ'`.
//
// burn 0.22 has no helper for this. A target made by cloning the online module keeps the
// online [`ParamId`]s, so a visitor collects the online tensors by id and a mapper blends
// each target tensor with its namesake. Any module works, whatever its layers. The blend
// is one loop over host memory per parameter (three tensor operations each cost a pass and
// an allocation), with the arithmetic of `θ' + τ(θ − θ')` in that order.

/// Blend `target` towards `online` by `tau`; parameters without an online twin are kept.
///
/// `target` lives on the non-autodiff device; `online` may be on the autodiff one.
pub(crate) fn soft_update<M: Module>(target: M, online: &M, tau: f32) -> M {
    let mut collect = Collect::default();
    online.visit(&mut collect);
    target.map(&mut Blend {
        online: collect.tensors,
        tau,
    })
}

/// A copy of `online` without autodiff, keeping its parameter ids (a fresh target network).
pub(crate) fn detached_copy<M: Module>(online: &M) -> M {
    online.valid()
}

#[derive(Default)]
struct Collect {
    tensors: HashMap<ParamId, TensorData>,
}

impl ModuleVisitor for Collect {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let data = param.val().without_autodiff().into_data();
        let data = if data.dtype() == DType::F32 {
            f32_buffer(data)
        } else {
            data
        };
        self.tensors.insert(param.id, data);
    }
}

struct Blend {
    online: HashMap<ParamId, TensorData>,
    tau: f32,
}

impl ModuleMapper for Blend {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let Some(online) = self.online.remove(&param.id) else {
            return param;
        };
        let tau = self.tau;
        param.map(|target| {
            let device = target.device();
            if target.dtype() != DType::F32 || online.dtype() != DType::F32 {
                // Not f32: the same blend as tensor operations.
                let online = Tensor::<D>::from_data(online.convert_dtype(target.dtype()), &device);
                return target.clone() + (online.reshape(target.shape()) - target).mul_scalar(tau);
            }
            // Moved, not cloned: an unshared buffer is blended where it lies.
            let mut blended = f32_buffer(target.into_data());
            let (t, o) = (f32s_mut(&mut blended), f32s(&online));
            assert_eq!(t.len(), o.len(), "target and online parameter sizes differ");
            for (t, &o) in t.iter_mut().zip(o) {
                *t += (o - *t) * tau;
            }
            Tensor::from_data(blended, &device)
        })
    }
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
    use crate::host::parameter_values as flat;

    fn trained_agent() -> Ddpg<MlpActor> {
        let mut agent = filled_agent();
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

    #[test]
    fn blends_every_parameter_by_tau() {
        let device = Device::flex();
        let online = MlpActor::new(3, [4, 5], 2, &mut seeded(1, 0), &device);
        let target = detached_copy(&online);
        // Different weights with the same ids: θ = 2θ' + 1.
        struct Affine;
        impl ModuleMapper for Affine {
            fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
                p.map(|t| t.mul_scalar(2.0).add_scalar(1.0))
            }
        }
        let other = online.clone().map(&mut Affine);
        let (before, theta) = (flat(&target), flat(&other));
        let blended = soft_update(target, &other, 0.25);
        let after = flat(&blended);
        assert_eq!(after.len(), before.len());
        for ((a, b), o) in after.iter().zip(&before).zip(&theta) {
            // Exactly the tensor formula θ' + τ(θ − θ') in f32.
            assert_eq!(a.to_bits(), (b + (o - b) * 0.25).to_bits());
            assert!((a - (0.25 * o + 0.75 * b)).abs() < 1e-6);
        }
        assert_eq!(blended.act_dim(), 2);
    }

    struct Poison;
    impl ModuleMapper for Poison {
        fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
            p.map(|t| t.mul_scalar(f32::NAN))
        }
    }

    fn filled_agent() -> Ddpg<MlpActor> {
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
        agent
    }

    fn demonstrated(agent: &mut Ddpg<MlpActor>, k: usize) {
        for k in 0..k {
            let x = 1.0 - k as f32 / 8.0;
            agent
                .demonstrate(&Transition {
                    obs: &[x, x],
                    action: &[-x],
                    reward: 2.0 * x,
                    next_obs: &[x, -x],
                    terminated: k == 3,
                })
                .unwrap();
        }
    }

    #[test]
    fn demonstrations_are_learnt_from_count_no_step_and_are_not_saved() {
        let config = DdpgConfig {
            hidden: [8, 8],
            batch_size: 4,
            learning_starts: 4,
            ..DdpgConfig::thesis()
        };
        let mut agent = Ddpg::mlp(2, 1, config.clone(), &Device::flex());
        demonstrated(&mut agent, 6);
        assert_eq!(agent.demonstrations().len(), 6);
        assert_eq!((agent.env_steps(), agent.buffer().len()), (0, 0));
        assert_eq!(
            agent.noise_scale(),
            1.0,
            "no step of the agent's: no noise decay"
        );
        // They fill the minibatch on their own: the agent learns before it has driven.
        let before = flat(agent.actor());
        assert!(agent.update().unwrap().is_some());
        assert_ne!(flat(agent.actor()), before);

        // Saved and loaded, the file holds the agent without them, and the agent that
        // loads it keeps its own.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("agent.ddpg");
        agent.save(&path, true).unwrap();
        let mut fresh = Ddpg::mlp(2, 1, config, &Device::flex());
        fresh.load(&path).unwrap();
        assert_eq!(fresh.demonstrations().len(), 0);
        assert_eq!(fresh.updates(), 1);
        agent.load(&path).unwrap();
        assert_eq!(agent.demonstrations().len(), 6);
    }

    #[test]
    fn demonstrations_change_the_minibatches_of_an_agent_that_has_driven() {
        let (mut plain, mut shown) = (filled_agent(), filled_agent());
        demonstrated(&mut shown, 8);
        for _ in 0..3 {
            plain.update().unwrap();
            shown.update().unwrap();
        }
        assert_ne!(flat(plain.critic()), flat(shown.critic()));
        assert_eq!(plain.env_steps(), shown.env_steps());
    }

    /// An agent of one input and one output shown two actions in every state: −0.5,
    /// worth 1, and +0.5, worth 0 (one-step episodes).
    fn shown_two_actions(cloning: Option<f32>) -> Ddpg<MlpActor> {
        let config = DdpgConfig {
            hidden: [16, 16],
            batch_size: 16,
            learning_starts: 16,
            ..DdpgConfig::thesis()
        };
        let mut agent = Ddpg::mlp(1, 1, config, &Device::flex());
        agent.set_demonstration_cloning(cloning);
        for k in 0..64 {
            let x = k as f32 / 32.0 - 1.0;
            for (action, reward) in [(-0.5, 1.0), (0.5, 0.0)] {
                agent
                    .demonstrate(&Transition {
                        obs: &[x],
                        action: &[action],
                        reward,
                        next_obs: &[x],
                        terminated: true,
                    })
                    .unwrap();
            }
        }
        agent
    }

    fn distance_to_minus_half(agent: &mut Ddpg<MlpActor>) -> f32 {
        let xs = [-0.9f32, -0.3, 0.2, 0.8];
        xs.iter()
            .map(|&x| (agent.act(&[x], false)[0] + 0.5).abs())
            .sum::<f32>()
            / xs.len() as f32
    }

    /// Cloned without the Q filter, a strong cloning term would hold the actor at the two
    /// actions' mean, 0.5 from the better one; filtered, it clones the better one only,
    /// and only where the critic rates it above the actor's own (plain DDPG's actor
    /// wanders off along the critic's extrapolation).
    #[test]
    fn cloning_pulls_the_actor_to_the_demonstrations_the_critic_rates_higher() {
        let (mut plain, mut cloning) = (shown_two_actions(None), shown_two_actions(Some(0.01)));
        let start = distance_to_minus_half(&mut plain);
        assert_eq!(
            start,
            distance_to_minus_half(&mut cloning),
            "one seed, one actor"
        );
        for _ in 0..3000 {
            plain.update().unwrap().unwrap();
            cloning.update().unwrap().unwrap();
        }
        let (d_plain, d_cloning) = (
            distance_to_minus_half(&mut plain),
            distance_to_minus_half(&mut cloning),
        );
        assert!(
            d_cloning < 0.3 && d_cloning < d_plain / 1.5,
            "from {start}: cloning {d_cloning}, plain {d_plain}"
        );
    }

    #[test]
    fn cloning_without_demonstrations_is_ddpgs_update() {
        let (mut plain, mut cloning) = (filled_agent(), filled_agent());
        cloning.set_demonstration_cloning(Some(2.5));
        for _ in 0..5 {
            plain.update().unwrap();
            cloning.update().unwrap();
        }
        assert_eq!(flat(plain.actor()), flat(cloning.actor()));
        assert_eq!(flat(plain.critic()), flat(cloning.critic()));
    }

    #[test]
    fn demonstrate_rejects_non_finite_and_misshapen_input() {
        let mut agent = filled_agent();
        let nan = agent.demonstrate(&Transition {
            obs: &[0.0, f32::NAN],
            action: &[0.0],
            reward: 0.0,
            next_obs: &[0.0, 0.0],
            terminated: false,
        });
        assert!(
            nan.unwrap_err()
                .to_string()
                .contains("demonstrated observation"),
            "the error names the demonstration"
        );
        let wide = agent.demonstrate(&Transition {
            obs: &[0.0, 0.0],
            action: &[0.0, 1.0],
            reward: 0.0,
            next_obs: &[0.0, 0.0],
            terminated: false,
        });
        assert!(wide.is_err());
        assert_eq!(agent.demonstrations().len(), 0);
    }

    #[test]
    fn non_finite_critic_is_reported_and_rolled_back() {
        let mut agent = filled_agent();
        assert!(agent.update().unwrap().is_some());
        agent.checkpoint_if_finite().unwrap();
        let good = agent.updates();

        agent.critic = agent.critic.clone().map(&mut Poison);
        assert!(agent.check_parameters().is_err());
        match agent.update() {
            Err(DdpgError::Diverged(d)) => {
                assert_eq!(d.what, "critic loss");
                assert!(d.value.is_nan());
            }
            other => panic!("expected a divergence, got {other:?}"),
        }
        assert_eq!(agent.rollback().unwrap(), good);
        agent.check_parameters().unwrap();
        assert!(
            agent.update().unwrap().is_some(),
            "training goes on after rollback"
        );
    }

    #[test]
    fn the_critic_warm_up_leaves_the_actor_alone_then_ends() {
        let mut plain = filled_agent();
        let mut warm = filled_agent();
        warm.config.critic_warmup_updates = 2;
        let (actor, target_actor) = (flat(&warm.actor), flat(&warm.target_actor));
        for _ in 0..2 {
            let losses = warm.update().unwrap().expect("an update");
            assert!(
                losses.actor.is_finite(),
                "the actor's objective is reported"
            );
            plain.update().unwrap();
        }
        assert_eq!(flat(&warm.actor), actor, "the actor waits for the critic");
        assert_eq!(flat(&warm.target_actor), target_actor);
        assert_eq!(
            flat(&warm.critic),
            flat(&plain.critic),
            "the critic learns as usual"
        );
        assert_eq!(flat(&warm.target_critic), flat(&plain.target_critic));
        assert_ne!(
            flat(&plain.actor),
            actor,
            "without a warm-up the actor moves"
        );
        warm.update().unwrap();
        assert_ne!(
            flat(&warm.actor),
            actor,
            "after the warm-up the actor learns"
        );
        assert_ne!(flat(&warm.target_actor), target_actor);
    }

    #[test]
    fn a_step_of_k_updates_is_k_single_updates() {
        let mut single = filled_agent();
        let mut triple = filled_agent();
        triple.config.updates_per_step = 3;
        let mut last = None;
        for _ in 0..3 {
            last = single.update().unwrap();
        }
        let step = triple.update().unwrap();
        assert_eq!((single.updates(), triple.updates()), (3, 3));
        assert_eq!(flat(&triple.actor), flat(&single.actor));
        assert_eq!(flat(&triple.critic), flat(&single.critic));
        assert_eq!(flat(&triple.target_actor), flat(&single.target_actor));
        assert_eq!(flat(&triple.target_critic), flat(&single.target_critic));
        assert_eq!(step, last, "the step reports its last update's losses");
        triple.update().unwrap();
        assert_eq!(triple.updates(), 6);
    }

    fn td3_agent(td3: crate::config::Td3) -> Ddpg<MlpActor> {
        let mut agent = filled_agent();
        agent.config.td3 = Some(td3);
        let plain = agent.device.clone().inner();
        agent.twin = Some(TwinCritic::new(2, 1, &agent.config, &plain));
        agent
    }

    fn values(t: Tensor<2>) -> Vec<f32> {
        t.into_data().try_into_vec::<f32>().unwrap()
    }

    #[test]
    fn td3s_target_takes_the_smaller_target_critic() {
        let still = crate::config::Td3 {
            target_noise: 0.0,
            ..crate::config::Td3::paper()
        };
        let mut agent = td3_agent(still);
        // Q'₂ = 0 everywhere (all weights and biases 0), so y = r + γ(1 − d)·min(Q'₁, 0).
        struct Zero;
        impl ModuleMapper for Zero {
            fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
                p.map(|t| t.mul_scalar(0.0))
            }
        }
        let twin = agent.twin.as_mut().unwrap();
        twin.target = twin.target.clone().map(&mut Zero);
        let plain = agent.device.clone().inner();
        let column = |v: &[f32], cols| {
            Tensor::<2>::from_data(TensorData::new(v.to_vec(), [v.len() / cols, cols]), &plain)
        };
        let next_obs: Vec<f32> = (0..16).map(|k| (k as f32 * 0.37).sin() * 3.0).collect();
        let reward = [1.0, -2.0, 0.5, 3.0, 0.0, 1.5, -1.0, 2.0];
        let not_done = [1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0];
        let q1 = values(agent.target_critic.forward(
            column(&next_obs, 2),
            agent.target_actor.forward(column(&next_obs, 2)),
        ));
        assert!(
            q1.iter().any(|q| *q > 0.0) && q1.iter().any(|q| *q < 0.0),
            "both signs, so the minimum is tested both ways: {q1:?}"
        );
        let y = values(agent.critic_target(
            column(&reward, 1),
            column(&not_done, 1),
            column(&next_obs, 2),
        ));
        for k in 0..8 {
            let want = reward[k] + not_done[k] * 0.99 * q1[k].min(0.0);
            assert!((y[k] - want).abs() < 1e-5, "row {k}: {} vs {want}", y[k]);
        }
        // Without TD3 the same agent's target is DDPG's.
        agent.config.td3 = None;
        agent.twin = None;
        let y = values(agent.critic_target(
            column(&reward, 1),
            column(&not_done, 1),
            column(&next_obs, 2),
        ));
        for k in 0..8 {
            let want = reward[k] + not_done[k] * 0.99 * q1[k];
            assert!((y[k] - want).abs() < 1e-5, "row {k}: {} vs {want}", y[k]);
        }
    }

    #[test]
    fn td3_moves_both_critics_every_update_and_the_actor_every_second() {
        let mut agent = td3_agent(crate::config::Td3::paper());
        let snapshot = |a: &Ddpg<MlpActor>| {
            let twin = a.twin.as_ref().unwrap();
            [
                flat(&a.actor),
                flat(&a.target_actor),
                flat(&a.critic),
                flat(&a.target_critic),
                flat(&twin.critic),
                flat(&twin.target),
            ]
        };
        let start = snapshot(&agent);
        assert_ne!(start[2], start[4], "the two critics start apart");
        agent.update().unwrap().expect("an update");
        let first = snapshot(&agent);
        assert_eq!(first[0], start[0], "the actor waits");
        assert_eq!(first[1], start[1], "so does its target");
        assert_eq!(first[3], start[3], "and the target critics");
        assert_eq!(first[5], start[5]);
        assert_ne!(first[2], start[2], "the first critic learns");
        assert_ne!(first[4], start[4], "the second critic learns");
        agent.update().unwrap().expect("an update");
        let second = snapshot(&agent);
        for (k, what) in [
            "actor",
            "target actor",
            "critic",
            "target critic",
            "second critic",
        ]
        .iter()
        .enumerate()
        .chain([(5, &"second target critic")])
        {
            assert_ne!(second[k], first[k], "the {what} moves on the second update");
        }
        // A rollback brings the second critic back with the rest.
        agent.checkpoint_if_finite().unwrap();
        let saved = snapshot(&agent);
        agent.update().unwrap();
        agent.rollback().unwrap();
        assert_eq!(snapshot(&agent), saved);
    }

    #[test]
    fn ddpg_and_td3_agents_of_one_seed_share_their_first_critic_and_actor() {
        let config = DdpgConfig {
            hidden: [8, 8],
            ..DdpgConfig::thesis().with_seed(4)
        };
        let td3 = DdpgConfig {
            td3: Some(crate::config::Td3::paper()),
            ..config.clone()
        };
        let plain = Ddpg::mlp(2, 1, config, &Device::flex());
        let td3 = Ddpg::mlp(2, 1, td3, &Device::flex());
        assert!(plain.twin.is_none());
        assert_eq!(flat(&plain.actor), flat(&td3.actor));
        assert_eq!(flat(&plain.critic), flat(&td3.critic));
        let twin = td3.twin.as_ref().expect("TD3 builds a second critic");
        assert_ne!(flat(&twin.critic), flat(&td3.critic), "its own weights");
        assert_eq!(
            flat(&twin.target),
            flat(&twin.critic),
            "its target starts as it"
        );
    }

    #[test]
    fn rollback_without_checkpoint_is_an_error() {
        let mut agent = filled_agent();
        assert!(matches!(
            agent.rollback(),
            Err(DdpgError::NoCheckpoint { .. })
        ));
    }

    #[test]
    fn observe_rejects_non_finite_and_misshapen_input() {
        let mut agent = filled_agent();
        let t = Transition {
            obs: &[0.0, f32::NAN],
            action: &[0.0],
            reward: 0.0,
            next_obs: &[0.0, 0.0],
            terminated: false,
        };
        let err = agent.observe(&t).unwrap_err().to_string();
        assert!(
            err.contains("observation") && err.contains("component 1"),
            "{err}"
        );
        let t = Transition {
            action: &[0.0, 1.0],
            obs: &[0.0, 0.0],
            ..t
        };
        let err = agent.observe(&t).unwrap_err().to_string();
        assert!(
            err.contains("action") && err.contains("expected 1"),
            "{err}"
        );
    }
}
