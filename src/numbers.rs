//! How numbers are written to CSV files: rounded to 15 significant digits, then in the shortest
//! form that reads back to that rounded value. 15 digits is what an f64 always carries through a
//! decimal round trip, so nothing a computation resolves is lost, while the one or two units in
//! the last place that binary arithmetic adds (0.1 + 0.2 = 0.30000000000000004, 2.76 read back
//! as 2.7600000000000002) are not written. Every CSV of capsize uses this one rule.

/// `x` for a CSV field: 15 significant digits, shortest round-trip, with an exponent (`1.25e-126`)
/// below 1e-9 and from 1e21 in magnitude; `NaN`, `inf`, `-inf` as Rust writes them; -0 as 0.
pub fn csv(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    // `{:.14e}` is 15 significant digits; parsing it back gives the nearest f64 of the rounded
    // decimal, which `Display` writes in its shortest round-trip form.
    let rounded: f64 = format!("{x:.14e}")
        .parse()
        .expect("a formatted finite f64 parses");
    if rounded == 0.0 {
        "0".to_string()
    } else if rounded.abs() < TINY || rounded.abs() >= HUGE {
        // Positional notation would spell out every zero (a rate of 1e-126 per hour took 130
        // characters): the same shortest digits with an exponent.
        format!("{rounded:e}")
    } else {
        rounded.to_string()
    }
}

/// Below this magnitude (and from [`HUGE`] up) a CSV number is written with an exponent.
const TINY: f64 = 1e-9;
/// See [`TINY`].
const HUGE: f64 = 1e21;

/// `x` for a message: rounded to `decimals` places, trailing zeros cut (0.9 stays "0.9",
/// 0.17994228634059933 becomes "0.1799" with 4).
pub fn short(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// `x` to `decimals` places for a table, with no "-0.0000" where a tiny negative value (a
/// hull's GZ of -1e-17 upright) rounds to zero.
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A percentage for a message: `decimals` places below 1e4 %, three significant digits in
/// exponent notation from there (an absurd input can make a relative error of 1e40 %, which
/// fixed notation writes as 41 digits).
pub fn percent(x: f64, decimals: usize) -> String {
    if x.is_finite() && x.abs() >= 1e4 {
        format!("{x:.2e}")
    } else {
        format!("{x:.decimals$}")
    }
}

/// An optional number: empty when absent.
pub fn csv_opt(x: Option<f64>) -> String {
    x.map_or(String::new(), csv)
}

#[cfg(test)]
mod tests {
    use super::csv;

    #[test]
    fn short_numbers_for_messages() {
        use super::short;
        assert_eq!(short(0.9, 4), "0.9");
        assert_eq!(short(0.17994228634059933, 4), "0.1799");
        assert_eq!(short(2.0, 4), "2");
        assert_eq!(short(-0.00001, 4), "0");
        assert_eq!(super::fixed(-1e-17, 4), "0.0000");
        assert_eq!(super::fixed(-0.00005001, 4), "-0.0001");
        assert_eq!(super::fixed(0.5, 2), "0.50");
    }

    #[test]
    fn representation_noise_is_not_written() {
        // Expected strings: the decimal the computation meant (IEEE 754 sums shown in the
        // comments) and exact values unchanged.
        assert_eq!(csv(0.1 + 0.2), "0.3"); // 0.30000000000000004
        assert_eq!(csv(2.7600000000000002), "2.76");
        assert_eq!(csv(1.0000000000000002), "1");
        assert_eq!(csv(3.0 * 1.1), "3.3"); // 3.3000000000000003
        assert_eq!(csv(0.25), "0.25");
        assert_eq!(csv(200.0), "200");
        assert_eq!(csv(-0.0), "0");
        assert_eq!(csv(-1.5e-7), "-0.00000015");
        // Tiny and huge magnitudes keep their digits and get an exponent.
        assert_eq!(csv(1.255503076463981e-126), "1.25550307646398e-126");
        assert_eq!(csv(-2.5e-10), "-2.5e-10");
        assert_eq!(csv(3.0e22), "3e22");
        assert_eq!(csv(1e-9), "0.000000001");
        assert_eq!(csv(9.99e-10), "9.99e-10");
        assert_eq!(csv(6.73947e6), "6739470");
        // 15 significant digits of a genuinely long value are kept.
        assert_eq!(csv(1.0 / 3.0), "0.333333333333333");
        assert_eq!(csv(130.18867924528303), "130.188679245283");
        assert_eq!(csv(f64::NAN), "NaN");
        assert_eq!(csv(f64::INFINITY), "inf");
        // What is written reads back within half a unit of the 15th digit.
        for x in [
            std::f64::consts::PI,
            1e-300,
            123456.78901234567,
            9.99999999999999e22,
        ] {
            let back: f64 = csv(x).parse().unwrap();
            assert!(((back - x) / x).abs() <= 5e-15, "{x} -> {}", csv(x));
        }
    }
}
