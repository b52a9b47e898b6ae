//! The engine (`engine.cpp`, torcs-semantics §3.6): full-load torque curve,
//! rev limiter, engine brake, fuel burn, and the kinematic coupling of the
//! engine speed to the driven wheels.

use super::params::{CarParams, TorquePoint};

/// Engine speed and the torque it produces this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Engine {
    /// Engine speed, rad/s.
    pub omega: f64,
    /// Torque at the crankshaft this step, N·m (negative when engine-braking).
    pub torque: f64,
}

/// Full-load torque at `omega`, linear between curve points and extended
/// along the first and last segments.
pub fn full_load_torque(curve: &[TorquePoint], omega: f64) -> f64 {
    // Segment whose upper end lies above omega (the last one beyond the curve).
    let i = curve[1..curve.len() - 1].partition_point(|pt| pt.omega <= omega);
    let (a, b) = (curve[i], curve[i + 1]);
    a.torque + (b.torque - a.torque) * (omega - a.omega) / (b.omega - a.omega)
}

impl Engine {
    /// An engine idling at tickover.
    pub fn idle(p: &CarParams) -> Self {
        Self {
            omega: p.tickover,
            torque: 0.0,
        }
    }

    /// SimEngineUpdateTq: the torque for this step from the throttle, and the
    /// fuel it burns. Above the limiter the speed is cut back to the limiter
    /// and the torque is 0 for the step; with an empty tank the engine stops.
    // Inlined into the physics step (as a call it passes its state through memory).
    #[inline(always)]
    pub fn update_torque(&mut self, p: &CarParams, accel: f64, fuel: &mut f64, dt: f64) {
        if *fuel <= 0.0 {
            self.omega = 0.0;
            self.torque = 0.0;
            return;
        }
        if self.omega > p.revs_limiter {
            self.omega = p.revs_limiter;
            self.torque = 0.0;
            return;
        }
        let t_max = full_load_torque(&p.torque_curve, self.omega);
        let k = p.engine_brake * (self.omega - p.tickover) / (p.revs_max - p.tickover);
        self.torque = t_max * (accel * (1.0 + k) - k);
        *fuel = (*fuel - self.torque.abs() * self.omega * p.fuel_per_joule * dt).max(0.0);
    }

    /// SimEngineUpdateRpm: the new engine speed given the clutch transfer
    /// value `transfer`, the overall `ratio` (0 in neutral) and the mean
    /// driven-wheel speed. With the clutch in, the engine follows the wheels
    /// (blended by transfer⁴) and never drops below tickover; returns the
    /// wheel speed the driven wheels must be held to when the engine hits
    /// its maximum revs.
    pub fn update_speed(
        &mut self,
        p: &CarParams,
        transfer: f64,
        ratio: f64,
        axle_omega: f64,
        fuel: f64,
        dt: f64,
    ) -> Option<f64> {
        if fuel <= 0.0 {
            self.omega = 0.0;
            return None;
        }
        let free = self.omega + self.torque * dt / p.engine_inertia;
        if transfer > 0.01 && ratio != 0.0 {
            let t4 = transfer * transfer * transfer * transfer;
            let omega = axle_omega * ratio * t4 + free * (1.0 - t4);
            if omega < p.tickover {
                self.omega = p.tickover;
            } else if omega > p.revs_max {
                self.omega = p.revs_max;
                return Some(p.revs_max / ratio);
            } else {
                self.omega = omega;
            }
        } else {
            self.omega = free;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_interpolates_and_peaks_at_8000_rpm() {
        let p = CarParams::trb1();
        let c = &p.torque_curve;
        assert!((full_load_torque(c, p.tickover) - 154.0).abs() < 0.1);
        let w8000 = 8000.0 * std::f64::consts::PI / 30.0;
        assert!((full_load_torque(c, w8000) - 483.0).abs() < 1e-9);
        assert!(full_load_torque(c, w8000 * 1.05) < 483.0);
        assert!(full_load_torque(c, w8000 * 0.95) < 483.0);
    }

    #[test]
    fn closed_throttle_brakes_and_the_limiter_cuts() {
        let p = CarParams::trb1();
        let mut fuel = 10.0;
        let mut e = Engine {
            omega: 700.0,
            torque: 0.0,
        };
        e.update_torque(&p, 0.0, &mut fuel, 0.002);
        assert!(e.torque < 0.0);
        e.omega = p.revs_limiter + 1.0;
        e.update_torque(&p, 1.0, &mut fuel, 0.002);
        assert_eq!(e.torque, 0.0);
        assert_eq!(e.omega, p.revs_limiter);
    }

    #[test]
    fn full_power_burns_about_48_grams_per_second() {
        let p = CarParams::trb1();
        let mut fuel = 10.0;
        let mut e = Engine {
            omega: 8000.0 * std::f64::consts::PI / 30.0,
            torque: 0.0,
        };
        e.update_torque(&p, 1.0, &mut fuel, 1.0);
        let burnt = 10.0 - fuel;
        assert!((burnt - 0.048).abs() < 0.002, "burnt {burnt}");
    }

    #[test]
    fn clutched_engine_follows_the_wheels_and_idles_at_tickover() {
        let p = CarParams::trb1();
        let mut e = Engine {
            omega: 500.0,
            torque: 300.0,
        };
        assert_eq!(e.update_speed(&p, 1.0, 13.5, 10.0, 1.0, 0.002), None);
        assert!((e.omega - 135.0).abs() < 1e-9);
        e.update_speed(&p, 1.0, 13.5, 0.0, 1.0, 0.002);
        assert_eq!(e.omega, p.tickover);
        let cap = e.update_speed(&p, 1.0, 13.5, 100.0, 1.0, 0.002);
        assert_eq!(cap, Some(p.revs_max / 13.5));
    }
}
