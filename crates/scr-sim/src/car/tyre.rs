//! TORCS's magic-formula tyre law (`wheel.cpp` : SimWheelUpdateForce,
//! torcs-semantics §3.4).
//!
//! One combined slip `s = √(s_x² + s_y²)` drives one force magnitude,
//! `F̂(ŝ) = sin(C·atan(B·ŝ·(1−E) + E·atan(B·ŝ)))·(1 + k_skid·ŝ)` with
//! `ŝ = min(s, 1.5)`, which keeps rising with slip: a locked wheel grips
//! harder than one at the magic-formula peak. The load sensitivity scales µ
//! from 1.6× at no load down towards 0.8× at high load.

/// Largest combined slip the law looks at (simuv2 clamps at 1.5).
pub const MAX_SLIP: f64 = 1.5;

/// Intervals of the F̂ lookup table over `[0, MAX_SLIP]`.
const TABLE_INTERVALS: usize = 1024;

/// The tyre law of one car: magic-formula coefficients, skid factor, load
/// sensitivity, and a lookup table of F̂ (two `atan` and a `sin` per wheel and
/// step are the hot spot of the model; linear interpolation between 1025
/// points is within 1e-4 of the closed form, 0.02 % of the force).
#[derive(Clone, PartialEq)]
pub struct TyreLaw {
    /// Magic-formula B = stiffness / C.
    pub b: f64,
    /// Magic-formula C = 2 − (2/π)·asin(dynamic friction).
    pub c: f64,
    /// Magic-formula E (elasticity factor).
    pub e: f64,
    /// Skid factor k_skid (skill level: semi-pro 0.30).
    pub skid: f64,
    /// Load factor at high load (`load factor min`).
    pub load_factor_min: f64,
    /// Load factor at zero load (`load factor max`).
    pub load_factor_max: f64,
    /// `ln((1 − lfMin)/(lfMax − lfMin))`: the load factor is 1 at the operating load.
    pub load_exponent: f64,
    table: Vec<f64>,
}

impl std::fmt::Debug for TyreLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TyreLaw")
            .field("b", &self.b)
            .field("c", &self.c)
            .field("e", &self.e)
            .field("skid", &self.skid)
            .field("load_factor_min", &self.load_factor_min)
            .field("load_factor_max", &self.load_factor_max)
            .finish_non_exhaustive()
    }
}

impl TyreLaw {
    /// Builds the law from the car-file values as simuv2 does in SimWheelConfig:
    /// `stiffness` (Ca), `dynamic_friction` (RFactor), `elasticity` (EFactor),
    /// the skill-level `skid` factor and the load-factor range.
    pub fn new(
        stiffness: f64,
        dynamic_friction: f64,
        elasticity: f64,
        skid: f64,
        load_factor_min: f64,
        load_factor_max: f64,
    ) -> Self {
        let c = 2.0 - std::f64::consts::FRAC_2_PI * dynamic_friction.asin();
        let mut law = Self {
            b: stiffness / c,
            c,
            e: elasticity,
            skid,
            load_factor_min,
            load_factor_max,
            load_exponent: ((1.0 - load_factor_min) / (load_factor_max - load_factor_min)).ln(),
            table: Vec::new(),
        };
        law.table = (0..=TABLE_INTERVALS)
            .map(|i| law.magic(MAX_SLIP * i as f64 / TABLE_INTERVALS as f64))
            .collect();
        law
    }

    /// F̂ in closed form, for `s` in `[0, MAX_SLIP]`.
    pub fn magic(&self, s: f64) -> f64 {
        let bs = self.b * s;
        (self.c * (bs * (1.0 - self.e) + self.e * bs.atan()).atan()).sin() * (1.0 + self.skid * s)
    }

    /// F̂ of a combined slip (clamped to `MAX_SLIP`), from the table.
    #[inline]
    pub fn normalised_force(&self, slip: f64) -> f64 {
        let pos = slip.clamp(0.0, MAX_SLIP) * (TABLE_INTERVALS as f64 / MAX_SLIP);
        // `pos` is in [0, TABLE_INTERVALS] or NaN, where the cast through
        // i64 gives what `pos as usize` gives (NaN: 0) with a shorter
        // conversion than the unsigned one.
        let i = (pos as i64 as usize).min(TABLE_INTERVALS - 1);
        let frac = pos - i as f64;
        let (a, b) = (self.table[i], self.table[i + 1]);
        a + (b - a) * frac
    }

    /// Load-sensitivity factor µ_eff/µ at wheel load `fz` for operating load `op`.
    #[inline]
    pub fn load_factor(&self, fz: f64, op: f64) -> f64 {
        self.load_factor_min
            + (self.load_factor_max - self.load_factor_min) * (self.load_exponent * fz / op).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trb1() -> TyreLaw {
        TyreLaw::new(20.0, 0.80, 0.7, 0.30, 0.8, 1.6)
    }

    #[test]
    fn table_index_through_i64_is_the_unsigned_cast_bit_for_bit() {
        let t = trb1();
        // The lookup as it was written with `pos as usize`.
        let full = |slip: f64| {
            let pos = slip.clamp(0.0, MAX_SLIP) * (TABLE_INTERVALS as f64 / MAX_SLIP);
            let i = (pos as usize).min(TABLE_INTERVALS - 1);
            let frac = pos - i as f64;
            let (a, b) = (t.table[i], t.table[i + 1]);
            a + (b - a) * frac
        };
        let mut slips = vec![0.0, -0.0, -1.0, MAX_SLIP, 2.0 * MAX_SLIP, 1e300, -1e300];
        slips.extend([
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
        ]);
        for k in 0..=200_000 {
            slips.push(k as f64 * 1.1e-5);
        }
        for i in 0..=TABLE_INTERVALS {
            let at = MAX_SLIP * i as f64 / TABLE_INTERVALS as f64;
            slips.extend([at, at.next_up(), at.next_down()]);
        }
        for s in slips {
            assert_eq!(t.normalised_force(s).to_bits(), full(s).to_bits(), "{s:e}");
        }
    }

    #[test]
    fn coefficients_match_semantics() {
        let t = trb1();
        assert!((t.c - 1.40967).abs() < 1e-5);
        assert!((t.b - 14.1878).abs() < 1e-3);
        assert!((t.load_exponent + 1.3863).abs() < 1e-4);
    }

    #[test]
    fn force_curve_matches_the_semantics_table_and_keeps_rising() {
        let t = trb1();
        let table = [
            (0.02, 0.376),
            (0.05, 0.733),
            (0.10, 0.949),
            (0.15, 1.021),
            (0.20, 1.055),
            (0.26, 1.078),
            (0.40, 1.109),
            (0.60, 1.141),
            (1.00, 1.207),
            (1.50, 1.302),
        ];
        for (s, f) in table {
            let got = t.normalised_force(s);
            assert!((got - f).abs() < 2e-3, "F({s}) = {got}, want {f}");
        }
        let mut last = 0.0;
        for i in 1..=300 {
            let f = t.normalised_force(i as f64 * 0.005);
            assert!(f > last, "F̂ fell at s = {}", i as f64 * 0.005);
            last = f;
        }
        assert_eq!(t.normalised_force(5.0), t.normalised_force(MAX_SLIP));
    }

    #[test]
    fn table_is_close_to_the_closed_form() {
        let t = trb1();
        for i in 0..10_000 {
            let s = MAX_SLIP * i as f64 / 10_000.0;
            assert!((t.normalised_force(s) - t.magic(s)).abs() < 1e-4, "s = {s}");
        }
    }

    #[test]
    fn load_factor_is_one_at_operating_load() {
        let t = trb1();
        assert!((t.load_factor(0.0, 3000.0) - 1.6).abs() < 1e-12);
        assert!((t.load_factor(3000.0, 3000.0) - 1.0).abs() < 1e-12);
        assert!((t.load_factor(2932.2, 3518.6) - 1.052).abs() < 1e-3);
        assert!(t.load_factor(1e6, 3000.0) >= 0.8);
    }
}
