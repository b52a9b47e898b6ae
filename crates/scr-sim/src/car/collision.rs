//! The car's response to a barrier contact (`collide.cpp` :
//! SimCarCollideXYScene, torcs-semantics §3.11). Finding the contact (which
//! corner is beyond which barrier) is the track's job; this applies the
//! push-back, the loss of normal speed, the yaw kick and the damage.

use super::vehicle::Car;

/// The barrier material: TORCS `tTrackSurface` of the barrier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrierSurface {
    /// Share of the normal corner speed removed (`kFriction`).
    pub friction: f64,
    /// Further share removed when moving into the wall (`kRebound`).
    pub rebound: f64,
    /// Damage scale (`kDammage`).
    pub damage: f64,
}

/// One corner beyond a barrier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrierContact {
    /// World position of the corner, m.
    pub point: (f64, f64),
    /// Unit normal of the barrier, pointing back into the track.
    pub normal: (f64, f64),
    /// How far the corner is beyond the barrier line, m.
    pub penetration: f64,
}

/// Largest yaw rate a wall contact may leave, rad/s.
const MAX_CONTACT_YAW_RATE: f64 = 6.0;

impl Car {
    /// Applies simuv2's response to one corner beyond a barrier and returns
    /// the damage it added. Call it once per corner and physics step while
    /// the corner stays outside, as TORCS does.
    ///
    /// The CG is pushed back along the normal by the penetration; the normal
    /// speed of the corner `v_c` is removed from the CG velocity with
    /// `kFriction` (plus `kRebound` when moving in); the yaw rate gets a kick
    /// of `(n·r)·v_c·kFriction/10`; the tangential speed is untouched. Damage
    /// `kDammage·(½(v_n·cosα)² + 0.005·|1 − cosα|·|v|)·skill factor`,
    /// truncated to an integer, is added when the corner moves into the wall.
    pub fn collide(&mut self, contact: &BarrierContact, barrier: &BarrierSurface) -> f64 {
        let (params, state, vel) = self.body_mut();
        let (nx, ny) = contact.normal;
        let (rx, ry) = (contact.point.0 - state.x, contact.point.1 - state.y);
        state.x += nx * contact.penetration.abs();
        state.y += ny * contact.penetration.abs();

        let r = state.yaw_rate;
        let (cvx, cvy) = (vel.0 - r * ry, vel.1 + r * rx);
        let v_corner = nx * cvx + ny * cvy;

        let mut added = 0.0;
        if v_corner < 0.0 {
            let speed = vel.0.hypot(vel.1).max(1.0);
            let v_normal = nx * vel.0 + ny * vel.1;
            let cos_a = v_normal / speed;
            let dmg = barrier.damage
                * (0.5 * (v_normal * cos_a).powi(2) + 0.005 * (1.0 - cos_a).abs() * speed)
                * params.damage_factor;
            added = dmg.trunc();
            state.damage += added;
        }

        let removed = v_corner * barrier.friction;
        vel.0 -= nx * removed;
        vel.1 -= ny * removed;
        state.yaw_rate = (r - (nx * rx + ny * ry) * removed / 10.0)
            .clamp(-MAX_CONTACT_YAW_RATE, MAX_CONTACT_YAW_RATE);
        if v_corner * barrier.rebound < 0.0 {
            vel.0 -= nx * v_corner * barrier.rebound;
            vel.1 -= ny * v_corner * barrier.rebound;
        }
        let (sin_yaw, cos_yaw) = state.yaw.sin_cos();
        state.vx = vel.0 * cos_yaw + vel.1 * sin_yaw;
        state.vy = -vel.0 * sin_yaw + vel.1 * cos_yaw;
        added
    }
}
