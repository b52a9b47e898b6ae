//! TORCS unit strings (`unit="deg"`, `"ft"`, `"%"`, `"km/h"` ...) to SI factors.
//!
//! Same rules as TORCS's parameter reader: a compound unit is split at `.`
//! (multiply), `/` (everything after divides) and the digit `2` (square the
//! previous factor); unknown units count as 1.

/// The factor that turns a value written in `unit` into SI.
pub fn si_factor(unit: &str) -> f64 {
    let mut factor = 1.0;
    let mut dividing = false;
    let mut token = String::new();
    let mut last = 1.0;
    let flush = |token: &mut String, factor: &mut f64, dividing: bool, last: &mut f64| {
        if !token.is_empty() {
            let f = unit_factor(token);
            *last = f;
            if dividing {
                *factor /= f;
            } else {
                *factor *= f;
            }
            token.clear();
        }
    };
    for c in unit.trim().chars() {
        match c {
            '.' => flush(&mut token, &mut factor, dividing, &mut last),
            '/' => {
                flush(&mut token, &mut factor, dividing, &mut last);
                dividing = true;
            }
            '2' => {
                flush(&mut token, &mut factor, dividing, &mut last);
                // square: apply the last factor once more
                if dividing {
                    factor /= last;
                } else {
                    factor *= last;
                }
            }
            _ => token.push(c),
        }
    }
    flush(&mut token, &mut factor, dividing, &mut last);
    factor
}

fn unit_factor(u: &str) -> f64 {
    match u {
        "m" | "s" | "kg" | "N" | "rad" | "Pa" => 1.0,
        "ft" | "feet" => 0.304_8,
        "deg" => std::f64::consts::PI / 180.0,
        "h" | "hour" | "hours" => 3_600.0,
        "day" | "days" => 86_400.0,
        "km" => 1_000.0,
        "mm" => 0.001,
        "cm" => 0.01,
        "in" | "inch" | "inches" => 0.025_4,
        "lbs" | "lb" => 0.453_59,
        "lbf" => 4.448_2,
        "slug" | "slugs" => 14.59484,
        "kPa" => 1_000.0,
        "MPa" => 1_000_000.0,
        "psi" => 6_894.76,
        "rpm" | "RPM" => 0.104_719_755,
        "percent" | "%" => 0.01,
        "mph" => 0.447_04,
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::si_factor;

    #[test]
    fn common_track_units() {
        assert!((si_factor("deg") - std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert_eq!(si_factor("%"), 0.01);
        assert_eq!(si_factor("m"), 1.0);
        assert!((si_factor("ft") - 0.3048).abs() < 1e-12);
        assert!((si_factor("km/h") - 1.0 / 3.6).abs() < 1e-12);
        assert!((si_factor("cm2") - 1e-4).abs() < 1e-15);
        assert!((si_factor("lbs/in") - 0.45359 / 0.0254).abs() < 1e-9);
        assert_eq!(si_factor("l"), 1.0);
    }
}
