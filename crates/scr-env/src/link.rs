//! The one seam between the environment and a simulator: SCR frames in, SCR actions out.
//!
//! [`UdpLink`](crate::UdpLink) and [`SimLink`](crate::SimLink) both implement [`Link`],
//! and [`RacingEnv`](crate::RacingEnv) knows nothing else, so a policy trained in
//! process runs unchanged against real TORCS.

use scr_proto::{Action, SensorFrame};

use crate::EnvError;

/// What the server did in answer to an action.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tick {
    /// A new sensor frame was written.
    Sensors,
    /// The race is over (`***shutdown***`); no frame was written. The next
    /// [`Link::reset`] starts a new race (or fails if none comes).
    RaceOver,
}

/// A connection to something that speaks SCR.
pub trait Link {
    /// Sets the 19 range-finder angles (degrees, −90 = left) for every later race.
    /// Takes effect at the next [`Link::reset`].
    fn set_angles(&mut self, angles: [f64; 19]);

    /// Starts a new race (restarting a running one) and writes its first frame.
    ///
    /// `seed` picks the start where the link can choose one (the embedded simulator's
    /// random start); a real server starts from its grid and ignores it.
    fn reset(&mut self, seed: u64, frame: &mut SensorFrame) -> Result<(), EnvError>;

    /// Sends `action` and waits for the next tick.
    fn step(&mut self, action: &Action, frame: &mut SensorFrame) -> Result<Tick, EnvError>;

    /// Ends the running race, if any, so the server is free for another client (a UDP
    /// link sends `meta 1`). The next [`Link::reset`] starts a new race as usual.
    fn close(&mut self) -> Result<(), EnvError> {
        Ok(())
    }
}

impl<L: Link + ?Sized> Link for Box<L> {
    fn set_angles(&mut self, angles: [f64; 19]) {
        (**self).set_angles(angles)
    }

    fn reset(&mut self, seed: u64, frame: &mut SensorFrame) -> Result<(), EnvError> {
        (**self).reset(seed, frame)
    }

    fn step(&mut self, action: &Action, frame: &mut SensorFrame) -> Result<Tick, EnvError> {
        (**self).step(action, frame)
    }

    fn close(&mut self) -> Result<(), EnvError> {
        (**self).close()
    }
}

impl<L: Link + ?Sized> Link for &mut L {
    fn set_angles(&mut self, angles: [f64; 19]) {
        (**self).set_angles(angles)
    }

    fn reset(&mut self, seed: u64, frame: &mut SensorFrame) -> Result<(), EnvError> {
        (**self).reset(seed, frame)
    }

    fn step(&mut self, action: &Action, frame: &mut SensorFrame) -> Result<Tick, EnvError> {
        (**self).step(action, frame)
    }

    fn close(&mut self) -> Result<(), EnvError> {
        (**self).close()
    }
}
