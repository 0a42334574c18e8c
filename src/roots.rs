//! Roots of one-dimensional functions by a scan and bisection: the first sign change of a
//! function on an interval, found to the last bit.
//!
//! Shared by the basin kernel (the rim of the calm-water potential well under a steady heeling
//! moment) and the weather criterion (the angles where a heeling lever meets the GZ curve).

/// The first x in (lo, hi] where `below(x)` turns false, scanning the points
/// lo + i step (i = 1 .. cells - 1) and hi itself, then bisecting the first bracket until the
/// midpoint rounds onto an end; the answer is the bracket's upper end, where `below` is false.
/// None when `below(lo)` is false already, when hi <= lo or hi is NaN, or when `below` stays
/// true up to hi.
///
/// The scan is what finds the *first* change (a bisection of (lo, hi) alone could land on a
/// later one); it must be fine enough that no two changes share one scan cell.
pub fn first_change(
    below: impl Fn(f64) -> bool,
    lo: f64,
    hi: f64,
    cells: usize,
    step: f64,
) -> Option<f64> {
    if hi <= lo || hi.is_nan() || !below(lo) {
        return None;
    }
    let mut a = lo;
    for i in 1..=cells {
        let b = if i == cells { hi } else { lo + i as f64 * step };
        if !below(b) {
            let (mut a, mut b) = (a, b);
            loop {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    return Some(b);
                }
                if below(m) {
                    a = m;
                } else {
                    b = m;
                }
            }
        }
        a = b;
    }
    None
}

/// The first x in (lo, hi] where `f` is no longer positive, for an `f` positive at lo (None
/// otherwise, or when it stays positive up to hi): [`first_change`] over 2000 scan cells, at
/// most 0.05 deg on a GZ curve to 90 deg, finer than any table spacing, so no two sign changes
/// share a cell. The end of the range of positive stability of a GZ curve.
pub fn first_non_positive(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<f64> {
    const CELLS: usize = 2000;
    first_change(|x| f(x) > 0.0, lo, hi, CELLS, (hi - lo) / CELLS as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_root_of_a_cosine_to_the_last_bit() {
        // cos x = 0 first at pi/2 in (0, 10]; later roots (3 pi/2, ...) are not taken. The
        // bisection ends on two adjacent doubles: the answer has cos x <= 0 and the double
        // below it cos > 0. The double nearest pi/2 has cos = 6.1e-17 > 0, so the answer is
        // the next one up.
        let x = first_change(|x| x.cos() > 0.0, 0.0, 10.0, 1000, 0.01).unwrap();
        let below = f64::from_bits(x.to_bits() - 1);
        assert!(x.cos() <= 0.0 && below.cos() > 0.0, "{x}");
        assert_eq!(below, std::f64::consts::FRAC_PI_2);
        // Nothing to find: already false at lo, an empty or NaN interval, true throughout.
        assert_eq!(first_change(|x| x.cos() > 0.0, 2.0, 3.0, 10, 0.1), None);
        assert_eq!(first_change(|_| true, 1.0, 1.0, 10, 0.1), None);
        assert_eq!(first_change(|_| true, 0.0, f64::NAN, 10, 0.1), None);
        assert_eq!(first_change(|x| x < 20.0, 0.0, 10.0, 10, 1.0), None);
    }

    #[test]
    fn the_last_scan_point_is_hi_itself() {
        // A change between the last regular point (0.9) and hi = 0.95 is found.
        let x = first_change(|x| x < 0.93, 0.0, 0.95, 10, 0.1).unwrap();
        assert!((x - 0.93).abs() < 1e-15, "{x}");
    }
}
