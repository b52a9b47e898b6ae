//! Reference drivers: the built-in bot that knows the track (a racing line,
//! a speed profile from curvature and grip, pure-pursuit steering, automatic
//! gears) and the simple documented SCR driver of the TORCS reference runs;
//! the open-loop off-road probe of the TORCS recordings
//! ([`offroad_probe`]); and the public SCR example client that showed the
//! off-road gap ([`snakeoil`]).
//!
//! Both drive from an SCR [`SensorFrame`] alone, so they run against real
//! TORCS as well as against the simulator (which uses the bot's speed profile for
//! rolling starts, so the arrow runs from `world` to `bot` only).

pub mod offroad_probe;
pub mod racing_line;
pub mod simple_driver;
pub mod snakeoil;
pub mod speed_profile;

pub use simple_driver::SimpleDriver;

use scr_proto::{Action, SensorFrame};

use crate::car::CarParams;
use crate::surface::Ground;
use crate::track::Track;
use racing_line::{Centreline, curvature, min_curvature_offsets};
use speed_profile::{GripModel, speed_profile};

/// Which line the bot follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// The centre line.
    Centre,
    /// Minimum-curvature offsets within the track width.
    Racing,
}

/// The bot's tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BotConfig {
    /// The line to follow.
    pub line: LineKind,
    /// Share of the modelled grip the speed profile uses (≤ 1 is safer).
    pub grip_margin: f64,
    /// Distance kept between the car's CG and the asphalt edge, m.
    pub edge_margin: f64,
    /// Run-off wanted between the asphalt edge and a barrier, m; where there is
    /// less, the line keeps the difference further from the edge.
    pub wall_margin: f64,
    /// Look-ahead of the pure-pursuit steering, s of travel.
    pub look_ahead_time: f64,
    /// Shortest look-ahead, m.
    pub min_look_ahead: f64,
    /// Spacing of the line's samples, m.
    pub spacing: f64,
}

impl Default for BotConfig {
    /// The tuning of the lap-time table in `docs/simulator.md` (a sweep of grip
    /// margin 0.95–1.05, edge margin 1.3–1.6 m and look-ahead 0.25–0.35 s; the
    /// wall margin of 2 m keeps alpine-1's laps off its close barriers).
    fn default() -> Self {
        Self {
            line: LineKind::Racing,
            grip_margin: 1.0,
            edge_margin: 1.3,
            wall_margin: 2.0,
            look_ahead_time: 0.25,
            min_look_ahead: 6.0,
            spacing: 2.0,
        }
    }
}

/// Upshift at or above this SCR rpm (10 × rad/s), just under the 9584 limiter.
const UPSHIFT_RPM: f64 = 9500.0;
/// Downshift when the lower gear would still be below this SCR rpm.
const DOWNSHIFT_TARGET_RPM: f64 = 8800.0;
/// Slip of a rear wheel over the road speed, m/s, above which throttle is cut.
const TRACTION_SLIP: f64 = 3.0;

/// The built-in bot: follows a precomputed line at a precomputed speed.
#[derive(Debug, Clone)]
pub struct Bot {
    config: BotConfig,
    track_length: f64,
    /// Centre-line samples every `ds` metres: position and heading.
    centre: Vec<(f64, f64, f64)>,
    half_width: Vec<f64>,
    /// The line, in world coordinates, one point per centre sample.
    line: Vec<(f64, f64)>,
    /// Target speed at each sample, m/s.
    speed: Vec<f64>,
    ds: f64,
    wheelbase: f64,
    steer_lock: f64,
    ratios: [f64; 8],
    rear_radius: f64,
    gear: i32,
}

impl Bot {
    /// A bot with the default tuning for `track`.
    pub fn new(track: &Track) -> Self {
        Self::with_config(track, BotConfig::default())
    }

    /// A bot with `config` for `track`.
    pub fn with_config(track: &Track, config: BotConfig) -> Self {
        let length = track.length();
        let n = (length / config.spacing).round().max(16.0) as usize;
        let ds = length / n as f64;
        let centre: Vec<(f64, f64, f64)> = (0..n)
            .map(|i| {
                let p = track.pose_at(i as f64 * ds, 0.0);
                (p.x, p.y, p.yaw)
            })
            .collect();
        let half_width = vec![0.5 * track.width(); n];
        // Where a barrier stands close to the asphalt edge there is no run-off to
        // absorb an overshoot, so the line keeps further in.
        let margin = |dist: f64, lateral: f64| {
            let p = track.pose_at(dist, lateral);
            let gap = track
                .nearest_barrier(&track.locate(p.x, p.y, p.yaw))
                .distance;
            config.edge_margin + (config.wall_margin - gap).max(0.0)
        };
        let (mut min_offset, mut max_offset) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for (i, &h) in half_width.iter().enumerate() {
            let d = i as f64 * ds;
            min_offset.push(-(h - margin(d, -h)).max(0.0));
            max_offset.push((h - margin(d, h)).max(0.0));
        }
        let cl = Centreline {
            x: centre.iter().map(|c| c.0).collect(),
            y: centre.iter().map(|c| c.1).collect(),
            nx: centre.iter().map(|c| -c.2.sin()).collect(),
            ny: centre.iter().map(|c| c.2.cos()).collect(),
            min_offset,
            max_offset,
        };
        let offsets = match config.line {
            LineKind::Centre => vec![0.0; n],
            LineKind::Racing => min_curvature_offsets(&cl, 150),
        };
        let line: Vec<(f64, f64)> = (0..n).map(|i| cl.point(i, offsets[i])).collect();
        let lx: Vec<f64> = line.iter().map(|p| p.0).collect();
        let ly: Vec<f64> = line.iter().map(|p| p.1).collect();
        let kappa = curvature(&lx, &ly);
        let gaps: Vec<f64> = (0..n)
            .map(|i| {
                let j = (i + 1) % n;
                (lx[j] - lx[i]).hypot(ly[j] - ly[i])
            })
            .collect();
        let friction = median(
            centre
                .iter()
                .map(|c| track.surface_at(c.0, c.1).friction)
                .collect(),
        );
        let mut grip = GripModel::trb1(friction);
        grip.mu *= config.grip_margin;
        let speed = speed_profile(&kappa, &gaps, &grip);
        let params = CarParams::trb1();
        let mut ratios = [0.0; 8];
        for (g, r) in (-1..=6).zip(ratios.iter_mut()) {
            *r = params.ratio(g);
        }
        Self {
            config,
            track_length: length,
            centre,
            half_width,
            line,
            speed,
            ds,
            wheelbase: params.wheelbase,
            steer_lock: params.steer_lock,
            ratios,
            rear_radius: params.wheel_radius[2],
            gear: 1,
        }
    }

    /// The tuning.
    pub fn config(&self) -> &BotConfig {
        &self.config
    }

    /// The target speed, m/s, at `dist` metres from the start line.
    pub fn target_speed(&self, dist: f64) -> f64 {
        self.speed[self.index(dist)]
    }

    /// The line's lateral offset, m (+ = left), at `dist` metres from the start line.
    pub fn line_offset(&self, dist: f64) -> f64 {
        let i = self.index(dist);
        let (cx, cy, yaw) = self.centre[i];
        let (lx, ly) = self.line[i];
        (lx - cx) * -yaw.sin() + (ly - cy) * yaw.cos()
    }

    fn index(&self, dist: f64) -> usize {
        let n = self.centre.len();
        ((dist.rem_euclid(self.track_length) / self.ds).round() as usize) % n
    }

    /// One control tick: the action answering `frame`.
    pub fn drive(&mut self, frame: &SensorFrame) -> Action {
        let mut action = Action {
            gear: 1,
            ..Action::default()
        };
        if frame.cur_lap_time < 0.0 {
            self.gear = 1;
            return action;
        }
        let n = self.centre.len();
        let v = frame.speed_x / 3.6;
        let s = frame.dist_from_start.rem_euclid(self.track_length);
        let i0 = (s / self.ds).floor() as usize % n;
        let i1 = (i0 + 1) % n;
        let f = (s / self.ds - (s / self.ds).floor()).clamp(0.0, 1.0);
        let lerp = |a: f64, b: f64| a + (b - a) * f;
        let (c0, c1) = (self.centre[i0], self.centre[i1]);
        let heading = c0.2 + f * wrap(c1.2 - c0.2);
        let half = lerp(self.half_width[i0], self.half_width[i1]);
        let lateral = frame.track_pos * half;
        let x = lerp(c0.0, c1.0) - lateral * heading.sin();
        let y = lerp(c0.1, c1.1) + lateral * heading.cos();
        let yaw = heading - frame.angle;

        // Pure pursuit towards the line point one look-ahead away.
        let look = (self.config.look_ahead_time * v).max(self.config.min_look_ahead);
        let k = (i0 + (look / self.ds).ceil() as usize) % n;
        let (tx, ty) = self.line[k];
        let (dx, dy) = (tx - x, ty - y);
        let dist = dx.hypot(dy).max(1.0);
        let alpha = wrap(dy.atan2(dx) - yaw);
        let kappa = 2.0 * alpha.sin() / dist;
        let delta = (self.wheelbase * kappa).atan();
        action.steer = (delta / self.steer_lock).clamp(-1.0, 1.0);

        // Speed: the profile a little ahead, so the pedals act before the point.
        let ahead = (i0 + ((0.1 * v) / self.ds).ceil() as usize) % n;
        let target = self.speed[ahead];
        let err = target - v;
        if err >= 0.0 {
            action.accel = (err / 2.0 + 0.6).clamp(0.0, 1.0);
            let rear = frame.wheel_spin_vel[2].max(frame.wheel_spin_vel[3]) * self.rear_radius;
            if rear - v > TRACTION_SLIP {
                action.accel *= 0.3;
            }
        } else {
            action.brake = (-err / 3.0).clamp(0.0, 1.0);
        }
        if frame.track_pos.abs() > 1.0 {
            action.accel = action.accel.min(0.5);
        }

        action.gear = self.shift(frame);
        action
    }

    /// Up at the limiter; down when the lower gear stays under the limiter.
    fn shift(&mut self, frame: &SensorFrame) -> i32 {
        if frame.gear != self.gear {
            return self.gear;
        }
        let g = self.gear;
        if g < 6 && frame.rpm >= UPSHIFT_RPM {
            self.gear += 1;
        } else if g > 1 {
            let ratio = |g: i32| self.ratios[(g + 1) as usize];
            let lower_rpm = frame.rpm * ratio(g - 1) / ratio(g);
            if lower_rpm < DOWNSHIFT_TARGET_RPM {
                self.gear -= 1;
            }
        }
        self.gear
    }
}

fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let t = a + PI;
    // In [0, 2π) the Euclidean remainder is `t` itself, bit for bit (`t % 2π`
    // is exact and non-negative there): the software fmod is skipped.
    let r = if (0.0..TAU).contains(&t) {
        t
    } else {
        t.rem_euclid(TAU)
    };
    r - PI
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 1.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::wrap;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_shortcut_matches_the_euclidean_remainder_bit_for_bit() {
        let full = |a: f64| (a + PI).rem_euclid(TAU) - PI;
        let mut angles = vec![0.0, -0.0, PI, -PI, TAU, -TAU, 1e6, -1e6, f64::MAX];
        angles.extend([f64::INFINITY, f64::NEG_INFINITY]);
        for c in [PI, -PI, TAU - PI, 0.0] {
            let mut x = c;
            for _ in 0..64 {
                angles.extend([x, x.next_up(), x.next_down()]);
                x = x.next_down();
            }
        }
        for k in -200_000..200_000 {
            angles.push(k as f64 * 1.37e-4);
        }
        for a in angles {
            assert_eq!(wrap(a).to_bits(), full(a).to_bits(), "{a:e}");
        }
        assert!(wrap(f64::NAN).is_nan());
    }
}
