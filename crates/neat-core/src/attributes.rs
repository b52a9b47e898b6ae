//! Gene attribute kinds (float, bool, choice) with neat-python's init and mutation rules.
//! The order in which these draw from the generator is part of the semantics.

use serde::{Deserialize, Serialize};

use crate::rng::NeatRng;

/// How a float attribute's initial value is drawn (`*_init_type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum InitType {
    /// `clamp(gauss(mean, stdev))`.
    Gaussian,
    /// `uniform(max(min, mean − 2·stdev), min(max, mean + 2·stdev))`.
    Uniform,
}

/// `X_init_mean`, `X_init_stdev`, `X_init_type`, `X_replace_rate`, `X_mutate_rate`,
/// `X_mutate_power`, `X_max_value`, `X_min_value` for a float attribute `X`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloatAttributeConfig {
    pub init_mean: f64,
    pub init_stdev: f64,
    pub init_type: InitType,
    pub replace_rate: f64,
    pub mutate_rate: f64,
    pub mutate_power: f64,
    pub max_value: f64,
    pub min_value: f64,
}

impl FloatAttributeConfig {
    /// Clamps into `[min_value, max_value]` the way Python's `max(min(v, hi), lo)` does.
    #[inline]
    pub fn clamp(&self, v: f64) -> f64 {
        v.min(self.max_value).max(self.min_value)
    }

    /// A fresh value from the init distribution.
    pub fn init_value(&self, rng: &mut NeatRng) -> f64 {
        match self.init_type {
            InitType::Gaussian => self.clamp(rng.gauss(self.init_mean, self.init_stdev)),
            InitType::Uniform => {
                let lo = self.min_value.max(self.init_mean - 2.0 * self.init_stdev);
                let hi = self.max_value.min(self.init_mean + 2.0 * self.init_stdev);
                rng.uniform_range(lo, hi)
            }
        }
    }

    /// One uniform draw `r`: `r < mutate_rate` perturbs by `gauss(0, mutate_power)`,
    /// `r < mutate_rate + replace_rate` re-draws, otherwise the value stays.
    #[inline]
    pub fn mutate_value(&self, v: f64, rng: &mut NeatRng) -> f64 {
        let r = rng.uniform();
        if r < self.mutate_rate {
            self.clamp(v + rng.gauss(0.0, self.mutate_power))
        } else if r < self.replace_rate + self.mutate_rate {
            self.init_value(rng)
        } else {
            v
        }
    }
}

/// `enabled_default`, `enabled_mutate_rate`, `enabled_rate_to_true_add`,
/// `enabled_rate_to_false_add`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoolAttributeConfig {
    /// `None` means `random` / `none`: a 50/50 draw.
    pub default: Option<bool>,
    pub mutate_rate: f64,
    pub rate_to_true_add: f64,
    pub rate_to_false_add: f64,
}

impl BoolAttributeConfig {
    /// The initial value (draws only when the default is random).
    pub fn init_value(&self, rng: &mut NeatRng) -> bool {
        match self.default {
            Some(v) => v,
            None => rng.uniform() < 0.5,
        }
    }

    /// With probability `p` (the mutate rate plus the matching add rate) the value is
    /// re-drawn 50/50, so it actually flips with probability `p/2`, as neat-python.
    #[inline]
    pub fn mutate_value(&self, v: bool, rng: &mut NeatRng) -> bool {
        let p = self.mutate_rate
            + if v {
                self.rate_to_false_add
            } else {
                self.rate_to_true_add
            };
        if p > 0.0 && rng.uniform() < p {
            rng.uniform() < 0.5
        } else {
            v
        }
    }
}

/// `X_default`, `X_options`, `X_mutate_rate` for a choice (string) attribute such as
/// `activation` or `aggregation`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChoiceAttributeConfig<T> {
    /// `None` means `random` / `none`: a uniform choice from `options`.
    pub default: Option<T>,
    pub options: Vec<T>,
    pub mutate_rate: f64,
}

impl<T: Copy> ChoiceAttributeConfig<T> {
    /// The initial value (draws only when the default is random).
    pub fn init_value(&self, rng: &mut NeatRng) -> T {
        match self.default {
            Some(v) => v,
            None => self.options[rng.below(self.options.len())],
        }
    }

    /// With probability `mutate_rate` a uniform choice from the options (maybe the same).
    #[inline]
    pub fn mutate_value(&self, v: T, rng: &mut NeatRng) -> T {
        if self.mutate_rate > 0.0 && rng.uniform() < self.mutate_rate {
            self.options[rng.below(self.options.len())]
        } else {
            v
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn float_cfg() -> FloatAttributeConfig {
        FloatAttributeConfig {
            init_mean: 0.0,
            init_stdev: 1.0,
            init_type: InitType::Gaussian,
            replace_rate: 0.0,
            mutate_rate: 0.0,
            mutate_power: 0.5,
            max_value: 2.0,
            min_value: -2.0,
        }
    }

    #[test]
    fn init_is_clamped_and_uniform_stays_in_window() {
        let mut rng = NeatRng::seed_from_u64(0);
        let mut c = float_cfg();
        c.init_stdev = 100.0;
        for _ in 0..200 {
            let v = c.init_value(&mut rng);
            assert!((-2.0..=2.0).contains(&v));
        }
        c.init_type = InitType::Uniform;
        c.init_mean = 1.0;
        c.init_stdev = 0.25;
        for _ in 0..200 {
            let v = c.init_value(&mut rng);
            assert!((0.5..1.5).contains(&v), "{v}");
        }
    }

    #[test]
    fn mutation_rates_select_the_branch() {
        let mut rng = NeatRng::seed_from_u64(1);
        let mut c = float_cfg();
        // Neither rate: unchanged, but one draw consumed.
        let before = rng.clone();
        assert_eq!(c.mutate_value(0.3, &mut rng), 0.3);
        assert_ne!(before, rng);
        // Always mutate, with clamping.
        c.mutate_rate = 1.0;
        c.mutate_power = 1000.0;
        for _ in 0..50 {
            let v = c.mutate_value(0.3, &mut rng);
            assert!(v == 2.0 || v == -2.0 || (-2.0..=2.0).contains(&v));
        }
        // Always replace: init draws with stdev 0 give the mean.
        c.mutate_rate = 0.0;
        c.replace_rate = 1.0;
        c.init_stdev = 0.0;
        c.init_mean = 1.25;
        assert_eq!(c.mutate_value(0.3, &mut rng), 1.25);
    }

    #[test]
    fn bool_flip_probability_is_half_the_rate() {
        let mut rng = NeatRng::seed_from_u64(2);
        let c = BoolAttributeConfig {
            default: Some(true),
            mutate_rate: 0.2,
            rate_to_true_add: 0.0,
            rate_to_false_add: 0.0,
        };
        let n = 40_000;
        let flips = (0..n).filter(|_| !c.mutate_value(true, &mut rng)).count();
        let p = flips as f64 / n as f64;
        assert!((p - 0.1).abs() < 0.01, "{p}");
        let never = BoolAttributeConfig {
            mutate_rate: 0.0,
            ..c
        };
        let before = rng.clone();
        assert!(never.mutate_value(true, &mut rng));
        assert_eq!(before, rng, "no draw when the rate is 0");
    }

    #[test]
    fn choice_default_and_random() {
        let mut rng = NeatRng::seed_from_u64(3);
        let c = ChoiceAttributeConfig {
            default: None,
            options: vec![1, 2, 3],
            mutate_rate: 0.0,
        };
        let seen: std::collections::BTreeSet<i32> =
            (0..100).map(|_| c.init_value(&mut rng)).collect();
        assert_eq!(seen.len(), 3);
        let fixed = ChoiceAttributeConfig {
            default: Some(7),
            ..c
        };
        assert_eq!(fixed.init_value(&mut rng), 7);
        assert_eq!(fixed.mutate_value(7, &mut rng), 7);
    }
}
