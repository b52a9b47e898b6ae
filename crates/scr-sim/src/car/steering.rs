//! Steering (`steer.cpp`, torcs-semantics §3.10): command × lock, a rate
//! limit of 360°/s, and Ackermann geometry for the two front wheels.

use super::params::CarParams;

/// Moves the steering angle `current` towards `command·lock` by at most the
/// rate limit over `dt`.
#[inline]
pub fn rate_limited(p: &CarParams, current: f64, command: f64, dt: f64) -> f64 {
    let target = command * p.steer_lock;
    let max_step = p.steer_rate * dt;
    current + (target - current).clamp(-max_step, max_step)
}

/// Road-wheel angles (front-right, front-left) for steering angle `delta`
/// (+ = left): the inside wheel gets `delta`, the outside one less.
#[inline]
pub fn ackermann(p: &CarParams, delta: f64) -> [f64; 2] {
    if delta == 0.0 {
        return [0.0, 0.0];
    }
    let t = delta.abs().tan();
    let outside = (p.wheelbase * t / (p.wheelbase + p.mean_track * t))
        .atan()
        .copysign(delta);
    if delta > 0.0 {
        [outside, delta]
    } else {
        [delta, outside]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_lock_is_21_inside_and_17_2_outside() {
        let p = CarParams::trb1();
        let [fr, fl] = ackermann(&p, p.steer_lock);
        assert!((fl.to_degrees() - 21.0).abs() < 1e-9);
        assert!(
            (fr.to_degrees() - 17.2).abs() < 0.05,
            "outside {}",
            fr.to_degrees()
        );
        let [fr, fl] = ackermann(&p, -p.steer_lock);
        assert!((fr.to_degrees() + 21.0).abs() < 1e-9);
        assert!((fl.to_degrees() + 17.2).abs() < 0.05);
    }

    #[test]
    fn centre_to_full_lock_takes_about_58_ms() {
        let p = CarParams::trb1();
        let mut d = 0.0;
        let mut steps = 0;
        while d < p.steer_lock {
            d = rate_limited(&p, d, 1.0, 0.002);
            steps += 1;
        }
        assert_eq!(steps, 30);
        assert_eq!(d, p.steer_lock);
    }
}
