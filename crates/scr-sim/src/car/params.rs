//! Physical parameters of the car, as simuv2 uses them after merging the car
//! and category files and converting units (torcs-semantics §0, §3.13).
//!
//! Every field names its TORCS source (`section/attribute` of
//! `car1-trb1.xml` / `categories/trb1.xml`) or the simuv2 formula it is
//! derived from. Positions are in the body frame relative to the centre of
//! gravity: x forward, y left. Per-wheel arrays use TORCS order
//! 0 = front-right, 1 = front-left, 2 = rear-right, 3 = rear-left.

use super::tyre::TyreLaw;

/// Standard gravity, `G` in `tgf.h`.
pub const G: f64 = 9.80665;

/// Index of the front-right wheel (TORCS `FRNT_RGT`).
pub const FRONT_RIGHT: usize = 0;
/// Index of the front-left wheel (TORCS `FRNT_LFT`).
pub const FRONT_LEFT: usize = 1;
/// Index of the rear-right wheel (TORCS `REAR_RGT`).
pub const REAR_RIGHT: usize = 2;
/// Index of the rear-left wheel (TORCS `REAR_LFT`).
pub const REAR_LEFT: usize = 3;

/// Number of gearbox positions: reverse, neutral, 1st..6th.
pub const GEAR_SLOTS: usize = 8;

/// One point of the full-load torque curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorquePoint {
    /// Engine speed, rad/s.
    pub omega: f64,
    /// Full-load torque at that speed, N·m.
    pub torque: f64,
}

/// One damper direction (bump or rebound): TORCS's two-slope law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperRate {
    /// Slow rate below the threshold, N·s/m (`slow bump` / `slow rebound`).
    pub slow: f64,
    /// Fast rate above it, N·s/m (`fast bump` / `fast rebound`).
    pub fast: f64,
    /// Threshold speed, m/s (`bump theshold` / `rebound theshold`, 0.5).
    pub threshold: f64,
}

impl DamperRate {
    /// Force magnitude at damper speed `v ≥ 0` (`susp.cpp` : damperForce).
    #[inline]
    pub(crate) fn force(&self, v: f64) -> f64 {
        if v < self.threshold {
            self.slow * v
        } else {
            self.fast * v + (self.slow - self.fast) * self.threshold
        }
    }
}

/// The suspension of one axle and the body inertias the vertical motion needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Bellcrank (motion ratio) `b`: the damper moves `b` times the wheel.
    pub bellcrank: f64,
    /// Damper in bump (compression), front and rear axle.
    pub bump: [DamperRate; 2],
    /// Damper in rebound (extension), front and rear axle.
    pub rebound: [DamperRate; 2],
    /// Suspension course, m, in damper units (`suspension course`).
    pub course: f64,
    /// Unsprung mass of one wheel, kg (`mass`, default 20).
    pub wheel_mass: f64,
    /// Roll inertia, kg·m²: `m_dry·(W² + H²)/12` (simuv2 `Iinv.x`).
    pub roll_inertia: f64,
    /// Pitch inertia, kg·m²: `m_dry·(L² + H²)/12` (simuv2 `Iinv.y`).
    pub pitch_inertia: f64,
}

/// A wing: simuv2 `Front Wing` / `Rear Wing` sections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wing {
    /// Drag coefficient per v², `1.23·area·sin(angle)` (simuv2 `Kx·sin(aoa)`).
    pub drag: f64,
    /// Downforce coefficient per v², `4·1.23·area·sin(angle)`.
    pub lift: f64,
    /// x position relative to the CG, m.
    pub x: f64,
    /// z position (the lever of the drag in the pitch balance), m.
    pub z: f64,
}

/// Everything the car model needs to know about the car. Build the thesis
/// car with [`CarParams::trb1`].
#[derive(Debug, Clone, PartialEq)]
pub struct CarParams {
    // ---- mass and geometry -------------------------------------------------
    /// Dry mass, kg (`Car/mass`).
    pub mass: f64,
    /// Fuel tank capacity, kg (`Car/fuel tank`; litres read as kg).
    pub fuel_tank: f64,
    /// Fuel at the start, kg (`Car/initial fuel`).
    pub initial_fuel: f64,
    /// CG height above the suspension attachment, m (`Car/GC height`).
    pub cg_height: f64,
    /// Yaw inertia, kg·m²: `m_dry·(W² + k²·L²)/12` (simuv2 `SimCarConfig`).
    pub izz: f64,
    /// Body length, m (`Car/body length`).
    pub body_length: f64,
    /// Overall body width, m (`Car/overall width`).
    pub body_width: f64,
    /// CG x relative to the car's reference point, m (derived from the axle
    /// positions and `Car/front-rear weight repartition`).
    pub cg_x: f64,
    /// Wheel x relative to the CG, m (`Front/Rear Axle/xpos` − CG x).
    pub wheel_x: [f64; 4],
    /// Wheel y relative to the CG, m (± half of `Front/Rear Axle/track`).
    pub wheel_y: [f64; 4],
    /// Wheelbase, m (derived).
    pub wheelbase: f64,
    /// Mean track used by Ackermann steering and the bank-slope force, m
    /// (simuv2 `wheeltrack`).
    pub mean_track: f64,
    /// Roll-centre heights front / rear, m (`Front/Rear Axle/roll center height`).
    pub roll_centre: [f64; 2],
    /// Share of the roll moment taken by the front axle: equal springs and no
    /// anti-roll bars give roll stiffness ∝ track² (planar simplification).
    pub roll_share_front: f64,
    /// Share of the weight on the front axle (`Car/front-rear weight repartition`).
    pub front_weight_share: f64,

    // ---- suspension, reduced to what a planar model keeps ------------------
    /// Static ride height front / rear, m (`Front/Rear Suspension/ride height`).
    pub ride_height: [f64; 2],
    /// Effective wheel rate `spring·bellcrank²`, N/m (5500 lbs/in, bellcrank 1.1).
    pub wheel_rate: f64,
    /// Static wheel loads with the dry mass, N (simuv2 `weight0`).
    pub static_load: [f64; 4],
    /// Dampers, wheel mass, course and body inertias: how the suspension
    /// answers surface roughness (`Front/Rear Suspension`, `<wheel>/mass`).
    pub suspension: Suspension,

    // ---- tyres and wheels --------------------------------------------------
    /// Rolling radius, m: `rim diameter/2 + tire width·tire height-width ratio`.
    pub wheel_radius: [f64; 4],
    /// Tyre friction µ (`<wheel>/mu`).
    pub tyre_mu: [f64; 4],
    /// Operating load for the load sensitivity, N: 1.2 × static load (default).
    pub operating_load: [f64; 4],
    /// Camber grip factor `1 + 0.05·sin(−18·camber)` (`<wheel>/camber`).
    pub camber_factor: [f64; 4],
    /// The magic-formula tyre law shared by the four wheels.
    pub tyre: TyreLaw,
    /// Spin inertia of a free (front) wheel, kg·m²: wheel 1.22 + front axle 0.0056/2.
    pub front_wheel_inertia: f64,
    /// Wheel plus rear-axle share seen through the gearbox, kg·m²: 1.22 + 0.004.
    pub rear_wheel_inertia: f64,

    // ---- brakes ------------------------------------------------------------
    /// Brake torque per wheel at brake = 1, N·m:
    /// `max pressure·repartition·(disk diameter/2)·piston area·mu`.
    pub brake_torque: [f64; 4],

    // ---- engine ------------------------------------------------------------
    /// Full-load torque curve (`Engine/data points`), linear between points.
    pub torque_curve: [TorquePoint; 11],
    /// Tickover, rad/s (`Engine/tickover`).
    pub tickover: f64,
    /// Rev-limiter speed, rad/s (`Engine/revs limiter`).
    pub revs_limiter: f64,
    /// Maximum engine speed, rad/s (`Engine/revs maxi`).
    pub revs_max: f64,
    /// Engine inertia, kg·m² (`Engine/inertia`, category file).
    pub engine_inertia: f64,
    /// Engine-brake coefficient (`Engine/brake coefficient`, default 0.33).
    pub engine_brake: f64,
    /// Fuel burnt per joule of engine work, kg/J (`Engine/fuel cons factor` × 1e-7).
    pub fuel_per_joule: f64,

    // ---- transmission ------------------------------------------------------
    /// Overall ratio (gearbox × final drive 4.5) per gear slot R, N, 1..6
    /// (`Gearbox/gears/*/ratio`, `Rear Differential/ratio`).
    pub overall_ratio: [f64; GEAR_SLOTS],
    /// Inertia seen by each rear wheel per gear slot, kg·m²:
    /// `gear inertia·ratio²/2 + (wheel + axle)/efficiency` (torcs-semantics §3.8).
    pub driven_wheel_inertia: [f64; GEAR_SLOTS],
    /// Clutch release time after a gear change, s (`Gearbox/shift time`).
    pub shift_time: f64,
    /// Limited-slip maximum slip bias (`Rear Differential/max slip bias`).
    pub diff_max_slip_bias: f64,
    /// Drive torque above which the differential locks, N·m
    /// (`Rear Differential/locking input torque`).
    pub diff_lock_torque: f64,
    /// Engine-brake torque below whose negative the differential locks, N·m
    /// (`Rear Differential/locking brake input torque`).
    pub diff_lock_brake_torque: f64,

    // ---- aerodynamics ------------------------------------------------------
    /// Body drag per v², `0.645·Cx·frontal area` (`Aerodynamics/Cx`, `front area`).
    pub body_drag: f64,
    /// Body lift coefficients front / rear (`Aerodynamics/front|rear Clift`).
    pub body_lift: [f64; 2],
    /// Front wing.
    pub front_wing: Wing,
    /// Rear wing.
    pub rear_wing: Wing,

    // ---- steering ----------------------------------------------------------
    /// Steering lock, rad (`Steer/steer lock`): steer = ±1 maps to ±lock.
    pub steer_lock: f64,
    /// Maximum steering-angle rate, rad/s (`Steer/max steer speed`).
    pub steer_rate: f64,

    // ---- damage ------------------------------------------------------------
    /// Skill-level damage factor (semi-pro: 0.8, simuv2 `categories.cpp`).
    pub damage_factor: f64,
}

/// Rear-wheel inertia through the gearbox: `I_gear·ratio²/2 + I_wheel/η`.
fn driven_inertia(gear_inertia: f64, overall_ratio: f64, wheel: f64, efficiency: f64) -> f64 {
    gear_inertia * overall_ratio * overall_ratio / 2.0 + wheel / efficiency
}

impl CarParams {
    /// car1-trb1 as simuv2 runs it under the SCR robot (no setup file,
    /// semi-pro skill level): torcs-reference/car-trb1-parameters.md.
    pub fn trb1() -> Self {
        let mass = 1150.0;
        let front_share = 0.52;
        // Axle x from the car reference point: Front Axle/xpos, Rear Axle/xpos.
        let (axle_front, axle_rear) = (1.22, -1.42);
        let cg_x = axle_front * front_share + axle_rear * (1.0 - front_share);
        let (xf, xr) = (axle_front - cg_x, axle_rear - cg_x);
        // Half tracks: Front Axle/track 1.68, Rear Axle/track 1.60.
        let (yf, yr) = (0.84, 0.80);
        let (body_length, body_width) = (4.52, 1.94);
        let k = 0.62; // Car/mass repartition coefficient
        let izz = mass * (body_width * body_width + k * k * body_length * body_length) / 12.0;

        let w_front = mass * G * front_share / 2.0;
        let w_rear = mass * G * (1.0 - front_share) / 2.0;
        let static_load = [w_front, w_front, w_rear, w_rear];

        let inch = 0.0254;
        let lbs = 0.45359; // TORCS reads lbs as a mass (torcs-semantics §0)
        let bellcrank = 1.1;
        let spring = 5500.0 * lbs / inch; // Front/Rear Spring/spring
        let r_front = 18.0 * inch / 2.0 + 0.255 * 0.40;
        let r_rear = 18.0 * inch / 2.0 + 0.330 * 0.30;
        let camber = |deg: f64| 1.0 + 0.05 * (-18.0 * deg.to_radians()).sin();
        // Dampers in lbs/in/s, read by TORCS as lbs/in/s × 0.45359/0.0254.
        let damper = |slow: f64, fast: f64| DamperRate {
            slow: slow * lbs / inch,
            fast: fast * lbs / inch,
            threshold: 0.5,
        };
        let body_height = 1.10; // Car/body height, for the roll and pitch inertias
        let suspension = Suspension {
            bellcrank,
            bump: [damper(400.0, 60.0), damper(300.0, 60.0)],
            rebound: [damper(300.0, 60.0), damper(400.0, 60.0)],
            course: 0.2,
            wheel_mass: 20.0,
            roll_inertia: mass * (body_width * body_width + body_height * body_height) / 12.0,
            pitch_inertia: mass * (body_length * body_length + body_height * body_height) / 12.0,
        };
        let (cf, cr) = (camber(-4.0), camber(-3.0));

        // Brake System/max pressure 29000 kPa, front-rear brake repartition 0.54;
        // Brakes: disk diameter 380 / 330 mm, piston area 50 / 25 cm², mu 0.4.
        let pressure = 29.0e6;
        let tb_front = pressure * 0.54 * 0.19 * 50.0e-4 * 0.4;
        let tb_rear = pressure * 0.46 * 0.165 * 25.0e-4 * 0.4;

        let rpm = std::f64::consts::PI / 30.0; // TORCS `rpm` unit → rad/s
        let curve_nm = [
            100.0, 160.0, 190.0, 280.0, 350.0, 405.0, 443.0, 465.0, 483.0, 415.0, 360.0,
        ];
        let torque_curve = std::array::from_fn(|i| TorquePoint {
            omega: 1000.0 * i as f64 * rpm,
            torque: curve_nm[i],
        });

        // Gearbox/gears: r, 1..6 ratio / efficiency / inertia; neutral has none.
        let final_drive = 4.5;
        let gearbox = [-4.0, 0.0, 3.0, 1.9, 1.4, 1.1, 0.9, 0.77];
        let efficiency = [0.957, 1.0, 0.955, 0.957, 0.950, 0.983, 0.948, 0.940];
        let gear_inertia = [0.0037, 0.0, 0.003, 0.0037, 0.0048, 0.0064, 0.0107, 0.0150];
        let overall_ratio = gearbox.map(|r| r * final_drive);
        let rear_wheel_inertia = 1.22 + 0.004;
        let driven_wheel_inertia = std::array::from_fn(|i| {
            driven_inertia(
                gear_inertia[i],
                overall_ratio[i],
                rear_wheel_inertia,
                efficiency[i],
            )
        });

        let wing = |area: f64, angle_deg: f64, x: f64, z: f64| {
            let kx = 1.23 * area * f64::to_radians(angle_deg).sin();
            Wing {
                drag: kx,
                lift: 4.0 * kx,
                x: x - cg_x,
                z,
            }
        };

        Self {
            mass,
            fuel_tank: 94.0,
            initial_fuel: 94.0,
            cg_height: 0.25,
            izz,
            body_length,
            body_width,
            cg_x,
            wheel_x: [xf, xf, xr, xr],
            wheel_y: [-yf, yf, -yr, yr],
            wheelbase: xf - xr,
            mean_track: yf + yr,
            roll_centre: [0.07, 0.09],
            roll_share_front: (2.0 * yf).powi(2) / ((2.0 * yf).powi(2) + (2.0 * yr).powi(2)),
            front_weight_share: front_share,
            ride_height: [0.09, 0.105],
            wheel_rate: spring * bellcrank * bellcrank,
            static_load,
            suspension,
            wheel_radius: [r_front, r_front, r_rear, r_rear],
            tyre_mu: [1.6; 4],
            operating_load: static_load.map(|w| 1.2 * w),
            camber_factor: [cf, cf, cr, cr],
            // Stiffness 20, dynamic friction 0.80, elasticity 0.7 (default),
            // load factor 0.8..1.6 (defaults), skid factor 0.30 (semi-pro).
            tyre: TyreLaw::new(20.0, 0.80, 0.7, 0.30, 0.8, 1.6),
            front_wheel_inertia: 1.22 + 0.0056 / 2.0,
            rear_wheel_inertia,
            brake_torque: [tb_front, tb_front, tb_rear, tb_rear],
            torque_curve,
            tickover: 900.0 * rpm,
            revs_limiter: 9152.0 * rpm,
            revs_max: 10000.0 * rpm,
            engine_inertia: 0.20,
            engine_brake: 0.33,
            fuel_per_joule: 1.19e-7,
            overall_ratio,
            driven_wheel_inertia,
            shift_time: 0.15,
            diff_max_slip_bias: 0.03,
            diff_lock_torque: 5000.0,
            diff_lock_brake_torque: 1500.0,
            body_drag: 0.645 * 0.35 * 1.92,
            body_lift: [0.69, 0.70],
            front_wing: wing(0.25, 6.0, 2.20, 0.04),
            rear_wing: wing(0.70, 14.0, -2.01, 0.99),
            steer_lock: 21.0_f64.to_radians(),
            steer_rate: 360.0_f64.to_radians(),
            damage_factor: 0.8,
        }
    }

    /// Overall ratio for a gear in −1..=6 (0 = neutral gives 0).
    pub fn ratio(&self, gear: i32) -> f64 {
        self.overall_ratio[gear_slot(gear)]
    }

    /// Body corners relative to the CG (front-right, front-left, rear-right,
    /// rear-left), m: simuv2 `corner[].pos`.
    pub fn corners(&self) -> [(f64, f64); 4] {
        let xf = self.body_length / 2.0 - self.cg_x;
        let xr = -self.body_length / 2.0 - self.cg_x;
        let y = self.body_width / 2.0;
        [(xf, -y), (xf, y), (xr, -y), (xr, y)]
    }
}

/// Slot of a gear −1..=6 in the per-gear arrays (R, N, 1..6).
pub(crate) fn gear_slot(gear: i32) -> usize {
    (gear.clamp(-1, 6) + 1) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_values_match_torcs_semantics() {
        let p = CarParams::trb1();
        assert!((p.izz - 1113.0).abs() < 1.0, "izz {}", p.izz);
        assert!((p.wheel_x[0] - 1.2672).abs() < 1e-4);
        assert!((p.wheel_x[2] + 1.3728).abs() < 1e-4);
        assert!((p.static_load[0] - 2932.2).abs() < 0.1);
        assert!((p.static_load[2] - 2706.6).abs() < 0.1);
        assert!((p.wheel_radius[0] - 0.3306).abs() < 1e-4);
        assert!((p.wheel_radius[2] - 0.3276).abs() < 1e-4);
        assert!((p.brake_torque[0] - 5951.0).abs() < 1.0);
        assert!((p.brake_torque[2] - 2201.0).abs() < 1.0);
        assert!(
            (p.wheel_rate - 118_845.0).abs() < 20.0,
            "rate {}",
            p.wheel_rate
        );
        assert!((p.camber_factor[0] - 1.0476).abs() < 1e-4);
        assert!((p.suspension.bump[0].slow - 7143.3).abs() < 0.5);
        assert!((p.suspension.roll_inertia - 476.6).abs() < 0.5);
        assert!((p.suspension.pitch_inertia - 2073.9).abs() < 0.5);
        assert!((p.camber_factor[2] - 1.0405).abs() < 1e-4);
        assert!((p.driven_wheel_inertia[gear_slot(1)] - 1.555).abs() < 1e-3);
        assert!((p.driven_wheel_inertia[gear_slot(6)] - 1.392).abs() < 1e-3);
        assert!((p.revs_limiter - 958.4).abs() < 0.1);
        assert!((p.body_drag - 0.43344).abs() < 1e-5);
        assert!((p.front_wing.drag - 0.0321).abs() < 1e-4);
        assert!((p.rear_wing.lift - 0.8332).abs() < 1e-4);
        assert!((p.front_wing.x - 2.247).abs() < 1e-3);
        assert!((p.rear_wing.x + 1.963).abs() < 1e-3);
        assert_eq!(p.ratio(1), 13.5);
        assert_eq!(p.ratio(0), 0.0);
        assert_eq!(p.ratio(-1), -18.0);
    }
}
