//! The suspension's answer to surface roughness: simuv2's per-wheel spring,
//! damper and 20 kg wheel (`wheel.cpp` : SimWheelUpdateRide /
//! SimWheelUpdateForce, `susp.cpp`) and the body's heave, pitch and roll
//! (`car.cpp`), run as a perturbation of the quasi-static loads.
//!
//! The car's loads and ride heights are quasi-static on a smooth road (the
//! equilibrium of this same suspension). Roughness adds centimetre waves at
//! up to 50 Hz, far above the body's 3 Hz: the springs, the dampers and the
//! wheels' own mass answer them, the body hardly does. So the model here
//! carries only the departure from that equilibrium — each wheel's
//! suspension length and vertical speed, the body's heave, pitch and roll —
//! driven by the roughness under the wheels, with TORCS's rules: a wheel
//! that the road drops away from flies on its own mass until it lands, the
//! damper has a slow and a fast rate, and no suspension ever pulls (its
//! force is floored at 0). On a smooth surface every state stays exactly 0
//! and the loads are the quasi-static ones, bit for bit.

use super::params::CarParams;
use crate::surface::sine_pair;

/// Largest damper speed TORCS uses, m/s (`SUSP_DAMPER_MAX_VELOCITY`).
const MAX_DAMPER_SPEED: f64 = 10.0;
/// Roll and pitch limit, rad (`aMax`).
const MAX_ANGLE: f64 = 1.04;

/// The departure of the suspension and the body from their quasi-static
/// state. All zero on a smooth road.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ride {
    /// Suspension length minus its quasi-static value, per wheel, m.
    extension: [f64; 4],
    /// Vertical speed of each wheel relative to the body, m/s (+ = towards
    /// the body), simuv2's `rel_vel`.
    wheel_speed: [f64; 4],
    /// Body heave, m, and its speed, m/s.
    heave: (f64, f64),
    /// Body pitch, rad (+ = nose down), and its rate.
    pitch: (f64, f64),
    /// Body roll, rad (+ = left side up), and its rate.
    roll: (f64, f64),
    /// False only while every state above is exactly zero (then a smooth
    /// road needs no work): cheaper to test every step than the states.
    moving: bool,
}

impl Ride {
    /// Body heave above the quasi-static ride, m.
    pub fn heave(&self) -> f64 {
        self.heave.0
    }

    /// One 2 ms step. `quasi_static` are the wheel loads and `ride_height`
    /// the ride heights of the quasi-static model, `roughness` the height
    /// of the roughness under each wheel, `mass` the car's mass with fuel,
    /// `dt` the physics step.
    /// Returns the tyre loads, and updates `ride_height` to the distance
    /// from each wheel's attachment to the road (what the ground effect
    /// reads). On a smooth road at rest both come back unchanged.
    // Inlined, with `perturbed`, into the physics step: as calls they pass the
    // four-wheel arrays through memory.
    #[inline(always)]
    pub fn step(
        &mut self,
        p: &CarParams,
        mass: f64,
        quasi_static: &[f64; 4],
        ride_height: &mut [f64; 4],
        roughness: &[f64; 4],
        dt: f64,
    ) -> [f64; 4] {
        if !self.moving && roughness.iter().all(|&r| r == 0.0) {
            return *quasi_static;
        }
        self.moving = true;
        self.perturbed(p, mass, quasi_static, ride_height, roughness, dt)
    }

    /// [`Ride::step`] once the suspension is moving (or the road is rough).
    #[inline(always)]
    fn perturbed(
        &mut self,
        p: &CarParams,
        mass: f64,
        quasi_static: &[f64; 4],
        ride_height: &mut [f64; 4],
        roughness: &[f64; 4],
        dt: f64,
    ) -> [f64; 4] {
        let s = &p.suspension;
        let b = s.bellcrank;
        let [sin_pitch, sin_roll] = sine_pair([self.pitch.0, self.roll.0]);
        let mut fz = [0.0; 4];
        let mut extra = [0.0; 4];
        for i in 0..4 {
            // SimWheelUpdateRide: the wheel moves at its own speed unless
            // the road stops it (it stands on the road) or the packers do.
            let attach = self.heave.0 - p.wheel_x[i] * sin_pitch + p.wheel_y[i] * sin_roll;
            let on_road = attach - roughness[i];
            let before = self.extension[i];
            let mut e = before - self.wheel_speed[i] * dt;
            if on_road < e {
                e = on_road;
                self.wheel_speed[i] = 0.0;
            } else if ride_height[i] + e < 0.0 {
                e = -ride_height[i];
                self.wheel_speed[i] = 0.0;
            }
            // SimSuspCheckIn: the course limits the extension.
            let mut extended = false;
            if b * (ride_height[i] + e) > s.course {
                e = s.course / b - ride_height[i];
                extended = true;
            }
            self.extension[i] = e;
            // Damper speed in damper units, + = bump.
            let v = (b * (before - e) / dt).clamp(-MAX_DAMPER_SPEED, MAX_DAMPER_SPEED);
            let axle = i / 2;
            let damper = if v < 0.0 {
                -s.rebound[axle].force(-v)
            } else {
                s.bump[axle].force(v)
            };
            // SimSuspUpdate: spring (never pulling) plus damper, floored at
            // 0, through the bellcrank; the quasi-static load is the spring
            // force at the quasi-static length.
            let spring = (quasi_static[i] - p.wheel_rate * e).max(0.0);
            let force = (spring + b * damper).max(0.0);
            // SimWheelUpdateForce: the force accelerates the wheel away from
            // the body; a fully extended wheel moving out is stopped.
            let load = if extended && self.wheel_speed[i] <= 0.0 {
                let f = self.wheel_speed[i] / dt * s.wheel_mass;
                self.wheel_speed[i] = 0.0;
                f
            } else {
                self.wheel_speed[i] -= dt * force / s.wheel_mass;
                force
            };
            fz[i] = load.max(0.0);
            extra[i] = load - quasi_static[i];
            ride_height[i] += attach - roughness[i];
        }
        // SimCarUpdateForces / UpdateSpeed / UpdatePos: what the wheels push
        // beyond the quasi-static loads moves the body (semi-implicit Euler).
        let lift: f64 = extra.iter().sum();
        let roll_moment: f64 = (0..4).map(|i| extra[i] * p.wheel_y[i]).sum();
        let pitch_moment: f64 = (0..4).map(|i| -extra[i] * p.wheel_x[i]).sum();
        self.heave.1 += lift / mass * dt;
        self.roll.1 += roll_moment / s.roll_inertia * dt;
        self.pitch.1 += pitch_moment / s.pitch_inertia * dt;
        self.heave.0 += self.heave.1 * dt;
        self.roll.0 = (self.roll.0 + self.roll.1 * dt).clamp(-MAX_ANGLE, MAX_ANGLE);
        self.pitch.0 = (self.pitch.0 + self.pitch.1 * dt).clamp(-MAX_ANGLE, MAX_ANGLE);
        // Back on a smooth road the motion dies away; once it is below a
        // nanometre, stop carrying it (and the cost of it).
        if roughness.iter().all(|&r| r == 0.0) && self.is_negligible() {
            *self = Ride::default();
        }
        fz
    }

    /// Every state below 1e-9 (m, m/s, rad, rad/s).
    fn is_negligible(&self) -> bool {
        let small = |x: f64| x.abs() < 1e-9;
        self.extension
            .iter()
            .chain(&self.wheel_speed)
            .all(|&x| small(x))
            && [self.heave, self.pitch, self.roll]
                .iter()
                .all(|&(a, b)| small(a) && small(b))
    }
}
