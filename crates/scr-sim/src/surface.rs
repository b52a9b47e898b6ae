//! The seam between the track and the car: what a tyre touches.

/// The ground under one contact point, as TORCS's `tTrackSurface` and
/// `RtTrackHeightL` give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Coulomb friction coefficient µ of the surface (TORCS `friction`).
    pub friction: f64,
    /// Rolling resistance coefficient (TORCS `rollingResistance`).
    pub rolling_resistance: f64,
    /// Height of the ground at that point, metres, roughness included
    /// (what `RtTrackHeightL` returns: the slope force reads it).
    pub height: f64,
    /// The share of `height` that is surface roughness, metres (0 on a
    /// smooth surface): the suspension feels it as a bump, the body does not
    /// follow it.
    pub roughness: f64,
}

/// Anything the car can drive on: the track, or an endless flat test ground.
pub trait Ground {
    /// The surface at world position `(x, y)` in metres.
    fn surface_at(&self, x: f64, y: f64) -> Surface;
}

/// An endless flat plane of one surface: the ground of the fidelity tests
/// (launch, braking, coast-down and steady cornering need no track).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatGround(pub Surface);

impl Ground for FlatGround {
    fn surface_at(&self, _x: f64, _y: f64) -> Surface {
        self.0
    }
}

/// TORCS's surface roughness (`rttrack.cpp` : RtTrackHeightL): the road
/// height gains `kRoughness·sin(kRoughWaveLen·tr)·sin(kRoughWaveLen·lg)`,
/// with `kRoughness = roughness/2` and `kRoughWaveLen = 2π/wavelength` as
/// `track4.cpp` stores them, `tr` the distance from the right edge of the
/// segment the point lies on and `lg` the metres from that segment's start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roughness {
    /// Half the file's `roughness`, m (TORCS `kRoughness`).
    pub amplitude: f64,
    /// `2π / roughness wavelength`, rad/m (TORCS `kRoughWaveLen`).
    pub wave_number: f64,
}

impl Roughness {
    /// From a track file's `roughness` (m) and `roughness wavelength` (m).
    /// A wavelength that is not positive gives a smooth surface.
    pub fn from_file(roughness: f64, wavelength: f64) -> Self {
        let positive_wavelength = wavelength > 0.0 && wavelength.is_finite();
        if roughness == 0.0 || !roughness.is_finite() || !positive_wavelength {
            return Self::SMOOTH;
        }
        Self {
            amplitude: roughness / 2.0,
            wave_number: std::f64::consts::TAU / wavelength,
        }
    }

    /// No roughness at all.
    pub const SMOOTH: Self = Self {
        amplitude: 0.0,
        wave_number: 0.0,
    };

    /// Whether the surface is smooth (no height offset anywhere).
    #[inline]
    pub fn is_smooth(&self) -> bool {
        self.amplitude == 0.0
    }

    /// The height offset at `tr` metres from the segment's right edge and
    /// `lg` metres from its start.
    #[inline]
    pub fn height(&self, tr: f64, lg: f64) -> f64 {
        if self.is_smooth() {
            return 0.0;
        }
        let [s_tr, s_lg] = sine_pair([self.wave_number * tr, self.wave_number * lg]);
        self.amplitude * s_tr * s_lg
    }
}

/// The Taylor coefficients of `sin r / r − 1` in r², from r³ to r¹³.
const SINE_TAYLOR: [f64; 6] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
];

/// `sin x` to about 1e-9 absolute for any finite `x`, without the library
/// call: the physics asks for ten per 2 ms step on a rough surface (two per
/// wheel, and the body's pitch and roll), where `f64::sin` would cost a
/// third of the step. (On an amplitude of at most a
/// few centimetres the error is below a micrometre.) Deterministic: plain
/// arithmetic, the same on every machine.
///
/// The physics runs it as [`sine_pair`]; this scalar form is its reference.
#[cfg(test)]
pub(crate) fn sine(x: f64) -> f64 {
    use std::f64::consts::{FRAC_1_PI, PI};
    // x = k·π + r with r in [−π/2, π/2]; sin x = (−1)^k · sin r. The
    // nearest k by a truncating cast (no libm `round` call).
    let y = x * FRAC_1_PI;
    let k = (y + 0.5f64.copysign(y)) as i64;
    let r = x - k as f64 * PI;
    let r2 = r * r;
    // Taylor series to r¹³ in Horner form: error below (π/2)¹⁵/15! ≈ 6e-10.
    const C: [f64; 6] = SINE_TAYLOR;
    let p = C[0] + r2 * (C[1] + r2 * (C[2] + r2 * (C[3] + r2 * (C[4] + r2 * C[5]))));
    let s = r + r * r2 * p;
    // `-s` for odd k, without a branch: negation flips the sign bit and
    // nothing else.
    f64::from_bits(s.to_bits() ^ ((k as u64 & 1) << 63))
}

/// [`sine`] of two arguments: the same operations, in the same order, on
/// each lane, so each result is `sine`'s bit for bit. Written lane by lane,
/// the two chains compile to fewer instructions than two scalar calls
/// (callgrind: about 150 per tick fewer on e-track-2's rough asphalt).
#[inline(always)]
pub(crate) fn sine_pair(x: [f64; 2]) -> [f64; 2] {
    use std::f64::consts::{FRAC_1_PI, PI};
    const C: [f64; 6] = SINE_TAYLOR;
    let lanes = |f: &dyn Fn(usize) -> f64| [f(0), f(1)];
    let y = lanes(&|i| x[i] * FRAC_1_PI);
    let k = [
        (y[0] + 0.5f64.copysign(y[0])) as i64,
        (y[1] + 0.5f64.copysign(y[1])) as i64,
    ];
    let r = lanes(&|i| x[i] - k[i] as f64 * PI);
    let r2 = lanes(&|i| r[i] * r[i]);
    let p = lanes(&|i| C[4] + r2[i] * C[5]);
    let p = lanes(&|i| C[3] + r2[i] * p[i]);
    let p = lanes(&|i| C[2] + r2[i] * p[i]);
    let p = lanes(&|i| C[1] + r2[i] * p[i]);
    let p = lanes(&|i| C[0] + r2[i] * p[i]);
    let s = lanes(&|i| r[i] + r[i] * r2[i] * p[i]);
    lanes(&|i| f64::from_bits(s[i].to_bits() ^ ((k[i] as u64 & 1) << 63)))
}

/// An endless plane of one surface with TORCS's roughness, its "segment"
/// starting at the origin and running along +x with its right edge on the
/// x axis (`lg = x`, `tr = y`): the ground of the off-road tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoughGround {
    /// Friction and rolling resistance (its `height` is the plane's height).
    pub surface: Surface,
    /// The roughness on top of it.
    pub roughness: Roughness,
}

impl Ground for RoughGround {
    fn surface_at(&self, x: f64, y: f64) -> Surface {
        let bump = self.roughness.height(y, x);
        Surface {
            height: self.surface.height + bump,
            roughness: bump,
            ..self.surface
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Roughness, sine, sine_pair};

    #[test]
    fn the_sine_pair_is_the_scalar_sine_bit_for_bit() {
        let mut xs = vec![
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e9,
            -1e9,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for i in -200_000..200_000 {
            xs.push(i as f64 * 0.0123);
            xs.push(i as f64 * 1.7e-7);
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        for k in -50..50 {
            let c = k as f64 * half_pi;
            xs.extend([c, c.next_up(), c.next_down()]);
        }
        for pair in xs.chunks(2) {
            let (a, b) = (pair[0], *pair.get(1).unwrap_or(&0.3));
            let [sa, sb] = sine_pair([a, b]);
            for (got, want, x) in [(sa, sine(a), a), (sb, sine(b), b)] {
                let same = got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan());
                assert!(same, "x = {x:e}: {got:e} vs {want:e}");
            }
        }
    }

    #[test]
    fn the_fast_sine_is_within_1e_9_of_the_library_one() {
        for i in -200_000..200_000 {
            let x = i as f64 * 0.0123;
            assert!((sine(x) - x.sin()).abs() < 1e-9, "x = {x}");
        }
    }

    #[test]
    fn roughness_halves_the_file_value_and_follows_the_wavelength() {
        let r = Roughness::from_file(0.01, 0.5);
        assert_eq!(r.amplitude, 0.005);
        // Peaks at a quarter wavelength in both directions.
        assert!((r.height(0.125, 0.125) - 0.005).abs() < 1e-9);
        assert!((r.height(0.125, 0.375) + 0.005).abs() < 1e-9);
        assert!(r.height(0.0, 0.3).abs() < 1e-12);
        assert!(Roughness::from_file(0.0, 0.5).is_smooth());
        assert!(Roughness::from_file(0.01, 0.0).is_smooth());
        assert_eq!(Roughness::SMOOTH.height(1.0, 2.0), 0.0);
    }
}
