//! `number::format_float` against C's `printf("%.6g")` on 2652 doubles:
//! wire-like values, floats widened to double, random bit patterns, and
//! exact ties at the 7th digit. The expected strings in `data/g6-cases.txt`
//! were made with Python 3's `%.6g` and cross-checked against C `printf`
//! (through awk); both round correctly, ties to even.

use scr_proto::number::{MAX_FLOAT_LEN, format_float, parse_float};

#[test]
fn matches_c_printf_g6() {
    let text = include_str!("data/g6-cases.txt");
    let mut checked = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let (bits, want) = line.split_once(' ').unwrap();
        let value = f64::from_bits(u64::from_str_radix(bits, 16).unwrap());
        let mut buf = [0u8; 16];
        let n = format_float(value, &mut buf);
        assert_eq!(std::str::from_utf8(&buf[..n]).unwrap(), want, "bits {bits}");
        assert!(n <= MAX_FLOAT_LEN);
        // What we write, we read back to the nearest double of that text.
        assert_eq!(
            parse_float(&buf[..n]),
            want.parse::<f64>().ok(),
            "bits {bits}"
        );
        checked += 1;
    }
    assert_eq!(checked, 2652);
}
