//! The car: a planar rigid body on four tyres, stepped at 500 Hz in simuv2's
//! update order (torcs-semantics §3.1).
//!
//! Per 2 ms step: steering, gearbox, engine torque, aero, quasi-static wheel
//! loads, the four tyres, differential and wheel spin, then semi-implicit
//! Euler on the body (velocity first, position with the new velocity).

use super::aero::aero_forces;
use super::controls::Controls;
use super::drivetrain::{AxleInput, Gearbox, free_wheel, rear_differential};
use super::engine::Engine;
use super::params::{CarParams, G, REAR_LEFT, REAR_RIGHT};
use super::ride::Ride;
use super::state::CarState;
use super::steering::{ackermann, rate_limited};
use crate::surface::{Ground, Surface};

/// The physics step, s (`RCM_MAX_DT_SIMU`).
pub const PHYSICS_DT: f64 = 0.002;

/// Largest yaw rate the integrator allows, rad/s.
const MAX_YAW_RATE: f64 = 9.0;

/// Below this hub speed, m/s, a wheel counts as standing still (simuv2's 1e-6).
const STILL: f64 = 1e-6;

/// The simulated car. Create it with [`Car::new`], drive it with
/// [`Car::step_control`] (or [`Car::substep`] for one 2 ms physics step).
#[derive(Debug, Clone)]
pub struct Car {
    params: CarParams,
    state: CarState,
    /// Velocity of the CG in the world frame, m/s.
    vel_world: (f64, f64),
    engine: Engine,
    gearbox: Gearbox,
    /// Previous raw wheel spins (for the two-tap spin smoothing).
    spin_raw_prev: [f64; 4],
    /// Previous raw tyre forces (longitudinal, lateral) in the wheel frame.
    force_raw_prev: [(f64, f64); 4],
    /// Ride height of each wheel, m.
    ride_height: [f64; 4],
    /// The suspension's departure from the quasi-static loads on a rough road.
    ride: Ride,
    /// Sum of the tyre forces along the body x axis in the last step, N.
    tyre_fx_sum: f64,
    /// Roll moment of the tyre side forces about the roll centres, last step, N·m.
    roll_moment: f64,
    /// World height of the CG after the last step, `None` before the first.
    z_world: Option<f64>,
    /// Steering angle and the (sin, cos) of the FR and FL wheel angles it
    /// gives (Ackermann is only recomputed when the steering moves).
    wheel_angles: (f64, [(f64, f64); 2]),
}

impl Car {
    /// A car at rest at world position `(x, y)` with heading `yaw`: neutral,
    /// engine at tickover, tank at its initial fuel, no damage.
    pub fn new(params: CarParams, x: f64, y: f64, yaw: f64) -> Self {
        let engine = Engine::idle(&params);
        let ride_height = [
            params.ride_height[0],
            params.ride_height[0],
            params.ride_height[1],
            params.ride_height[1],
        ];
        let state = CarState {
            x,
            y,
            yaw,
            vx: 0.0,
            vy: 0.0,
            vz: 0.0,
            yaw_rate: 0.0,
            wheel_spin: [0.0; 4],
            engine_omega: engine.omega,
            gear: 0,
            fuel: params.initial_fuel,
            damage: 0.0,
            steer_angle: 0.0,
            z: params.cg_height + ride_height.iter().sum::<f64>() / 4.0,
            wheel_load: params.static_load,
        };
        let mut car = Self {
            params,
            state,
            vel_world: (0.0, 0.0),
            engine,
            gearbox: Gearbox::neutral(),
            spin_raw_prev: [0.0; 4],
            force_raw_prev: [(0.0, 0.0); 4],
            ride_height,
            ride: Ride::default(),
            tyre_fx_sum: 0.0,
            roll_moment: 0.0,
            z_world: None,
            wheel_angles: (0.0, [(0.0, 1.0); 2]),
        };
        car.settle_loads();
        car
    }

    /// A car under way at world position `(x, y)` with heading `yaw`, rolling straight
    /// ahead at `speed` m/s: every wheel spinning at the road speed, in the lowest gear
    /// that keeps the engine below 80 % of its limiter, the engine turning with the
    /// wheels. What a rolling start needs to meet a bend at a lap's speed without a
    /// run-up; `speed` 0 is [`Car::new`].
    pub fn rolling(params: CarParams, x: f64, y: f64, yaw: f64, speed: f64) -> Self {
        let mut car = Self::new(params, x, y, yaw);
        let speed = speed.max(0.0);
        if speed <= STILL {
            return car;
        }
        let p = &car.params;
        for i in 0..4 {
            car.state.wheel_spin[i] = speed / p.wheel_radius[i];
        }
        car.spin_raw_prev = car.state.wheel_spin;
        let axle = speed / p.wheel_radius[2];
        let gear = (1..=6)
            .find(|&g| axle * p.ratio(g) <= 0.8 * p.revs_limiter)
            .unwrap_or(6);
        car.gearbox = Gearbox::in_gear(gear);
        car.engine.omega = (axle * p.ratio(gear)).clamp(p.tickover, p.revs_max);
        car.state.engine_omega = car.engine.omega;
        car.state.gear = gear;
        car.state.vx = speed;
        car.vel_world = (speed * yaw.cos(), speed * yaw.sin());
        car
    }

    /// Static loads and ride heights with the current fuel, so a new car
    /// starts at its rest height (TORCS settles it during the pre-start second).
    fn settle_loads(&mut self) {
        let p = &self.params;
        let weight = (p.mass + self.state.fuel) * G;
        let axle = [
            weight * p.front_weight_share,
            weight * (1.0 - p.front_weight_share),
        ];
        for i in 0..4 {
            let fz = axle[i / 2] / 2.0;
            self.state.wheel_load[i] = fz;
            self.ride_height[i] = self.ride_height_at(i, fz);
        }
        self.state.z = p.cg_height + self.ride_height.iter().sum::<f64>() / 4.0;
    }

    /// Quasi-static ride height of wheel `i` under load `fz`.
    #[inline]
    fn ride_height_at(&self, i: usize, fz: f64) -> f64 {
        let p = &self.params;
        (p.ride_height[i / 2] - (fz - p.static_load[i]) / p.wheel_rate).max(0.0)
    }

    /// The parameters this car was built with.
    pub fn params(&self) -> &CarParams {
        &self.params
    }

    /// The state after the last physics step.
    pub fn state(&self) -> &CarState {
        &self.state
    }

    /// Whether the clutch is in the release phase after a gear change.
    pub fn is_shifting(&self) -> bool {
        self.gearbox.is_releasing()
    }

    /// Runs one control step of `dt` seconds (0.020 or 0.022 in TORCS) as
    /// `round(dt / 2 ms)` physics steps with `controls` held.
    pub fn step_control(&mut self, controls: &Controls, ground: &impl Ground, dt: f64) {
        let c = controls.sanitized();
        let n = (dt / PHYSICS_DT).round() as usize;
        for _ in 0..n {
            self.physics_step(&c, ground);
        }
    }

    /// One 2 ms physics step with `controls` (clamped as simuv2 does).
    pub fn substep(&mut self, controls: &Controls, ground: &impl Ground) {
        let c = controls.sanitized();
        self.physics_step(&c, ground);
    }

    /// One 2 ms pre-start step (torcs-semantics §5.1): the body, wheels and
    /// tyres are frozen, the gear is held in neutral, and only the steering
    /// and the free-revving engine move.
    pub fn substep_frozen(&mut self, controls: &Controls) {
        let c = Controls {
            gear: 0,
            ..controls.sanitized()
        };
        let p = &self.params;
        let dt = PHYSICS_DT;
        self.state.steer_angle = rate_limited(p, self.state.steer_angle, c.steer, dt);
        let accel = self.gearbox.update(p, c.gear, c.clutch, c.accel, dt);
        self.engine
            .update_torque(p, accel, &mut self.state.fuel, dt);
        self.engine
            .update_speed(p, 0.0, 0.0, 0.0, self.state.fuel, dt);
        self.state.engine_omega = self.engine.omega;
        self.state.gear = self.gearbox.gear;
    }

    /// One 2 ms step in simuv2's order: each block below is one stage of
    /// `SimUpdate` (torcs-semantics §3.1). The stages are inlined into it:
    /// as calls they pass their arrays through memory, about a tenth of
    /// the step's instructions.
    fn physics_step(&mut self, c: &Controls, ground: &impl Ground) {
        let [fr_sc, fl_sc] = self.steer_and_engine(c);
        let (sin_yaw, cos_yaw) = self.state.yaw.sin_cos();
        let surface = self.surfaces_under_wheels(ground, sin_yaw, cos_yaw);
        let loads = self.wheel_loads(&surface);
        let wheel_angle = [fr_sc, fl_sc, (0.0, 1.0), (0.0, 1.0)];
        let tyres = self.tyre_forces(&loads.fz, &wheel_angle, &surface);
        self.spin_wheels(c, &tyres.road_torque);
        self.move_body(&loads, &tyres, &surface, (sin_yaw, cos_yaw));
    }

    /// Steering, gearbox and engine torque (run even when the car is still);
    /// returns the (sin, cos) of the FR and FL wheel angles.
    #[inline(always)]
    fn steer_and_engine(&mut self, c: &Controls) -> [(f64, f64); 2] {
        let dt = PHYSICS_DT;
        let p = &self.params;
        let s = &mut self.state;
        s.steer_angle = rate_limited(p, s.steer_angle, c.steer, dt);
        if s.steer_angle != self.wheel_angles.0 {
            let [fr, fl] = ackermann(p, s.steer_angle);
            self.wheel_angles = (s.steer_angle, [fr.sin_cos(), fl.sin_cos()]);
        }
        let accel = self.gearbox.update(p, c.gear, c.clutch, c.accel, dt);
        self.engine.update_torque(p, accel, &mut s.fuel, dt);
        self.wheel_angles.1
    }

    /// Wheel world positions and the surfaces under them.
    fn surfaces_under_wheels(
        &self,
        ground: &impl Ground,
        sin_yaw: f64,
        cos_yaw: f64,
    ) -> [Surface; 4] {
        let (p, s) = (&self.params, &self.state);
        std::array::from_fn(|i| {
            let (wx, wy) = (p.wheel_x[i], p.wheel_y[i]);
            ground.surface_at(
                s.x + wx * cos_yaw - wy * sin_yaw,
                s.y + wx * sin_yaw + wy * cos_yaw,
            )
        })
    }

    /// Aero, then quasi-static wheel loads: weight, downforce, and the
    /// pitch and roll moments of last step's tyre forces; then the
    /// suspension's answer to the roughness under the wheels.
    #[inline(always)]
    fn wheel_loads(&mut self, surface: &[Surface; 4]) -> Loads {
        let p = &self.params;
        let s = &self.state;
        let mass = p.mass + s.fuel;
        let speed = (s.vx * s.vx + s.vy * s.vy).sqrt();
        let rh_sum: f64 = self.ride_height.iter().sum();
        let aero = aero_forces(p, s.vx, speed, rh_sum, s.damage);
        let (xf, xr) = (p.wheel_x[0], p.wheel_x[2]);
        let wb = p.wheelbase;
        let weight = mass * G;
        let pitch_lever = p.cg_height + rh_sum / 4.0;
        let moment = -self.tyre_fx_sum * pitch_lever + aero.wing_pitch_moment;
        let total = weight + aero.axle_load[0] + aero.axle_load[1];
        // Weight at the CG (x = 0) and the axle downforces at the axles:
        // moments about the CG fix the front share.
        let front = (weight * (-xr) + aero.axle_load[0] * (xf - xr) + moment) / wb;
        let axle = [front, total - front];
        let roll = [
            self.roll_moment * p.roll_share_front,
            self.roll_moment * (1.0 - p.roll_share_front),
        ];
        let mut fz = [0.0; 4];
        for (i, load) in fz.iter_mut().enumerate() {
            let a = i / 2;
            let track = 2.0 * p.wheel_y[2 * a + 1];
            // Left wheels (odd index) lose load when the side force points left.
            let side = if i % 2 == 1 {
                -roll[a] / track
            } else {
                roll[a] / track
            };
            *load = (axle[a] / 2.0 + side).max(0.0);
        }
        for (i, &load) in fz.iter().enumerate() {
            self.ride_height[i] = self.ride_height_at(i, load);
        }
        // Roughness: springs, dampers and wheels answer the bumps (the
        // quasi-static loads come back unchanged on a smooth road).
        let roughness = surface.map(|g| g.roughness);
        let fz = self
            .ride
            .step(p, mass, &fz, &mut self.ride_height, &roughness, PHYSICS_DT);
        self.state.wheel_load = fz;
        Loads {
            fz,
            aero_fx: aero.fx,
            mass,
            weight,
            roughness,
        }
    }

    /// The four tyres: slips, the magic formula, smoothing, body frame.
    #[inline(always)]
    fn tyre_forces(
        &mut self,
        fz: &[f64; 4],
        wheel_angle: &[(f64, f64); 4],
        surface: &[Surface; 4],
    ) -> TyreSums {
        let p = &self.params;
        let s = &self.state;
        let (vx, vy, r) = (s.vx, s.vy, s.yaw_rate);
        let mut sums = TyreSums::default();
        for i in 0..4 {
            let (wx, wy) = (p.wheel_x[i], p.wheel_y[i]);
            let (ux, uy) = (vx - r * wy, vy + r * wx);
            let (sin_phi, cos_phi) = wheel_angle[i];
            let hub_speed = (ux * ux + uy * uy).sqrt();
            let radius = p.wheel_radius[i];
            let omega = s.wheel_spin[i];
            let (sx, sy) = if hub_speed < STILL {
                (omega * radius, 0.0)
            } else {
                let vt = ux * cos_phi + uy * sin_phi;
                (
                    (vt - omega * radius) / vt.abs().max(STILL),
                    (uy * cos_phi - ux * sin_phi) / hub_speed,
                )
            };
            let slip = (sx * sx + sy * sy).sqrt();
            let (mut f_long, mut f_lat) = (0.0, 0.0);
            if slip > STILL {
                let mu = p.tyre_mu[i] * p.tyre.load_factor(fz[i], p.operating_load[i]);
                let f = p.tyre.normalised_force(slip)
                    * fz[i]
                    * mu
                    * surface[i].friction
                    * p.camber_factor[i];
                let k = -f / slip;
                f_long = k * sx;
                f_lat = k * sy;
            }
            // Two-tap smoothing of the raw force (RELAXATION2, rate 50).
            let (prev_long, prev_lat) = self.force_raw_prev[i];
            self.force_raw_prev[i] = (f_long, f_lat);
            let (f_long, f_lat) = (0.5 * (f_long + prev_long), 0.5 * (f_lat + prev_lat));
            let fx = f_long * cos_phi - f_lat * sin_phi;
            let fy = f_long * sin_phi + f_lat * cos_phi;
            sums.fx += fx;
            sums.fy += fy;
            sums.mz += -fx * wy + fy * wx;
            sums.roll_moment += fy * p.roll_centre[i / 2];
            sums.rolling += fz[i] * surface[i].rolling_resistance;
            sums.road_torque[i] = f_long * radius;
        }
        sums
    }

    /// Brakes, differential, wheel spin and engine speed.
    #[inline(always)]
    fn spin_wheels(&mut self, c: &Controls, road_torque: &[f64; 4]) {
        let dt = PHYSICS_DT;
        let p = &self.params;
        let s = &mut self.state;
        let brake = p.brake_torque.map(|t| t * c.brake);
        let ratio = p.ratio(self.gearbox.gear);
        let drive = self.engine.torque * ratio * (3.0 * self.gearbox.transfer).min(1.0);
        let rear = rear_differential(
            p,
            &self.gearbox,
            &mut self.engine,
            s.fuel,
            AxleInput {
                drive,
                omega: [s.wheel_spin[REAR_RIGHT], s.wheel_spin[REAR_LEFT]],
                road_torque: [road_torque[REAR_RIGHT], road_torque[REAR_LEFT]],
                brake_torque: [brake[REAR_RIGHT], brake[REAR_LEFT]],
            },
            dt,
        );
        let raw = [
            free_wheel(
                s.wheel_spin[0],
                road_torque[0],
                brake[0],
                p.front_wheel_inertia,
                dt,
            ),
            free_wheel(
                s.wheel_spin[1],
                road_torque[1],
                brake[1],
                p.front_wheel_inertia,
                dt,
            ),
            rear[0],
            rear[1],
        ];
        // Two-tap smoothing of the spin (SimWheelUpdateRotation).
        for ((spin, new), old) in s.wheel_spin.iter_mut().zip(raw).zip(self.spin_raw_prev) {
            *spin = 0.5 * (new + old);
        }
        self.spin_raw_prev = raw;
        s.engine_omega = self.engine.omega;
        s.gear = self.gearbox.gear;
    }

    /// Body: forces, rolling resistance, semi-implicit Euler; then the ride
    /// height and vertical speed the sensors read.
    #[inline(always)]
    fn move_body(
        &mut self,
        loads: &Loads,
        tyres: &TyreSums,
        surface: &[Surface; 4],
        (sin_yaw, cos_yaw): (f64, f64),
    ) {
        let dt = PHYSICS_DT;
        let p = &self.params;
        let s = &mut self.state;
        let (mass, weight, wb) = (loads.mass, loads.weight, p.wheelbase);
        let r = s.yaw_rate;
        let z_front = 0.5 * (surface[0].height + surface[1].height);
        let z_rear = 0.5 * (surface[2].height + surface[3].height);
        let z_right = 0.5 * (surface[0].height + surface[2].height);
        let z_left = 0.5 * (surface[1].height + surface[3].height);
        let fx_body = tyres.fx + loads.aero_fx + weight * (z_rear - z_front) / wb;
        let fy_body = tyres.fy + weight * (z_right - z_left) / p.mean_track;

        let (gvx, gvy) = self.vel_world;
        let gspeed = (gvx * gvx + gvy * gvy).sqrt();
        let rolling = tyres.rolling;
        let rv = if gspeed > 1e-5 {
            (rolling / gspeed).min(mass / dt)
        } else {
            0.0
        };
        let yaw_damping = if rolling * wb / 2.0 / p.izz > r.abs() {
            r * p.izz
        } else {
            r.signum() * rolling * wb / 2.0
        };
        let ax = (fx_body * cos_yaw - fy_body * sin_yaw - rv * gvx) / mass;
        let ay = (fx_body * sin_yaw + fy_body * cos_yaw - rv * gvy) / mass;
        let (gvx, gvy) = (gvx + ax * dt, gvy + ay * dt);
        self.vel_world = (gvx, gvy);
        s.yaw_rate = (r + (tyres.mz - yaw_damping) / p.izz * dt).clamp(-MAX_YAW_RATE, MAX_YAW_RATE);
        s.x += gvx * dt;
        s.y += gvy * dt;
        s.yaw = wrap_pi(s.yaw + s.yaw_rate * dt);
        // The body velocity uses the yaw at the start of the step, as simuv2.
        s.vx = gvx * cos_yaw + gvy * sin_yaw;
        s.vy = -gvx * sin_yaw + gvy * cos_yaw;

        self.tyre_fx_sum = tyres.fx;
        self.roll_moment = tyres.roll_moment;
        // The body rides on the smooth road; the roughness under the wheels
        // moves it only through the suspension (its heave).
        let roughness = &loads.roughness;
        let smooth: [f64; 4] = std::array::from_fn(|i| surface[i].height - roughness[i]);
        let road = 0.5 * (0.5 * (smooth[0] + smooth[1]) + 0.5 * (smooth[2] + smooth[3]));
        let above_smooth = |i: usize| self.ride_height[i] + roughness[i];
        s.z = p.cg_height + (0..4).map(above_smooth).sum::<f64>() / 4.0;
        let z_world = road + s.z;
        s.vz = self.z_world.map_or(0.0, |prev| (z_world - prev) / dt);
        self.z_world = Some(z_world);
    }

    // ---- SCR-facing accessors ---------------------------------------------

    /// SCR `speedX`: body-frame forward speed, km/h.
    pub fn speed_x_kmh(&self) -> f64 {
        self.state.vx * 3.6
    }

    /// SCR `speedY`: body-frame lateral speed, km/h (+ = left).
    pub fn speed_y_kmh(&self) -> f64 {
        self.state.vy * 3.6
    }

    /// SCR `speedZ`: vertical speed, km/h.
    pub fn speed_z_kmh(&self) -> f64 {
        self.state.vz * 3.6
    }

    /// SCR `rpm`: 10 × engine speed in rad/s (not true rpm; tickover reads 942.5).
    pub fn rpm(&self) -> f64 {
        self.state.engine_omega * 10.0
    }

    /// SCR `gear`: −1 reverse, 0 neutral, 1..=6.
    pub fn gear(&self) -> i32 {
        self.state.gear
    }

    /// SCR `wheelSpinVel`: smoothed wheel spins, rad/s, in TORCS order
    /// front-right, front-left, rear-right, rear-left.
    pub fn wheel_spin_vel(&self) -> [f64; 4] {
        self.state.wheel_spin
    }

    /// SCR `fuel`, kg.
    pub fn fuel(&self) -> f64 {
        self.state.fuel
    }

    /// SCR `damage` (integer-valued points).
    pub fn damage(&self) -> f64 {
        self.state.damage
    }

    /// CG height above the smooth road under it, m (≈ 0.345 at rest): SCR
    /// `z` less the roughness under the CG, which only the track knows
    /// ([`crate::world::Simulation`] subtracts it).
    pub fn z(&self) -> f64 {
        self.state.z
    }

    /// World pose of the CG: `(x, y, yaw)`.
    pub fn pose(&self) -> (f64, f64, f64) {
        (self.state.x, self.state.y, self.state.yaw)
    }

    /// World velocity of the CG, m/s.
    pub fn velocity_world(&self) -> (f64, f64) {
        self.vel_world
    }

    /// World positions of the four body corners (FR, FL, RR, RL), for barrier
    /// collision detection.
    pub fn corners_world(&self) -> [(f64, f64); 4] {
        let (sin_yaw, cos_yaw) = self.state.yaw.sin_cos();
        let (x, y) = (self.state.x, self.state.y);
        self.params.corners().map(|(cx, cy)| {
            (
                x + cx * cos_yaw - cy * sin_yaw,
                y + cx * sin_yaw + cy * cos_yaw,
            )
        })
    }

    /// Mutable access for the collision response (same module tree).
    pub(super) fn body_mut(&mut self) -> (&CarParams, &mut CarState, &mut (f64, f64)) {
        (&self.params, &mut self.state, &mut self.vel_world)
    }
}

/// What the load stage hands on to the tyres and the body.
struct Loads {
    /// Tyre loads, N.
    fz: [f64; 4],
    /// Aero force along the body x axis, N.
    aero_fx: f64,
    /// Mass with fuel, kg.
    mass: f64,
    /// Its weight, N.
    weight: f64,
    /// Roughness under each wheel, m.
    roughness: [f64; 4],
}

/// The four tyres' forces summed for the body and their torques on the wheels.
#[derive(Default)]
struct TyreSums {
    /// Σ Fx (body frame), N.
    fx: f64,
    /// Σ Fy (body frame), N.
    fy: f64,
    /// Yaw moment, N·m.
    mz: f64,
    /// Roll moment of the side forces about the roll centres, N·m.
    roll_moment: f64,
    /// Σ Fz·rolling resistance, N.
    rolling: f64,
    /// Reaction torque of the road on each wheel, N·m.
    road_torque: [f64; 4],
}

/// Wraps an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut a = a;
    while a > PI {
        a -= TAU;
    }
    while a <= -PI {
        a += TAU;
    }
    a
}
