//! `tanh` in f64 without a libm call, so a network's nodes evaluate inline.
//!
//! libm's `tanh` (glibc: fdlibm's `expm1` path) is an opaque call of about 7 ns that the
//! compiler cannot overlap with the next node's sums; it was two thirds of a 12→2
//! activation. This is Cephes' `tanh`: a rational approximation below |x| = 0.625 and
//! `1 − 2/(eˣ·eˣ + 1)` above, with `exp` computed here too. Its error is within 2 ulp of
//! libm's result (test `within_two_ulp_of_libm`), and being plain Rust arithmetic it gives
//! the same bits on every platform, which libm does not promise.

/// Cephes `tanh.c` coefficients for |x| < 0.625: `tanh x = x + x·x²·P(x²)/Q(x²)`.
const P: [f64; 3] = [
    -9.643_991_794_250_523e-1,
    -9.928_772_310_019_186e1,
    -1.614_687_684_417_084_5e3,
];
/// `Q(s) = s³ + Q[0]·s² + Q[1]·s + Q[2]`.
const Q: [f64; 3] = [
    1.128_116_784_916_329_3e2,
    2.235_488_390_601_004_6e3,
    4.844_063_053_251_255e3,
];

/// Above this |x|, `tanh x` rounds to ±1 in f64 (1 − tanh x < 2⁻⁵⁴ from x ≈ 19.06).
const SATURATED: f64 = 19.5;

/// The hyperbolic tangent of `x`; NaN for NaN.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let t = if a < 0.625 {
        let s = a * a;
        let p = (P[0] * s + P[1]) * s + P[2];
        let q = ((s + Q[0]) * s + Q[1]) * s + Q[2];
        a + a * s * (p / q)
    } else if a < SATURATED {
        1.0 - 2.0 / (exp_2x(a) + 1.0)
    } else if a.is_nan() {
        return x;
    } else {
        1.0
    };
    t.copysign(x)
}

/// `e²ˣ` for `0 ≤ x ≤ SATURATED`: `2x = k·ln 2 + r` with |r| ≤ ln 2 / 2, `eʳ` by its Taylor
/// series to the 13th power (truncation below 10⁻¹⁷ relative), then scaled by `2ᵏ`.
#[inline]
fn exp_2x(x: f64) -> f64 {
    let y = 2.0 * x;
    // Cody–Waite split of ln 2 (fdlibm's 0x3FE62E42FEE00000 and 0x3DEA39EF35793C76):
    // `k · LN2_HI` is exact for |k| < 2¹¹.
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // Round to nearest by adding and removing 1.5·2⁵² (`f64::round` is a libm call on
    // baseline x86-64, which has no rounding instruction).
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let k = (x * (2.0 * std::f64::consts::LOG2_E) + SHIFT) - SHIFT;
    let r = (y - k * LN2_HI) - k * LN2_LO;
    // Estrin's scheme: short dependency chains, so independent nodes overlap.
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let c = |n: usize| INV_FACTORIAL[n];
    let p01 = 1.0 + r;
    let p23 = c(2) + c(3) * r;
    let p45 = c(4) + c(5) * r;
    let p67 = c(6) + c(7) * r;
    let p89 = c(8) + c(9) * r;
    let p1011 = c(10) + c(11) * r;
    let p1213 = c(12) + c(13) * r;
    let p0_3 = p01 + p23 * r2;
    let p4_7 = p45 + p67 * r2;
    let p8_11 = p89 + p1011 * r2;
    let p0_7 = p0_3 + p4_7 * r4;
    let p8_13 = p8_11 + p1213 * r4;
    let e = p0_7 + p8_13 * r8;
    // 2ᵏ for 0 ≤ k ≤ 57, built from its exponent bits.
    e * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// `1/n!` for n = 0..=13, computed at compile time.
const INV_FACTORIAL: [f64; 14] = {
    let mut t = [1.0; 14];
    let mut factorial = 1.0;
    let mut n = 1;
    while n < 14 {
        factorial *= n as f64;
        t[n] = 1.0 / factorial;
        n += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite f64 of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let bits = x.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn within_two_ulp_of_libm() {
        let mut worst = (0, 0.0);
        // Dense over the range where tanh is not ±1, plus tiny and huge magnitudes.
        let dense = (0..2_000_000).map(|i| -21.0 + 42.0 * i as f64 / 2_000_000.0);
        let tiny = (0..2000).map(|i| 1e-300 * 1.4f64.powi(i));
        for x in dense
            .chain(tiny)
            .chain([0.625, 0.624_999_999, SATURATED, 60.0, 1e300])
        {
            for x in [x, -x] {
                let d = ulps(tanh(x), x.tanh());
                if d > worst.0 {
                    worst = (d, x);
                }
            }
        }
        assert!(worst.0 <= 2, "{} ulp at x = {:e}", worst.0, worst.1);
    }

    #[test]
    fn odd_saturating_and_nan() {
        assert_eq!(tanh(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(tanh(60.0), 1.0);
        assert_eq!(tanh(-60.0), -1.0);
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(1e-310), 1e-310);
        assert!(tanh(f64::NAN).is_nan());
        for x in [0.1, 0.7, 3.0, 12.0] {
            assert_eq!(tanh(-x), -tanh(x));
        }
    }
}
