//! Numbers as they appear on the SCR wire, without heap allocation.
//!
//! Writing follows C++ `std::ostream`'s default for a `float`/`double`, which
//! is `printf("%g")` with precision 6: six significant digits, correctly
//! rounded (ties to even), trailing zeros removed, exponent form when the
//! decimal exponent is below -4 or at least 6 (`-2.65566e-05`, `1e+06`),
//! `nan`/`-nan`/`inf`/`-inf` for the specials. Reading accepts exactly what
//! that writer (and a Python client's `%g`) produce, plus plain integers.

use std::fmt::Write as _;

use crate::sink::Sink;

/// The longest text [`format_float`] writes: `-2.22507e-308` is 13 bytes.
pub const MAX_FLOAT_LEN: usize = 13;

/// Formats `value` like C++ `ostream << value` (`%g`, 6 significant digits)
/// into `buf`, returning the number of bytes written.
pub fn format_float(value: f64, buf: &mut [u8; 16]) -> usize {
    let mut out = Cursor { buf, len: 0 };
    write_g6(&mut out, value);
    out.len
}

/// Appends `value` formatted like C++ `ostream << value` to `out`.
pub fn write_float(out: &mut Vec<u8>, value: f64) {
    write_g6(out, value);
}

/// A fixed 16-byte buffer that drops bytes past its end (never reached:
/// the longest output is [`MAX_FLOAT_LEN`]).
struct Cursor<'a> {
    buf: &'a mut [u8; 16],
    len: usize,
}

impl Sink for Cursor<'_> {
    fn put(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
        }
    }
}

/// Writes an integer in decimal.
pub(crate) fn write_int<S: Sink>(out: &mut S, value: i64) {
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    let negative = value < 0;
    let mut rest = value.unsigned_abs();
    loop {
        i -= 1;
        digits[i] = b'0' + (rest % 10) as u8;
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    if negative {
        out.put_byte(b'-');
    }
    out.put(&digits[i..]);
}

/// `%g` with precision 6, the C++ stream default.
pub(crate) fn write_g6<S: Sink>(out: &mut S, value: f64) {
    if value.is_nan() {
        out.put(if value.is_sign_negative() {
            b"-nan"
        } else {
            b"nan"
        });
        return;
    }
    if value.is_infinite() {
        out.put(if value < 0.0 { b"-inf" } else { b"inf" });
        return;
    }
    // Whole numbers below 10^6 print as plain integers ("200", "-1", "-0"):
    // the common case in sensor messages, and exact without rounding.
    if value.abs() < 1e6 && value.trunc() == value {
        if value == 0.0 && value.is_sign_negative() {
            out.put(b"-0");
        } else {
            write_int(out, value as i64);
        }
        return;
    }
    let Some((d, exponent)) = six_digits(value.abs()) else {
        out.put(b"nan");
        return;
    };
    let mut n = 6;
    while n > 1 && d[n - 1] == b'0' {
        n -= 1;
    }
    if value.is_sign_negative() {
        out.put_byte(b'-');
    }
    if !(-4..6).contains(&exponent) {
        out.put_byte(d[0]);
        if n > 1 {
            out.put_byte(b'.');
            out.put(&d[1..n]);
        }
        out.put_byte(b'e');
        out.put_byte(if exponent < 0 { b'-' } else { b'+' });
        let e = exponent.unsigned_abs();
        if e < 10 {
            out.put_byte(b'0');
        }
        write_int(out, i64::from(e));
    } else if exponent >= 0 {
        let int_len = exponent as usize + 1;
        // Integer part: the digits we have, padded with zeros ("1.5e5" -> "150000").
        out.put(&d[..n.min(int_len)]);
        for _ in n..int_len {
            out.put_byte(b'0');
        }
        if n > int_len {
            out.put_byte(b'.');
            out.put(&d[int_len..n]);
        }
    } else {
        out.put(b"0.");
        for _ in 0..(-exponent - 1) {
            out.put_byte(b'0');
        }
        out.put(&d[..n]);
    }
}

/// The 6 significant digits of `a` (> 0, finite), correctly rounded, and
/// its decimal exponent after rounding, as `%.5e` would give them.
fn six_digits(a: f64) -> Option<([u8; 6], i32)> {
    if let Some(fast) = six_digits_fast(a) {
        return Some(fast);
    }
    // Exact ties and extreme magnitudes: the standard library rounds
    // exactly (ties to even, like glibc).
    let mut sci = Scratch {
        buf: [0; 32],
        len: 0,
    };
    write!(sci, "{a:.5e}").ok()?;
    Some(split_scientific(&sci.buf[..sci.len]))
}

/// Scales by an exact power of ten (one rounding, error ~1e-11 on a
/// 6-digit integer part) and rounds; gives up when the fraction is so close
/// to one half that the scaling error could decide the rounding.
fn six_digits_fast(a: f64) -> Option<([u8; 6], i32)> {
    let mut exponent = a.log10().floor() as i32;
    for _ in 0..3 {
        let p = 5 - exponent;
        let pow = *POW10.get(p.unsigned_abs() as usize)?;
        let scaled = if p >= 0 { a * pow } else { a / pow };
        if scaled < 1e5 {
            exponent -= 1;
            continue;
        }
        if scaled >= 1e6 {
            exponent += 1;
            continue;
        }
        let fraction = scaled - scaled.floor();
        if (fraction - 0.5).abs() < 1e-6 {
            return None;
        }
        let mut r = scaled.round() as u32;
        if r == 1_000_000 {
            r = 100_000;
            exponent += 1;
        }
        let mut d = [b'0'; 6];
        for slot in d.iter_mut().rev() {
            *slot = b'0' + (r % 10) as u8;
            r /= 10;
        }
        return Some((d, exponent));
    }
    None
}

/// Splits Rust's `d.ddddde-X` into its digits (without the point) and exponent.
fn split_scientific(text: &[u8]) -> ([u8; 6], i32) {
    let mut digits = [b'0'; 6];
    let mut n = 0;
    let mut exponent = 0i32;
    let mut in_exponent = false;
    let mut negative_exponent = false;
    for &c in text {
        match c {
            b'e' => in_exponent = true,
            b'-' if in_exponent => negative_exponent = true,
            b'0'..=b'9' if in_exponent => exponent = exponent * 10 + i32::from(c - b'0'),
            b'0'..=b'9' => {
                if let Some(slot) = digits.get_mut(n) {
                    *slot = c;
                    n += 1;
                }
            }
            _ => {}
        }
    }
    (
        digits,
        if negative_exponent {
            -exponent
        } else {
            exponent
        },
    )
}

struct Scratch {
    buf: [u8; 32],
    len: usize,
}

impl std::fmt::Write for Scratch {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let end = self.len + s.len();
        let dst = self.buf.get_mut(self.len..end).ok_or(std::fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Exact powers of ten for the fast path (10^22 is the largest exact in f64).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a whole token as a real number: an optional sign, digits with an
/// optional decimal point, an optional exponent, or one of `nan`, `-nan`,
/// `inf`, `-inf` (what C++ streams print). `None` if anything is left over.
pub fn parse_float(token: &[u8]) -> Option<f64> {
    match scan_float(token) {
        (Some(v), used) if used == token.len() => Some(v),
        _ => None,
    }
}

/// Reads the real number at the start of `text` (same grammar as
/// [`parse_float`]): its value, if the grammar matched, and how many bytes
/// it spans. One pass, no allocation; the sensor parser calls this directly
/// on the message when [`scan_plain_decimal`] declines.
#[inline]
pub(crate) fn scan_float(text: &[u8]) -> (Option<f64>, usize) {
    let (negative, body) = match text {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, text),
    };
    // Up to 19 digits fit a u64 exactly; more go to the slow path.
    let (mut mantissa, int_digits, mut rest) = accumulate_digits(body, 0);
    let mut fraction_digits = 0;
    match rest {
        [b'.', tail @ ..] => {
            (mantissa, fraction_digits, rest) = accumulate_digits(tail, mantissa);
        }
        [b'n' | b'i', ..] if int_digits == 0 => {
            return scan_special(body, negative, text.len() - body.len());
        }
        _ => {}
    }
    let digits = int_digits + fraction_digits;
    if digits == 0 {
        return (None, text.len() - rest.len());
    }
    let mut scale = -(fraction_digits as i64);
    if let [b'e' | b'E', tail @ ..] = rest {
        let (exp, after) = match scan_exponent(tail) {
            Some(found) => found,
            None => {
                // `1e` / `1e+`: report the bytes read up to the failure.
                let signed = matches!(tail, [b'-' | b'+', ..]);
                return (None, text.len() - tail.len() + usize::from(signed));
            }
        };
        scale += exp;
        rest = after;
    }
    let used = text.len() - rest.len();
    let magnitude = if digits <= 19 && mantissa == 0 {
        0.0
    } else if digits <= 19 && mantissa < (1u64 << 53) && (-22..=22).contains(&scale) {
        // Clinger's fast path: both operands exact, so one IEEE operation
        // gives the correctly rounded result.
        let m = mantissa as f64;
        if scale >= 0 {
            m * POW10[scale as usize]
        } else {
            m / POW10[(-scale) as usize]
        }
    } else {
        return (slow_parse(&text[..used]), used);
    };
    (Some(if negative { -magnitude } else { magnitude }), used)
}

/// Folds the leading decimal digits of `bytes` into `mantissa` (wrapping
/// past 19 digits; the caller checks the count). Returns the new mantissa,
/// how many digits there were and the bytes after them. (An eight-bytes-
/// at-a-time SWAR version measured slower here: wire numbers are short.)
#[inline(always)]
fn accumulate_digits(mut bytes: &[u8], mut mantissa: u64) -> (u64, usize, &[u8]) {
    let start = bytes.len();
    while let [b, tail @ ..] = bytes {
        let d = b.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(d));
        bytes = tail;
    }
    (mantissa, start - bytes.len(), bytes)
}

/// The common shape on the wire, `-?digits[.digits]` with at most 15
/// digits, read without the general grammar's branches: its value and the
/// bytes after it. `None` (the caller then uses [`scan_float`]) for any
/// other shape, and when `delimits` rejects the byte after the number.
/// At most 15 digits means the mantissa is below 2^53 and the scale within
/// ±22, so this is exactly Clinger's fast path of [`scan_float`] and gives
/// bit-identical results.
#[inline(always)]
pub(crate) fn scan_plain_decimal(
    text: &[u8],
    delimits: impl Fn(u8) -> bool,
) -> Option<(f64, &[u8])> {
    let (negative, body) = match text {
        [b'-', rest @ ..] => (true, rest),
        _ => (false, text),
    };
    let (mut mantissa, int_digits, mut rest) = accumulate_digits(body, 0);
    let mut fraction_digits = 0;
    if let [b'.', tail @ ..] = rest {
        (mantissa, fraction_digits, rest) = accumulate_digits(tail, mantissa);
    }
    let digits = int_digits + fraction_digits;
    if digits == 0 || digits > 15 {
        return None;
    }
    if let Some(&b) = rest.first()
        && !delimits(b)
    {
        return None;
    }
    let m = mantissa as f64;
    // Division by 10^0 = 1 is exact, but skipping it is cheaper.
    let magnitude = if fraction_digits == 0 {
        m
    } else {
        m / *POW10.get(fraction_digits)?
    };
    Some((if negative { -magnitude } else { magnitude }, rest))
}

/// The signed exponent after `e` and the bytes after it, or `None` if no
/// digit follows the optional sign. Saturates at ±100 000 (far past any
/// finite double).
#[cold]
fn scan_exponent(text: &[u8]) -> Option<(i64, &[u8])> {
    let (negative, body) = match text {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, text),
    };
    let mut exp: i64 = 0;
    let mut n = 0;
    for &b in body {
        let d = b.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        exp = (exp * 10 + i64::from(d)).min(100_000);
        n += 1;
    }
    if n == 0 {
        return None;
    }
    Some((if negative { -exp } else { exp }, &body[n..]))
}

/// `nan` / `inf` after the optional sign (`body` starts after the sign).
#[cold]
fn scan_special(body: &[u8], negative: bool, sign_len: usize) -> (Option<f64>, usize) {
    for (word, magnitude) in [(b"nan", f64::NAN), (b"inf", f64::INFINITY)] {
        if body.starts_with(word) {
            return (
                Some(if negative { -magnitude } else { magnitude }),
                sign_len + 3,
            );
        }
    }
    (None, sign_len)
}

/// Rare (long or extreme numbers): the standard library is exact.
#[cold]
fn slow_parse(number: &[u8]) -> Option<f64> {
    std::str::from_utf8(number).ok()?.parse().ok()
}

/// Parses a whole token as an `i32`: optional sign and decimal digits only.
pub fn parse_int(token: &[u8]) -> Option<i32> {
    let (negative, digits) = match token.first() {
        Some(b'-') => (true, &token[1..]),
        Some(b'+') => (false, &token[1..]),
        _ => (false, token),
    };
    if digits.is_empty() {
        return None;
    }
    let mut value: i64 = 0;
    for &c in digits {
        if !c.is_ascii_digit() {
            return None;
        }
        value = value * 10 + i64::from(c - b'0');
        if value > i64::from(i32::MAX) + 1 {
            return None;
        }
    }
    i32::try_from(if negative { -value } else { value }).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(v: f64) -> String {
        let mut buf = [0u8; 16];
        let n = format_float(v, &mut buf);
        String::from_utf8(buf[..n].to_vec()).unwrap()
    }

    #[test]
    fn formats_like_cpp_ostream() {
        let cases: &[(f64, &str)] = &[
            (0.0, "0"),
            (-0.0, "-0"),
            (94.0, "94"),
            (200.0, "200"),
            (-1.0, "-1"),
            (5355.5, "5355.5"),
            (0.000490489, "0.000490489"),
            (-2.65566e-05, "-2.65566e-05"),
            (942.478, "942.478"),
            (0.0001, "0.0001"),
            (0.00001, "1e-05"),
            (999999.0, "999999"),
            (1e6, "1e+06"),
            (1234567.0, "1.23457e+06"),
            (999999.5, "1e+06"),
            (12345.25, "12345.2"),
            (12345.75, "12345.8"),
            (0.1 + 0.2, "0.3"),
            (1e100, "1e+100"),
            (-2.2250738585072014e-308, "-2.22507e-308"),
            (5e-324, "4.94066e-324"),
            (f64::NAN, "nan"),
            (-f64::NAN, "-nan"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (123456.4, "123456"),
            (-9.99999e-5, "-9.99999e-05"),
            (9.999995e-5, "0.0001"),
        ];
        for &(v, want) in cases {
            assert_eq!(g(v), want, "value {v:e}");
        }
    }

    /// The fast digit path agrees with exact formatting wherever it answers.
    #[test]
    fn fast_digits_agree_with_exact_rounding() {
        use proptest::prelude::*;
        let strategy = prop_oneof![
            any::<f64>().prop_filter("positive finite", |v| v.is_finite() && *v > 0.0),
            (1e-6..1e9f64),
            (1u32..1_000_000, -20i32..20).prop_map(|(m, e)| (f64::from(m) + 0.5) * 10f64.powi(e)),
        ];
        proptest!(ProptestConfig::with_cases(20_000), |(a in strategy)| {
            if let Some(fast) = six_digits_fast(a) {
                let exact = format!("{a:.5e}");
                prop_assert_eq!(fast, split_scientific(exact.as_bytes()), "{}", exact);
            }
        });
    }

    #[test]
    fn parses_wire_numbers() {
        assert_eq!(parse_float(b"-2.65566e-05"), Some(-2.65566e-05));
        assert_eq!(parse_float(b"5355.5"), Some(5355.5));
        assert_eq!(parse_float(b"200"), Some(200.0));
        assert_eq!(parse_float(b"+.5"), Some(0.5));
        assert_eq!(parse_float(b"5."), Some(5.0));
        assert_eq!(parse_float(b"1E3"), Some(1000.0));
        assert_eq!(parse_float(b"0.1"), Some(0.1));
        assert_eq!(
            parse_float(b"123456789012345678901234"),
            Some(123456789012345678901234.0)
        );
        assert_eq!(parse_float(b"1e-400"), Some(0.0));
        assert_eq!(parse_float(b"1e400"), Some(f64::INFINITY));
        assert!(parse_float(b"-nan").unwrap().is_nan());
        assert_eq!(parse_float(b"-inf"), Some(f64::NEG_INFINITY));
        assert!(parse_float(b"-0").unwrap().is_sign_negative());
        for bad in [
            &b""[..],
            b"-",
            b".",
            b"1e",
            b"1e+",
            b"e5",
            b"1.2.3",
            b"abc",
            b"infinity",
            b"NaN",
            b"1 ",
            b"0x10",
        ] {
            assert_eq!(parse_float(bad), None, "{:?}", String::from_utf8_lossy(bad));
        }
    }

    /// The plain-decimal fast path and the general scanner agree bit for
    /// bit with each other and with the standard library wherever the fast
    /// path answers, and it declines numbers followed by a non-delimiter.
    #[test]
    fn plain_decimal_path_matches_general_scanner() {
        use proptest::prelude::*;
        let number = "[-+]?[0-9]{0,20}(\\.[0-9]{0,20})?([eE][-+]?[0-9]{1,3})?";
        let next = prop_oneof![
            Just(""),
            Just(" "),
            Just(")"),
            Just("x"),
            Just("."),
            Just("e")
        ];
        proptest!(ProptestConfig::with_cases(20_000), |(text in number, after in next)| {
            let input = format!("{text}{after}");
            let delimits = |b: u8| b == b' ' || b == b')';
            let general = scan_float(input.as_bytes());
            if let Some((value, rest)) = scan_plain_decimal(input.as_bytes(), delimits) {
                // `after` may extend the number ("0" + "." reads "0.").
                let used = input.len() - rest.len();
                prop_assert!(rest.first().is_none_or(|&b| delimits(b)), "{}", input);
                let exact: f64 = input[..used].parse().unwrap();
                prop_assert_eq!(value.to_bits(), exact.to_bits(), "{}", input);
                prop_assert_eq!(general.0.map(f64::to_bits), Some(value.to_bits()));
                prop_assert_eq!(general.1, used);
            } else if let (Some(v), used) = general
                && used == text.len()
                && text.len() <= 16
                && !text.contains(['e', 'E', '+'])
                && input.as_bytes().get(used).is_none_or(|&b| delimits(b))
            {
                // Short plain decimals must take the fast path.
                prop_assert!(text.trim_start_matches('-').chars().filter(char::is_ascii_digit).count() > 15,
                    "{} ({}) declined", text, v);
            }
        });
    }

    #[test]
    fn parses_integers() {
        assert_eq!(parse_int(b"-1"), Some(-1));
        assert_eq!(parse_int(b"+6"), Some(6));
        assert_eq!(parse_int(b"2147483647"), Some(i32::MAX));
        assert_eq!(parse_int(b"-2147483648"), Some(i32::MIN));
        assert_eq!(parse_int(b"2147483648"), None);
        assert_eq!(parse_int(b"99999999999999999999999"), None);
        for bad in [&b""[..], b"-", b"2.0", b"1e3", b" 1"] {
            assert_eq!(parse_int(bad), None);
        }
    }
}
