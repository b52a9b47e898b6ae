//! The divergence guard's memory: the last good copy of everything an update changes, and
//! the scan that says whether a network is still good (no NaN, no infinity).
//!
//! [`Ddpg::update`](crate::Ddpg::update) refuses a non-finite loss before it reaches the
//! networks; [`Ddpg::rollback`](crate::Ddpg::rollback) then restores this copy. It lives in
//! memory only: the file format is `checkpoint.rs`'s job.

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;

use crate::fused_adam::OptimizerSlot;
use crate::networks::{Actor, Critic};
use crate::td3::TwinCritic;

/// An in-memory copy of everything an update changes (burn tensors are immutable
/// values, so cloning the modules and optimizers is a snapshot).
#[derive(Debug, Clone)]
pub(crate) struct Snapshot<A: Actor> {
    pub(crate) actor: A,
    pub(crate) critic: Critic,
    pub(crate) target_actor: A,
    pub(crate) target_critic: Critic,
    pub(crate) actor_optim: OptimizerSlot,
    pub(crate) critic_optim: OptimizerSlot,
    /// TD3's second critic, its target and optimizer.
    pub(crate) twin: Option<TwinCritic>,
    /// Updates done when the copy was taken.
    pub(crate) updates: u64,
}

impl<A: Actor> Snapshot<A> {
    /// Swap in a new actor, its target and a fresh actor optimizer (see
    /// [`Ddpg::replace_actor`](crate::Ddpg::replace_actor)); the critic side stays as it was.
    pub(crate) fn set_actor(&mut self, actor: A, target_actor: A, actor_optim: OptimizerSlot) {
        self.actor = actor;
        self.target_actor = target_actor;
        self.actor_optim = actor_optim;
    }
}

/// The first non-finite float parameter value of `module`, if any.
pub(crate) fn first_non_finite<M: Module>(module: &M) -> Option<f32> {
    let mut scan = Scan(None);
    module.visit(&mut scan);
    scan.0
}

struct Scan(Option<f32>);

impl ModuleVisitor for Scan {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0.is_some() {
            return;
        }
        let values = param
            .val()
            .into_data()
            .try_into_vec::<f32>()
            .unwrap_or_default();
        self.0 = values.into_iter().find(|v| !v.is_finite());
    }
}
