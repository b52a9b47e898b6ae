//! What the car is doing: the values the sensors and the race manager read.

/// The car's public state after the last physics step. Velocities are in
/// m/s and rad/s; the SCR unit conversions live on [`super::Car`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarState {
    /// World position of the CG, m.
    pub x: f64,
    /// World position of the CG, m.
    pub y: f64,
    /// Yaw, rad, counter-clockwise from +x, wrapped to (−π, π].
    pub yaw: f64,
    /// Body-frame forward velocity, m/s.
    pub vx: f64,
    /// Body-frame lateral velocity, m/s (+ = left).
    pub vy: f64,
    /// Vertical velocity of the CG, m/s (road height and ride height changes).
    pub vz: f64,
    /// Yaw rate, rad/s (+ = counter-clockwise).
    pub yaw_rate: f64,
    /// Smoothed wheel spin, rad/s, TORCS order FR, FL, RR, RL (as SCR's
    /// `wheelSpinVel`).
    pub wheel_spin: [f64; 4],
    /// Engine speed, rad/s.
    pub engine_omega: f64,
    /// Engaged gear: −1 reverse, 0 neutral, 1..=6.
    pub gear: i32,
    /// Fuel, kg.
    pub fuel: f64,
    /// Accumulated damage points (integer-valued, as TORCS).
    pub damage: f64,
    /// Steering angle of the steering wheel axis, rad (+ = left).
    pub steer_angle: f64,
    /// Height of the CG above the road under it, m (SCR `z`).
    pub z: f64,
    /// Vertical load on each wheel, N (FR, FL, RR, RL).
    pub wheel_load: [f64; 4],
}
