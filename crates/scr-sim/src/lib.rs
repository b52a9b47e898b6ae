//! scr-sim: a headless racing simulator that speaks SCR like TORCS's scr_server.
//!
//! - [`track`]: TORCS track XML import, built-in tracks, track-local coordinates
//!   and range finders.
//! - [`car`]: the car1-trb1 dynamics (tyres, engine, gearbox, aero, brakes) at 500 Hz.
//! - [`surface`]: what the car asks of the ground under each wheel; the seam
//!   between [`track`] and [`car`].

pub mod car;
pub mod surface;
pub mod track;
