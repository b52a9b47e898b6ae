//! Clutch, gearbox, rear limited-slip differential and wheel spin
//! (`transmission.cpp`, `differential.cpp`, `wheel.cpp` : SimUpdateFreeWheels;
//! torcs-semantics §3.5, §3.7, §3.8).

use super::engine::Engine;
use super::params::{CarParams, gear_slot};

/// Gear and clutch state: the gear engaged, and the 0.15 s release phase
/// after each engagement during which drive is cut and requests are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gearbox {
    /// Engaged gear: −1 reverse, 0 neutral, 1..=6.
    pub gear: i32,
    /// Clutch transfer value this step, 0 (open) ..= 1 (engaged).
    pub transfer: f64,
    releasing: bool,
    time_to_release: f64,
}

impl Gearbox {
    /// Neutral, clutch engaged, no shift in progress.
    pub fn neutral() -> Self {
        Self {
            gear: 0,
            transfer: 1.0,
            releasing: false,
            time_to_release: 0.0,
        }
    }

    /// In `gear`, clutch engaged, no shift in progress (a car already under way).
    pub fn in_gear(gear: i32) -> Self {
        Self {
            gear,
            ..Self::neutral()
        }
    }

    /// Whether the clutch is in its release phase (gear requests are ignored).
    pub fn is_releasing(&self) -> bool {
        self.releasing
    }

    /// ctrlCheck's clutch transfer plus SimGearboxUpdate for one step; returns
    /// the throttle after the release-phase cap (0.1).
    ///
    /// A request in −1..=6 that differs from the engaged gear is engaged at
    /// once (skipping gears is allowed) unless a release phase is running; a
    /// non-neutral engagement starts the release timer. While it runs, a
    /// driver who is not holding the clutch (transfer > 0.99) gets no drive.
    pub fn update(&mut self, p: &CarParams, request: i32, clutch: f64, accel: f64, dt: f64) -> f64 {
        self.transfer = 1.0 - clutch;
        if self.releasing {
            self.time_to_release -= dt;
            if self.time_to_release <= 0.0 {
                self.releasing = false;
            } else if self.transfer > 0.99 {
                self.transfer = 0.0;
                return accel.min(0.1);
            }
        } else if request != self.gear && (-1..=6).contains(&request) {
            self.gear = request;
            self.releasing = true;
            self.time_to_release = if request != 0 { p.shift_time } else { 0.0 };
        }
        accel
    }
}

/// simuv2's `SIGN`: −1 for negative, +1 otherwise (including 0).
#[inline]
fn sign(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// Applies a brake torque to a wheel spinning at `omega`: it slows the wheel
/// but never reverses it, and a stopped wheel stays stopped (the lock-up).
/// `dt_per_inertia` is the step over the spin inertia.
#[inline]
pub fn apply_brake(omega: f64, brake_torque: f64, dt_per_inertia: f64) -> f64 {
    // Without brake torque (most steps) `d` below is a signed zero, neither
    // test fires and `omega + d` is `omega` itself, bit for bit, for any
    // omega but a zero one (−0 + +0 is +0), given a finite step/inertia.
    if brake_torque == 0.0 && omega != 0.0 && dt_per_inertia.is_finite() {
        return omega;
    }
    let mut d = -sign(omega) * brake_torque * dt_per_inertia;
    if d * omega < 0.0 && d.abs() > omega.abs() {
        d = -omega;
    }
    if omega == 0.0 && d < 0.0 {
        d = 0.0;
    }
    omega + d
}

/// A free (undriven) wheel: the road torque `road_torque` (F_long·R) and the
/// brake act on its spin.
#[inline]
pub fn free_wheel(omega: f64, road_torque: f64, brake_torque: f64, inertia: f64, dt: f64) -> f64 {
    let k = dt / inertia;
    apply_brake(omega - k * road_torque, brake_torque, k)
}

/// What the rear axle hands the differential for one step.
#[derive(Debug, Clone, Copy)]
pub struct AxleInput {
    /// Drive torque into the differential, N·m.
    pub drive: f64,
    /// Spin of the right and left rear wheels, rad/s.
    pub omega: [f64; 2],
    /// Road reaction torques F_long·R, N·m.
    pub road_torque: [f64; 2],
    /// Brake torques, N·m.
    pub brake_torque: [f64; 2],
}

/// The rear limited-slip differential for one step: new raw spins of the
/// right and left rear wheels, updating the engine speed on the way.
///
/// Above the locking torques it is a spool; below, both wheels are driven
/// with a torque bias towards the slower one and their speed ratio is held
/// within `max slip bias·(1 − T/T_lock)`.
// Inlined into the physics step, like its stages (`Car::physics_step`):
// as a call it passes its arguments and results through memory.
#[inline(always)]
pub fn rear_differential(
    p: &CarParams,
    gearbox: &Gearbox,
    engine: &mut Engine,
    fuel: f64,
    input: AxleInput,
    dt: f64,
) -> [f64; 2] {
    let inertia = p.driven_wheel_inertia[gear_slot(gearbox.gear)];
    let ratio = p.ratio(gearbox.gear);
    let AxleInput {
        drive,
        omega,
        road_torque: t,
        brake_torque: b,
    } = input;

    if drive > p.diff_lock_torque || drive < -p.diff_lock_brake_torque {
        let k = dt / (2.0 * inertia);
        let spun = omega[0] + k * (drive - t[0] - t[1]);
        let mut w = apply_brake(spun, b[0] + b[1], k);
        if let Some(cap) = engine.update_speed(p, gearbox.transfer, ratio, w, fuel, dt) {
            w = cap;
        }
        return [w, w];
    }

    let (mut w0, mut w1) = (omega[0], omega[1]);
    let sum = w0.abs() + w1.abs();
    let mut bias = 0.0;
    if sum > 0.0 {
        let ratio_now = (w0 - w1).abs() / sum;
        let lock = if drive >= 0.0 {
            p.diff_lock_torque
        } else {
            -p.diff_lock_brake_torque
        };
        let ratio_max = p.diff_max_slip_bias * (1.0 - drive / lock);
        if ratio_now > ratio_max {
            let excess = ratio_now - ratio_max;
            let delta = excess * sum / 2.0;
            // Pull the speeds together; the slower wheel gets more torque.
            if w0 > w1 {
                w0 -= delta;
                w1 += delta;
                bias = -excess;
            } else {
                w0 += delta;
                w1 -= delta;
                bias = excess;
            }
        }
    }
    let split = bias * sign(drive);
    let d0 = 0.5 * (drive * (1.0 + split) + (t[1] - t[0]));
    let d1 = 0.5 * (drive * (1.0 - split) - (t[1] - t[0]));
    let k = dt / inertia;
    w0 = apply_brake(w0 + k * (d0 - t[0]), b[0], k);
    w1 = apply_brake(w1 + k * (d1 - t[1]), b[1], k);

    let mean = 0.5 * (w0 + w1);
    if let Some(cap) = engine.update_speed(p, gearbox.transfer, ratio, mean, fuel, dt)
        && mean != 0.0
    {
        let scale = cap / mean;
        w0 *= scale;
        w1 *= scale;
    }
    [w0, w1]
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.002;

    #[test]
    fn a_shift_cuts_drive_for_the_shift_time_and_ignores_requests() {
        let p = CarParams::trb1();
        let mut g = Gearbox::neutral();
        // Engagement step: the new gear with full transfer.
        assert_eq!(g.update(&p, 1, 0.0, 1.0, DT), 1.0);
        assert_eq!((g.gear, g.transfer), (1, 1.0));
        let mut cut_steps = 0;
        for _ in 0..100 {
            let a = g.update(&p, 3, 0.0, 1.0, DT);
            if g.transfer == 0.0 {
                assert_eq!(a, 0.1);
                assert_eq!(g.gear, 1, "request honoured during the release phase");
                cut_steps += 1;
            } else {
                break;
            }
        }
        assert!((73..=75).contains(&cut_steps), "cut for {cut_steps} steps");
        // The step the timer runs out still ignores requests; the next engages.
        g.update(&p, 3, 0.0, 1.0, DT);
        assert_eq!(g.gear, 3);
    }

    #[test]
    fn out_of_range_gears_are_ignored_and_a_held_clutch_is_respected() {
        let p = CarParams::trb1();
        let mut g = Gearbox::neutral();
        g.update(&p, 7, 0.0, 1.0, DT);
        assert_eq!(g.gear, 0);
        g.update(&p, -2, 0.0, 1.0, DT);
        assert_eq!(g.gear, 0);
        g.update(&p, -1, 0.0, 1.0, DT);
        assert_eq!(g.gear, -1);
        assert_eq!(g.update(&p, -1, 0.5, 1.0, DT), 1.0);
        assert_eq!(g.transfer, 0.5);
    }

    #[test]
    fn brakes_lock_but_never_reverse_a_wheel() {
        let k = DT / 1.2;
        assert_eq!(apply_brake(1.0, 1e6, k), 0.0);
        assert_eq!(apply_brake(0.0, 1e6, k), 0.0);
        assert_eq!(apply_brake(-1.0, 1e6, k), 0.0);
        let w = apply_brake(100.0, 1200.0, k);
        assert!((w - 98.0).abs() < 1e-9);
    }

    /// `apply_brake` as it was written before its no-brake shortcut.
    fn apply_brake_full(omega: f64, brake_torque: f64, dt_per_inertia: f64) -> f64 {
        let mut d = -sign(omega) * brake_torque * dt_per_inertia;
        if d * omega < 0.0 && d.abs() > omega.abs() {
            d = -omega;
        }
        if omega == 0.0 && d < 0.0 {
            d = 0.0;
        }
        omega + d
    }

    #[test]
    fn the_no_brake_shortcut_matches_the_full_brake_bit_for_bit() {
        let mut omegas = vec![0.0, -0.0, f64::MIN_POSITIVE, -f64::MIN_POSITIVE, 1e-300];
        omegas.extend([f64::MAX, -f64::MAX, f64::INFINITY, f64::NEG_INFINITY]);
        for k in -20_000..20_000 {
            omegas.push(k as f64 * 0.0173);
        }
        let brakes = [0.0, -0.0, 1e-300, 1200.0, 1e6, f64::INFINITY];
        let ks = [DT / 1.2, DT, 1e-300, 0.0, -0.0, f64::INFINITY, f64::NAN];
        for &w in &omegas {
            for &b in &brakes {
                for &k in &ks {
                    let (got, want) = (apply_brake(w, b, k), apply_brake_full(w, b, k));
                    assert!(
                        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                        "{w:e} {b:e} {k:e}: {got:e} vs {want:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn differential_keeps_the_rear_wheels_within_the_slip_bias() {
        let p = CarParams::trb1();
        let mut g = Gearbox::neutral();
        g.update(&p, 2, 0.0, 1.0, DT);
        let mut e = Engine {
            omega: 500.0,
            torque: 400.0,
        };
        let out = rear_differential(
            &p,
            &g,
            &mut e,
            50.0,
            AxleInput {
                drive: 400.0 * 8.55,
                omega: [60.0, 40.0],
                road_torque: [1000.0, 1000.0],
                brake_torque: [0.0, 0.0],
            },
            DT,
        );
        let ratio = (out[0] - out[1]).abs() / (out[0].abs() + out[1].abs());
        assert!(ratio < 0.03, "ratio {ratio}");
        assert!((e.omega - 8.55 * 0.5 * (out[0] + out[1])).abs() < 1e-9);
    }
}
