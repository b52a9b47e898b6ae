//! The car1-trb1 dynamics: a planar four-wheel model of TORCS simuv2 at 500 Hz.
//!
//! - [`params`]: every physical parameter, from the car and category files.
//! - [`tyre`]: TORCS's magic-formula tyre law and load sensitivity.
//! - [`engine`]: torque curve, rev limiter, engine brake, fuel burn.
//! - [`drivetrain`]: clutch and gearbox timing, rear limited-slip
//!   differential, wheel spin and brakes.
//! - [`aero`]: drag, ground-effect downforce and wings.
//! - [`ride`]: the suspension's answer to surface roughness (springs,
//!   dampers, wheel mass, heave, pitch and roll around the quasi-static loads).
//! - [`steering`]: lock, rate limit, Ackermann.
//! - [`controls`] / [`state`]: what the driver sends and what the car reports.
//! - [`vehicle`]: the [`Car`] itself and its update order.
//! - [`collision`]: the car-side response to a barrier contact.
//! - [`fidelity`]: the reference manoeuvres (launch, braking, coast-down,
//!   steady cornering) and TORCS's figures for them.
//!
//! ```
//! use scr_sim::car::fidelity::FORZA_ROAD;
//! use scr_sim::car::{Car, CarParams, Controls};
//! use scr_sim::surface::FlatGround;
//!
//! let ground = FlatGround(FORZA_ROAD);
//! let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
//! let full = Controls { accel: 1.0, gear: 1, ..Controls::default() };
//! for _ in 0..100 {
//!     car.step_control(&full, &ground, 0.020); // one SCR tick: 10 steps of 2 ms
//! }
//! assert_eq!(car.gear(), 1);
//! assert!(car.speed_x_kmh() > 20.0);
//! ```

pub mod aero;
pub mod collision;
pub mod controls;
pub mod drivetrain;
pub mod engine;
pub mod fidelity;
pub mod params;
pub mod ride;
pub mod state;
pub mod steering;
pub mod tyre;
pub mod vehicle;

pub use collision::{BarrierContact, BarrierSurface};
pub use controls::Controls;
pub use params::CarParams;
pub use state::CarState;
pub use vehicle::{Car, PHYSICS_DT};
