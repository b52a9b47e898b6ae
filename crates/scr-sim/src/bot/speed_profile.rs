//! The fastest speed along a line that a point mass with a friction circle,
//! downforce, drag and limited power can hold: corner limits from
//! m·v²·|κ| = µ·(m·g + k_df·v²), then acceleration integrated forwards and
//! braking integrated backwards around the closed lap.

/// G as TORCS defines it, m/s².
const G: f64 = 9.80665;

/// What the car can do, as a point mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripModel {
    /// Effective tyre–road friction coefficient (tyre µ × surface friction × load effects).
    pub mu: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Downforce per (m/s)², N·s²/m².
    pub downforce: f64,
    /// Drag per (m/s)², N·s²/m².
    pub drag: f64,
    /// Power at the wheels, W.
    pub power: f64,
    /// A speed never exceeded, m/s.
    pub top_speed: f64,
}

impl GripModel {
    /// car1-trb1 on a surface of this friction, from the TORCS reference runs:
    /// 2.57 g at 184 km/h on r = 100 m (friction 1.2) and 2.8 g braking from
    /// 200 km/h (friction 1.1) both give µ ≈ 1.33 × friction with 2.9 v² N of
    /// downforce; coast-down gives ≈ 0.65 v² N of drag; 0–250 km/h gives the power.
    pub fn trb1(surface_friction: f64) -> Self {
        Self {
            mu: 1.33 * surface_friction,
            mass: 1244.0,
            downforce: 2.9,
            drag: 0.65,
            power: 330_000.0,
            top_speed: 290.0 / 3.6,
        }
    }

    /// The highest steady speed on a curve of curvature `kappa`, m/s.
    pub fn corner_speed(&self, kappa: f64) -> f64 {
        let k = kappa.abs();
        let denom = self.mass * k - self.mu * self.downforce;
        if denom <= 0.0 {
            return self.top_speed;
        }
        (self.mu * self.mass * G / denom).sqrt().min(self.top_speed)
    }

    /// Longitudinal grip left at speed `v` on curvature `kappa`, N.
    fn spare_grip(&self, v: f64, kappa: f64) -> f64 {
        let total = self.mu * (self.mass * G + self.downforce * v * v);
        let lateral = self.mass * v * v * kappa.abs();
        (total * total - lateral * lateral).max(0.0).sqrt()
    }
}

/// Speeds (m/s) at each vertex of a closed line, where `ds[i]` is the distance
/// from vertex i to vertex i+1 and `kappa[i]` the curvature at vertex i.
pub fn speed_profile(kappa: &[f64], ds: &[f64], grip: &GripModel) -> Vec<f64> {
    let n = kappa.len();
    let mut v: Vec<f64> = kappa.iter().map(|&k| grip.corner_speed(k)).collect();
    if n == 0 {
        return v;
    }
    // Two rounds around the ring settle the wrap at the line.
    for _ in 0..2 {
        for i in 0..2 * n {
            let (a, b) = (i % n, (i + 1) % n);
            let u = v[a];
            let drive = (grip.power / u.max(1.0)).min(grip.spare_grip(u, kappa[a]));
            let acc = (drive - grip.drag * u * u) / grip.mass;
            let reach = (u * u + 2.0 * acc * ds[a]).max(0.0).sqrt();
            v[b] = v[b].min(reach);
        }
        for i in (0..2 * n).rev() {
            let (a, b) = (i % n, (i + 1) % n);
            let u = v[b];
            let dec = (grip.spare_grip(u, kappa[b]) + grip.drag * u * u) / grip.mass;
            let reach = (u * u + 2.0 * dec * ds[a]).sqrt();
            v[a] = v[a].min(reach);
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_speed_at_r100_is_near_the_torcs_limit() {
        // TORCS held 180.6 km/h on e-track-5's r = 100 m turns at the limit.
        let v = GripModel::trb1(1.2).corner_speed(0.01) * 3.6;
        assert!((170.0..200.0).contains(&v), "{v} km/h");
    }

    #[test]
    fn braking_before_a_hairpin_starts_early_enough() {
        // 1000 m straight, then a tight curve: the speed must fall towards the curve
        // no faster than the braking capability.
        let n = 600;
        let mut kappa = vec![0.0; n];
        for k in kappa.iter_mut().skip(500).take(50) {
            *k = 1.0 / 30.0;
        }
        let ds = vec![2.0; n];
        let grip = GripModel::trb1(1.0);
        let v = speed_profile(&kappa, &ds, &grip);
        let v_corner = grip.corner_speed(1.0 / 30.0);
        assert!((v[520] - v_corner).abs() < 1e-9);
        assert!(v[300] > 1.5 * v_corner);
        for i in 400..500 {
            let dec = (v[i] * v[i] - v[i + 1] * v[i + 1]) / (2.0 * ds[i]);
            assert!(dec <= 4.0 * G, "{dec} at {i}");
        }
    }
}
