//! Node aggregation functions (how a node combines its weighted inputs), as neat-python's.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// An aggregation function known by its neat-python name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Aggregation {
    /// Left-to-right sum; 0 for no inputs.
    Sum,
    /// Product; 1 for no inputs.
    Product,
    /// Largest input; 0 for no inputs (neat-python 2.0).
    Max,
    /// Smallest input; 0 for no inputs (neat-python 2.0).
    Min,
    /// The input with the largest magnitude (first on ties); 0 for no inputs.
    MaxAbs,
    /// Median, averaging the two middle values; 0 for no inputs.
    Median,
    /// Arithmetic mean; 0 for no inputs.
    Mean,
}

impl Aggregation {
    /// Every aggregation, in neat-python's registration order.
    pub const ALL: [Aggregation; 7] = [
        Aggregation::Sum,
        Aggregation::Product,
        Aggregation::Max,
        Aggregation::Min,
        Aggregation::MaxAbs,
        Aggregation::Median,
        Aggregation::Mean,
    ];

    /// Aggregates `values`. Allocation-free except for `Median` over more than 32 inputs.
    #[inline]
    pub fn apply(self, values: impl Iterator<Item = f64> + Clone) -> f64 {
        match self {
            Aggregation::Sum => values.fold(0.0, |a, x| a + x),
            Aggregation::Product => values.fold(1.0, |a, x| a * x),
            Aggregation::Max => values.reduce(f64::max).unwrap_or(0.0),
            Aggregation::Min => values.reduce(f64::min).unwrap_or(0.0),
            Aggregation::MaxAbs => values
                .reduce(|best, x| if x.abs() > best.abs() { x } else { best })
                .unwrap_or(0.0),
            Aggregation::Mean => {
                let (sum, n) = values.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
                if n == 0 { 0.0 } else { sum / n as f64 }
            }
            Aggregation::Median => median(values),
        }
    }

    /// The neat-python name (`"sum"`, `"product"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Aggregation::Sum => "sum",
            Aggregation::Product => "product",
            Aggregation::Max => "max",
            Aggregation::Min => "min",
            Aggregation::MaxAbs => "maxabs",
            Aggregation::Median => "median",
            Aggregation::Mean => "mean",
        }
    }
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut small = [0.0f64; 32];
    let mut spill = Vec::new();
    let mut n = 0;
    for v in values {
        if n < small.len() {
            small[n] = v;
        } else {
            if spill.is_empty() {
                spill.extend_from_slice(&small);
            }
            spill.push(v);
        }
        n += 1;
    }
    let sorted: &mut [f64] = if n <= small.len() {
        &mut small[..n]
    } else {
        &mut spill
    };
    sorted.sort_by(f64::total_cmp);
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

impl fmt::Display for Aggregation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The name is not one of neat-python's aggregation functions.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown aggregation function {0:?}")]
pub struct UnknownAggregation(pub String);

impl FromStr for Aggregation {
    type Err = UnknownAggregation;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Aggregation::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| UnknownAggregation(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn agg(a: Aggregation, v: &[f64]) -> f64 {
        a.apply(v.iter().copied())
    }

    #[test]
    fn hand_computed_cases() {
        let v = [3.0, -4.0, 1.0, 2.0];
        assert_eq!(agg(Aggregation::Sum, &v), 2.0);
        assert_eq!(agg(Aggregation::Product, &v), -24.0);
        assert_eq!(agg(Aggregation::Max, &v), 3.0);
        assert_eq!(agg(Aggregation::Min, &v), -4.0);
        assert_eq!(agg(Aggregation::MaxAbs, &v), -4.0);
        assert_eq!(agg(Aggregation::MaxAbs, &[2.0, -2.0]), 2.0);
        assert_eq!(agg(Aggregation::Median, &v), 1.5);
        assert_eq!(agg(Aggregation::Median, &[5.0, 1.0, 3.0]), 3.0);
        assert_eq!(agg(Aggregation::Mean, &v), 0.5);
        let many: Vec<f64> = (0..41).map(f64::from).rev().collect();
        assert_eq!(agg(Aggregation::Median, &many), 20.0);
    }

    #[test]
    fn empty_inputs_as_neat_python_2() {
        assert_eq!(agg(Aggregation::Sum, &[]), 0.0);
        assert_eq!(agg(Aggregation::Product, &[]), 1.0);
        for a in [
            Aggregation::Max,
            Aggregation::Min,
            Aggregation::MaxAbs,
            Aggregation::Median,
            Aggregation::Mean,
        ] {
            assert_eq!(agg(a, &[]), 0.0, "{a}");
        }
    }

    #[test]
    fn names_round_trip() {
        for a in Aggregation::ALL {
            assert_eq!(a.name().parse::<Aggregation>(), Ok(a));
        }
    }
}
