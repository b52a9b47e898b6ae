//! [`SimLink`]: the embedded simulator (scr-sim) in process, behind the same
//! [`Link`] as real TORCS.
//!
//! By default every frame and action goes through the SCR text format on its way
//! (6 significant digits, `f32` controls), so a policy sees exactly what it would see
//! from `erl-racing serve` over UDP, bit for bit.

use std::sync::Arc;

use scr_proto::{Action, SensorFrame, Strictness};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation, Start};
use serde::{Deserialize, Serialize};

use crate::EnvError;
use crate::env::{EnvConfig, RacingEnv};
use crate::link::{Link, Tick};
use crate::vector::VecEnv;

/// Where each episode on the embedded simulator starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Starts {
    /// A random point along the lap and across the middle of the track, drawn from
    /// the seed given to `reset` (thesis §4.1: "stochastic starting positions").
    #[default]
    Random,
    /// The start in the simulator's [`SimConfig`] (its grid by default), every time;
    /// `reset`'s seed is ignored, as on a real server.
    Configured,
    /// From the grid, at rest, when `reset`'s seed is a multiple of `grid_every`
    /// (episode seeds are hashed, so about one episode in `grid_every`); otherwise as
    /// [`Starts::Random`], or under way if `at_speed` (scr-sim's `Start::Rolling`: a
    /// random share of the speed the reference bot carries there). Grid starts let long
    /// episodes meet a lap's speeds where the evaluation lap meets them; rolling starts
    /// meet them at every bend.
    Mixed {
        /// One grid start in this many episodes, on average (`0` or `1`: every one).
        grid_every: u32,
        /// Whether the other starts are under way rather than at rest.
        #[serde(default)]
        at_speed: bool,
    },
}

impl Starts {
    /// Whether an episode reset with `seed` starts from the grid.
    pub fn from_grid(self, seed: u64) -> bool {
        match self {
            Starts::Random => false,
            Starts::Configured => true,
            Starts::Mixed { grid_every, .. } => seed.is_multiple_of(u64::from(grid_every.max(1))),
        }
    }
}

/// scr-sim in process.
#[derive(Debug)]
pub struct SimLink {
    world: Simulation,
    starts: Starts,
    wire_exact: bool,
    race_over: bool,
    buf: Vec<u8>,
}

impl SimLink {
    /// A link to a new simulation of `track` with `config` (TORCS's rules:
    /// countdown, lap-time limit, damage limit), starting episodes as `starts` says.
    pub fn new(track: impl Into<Arc<Track>>, config: SimConfig, starts: Starts) -> Self {
        Self {
            world: Simulation::new(track, config),
            starts,
            wire_exact: true,
            race_over: false,
            buf: Vec::with_capacity(1024),
        }
    }

    /// A link to one of scr-sim's built-in tracks (`e-track-2`, `e-track-5`,
    /// `alpine-1`, `forza`) with TORCS's default rules and random starts.
    pub fn builtin(name: &str) -> Result<Self, EnvError> {
        let track = Track::builtin(name).map_err(|e| EnvError::Simulator(e.to_string()))?;
        Ok(Self::new(track, SimConfig::default(), Starts::Random))
    }

    /// Whether frames and actions pass through the SCR text format (default: yes).
    /// Off, the policy sees the simulator's full `f64` precision, which no UDP
    /// client gets.
    pub fn with_wire_exact(mut self, wire_exact: bool) -> Self {
        self.wire_exact = wire_exact;
        self
    }

    /// The simulation (track, car, race state).
    pub fn simulation(&self) -> &Simulation {
        &self.world
    }

    fn read_sensors(&mut self, frame: &mut SensorFrame) -> Result<(), EnvError> {
        self.world.sensors_into(frame);
        if self.wire_exact {
            self.buf.clear();
            frame.encode_into(&mut self.buf);
            *frame = SensorFrame::parse(&self.buf, Strictness::Strict).map_err(|e| {
                EnvError::Simulator(format!("sensor frame does not round-trip: {e}"))
            })?;
        }
        Ok(())
    }
}

impl Link for SimLink {
    fn set_angles(&mut self, angles: [f64; 19]) {
        self.world.set_angles(angles);
    }

    fn reset(&mut self, seed: u64, frame: &mut SensorFrame) -> Result<(), EnvError> {
        match self.starts {
            Starts::Random => self.world.reset(Start::Random { seed }),
            Starts::Configured => self.world.restart(),
            Starts::Mixed { .. } if self.starts.from_grid(seed) => self.world.reset(Start::Grid),
            Starts::Mixed { at_speed: true, .. } => self.world.reset(Start::Rolling { seed }),
            Starts::Mixed { .. } => self.world.reset(Start::Random { seed }),
        }
        self.race_over = false;
        self.read_sensors(frame)
    }

    fn step(&mut self, action: &Action, frame: &mut SensorFrame) -> Result<Tick, EnvError> {
        if self.race_over {
            return Ok(Tick::RaceOver);
        }
        let action = if self.wire_exact {
            self.buf.clear();
            action.encode_into(&mut self.buf);
            Action::parse(&self.buf)
        } else {
            *action
        };
        let outcome = self.world.step(&action);
        if outcome.race_over {
            self.race_over = true;
            return Ok(Tick::RaceOver);
        }
        self.read_sensors(frame)?;
        Ok(Tick::Sensors)
    }
}

impl RacingEnv<SimLink> {
    /// The thesis's training setup in process: built-in e-track-2 (the thesis's
    /// training track), random starts, TORCS's rules.
    pub fn embedded_default(config: EnvConfig) -> Result<Self, EnvError> {
        Self::new(SimLink::builtin("e-track-2")?, config)
    }
}

impl VecEnv<SimLink> {
    /// `count` embedded simulators of `track`, one per thread when stepped.
    pub fn embedded(
        track: impl Into<Arc<Track>>,
        sim: &SimConfig,
        starts: Starts,
        count: usize,
        config: &EnvConfig,
    ) -> Result<Self, EnvError> {
        let track = track.into();
        let envs = (0..count)
            .map(|_| {
                let link = SimLink::new(Arc::clone(&track), sim.clone(), starts);
                RacingEnv::new(link, config.clone())
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(envs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_frame(starts: Starts, seed: u64) -> SensorFrame {
        let mut link = SimLink::builtin("e-track-5").unwrap();
        link.starts = starts;
        let mut frame = SensorFrame::default();
        link.reset(seed, &mut frame).unwrap();
        frame
    }

    #[test]
    fn mixed_starts_put_one_episode_in_n_on_the_grid() {
        let mixed = Starts::Mixed {
            grid_every: 4,
            at_speed: false,
        };
        let grid = first_frame(Starts::Configured, 0);
        let mut on_grid = 0;
        for seed in [8_u64, 12, 400, 1_000_000] {
            let f = first_frame(mixed, seed);
            assert_eq!(f.dist_from_start, grid.dist_from_start, "seed {seed}");
            assert_eq!(f.track_pos, grid.track_pos, "seed {seed}");
            on_grid += 1;
        }
        for seed in [1_u64, 2, 3, 5, 7] {
            let f = first_frame(mixed, seed);
            assert_eq!(f, first_frame(Starts::Random, seed), "seed {seed}");
            assert_ne!(f.dist_from_start, grid.dist_from_start, "seed {seed}");
        }
        assert_eq!(on_grid, 4);
        let share = (0..10_000_u64).filter(|&s| mixed.from_grid(s)).count();
        assert_eq!(share, 2500);
        assert!(!Starts::Random.from_grid(0));
        assert!(
            Starts::Mixed {
                grid_every: 0,
                at_speed: false
            }
            .from_grid(7)
        );
    }

    #[test]
    fn mixed_starts_at_speed_roll_off_the_grid_and_start_at_rest_on_it() {
        let rolling = Starts::Mixed {
            grid_every: 4,
            at_speed: true,
        };
        assert_eq!(first_frame(rolling, 8), first_frame(Starts::Configured, 0));
        let moving = [1_u64, 2, 3, 5, 7]
            .map(|seed| first_frame(rolling, seed))
            .iter()
            .filter(|f| f.speed_x > 1.0)
            .count();
        assert!(moving >= 4, "{moving} of 5 rolling starts under way");
        assert_eq!(first_frame(rolling, 3), first_frame(rolling, 3));
    }
}
