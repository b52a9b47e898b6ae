//! scr-sim: a headless racing simulator that speaks SCR like TORCS's scr_server.
//!
//! - [`track`]: TORCS track XML import, built-in tracks, track-local coordinates
//!   and range finders.
//! - [`bot`]: reference drivers (the built-in bot and the simple documented SCR driver).
//! - [`car`]: the car1-trb1 dynamics (tyres, engine, gearbox, aero, brakes) at 500 Hz.
//! - [`race`]: TORCS's race clock (20/22 ms ticks), countdown, laps and lap times.
//! - [`sensors`]: the client's range-finder angles and the SCR track/focus readings.
//! - [`server`]: an SCR-compatible UDP server over [`world::Simulation`].
//! - [`surface`]: what the car asks of the ground under each wheel; the seam
//!   between [`track`] and [`car`].
//! - [`world`]: [`world::Simulation`], one car on one track stepped one SCR tick
//!   at a time, with TORCS's race rules.

pub mod bot;
pub mod car;
pub mod race;
pub mod sensors;
pub mod server;
pub mod surface;
pub mod track;
pub mod world;
