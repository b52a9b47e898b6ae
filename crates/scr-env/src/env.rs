//! [`RacingEnv`]: Gymnasium's `reset`/`step` over any [`Link`].

use scr_proto::SensorFrame;
use serde::{Deserialize, Serialize};

use crate::EnvError;
use crate::action::{ACTION_SIZE, ActionMapping};
use crate::laps::{LapEvent, LapTracker};
use crate::link::{Link, Tick};
use crate::observation::{ObservationConfig, Observer};
use crate::reward::{Penalty, progress};
use crate::stats::{EpisodeStats, StepRecord};
use crate::termination::{EndReason, Termination, TerminationCheck};

/// Everything that defines the task; [`EnvConfig::thesis`] is the thesis's setup.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvConfig {
    /// Which sensors the policy sees and how they are scaled (§3.6).
    pub observation: ObservationConfig,
    /// How the two outputs become an SCR action (§3.7).
    pub action: ActionMapping,
    /// The reward's penalty (§3.8).
    pub penalty: Penalty,
    /// When an episode ends (§4.2).
    pub termination: Termination,
    /// Ticks each action is held for (beyond the thesis, which decides every 20-ms
    /// tick): one [`RacingEnv::step`] runs this many ticks, or fewer if the episode ends,
    /// and returns their summed reward. Longer decisions stretch both the reach of γ and
    /// of exploration noise in seconds. Left out of a stored config when it is 1.
    #[serde(default = "one_tick", skip_serializing_if = "is_one_tick")]
    pub action_repeat: u32,
}

fn one_tick() -> u32 {
    1
}

fn is_one_tick(ticks: &u32) -> bool {
    *ticks == 1
}

impl EnvConfig {
    /// The thesis's environment: 12 inputs, 2 outputs, penalty 1/5/5, 5 km/h,
    /// backwards, 1000 steps.
    pub fn thesis() -> Self {
        Self {
            observation: ObservationConfig::thesis(),
            action: ActionMapping::thesis(),
            penalty: Penalty::thesis(),
            termination: Termination::thesis(),
            action_repeat: 1,
        }
    }

    /// The thesis's environment set up for one evaluation lap from the grid
    /// (§4.1: "a single, no-reset lap"): see [`Termination::evaluation_lap`].
    pub fn evaluation_lap() -> Self {
        Self {
            termination: Termination::evaluation_lap(),
            ..Self::thesis()
        }
    }
}

/// Each part's own default, and one tick per action (what a config that leaves a key
/// out reads as).
impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            observation: ObservationConfig::default(),
            action: ActionMapping::default(),
            penalty: Penalty::default(),
            termination: Termination::default(),
            action_repeat: 1,
        }
    }
}

/// The result of one [`RacingEnv::step`], named as in Gymnasium.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The observation after the action.
    pub observation: Vec<f32>,
    /// `(1 − penalty) · v_long` for this step (km/h), summed over its ticks when the
    /// action is held for several ([`EnvConfig::action_repeat`]).
    pub reward: f64,
    /// The episode reached a terminal state (too slow, backwards, stuck, laps done).
    pub terminated: bool,
    /// The episode was cut short (step limit, race over).
    pub truncated: bool,
    /// Everything else about the step.
    pub info: StepInfo,
}

impl Step {
    /// `terminated || truncated`: time to call `reset`.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// Gymnasium's `info`: the raw frame and what happened during the step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// The sensor frame the observation was made from.
    pub frame: SensorFrame,
    /// Start-line events of this step.
    pub lap_events: Vec<LapEvent>,
    /// How much `damage` rose during the step (> 0 means a wall contact).
    pub damage_delta: f64,
    /// The penalty that was applied.
    pub penalty: f64,
    /// Ticks the server ran on the previous action because our answer was late.
    pub late_ticks: u32,
    /// Why the episode ended, on its last step.
    pub end_reason: Option<EndReason>,
    /// The episode's statistics, on its last step (like Gymnasium's
    /// `RecordEpisodeStatistics`).
    pub episode: Option<EpisodeStats>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    NeverReset,
    Running,
    Ended(EndReason),
}

/// The racing environment: a [`Link`] to a simulator plus the thesis's task on top.
///
/// ```no_run
/// # #[cfg(feature = "embedded")] {
/// use scr_env::{EnvConfig, RacingEnv};
/// let mut env = RacingEnv::embedded_default(EnvConfig::thesis()).unwrap();
/// let mut obs = env.reset(7).unwrap();
/// loop {
///     let steer = obs[0] * 4.0 - obs[8] * 0.5; // angle and trackPos
///     let step = env.step([steer, 0.5]).unwrap();
///     if step.done() { break; }
///     obs = step.observation;
/// }
/// # }
/// ```
#[derive(Debug)]
pub struct RacingEnv<L> {
    link: L,
    config: EnvConfig,
    observer: Observer,
    frame: SensorFrame,
    phase: Phase,
    laps: LapTracker,
    termination: TerminationCheck,
    stats: EpisodeStats,
    start_dist_raced: f64,
    collided_last_step: bool,
}

impl<L: Link> RacingEnv<L> {
    /// An environment over `link`; fails when `config` is inconsistent.
    pub fn new(mut link: L, config: EnvConfig) -> Result<Self, EnvError> {
        let observer = Observer::new(&config.observation)?;
        link.set_angles(*observer.angles());
        Ok(Self {
            link,
            config,
            observer,
            frame: SensorFrame::default(),
            phase: Phase::NeverReset,
            laps: LapTracker::default(),
            termination: TerminationCheck::default(),
            stats: EpisodeStats::default(),
            start_dist_raced: 0.0,
            collided_last_step: false,
        })
    }

    /// Starts a new episode and returns its first observation. `seed` chooses the
    /// start on the embedded simulator; a real server starts from its grid.
    pub fn reset(&mut self, seed: u64) -> Result<Vec<f32>, EnvError> {
        self.phase = Phase::NeverReset;
        self.link.reset(seed, &mut self.frame)?;
        self.laps.start(&self.frame);
        self.termination.reset();
        self.stats = EpisodeStats::default();
        self.start_dist_raced = self.frame.dist_raced;
        self.collided_last_step = false;
        self.phase = Phase::Running;
        Ok(self.observer.observe(&self.frame))
    }

    /// Applies `[steer, throttle_brake]` (each in [−1, 1]) for one tick.
    pub fn step(&mut self, action: [f32; ACTION_SIZE]) -> Result<Step, EnvError> {
        let mut step = self.tick(action)?;
        for _ in 1..self.config.action_repeat.max(1) {
            if step.done() {
                break;
            }
            let mut next = self.tick(action)?;
            next.reward += step.reward;
            next.info.damage_delta += step.info.damage_delta;
            next.info.late_ticks += step.info.late_ticks;
            step.info.lap_events.append(&mut next.info.lap_events);
            next.info.lap_events = step.info.lap_events;
            step = next;
        }
        Ok(step)
    }

    /// One tick of the server with `action`.
    fn tick(&mut self, action: [f32; ACTION_SIZE]) -> Result<Step, EnvError> {
        match self.phase {
            Phase::NeverReset => return Err(EnvError::NotReset),
            Phase::Ended(reason) => return Err(EnvError::EpisodeOver(reason)),
            Phase::Running => {}
        }
        let command = self.config.action.to_action(action, &self.frame);
        let damage_before = self.frame.damage;
        match self.link.step(&command, &mut self.frame)? {
            Tick::Sensors => Ok(self.after_tick(damage_before)),
            Tick::RaceOver => Ok(self.race_over()),
        }
    }

    fn after_tick(&mut self, damage_before: f64) -> Step {
        let frame = &self.frame;
        let damage_delta = frame.damage - damage_before;
        let collided = damage_delta > 0.0;
        let penalty = self.config.penalty.value(frame.track_pos, collided);
        let reward = progress(frame.speed_x, frame.angle, penalty);
        let timing = self.laps.update(frame);
        self.stats.record(StepRecord {
            reward,
            distance_m: frame.dist_raced - self.start_dist_raced,
            timing: &timing,
            damage_delta,
            collided_before: self.collided_last_step,
            off_track: frame.track_pos.abs() > 1.0,
        });
        self.collided_last_step = collided;
        let end = self.termination.check(
            &self.config.termination,
            frame,
            self.stats.steps,
            self.stats.laps() as u32,
        );
        let mut step = Step {
            observation: self.observer.observe(frame),
            reward,
            terminated: false,
            truncated: false,
            info: StepInfo {
                frame: *frame,
                lap_events: timing.events,
                damage_delta,
                penalty,
                late_ticks: timing.late_ticks,
                end_reason: None,
                episode: None,
            },
        };
        if let Some(reason) = end {
            self.end(&mut step, reason);
        }
        step
    }

    fn race_over(&mut self) -> Step {
        let mut step = Step {
            observation: self.observer.observe(&self.frame),
            reward: 0.0,
            terminated: false,
            truncated: false,
            info: StepInfo {
                frame: self.frame,
                lap_events: Vec::new(),
                damage_delta: 0.0,
                penalty: 0.0,
                late_ticks: 0,
                end_reason: None,
                episode: None,
            },
        };
        self.end(&mut step, EndReason::RaceOver);
        step
    }

    fn end(&mut self, step: &mut Step, reason: EndReason) {
        step.terminated = !reason.is_truncation();
        step.truncated = reason.is_truncation();
        step.info.end_reason = Some(reason);
        self.stats.end_reason = Some(reason);
        step.info.episode = Some(self.stats.clone());
        self.phase = Phase::Ended(reason);
    }

    /// Number of values in an observation (12 for the thesis).
    pub fn observation_size(&self) -> usize {
        self.observer.len()
    }

    /// Number of policy outputs (2: steer, throttle/brake).
    pub fn action_size(&self) -> usize {
        ACTION_SIZE
    }

    /// The current episode's statistics so far.
    pub fn stats(&self) -> &EpisodeStats {
        &self.stats
    }

    /// The latest raw sensor frame.
    pub fn frame(&self) -> &SensorFrame {
        &self.frame
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The 19 range-finder angles sent in the identification.
    pub fn range_finder_angles(&self) -> &[f64; 19] {
        self.observer.angles()
    }

    /// Whether the current episode has ended (or none was started).
    pub fn is_done(&self) -> bool {
        !matches!(self.phase, Phase::Running)
    }

    /// The link.
    pub fn link(&self) -> &L {
        &self.link
    }

    /// The link, mutably (e.g. to read a UDP link's counters).
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }

    /// Gives the link back.
    pub fn into_link(self) -> L {
        self.link
    }
}

/// The reset seed of episode `k` of a run seeded `seed`: unrelated seeds for nearby
/// episodes (SplitMix64's finaliser), so that episode `k` starts at the same place
/// however the run was split by resumes. Committed runs replay only while it stays the
/// same. (ddpg-burn's `train` keeps its own, over its step count.)
pub fn episode_seed(seed: u64, k: u64) -> u64 {
    let mut z = seed ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episode_seeds_are_pinned() {
        // The stream committed runs replay; ddpg-burn's own copy gives the same values.
        let got = [episode_seed(1, 0), episode_seed(1, 1), episode_seed(7, 200)];
        assert_eq!(
            got,
            [
                0x5692_161d_100b_05e5,
                0xe4d9_7177_1b65_2c20,
                0x9620_fdc5_2938_a82a
            ],
            "{got:x?}"
        );
    }

    #[test]
    fn a_config_file_overrides_only_the_keys_it_names() {
        let json = r#"{"penalty": {"collision_coefficient": 2.0},
                       "termination": {"max_steps": null, "grace_steps": 50}}"#;
        let config: EnvConfig = serde_json::from_str(json).unwrap();
        let mut expected = EnvConfig::thesis();
        expected.penalty.collision_coefficient = 2.0;
        expected.termination.max_steps = None;
        expected.termination.grace_steps = 50;
        assert_eq!(config, expected);
    }

    #[test]
    fn a_misspelt_key_is_an_error_naming_it() {
        let err = serde_json::from_str::<EnvConfig>(r#"{"penalty": {"colision": 1}}"#).unwrap_err();
        assert!(err.to_string().contains("colision"), "{err}");
    }
}
