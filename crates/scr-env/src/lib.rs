//! scr-env: a Gymnasium-style racing environment over the SCR protocol.
//!
//! [`RacingEnv::reset`] and [`RacingEnv::step`] behave as in Gymnasium; underneath,
//! a [`Link`] talks SCR to real TORCS ([`UdpLink`]) or to the embedded simulator in
//! process ([`SimLink`], feature `embedded`). The defaults are the thesis's task
//! ([`EnvConfig::thesis`]); `docs/environment.md` explains every rule.
//!
//! - [`observation`]: which sensors the policy sees, scaled (thesis §3.6).
//! - [`action`]: two outputs to an SCR action, with an automatic gearbox (§3.7).
//! - [`reward`]: `(1 − penalty) · v_long` and the [`Penalty`] (§3.8).
//! - [`termination`]: when an episode ends and why (§4.2).
//! - [`laps`]: line crossings, lap times and late ticks from consecutive frames.
//! - [`stats`]: per-episode totals.
//! - [`link`]: the [`Link`] trait both links implement.
//! - [`udp`]: [`UdpLink`], an SCR client over UDP.
//! - [`sim`]: [`SimLink`], scr-sim in process.
//! - [`launcher`]: [`TorcsLauncher`], (re)starts a server process.
//! - [`env`]: [`RacingEnv`] and [`EnvConfig`].
//! - [`vector`]: [`VecEnv`], many environments stepped in parallel.
//! - `burn_rl`: `BurnEnv`, burn's `burn::rl::Environment` over a [`RacingEnv`]
//!   (feature `burn-rl`).

pub mod action;
#[cfg(feature = "burn-rl")]
pub mod burn_rl;
pub mod env;
mod error;
pub mod laps;
pub mod launcher;
pub mod link;
pub mod observation;
pub mod reward;
#[cfg(feature = "embedded")]
pub mod sim;
pub mod stats;
pub mod termination;
pub mod udp;
pub mod vector;
mod wire;

pub use action::{ACTION_SIZE, ActionMapping, GearShifter};
#[cfg(feature = "burn-rl")]
pub use burn_rl::BurnEnv;
pub use env::{EnvConfig, RacingEnv, Step, StepInfo, episode_seed};
pub use error::EnvError;
pub use laps::LapEvent;
pub use launcher::TorcsLauncher;
pub use link::{Link, Tick};
pub use observation::{Input, ObservationConfig, Observer};
pub use reward::Penalty;
#[cfg(feature = "embedded")]
pub use sim::{SimLink, Starts};
pub use stats::EpisodeStats;
pub use termination::{EndReason, StuckRule, Termination};
pub use udp::{UdpConfig, UdpCounters, UdpLink};
pub use vector::VecEnv;

pub use scr_proto::{Action, SensorFrame};
