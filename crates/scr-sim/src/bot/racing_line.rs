//! A racing line: lateral offsets from the centre line that minimise the summed
//! squared curvature within the track width, found by multi-resolution
//! Gauss–Seidel on the discrete second differences (the idea behind K1999-style
//! TORCS robots, in its simplest form).

/// A closed centre line sampled at equal arc length, with the room on each side.
#[derive(Debug, Clone, PartialEq)]
pub struct Centreline {
    /// Sample positions, metres.
    pub x: Vec<f64>,
    /// Sample positions, metres.
    pub y: Vec<f64>,
    /// Unit normal pointing to the left of the driving direction.
    pub nx: Vec<f64>,
    /// Unit normal pointing to the left of the driving direction.
    pub ny: Vec<f64>,
    /// Lowest allowed offset (right side, negative), metres.
    pub min_offset: Vec<f64>,
    /// Highest allowed offset (left side, positive), metres.
    pub max_offset: Vec<f64>,
}

impl Centreline {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The point at sample `i` moved `offset` metres to the left.
    pub fn point(&self, i: usize, offset: f64) -> (f64, f64) {
        (
            self.x[i] + offset * self.nx[i],
            self.y[i] + offset * self.ny[i],
        )
    }
}

/// Offsets (left positive) minimising Σ|P(i−1) − 2P(i) + P(i+1)|² over the ring,
/// each clamped to its sample's `[min_offset, max_offset]`. The objective is
/// curvature × spacing², so it blends minimum curvature with a shorter path.
///
/// Long wavelengths converge slowly on a fine ring, so the ring is solved first
/// at every 32nd sample and refined by halving the stride down to 1.
pub fn min_curvature_offsets(line: &Centreline, sweeps_per_level: usize) -> Vec<f64> {
    let n = line.len();
    let mut offset = vec![0.0; n];
    if n < 8 {
        return offset;
    }
    let mut stride = 32;
    while n / stride < 8 {
        stride /= 2;
    }
    loop {
        let ring: Vec<usize> = (0..n / stride).map(|k| k * stride).collect();
        for _ in 0..sweeps_per_level {
            gauss_seidel_sweep(line, &ring, &mut offset);
        }
        if stride == 1 {
            break;
        }
        // Fill the samples between the ring's points by linear interpolation.
        let half = stride / 2;
        let m = ring.len();
        for k in 0..m {
            let (a, b) = (ring[k], ring[(k + 1) % m]);
            let b_pos = if k + 1 == m { n } else { b };
            let mid = a + half;
            if mid < b_pos {
                let t = half as f64 / (b_pos - a) as f64;
                let v = offset[a] + (offset[b] - offset[a]) * t;
                offset[mid % n] = v.clamp(line.min_offset[mid % n], line.max_offset[mid % n]);
            }
        }
        stride = half;
    }
    offset
}

/// One sweep over the ring's points; each takes the offset that minimises the
/// three second differences it appears in, given its neighbours.
fn gauss_seidel_sweep(line: &Centreline, ring: &[usize], offset: &mut [f64]) {
    let m = ring.len();
    let p = |k: usize, off: &[f64]| {
        let i = ring[k % m];
        line.point(i, off[i])
    };
    for (k, &i) in ring.iter().enumerate() {
        let (nx, ny) = (line.nx[i], line.ny[i]);
        let pm2 = p(k + m - 2, offset);
        let pm1 = p(k + m - 1, offset);
        let pp1 = p(k + 1, offset);
        let pp2 = p(k + 2, offset);
        let c = (line.x[i], line.y[i]);
        // Second differences with P(i) at the centre line (offset 0).
        let a_prev = (pm2.0 - 2.0 * pm1.0 + c.0, pm2.1 - 2.0 * pm1.1 + c.1);
        let a_here = (pm1.0 - 2.0 * c.0 + pp1.0, pm1.1 - 2.0 * c.1 + pp1.1);
        let a_next = (c.0 - 2.0 * pp1.0 + pp2.0, c.1 - 2.0 * pp1.1 + pp2.1);
        let dot = |a: (f64, f64)| a.0 * nx + a.1 * ny;
        // d/do Σ (A_j + c_j·o·n)² = 0 with c = (1, −2, 1), Σc² = 6.
        let best = -(dot(a_prev) - 2.0 * dot(a_here) + dot(a_next)) / 6.0;
        offset[i] = best.clamp(line.min_offset[i], line.max_offset[i]);
    }
}

/// Signed curvature (left turn positive) of the closed polyline at each vertex,
/// from the circle through it and its two neighbours.
pub fn curvature(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let (a, b) = ((i + n - 1) % n, (i + 1) % n);
            let (ux, uy) = (x[i] - x[a], y[i] - y[a]);
            let (vx, vy) = (x[b] - x[i], y[b] - y[i]);
            let (wx, wy) = (x[b] - x[a], y[b] - y[a]);
            let cross = ux * vy - uy * vx;
            let denom = (ux.hypot(uy) * vx.hypot(vy) * wx.hypot(wy)).max(1e-12);
            2.0 * cross / denom
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stadium-less test ring: a circle of radius `r`, width `2·half`.
    fn circle(r: f64, half: f64, n: usize) -> Centreline {
        let mut line = Centreline {
            x: vec![],
            y: vec![],
            nx: vec![],
            ny: vec![],
            min_offset: vec![-half; n],
            max_offset: vec![half; n],
        };
        for i in 0..n {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            line.x.push(r * a.cos());
            line.y.push(r * a.sin());
            // Counter-clockwise travel: left is towards the centre.
            line.nx.push(-a.cos());
            line.ny.push(-a.sin());
        }
        line
    }

    #[test]
    fn a_circle_is_driven_on_its_inside_edge() {
        // Second differences weigh curvature by spacing², so on a uniform circle the
        // shorter inside edge wins; it is also the faster line there (t ∝ √r).
        let line = circle(100.0, 5.0, 256);
        let off = min_curvature_offsets(&line, 200);
        for o in &off {
            assert!((o - 5.0).abs() < 1e-6, "{o}");
        }
    }

    #[test]
    fn curvature_of_a_circle_is_one_over_r() {
        let line = circle(50.0, 5.0, 360);
        let k = curvature(&line.x, &line.y);
        for v in k {
            assert!((v - 0.02).abs() < 1e-4, "{v}");
        }
    }

    #[test]
    fn a_chicane_is_straightened_within_bounds() {
        // A straight with a 4 m sideways jog: the line cuts it and stays within ±5 m.
        let n = 400;
        let mut line = Centreline {
            x: vec![],
            y: vec![],
            nx: vec![0.0; n],
            ny: vec![1.0; n],
            min_offset: vec![-5.0; n],
            max_offset: vec![5.0; n],
        };
        for i in 0..n {
            let s = i as f64 * 2.0;
            line.x.push(s);
            line.y.push(if (200.0..300.0).contains(&s) {
                4.0
            } else {
                0.0
            });
        }
        // Closing the ring adds one huge jump back; the test looks only at the jog.
        let off = min_curvature_offsets(&line, 300);
        let before: f64 = (95..155).map(|i| (line.y[i + 1] - line.y[i]).abs()).sum();
        let after: f64 = (95..155)
            .map(|i| (line.y[i + 1] + off[i + 1] - line.y[i] - off[i]).abs())
            .sum();
        assert!(after <= before + 1e-9);
        assert!(off.iter().all(|o| o.abs() <= 5.0 + 1e-12));
        let kmax_before = curvature(&line.x, &line.y)[95..155]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let y2: Vec<f64> = (0..n).map(|i| line.y[i] + off[i]).collect();
        let kmax_after = curvature(&line.x, &y2)[95..155]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            kmax_after < 0.2 * kmax_before,
            "{kmax_after} vs {kmax_before}"
        );
    }
}
