//! How the real server reads one number: C++ `std::istringstream >> value`
//! (libstdc++, "C" locale, C++11 rules), reproduced without allocation.
//!
//! The stream skips C whitespace, then takes the longest prefix that looks
//! like a number (`[+-]digits[.digits][e[+-]digits]` for reals, `[+-]digits`
//! for integers) and converts it. A prefix that does not convert
//! (`abc`, `-`, `1e`) gives 0 and fails; a real beyond `float` range gives
//! ±`FLT_MAX` and fails; an integer beyond `int` range gives `INT_MAX`/`INT_MIN`
//! and fails. Text after the prefix is left for the next read.

/// One extraction: the value stored, whether the stream is still good, and
/// how many bytes were consumed (whitespace included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extracted<T> {
    pub value: T,
    pub ok: bool,
    pub consumed: usize,
}

/// `isspace` in the "C" locale: space, \t, \n, \v, \f, \r.
pub(crate) fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

fn skip_space(s: &[u8]) -> usize {
    s.iter().take_while(|&&b| is_c_space(b)).count()
}

/// `stream >> float_value`.
///
/// At end of input the real stream leaves the variable untouched (in
/// `CarControl` that is an uninitialised member); we report 0.
pub(crate) fn extract_f32(s: &[u8]) -> Extracted<f32> {
    let start = skip_space(s);
    let mut i = start;
    if matches!(s.get(i), Some(b'+' | b'-')) {
        i += 1;
    }
    let mut mantissa_digits = false;
    let mut seen_point = false;
    while let Some(&c) = s.get(i) {
        if c.is_ascii_digit() {
            mantissa_digits = true;
        } else if c == b'.' && !seen_point {
            seen_point = true;
        } else {
            break;
        }
        i += 1;
    }
    // libstdc++ takes an exponent marker only after a mantissa digit, and
    // the sign only right after the marker.
    if mantissa_digits && matches!(s.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(s.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        while s.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
    }
    let converted = std::str::from_utf8(&s[start..i])
        .ok()
        .and_then(|t| t.parse::<f32>().ok());
    let (value, ok) = match converted {
        None => (0.0, false),
        Some(v) if v == f32::INFINITY => (f32::MAX, false),
        Some(v) if v == f32::NEG_INFINITY => (f32::MIN, false),
        Some(v) => (v, true),
    };
    Extracted {
        value,
        ok,
        consumed: i,
    }
}

/// `stream >> int_value` (decimal).
pub(crate) fn extract_int(s: &[u8]) -> Extracted<i32> {
    let mut i = skip_space(s);
    let negative = match s.get(i) {
        Some(b'-') => {
            i += 1;
            true
        }
        Some(b'+') => {
            i += 1;
            false
        }
        _ => false,
    };
    let digits_start = i;
    let mut magnitude: i64 = 0;
    while let Some(&c) = s.get(i) {
        if !c.is_ascii_digit() {
            break;
        }
        magnitude = (magnitude * 10 + i64::from(c - b'0')).min(i64::from(u32::MAX));
        i += 1;
    }
    if i == digits_start {
        return Extracted {
            value: 0,
            ok: false,
            consumed: i,
        };
    }
    let signed = if negative { -magnitude } else { magnitude };
    let (value, ok) = match i32::try_from(signed) {
        Ok(v) => (v, true),
        Err(_) if negative => (i32::MIN, false),
        Err(_) => (i32::MAX, false),
    };
    Extracted {
        value,
        ok,
        consumed: i,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(s: &str) -> (f32, bool, usize) {
        let e = extract_f32(s.as_bytes());
        (e.value, e.ok, e.consumed)
    }

    fn i(s: &str) -> (i32, bool, usize) {
        let e = extract_int(s.as_bytes());
        (e.value, e.ok, e.consumed)
    }

    #[test]
    fn reals_follow_libstdcpp() {
        assert_eq!(f(" 0.5"), (0.5, true, 4));
        assert_eq!(f("abc"), (0.0, false, 0));
        assert_eq!(f("1abc"), (1.0, true, 1));
        assert_eq!(f("-"), (0.0, false, 1));
        assert_eq!(f("1e"), (0.0, false, 2));
        assert_eq!(f("1e5x"), (100000.0, true, 3));
        assert_eq!(f("+.5"), (0.5, true, 3));
        assert_eq!(f("5."), (5.0, true, 2));
        assert_eq!(f("1.2.3"), (1.2, true, 3));
        assert_eq!(f("0x10"), (0.0, true, 1));
        assert_eq!(f("inf"), (0.0, false, 0));
        assert_eq!(f("1e39"), (f32::MAX, false, 4));
        assert_eq!(f("-1e39"), (f32::MIN, false, 5));
        assert_eq!(f(""), (0.0, false, 0));
        assert_eq!(f("\t\x0b 7"), (7.0, true, 4));
    }

    #[test]
    fn integers_follow_libstdcpp() {
        assert_eq!(i("3"), (3, true, 1));
        assert_eq!(i(" -1"), (-1, true, 3));
        assert_eq!(i("2.7"), (2, true, 1));
        assert_eq!(i("x"), (0, false, 0));
        assert_eq!(i("+-3"), (0, false, 1));
        assert_eq!(i("99999999999"), (i32::MAX, false, 11));
        assert_eq!(i("-99999999999"), (i32::MIN, false, 12));
    }
}
