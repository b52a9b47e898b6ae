//! Aerodynamics (`aero.cpp`, torcs-semantics §3.9): body drag, body
//! downforce with the ground effect of the ride height, and the two wings.

use super::params::CarParams;

/// Aero forces on the car for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroForces {
    /// Longitudinal force in the body frame, N (negative: drag).
    pub fx: f64,
    /// Downforce on the front and rear axle, N (positive presses down),
    /// wings shared between the axles by their lever arms.
    pub axle_load: [f64; 2],
    /// Pitch moment of the wing drags, N·m, as simuv2 sums it
    /// (`−Fx_wing·z_wing`): its sign loads the front axle when the wings drag.
    pub wing_pitch_moment: f64,
}

/// Ground-effect factor `hm = 2·exp(−3·(1.5·Σ ride heights)⁴)`.
#[inline]
pub fn ground_effect(ride_height_sum: f64) -> f64 {
    let h = 1.5 * ride_height_sum;
    let h2 = h * h;
    2.0 * (-3.0 * h2 * h2).exp()
}

/// Aero forces at body-frame forward speed `vx` and planar speed `speed`,
/// with the four ride heights summing to `ride_height_sum` and `damage`
/// raising the drag by damage/10 000.
// Inlined into the physics step, like its stages (`Car::physics_step`):
// as a call it passes its arguments and results through memory.
#[inline(always)]
pub fn aero_forces(
    p: &CarParams,
    vx: f64,
    speed: f64,
    ride_height_sum: f64,
    damage: f64,
) -> AeroForces {
    let v2 = vx * vx;
    let damage_drag = 1.0 + damage / 10_000.0;
    let mut fx = -vx.signum() * p.body_drag * v2 * damage_drag;
    if vx == 0.0 {
        fx = 0.0;
    }
    let cos_beta = if speed > 0.0 {
        (vx / speed).max(0.0)
    } else {
        0.0
    };
    let body = ground_effect(ride_height_sum) * v2 * cos_beta;
    let mut load = [p.body_lift[0] * body, p.body_lift[1] * body];
    let mut wing_pitch_moment = 0.0;
    if vx > 0.0 {
        let (xf, xr) = (p.wheel_x[0], p.wheel_x[2]);
        let wb = xf - xr;
        for w in [&p.front_wing, &p.rear_wing] {
            let drag = w.drag * v2 * damage_drag;
            let down = w.lift * v2;
            fx -= drag;
            let front = down * (w.x - xr) / wb;
            load[0] += front;
            load[1] += down - front;
            wing_pitch_moment += drag * w.z;
        }
    }
    AeroForces {
        fx,
        axle_load: load,
        wing_pitch_moment,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_effect_at_rest_ride_height() {
        // Rest ride heights with a full tank: 88 / 103 mm (torcs-semantics §3.3).
        assert!((ground_effect(2.0 * 0.088 + 2.0 * 0.103) - 1.446).abs() < 0.01);
        assert!((ground_effect(0.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn totals_match_the_quasi_static_table_at_200_kmh() {
        let p = CarParams::trb1();
        let v = 200.0 / 3.6;
        // hm 1.789 at 200 km/h: ride heights 71 / 75 mm.
        let a = aero_forces(&p, v, v, 2.0 * 0.071 + 2.0 * 0.075, 0.0);
        let down = a.axle_load[0] + a.axle_load[1];
        assert!((down - 10_644.0).abs() < 150.0, "downforce {down}");
        assert!((-a.fx - 0.674 * v * v).abs() < 10.0, "drag {}", -a.fx);
    }

    #[test]
    fn damage_raises_body_and_wing_drag_but_not_downforce() {
        let p = CarParams::trb1();
        let clean = aero_forces(&p, 50.0, 50.0, 0.3, 0.0);
        let broken = aero_forces(&p, 50.0, 50.0, 0.3, 5000.0);
        assert!((broken.fx / clean.fx - 1.5).abs() < 1e-12);
        assert_eq!(broken.axle_load, clean.axle_load);
    }

    #[test]
    fn reversing_has_body_drag_but_no_wing_forces() {
        let p = CarParams::trb1();
        let a = aero_forces(&p, -10.0, 10.0, 0.38, 0.0);
        assert!(a.fx > 0.0);
        assert_eq!(a.axle_load, [0.0, 0.0]);
    }
}
