//! The reference manoeuvres of `torcs-reference/README.md`, driven with the
//! same control laws as the TORCS recordings, on flat ground; and TORCS's
//! figures for them. The fidelity tests and `examples/car_fidelity.rs` use
//! these.
//!
//! Differences from the recordings: the ground is flat (forza's straight
//! climbs up to 4 % near its end, e-track-5's turns are banked 5–10°), and
//! every control step is 20 ms (TORCS alternates 20 and 22 ms).

use super::{Car, CarParams, Controls};
use crate::surface::{FlatGround, Surface};

/// forza's main surface `rroad` (µ 1.1, rolling resistance 0.001), where the
/// launch, braking and coast-down were recorded.
pub const FORZA_ROAD: Surface = Surface {
    friction: 1.1,
    rolling_resistance: 0.001,
    height: 0.0,
    roughness: 0.0,
};
/// e-track-5's `asphalt-lines` (µ 1.2, rolling resistance 0.001), where the
/// cornering runs were recorded.
pub const E_TRACK_5_ASPHALT: Surface = Surface {
    friction: 1.2,
    rolling_resistance: 0.001,
    height: 0.0,
    roughness: 0.0,
};
/// e-track-2's `asphalt-e2-1` (µ 1.04, rolling resistance 0.021).
pub const E_TRACK_2_ASPHALT: Surface = Surface {
    friction: 1.04,
    rolling_resistance: 0.021,
    height: 0.0,
    roughness: 0.0,
};

/// TORCS's figures for car1-trb1 (torcs-reference/README.md, headline figures).
pub mod reference {
    /// 0–100 km/h from the start signal, s.
    pub const LAUNCH_0_100_S: f64 = 3.96;
    /// 0–200 km/h, s.
    pub const LAUNCH_0_200_S: f64 = 9.31;
    /// Speed after 400 m, km/h.
    pub const LAUNCH_V400_KMH: f64 = 222.7;
    /// Speed after 1000 m, km/h.
    pub const LAUNCH_V1000_KMH: f64 = 273.4;
    /// Stopping distance from 200.1 km/h (4th held), m.
    pub const BRAKE_200_M: f64 = 56.1;
    /// Stopping distance from 100.3 km/h (2nd held), m.
    pub const BRAKE_100_M: f64 = 16.9;
    /// Coast-down from 200.1 km/h in 6th, speed after 5, 10, 15, 20 s, km/h.
    pub const COAST_6TH_KMH: [f64; 4] = [166.6, 143.2, 125.3, 107.3];
    /// Coast-down from 200.1 km/h in neutral, km/h.
    pub const COAST_NEUTRAL_KMH: [f64; 4] = [174.2, 155.0, 139.1, 121.3];
    /// Highest constant target speed the simple driver holds on e-track-5's
    /// r = 100 m turns, km/h.
    pub const CORNER_TARGET_KMH: f64 = 184.0;
    /// Mean speed in the long r = 100 m turn t4 at that target, km/h.
    pub const CORNER_MEAN_KMH: f64 = 180.6;
    /// Lateral acceleration there on the 102.3 m path radius, g.
    pub const CORNER_LATERAL_G: f64 = 2.51;
    /// Lateral speed there, km/h (speedY about −7).
    pub const CORNER_SPEED_Y_KMH: f64 = -7.0;
    /// Range of t4 mean speeds at higher targets, where power meets tyre
    /// drag, km/h.
    pub const CORNER_SATURATION_KMH: (f64, f64) = (182.0, 191.0);
}

/// One control step, s.
pub const TICK: f64 = 0.020;

/// SCR steer lock used by the recorded drivers, rad.
const STEER_LOCK: f64 = 0.366519;

/// The recorded upshift rule: when the reported gear equals the last gear
/// commanded, below 6th, at SCR rpm ≥ 9500, ask for the next gear (and, for
/// the simple driver, down at ≤ 5500).
#[derive(Debug, Clone, Copy)]
struct GearRule {
    commanded: i32,
    downshift: bool,
}

impl GearRule {
    fn gear(&mut self, car: &Car) -> i32 {
        if car.gear() == self.commanded {
            if self.commanded < 6 && car.rpm() >= 9500.0 {
                self.commanded += 1;
            } else if self.downshift && self.commanded > 1 && car.rpm() <= 5500.0 {
                self.commanded -= 1;
            }
        }
        self.commanded
    }
}

/// A straight-line run on flat ground along +x: the car and what the
/// recorded straight-line driver sees of it.
#[derive(Debug, Clone)]
struct StraightRun {
    car: Car,
    ground: FlatGround,
    gears: GearRule,
    time: f64,
    distance: f64,
}

impl StraightRun {
    /// The car at rest, in neutral, as at the start signal.
    fn new(surface: Surface) -> Self {
        Self {
            car: Car::new(CarParams::trb1(), 0.0, 0.0, 0.0),
            ground: FlatGround(surface),
            gears: GearRule {
                commanded: 1,
                downshift: false,
            },
            time: 0.0,
            distance: 0.0,
        }
    }

    /// steer = angle − 0.1·trackPos on an 11 m wide straight along +x.
    fn steer(&self) -> f64 {
        let (_, y, yaw) = self.car.pose();
        (-yaw - 0.1 * y / 5.5).clamp(-1.0, 1.0)
    }

    fn step(&mut self, accel: f64, brake: f64, gear: i32) {
        let (x0, y0, _) = self.car.pose();
        let controls = Controls {
            accel,
            brake,
            steer: self.steer(),
            gear,
            clutch: 0.0,
        };
        self.car.step_control(&controls, &self.ground, TICK);
        let (x1, y1, _) = self.car.pose();
        self.distance += (x1 - x0).hypot(y1 - y0);
        self.time += TICK;
    }

    /// The launch law: the first tick still carries the pre-start answer
    /// (accel 0, gear 1), then full throttle with the upshift rule.
    fn launch_tick(&mut self) {
        if self.time == 0.0 {
            self.step(0.0, 0.0, 1);
        } else {
            let gear = self.gears.gear(&self.car);
            self.step(1.0, 0.0, gear);
        }
    }

    /// Launches until speedX reaches `kmh`.
    fn launch_to(&mut self, kmh: f64) {
        while self.car.speed_x_kmh() < kmh && self.time < 60.0 {
            self.launch_tick();
        }
    }
}

/// Linear interpolation of `y` where `x` crosses `level` between two samples.
fn cross(x0: f64, y0: f64, x1: f64, y1: f64, level: f64) -> f64 {
    if x1 == x0 {
        y1
    } else {
        y0 + (y1 - y0) * (level - x0) / (x1 - x0)
    }
}

/// Full-throttle launch figures.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchResult {
    /// 0–100 km/h, s.
    pub t_100: f64,
    /// 0–200 km/h, s.
    pub t_200: f64,
    /// Speed after 400 m, km/h.
    pub v_400: f64,
    /// Speed after 1000 m, km/h.
    pub v_1000: f64,
    /// Speed at each upshift (1-2 … 5-6), km/h.
    pub shift_kmh: Vec<f64>,
    /// Fuel left after 1000 m, kg.
    pub fuel_1000: f64,
    /// Every tick: (time from the start signal s, speedX km/h, distance m).
    pub trace: Vec<(f64, f64, f64)>,
}

/// Full throttle from rest with the recorded upshift rule, until 1000 m.
pub fn launch(surface: Surface) -> LaunchResult {
    let mut run = StraightRun::new(surface);
    let (mut t_100, mut t_200, mut v_400, mut v_1000) = (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    let mut shift_kmh = Vec::new();
    let mut fuel_1000 = f64::NAN;
    let mut trace = Vec::with_capacity(1100);
    while run.distance < 1000.0 && run.time < 60.0 {
        let (t0, d0, v0, g0) = (
            run.time,
            run.distance,
            run.car.speed_x_kmh(),
            run.car.gear(),
        );
        run.launch_tick();
        let (t1, d1, v1) = (run.time, run.distance, run.car.speed_x_kmh());
        trace.push((t1, v1, d1));
        if run.car.gear() > g0 && g0 >= 1 {
            shift_kmh.push(v1);
        }
        if v0 < 100.0 && v1 >= 100.0 {
            t_100 = cross(v0, t0, v1, t1, 100.0);
        }
        if v0 < 200.0 && v1 >= 200.0 {
            t_200 = cross(v0, t0, v1, t1, 200.0);
        }
        if d0 < 400.0 && d1 >= 400.0 {
            v_400 = cross(d0, v0, d1, v1, 400.0);
        }
        if d1 >= 1000.0 {
            v_1000 = cross(d0, v0, d1, v1, 1000.0);
            fuel_1000 = run.car.fuel();
        }
    }
    LaunchResult {
        t_100,
        t_200,
        v_400,
        v_1000,
        shift_kmh,
        fuel_1000,
        trace,
    }
}

/// Full-braking figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrakingResult {
    /// speedX when the brake was first applied, km/h.
    pub from_kmh: f64,
    /// Distance from brake onset to standstill, m.
    pub distance: f64,
    /// Time from brake onset to standstill, s.
    pub time: f64,
    /// Time after onset at which both front wheels were locked, s.
    pub front_lock: f64,
    /// Time after onset at which both rear wheels were locked, s.
    pub rear_lock: f64,
}

/// Launches to `from_kmh`, then brake 1 with the gear held and the clutch in.
pub fn braking(surface: Surface, from_kmh: f64) -> BrakingResult {
    let mut run = StraightRun::new(surface);
    run.launch_to(from_kmh);
    let from = run.car.speed_x_kmh();
    let gear = run.gears.commanded;
    let (t_on, d_on) = (run.time, run.distance);
    let (mut front_lock, mut rear_lock) = (f64::NAN, f64::NAN);
    loop {
        let (t0, d0, v0) = (run.time, run.distance, run.car.speed_x_kmh());
        run.step(0.0, 1.0, gear);
        let (t1, d1, v1) = (run.time, run.distance, run.car.speed_x_kmh());
        let w = run.car.wheel_spin_vel();
        if front_lock.is_nan() && w[0] == 0.0 && w[1] == 0.0 {
            front_lock = t1 - t_on;
        }
        if rear_lock.is_nan() && w[2] == 0.0 && w[3] == 0.0 {
            rear_lock = t1 - t_on;
        }
        if v1 <= 0.0 || run.time - t_on > 10.0 {
            return BrakingResult {
                from_kmh: from,
                distance: cross(v0, d0, v1, d1, 0.0) - d_on,
                time: cross(v0, t0, v1, t1, 0.0) - t_on,
                front_lock,
                rear_lock,
            };
        }
    }
}

/// Launches to 200 km/h, then coasts (accel 0, brake 0) with gear command
/// `gear` (6 or 0); speedX after 5, 10, 15 and 20 s, km/h.
pub fn coastdown(surface: Surface, gear: i32) -> [f64; 4] {
    let mut run = StraightRun::new(surface);
    run.launch_to(200.0);
    let t_on = run.time;
    let mut out = [f64::NAN; 4];
    for (k, slot) in out.iter_mut().enumerate() {
        let at = t_on + 5.0 * (k + 1) as f64;
        while run.time + 1e-9 < at {
            run.step(0.0, 0.0, gear);
        }
        *slot = run.car.speed_x_kmh();
    }
    out
}

/// Steady cornering on one circle at one target speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleRun {
    /// Constant target speed of the simple driver, km/h.
    pub target_kmh: f64,
    /// Mean speedX over the last 10 s, km/h.
    pub mean_kmh: f64,
    /// Mean speedY over the last 10 s, km/h.
    pub mean_speed_y_kmh: f64,
    /// Mean lateral acceleration v²/r over the last 10 s, g.
    pub lateral_g: f64,
    /// Largest |trackPos| after the car first reached 90 % of the target.
    pub max_track_pos: f64,
    /// Whether the car stayed within |trackPos| < 0.9 for the whole run.
    pub held: bool,
    /// Means of the SCR channels over the last 10 s.
    pub channels: SteadyChannels,
}

/// Means of what SCR reports (and the driver sends) in steady cornering.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteadyChannels {
    /// trackPos on the virtual 20 m wide track.
    pub track_pos: f64,
    /// Steer command.
    pub steer: f64,
    /// Throttle command.
    pub accel: f64,
    /// SCR rpm.
    pub rpm: f64,
    /// wheelSpinVel FR, FL, RR, RL, rad/s.
    pub wheel_spin: [f64; 4],
    /// SCR z, m.
    pub z: f64,
}

impl SteadyChannels {
    fn add(&mut self, other: &Self) {
        self.track_pos += other.track_pos;
        self.steer += other.steer;
        self.accel += other.accel;
        self.rpm += other.rpm;
        for (a, b) in self.wheel_spin.iter_mut().zip(other.wheel_spin) {
            *a += b;
        }
        self.z += other.z;
    }

    fn scaled(&self, k: f64) -> Self {
        Self {
            track_pos: self.track_pos * k,
            steer: self.steer * k,
            accel: self.accel * k,
            rpm: self.rpm * k,
            wheel_spin: self.wheel_spin.map(|w| w * k),
            z: self.z * k,
        }
    }
}

/// The recorded simple driver at constant target `target_kmh` on a flat
/// circle of centre-line radius `radius` (a 20 m wide track, turning left),
/// from rest, for 40 s.
pub fn circle(surface: Surface, radius: f64, target_kmh: f64) -> CircleRun {
    let ground = FlatGround(surface);
    let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
    let centre = (0.0, radius);
    let half_width = 10.0;
    let mut gears = GearRule {
        commanded: 1,
        downshift: true,
    };
    let (mut max_pos, mut held) = (0.0_f64, true);
    let (mut sum_v, mut sum_vy, mut sum_g, mut n) = (0.0, 0.0, 0.0, 0);
    let mut sum_channels = SteadyChannels::default();
    let ticks = (40.0 / TICK) as usize;
    for tick in 0..ticks {
        let (x, y, yaw) = car.pose();
        let (dx, dy) = (x - centre.0, y - centre.1);
        let dist = dx.hypot(dy);
        let track_pos = (radius - dist) / half_width;
        let tangent = dy.atan2(dx) + std::f64::consts::FRAC_PI_2;
        let angle = super::vehicle::wrap_pi(tangent - yaw);
        if track_pos.abs() >= 0.9 {
            held = false;
        }
        let v = car.speed_x_kmh();
        if v > 0.9 * target_kmh {
            max_pos = max_pos.max(track_pos.abs());
        }
        let controls = Controls {
            accel: ((target_kmh - v) / 5.0).clamp(0.0, 1.0),
            brake: ((v - target_kmh) / 5.0).clamp(0.0, 1.0),
            steer: ((angle - 0.5 * track_pos) / STEER_LOCK).clamp(-1.0, 1.0),
            gear: if tick == 0 { 1 } else { gears.gear(&car) },
            clutch: 0.0,
        };
        if tick >= ticks - (10.0 / TICK) as usize {
            sum_v += v;
            sum_vy += car.speed_y_kmh();
            sum_g += (v / 3.6).powi(2) / dist / super::params::G;
            sum_channels.add(&SteadyChannels {
                track_pos,
                steer: controls.steer,
                accel: controls.accel,
                rpm: car.rpm(),
                wheel_spin: car.wheel_spin_vel(),
                z: car.z(),
            });
            n += 1;
        }
        car.step_control(&controls, &ground, TICK);
    }
    CircleRun {
        target_kmh,
        mean_kmh: sum_v / n as f64,
        mean_speed_y_kmh: sum_vy / n as f64,
        lateral_g: sum_g / n as f64,
        max_track_pos: max_pos,
        held,
        channels: sum_channels.scaled(1.0 / n as f64),
    }
}

/// The highest steady speed on the circle: the run at `hi_kmh` if the
/// driver holds it (the car then settles where power meets tyre and aero
/// drag), otherwise the highest integer target it holds, searched down to
/// `lo_kmh` (which must hold).
pub fn max_circle_speed(surface: Surface, radius: f64, lo_kmh: f64, hi_kmh: f64) -> CircleRun {
    let top = circle(surface, radius, hi_kmh);
    if top.held {
        return top;
    }
    let (mut lo, mut hi) = (lo_kmh.round(), hi_kmh.round());
    let mut best = circle(surface, radius, lo);
    while hi - lo > 1.0 {
        let mid = ((lo + hi) / 2.0).floor();
        let run = circle(surface, radius, mid);
        if run.held {
            lo = mid;
            best = run;
        } else {
            hi = mid;
        }
    }
    best
}
