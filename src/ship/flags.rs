//! The command line's values for ship-file keys: `--grid` and the number lists and ranges of
//! `--heights`, `--set` and the study axes, parsed with the limits of the ship file.

use super::{MAX_HEIGHTS, expand_range};

/// Parse `--grid`: `N` or `N1xN2`.
pub fn parse_grid(s: &str) -> crate::Result<[usize; 2]> {
    let bad = || {
        crate::input_err!("`--grid` must be `N` or `N1xN2` with whole numbers >= 2; found `{s}`")
    };
    let parts: Vec<&str> = s.split(['x', 'X']).collect();
    let nums: Vec<usize> = parts
        .iter()
        .map(|p| p.trim().parse::<usize>().map_err(|_| bad()))
        .collect::<crate::Result<_>>()?;
    let grid = match nums.as_slice() {
        [n] => [*n, *n],
        [a, b] => [*a, *b],
        _ => return Err(bad()),
    };
    if grid[0] < 2 || grid[1] < 2 {
        return Err(bad());
    }
    Ok(grid)
}

/// Refuse a value listed twice: it would be computed twice and shown as two rows (or two
/// curves) of one case.
pub fn no_repeats(flag: &str, values: &[f64]) -> crate::Result<()> {
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(crate::input_err!(
                "`{flag}` lists {v} twice; give each value once"
            ));
        }
    }
    Ok(())
}

/// Parse a list of numbers `a,b,c` or a range `start:stop:step` (stop included).
pub fn parse_values(flag: &str, s: &str) -> crate::Result<Vec<f64>> {
    let num = |t: &str| -> crate::Result<f64> {
        let v: f64 = t.trim().parse().map_err(|_| {
            crate::input_err!("`{flag}`: `{}` is not a number (in `{s}`)", t.trim())
        })?;
        if !v.is_finite() {
            return Err(crate::input_err!(
                "`{flag}`: `{}` is not finite (in `{s}`)",
                t.trim()
            ));
        }
        Ok(v)
    };
    if s.contains(':') {
        let p: Vec<&str> = s.split(':').collect();
        let [a, b, c] = p.as_slice() else {
            return Err(crate::input_err!(
                "`{flag}` range must be `start:stop:step`; found `{s}`"
            ));
        };
        let (start, stop, step) = (num(a)?, num(b)?, num(c)?);
        if step <= 0.0 || stop < start {
            return Err(crate::input_err!(
                "`{flag}` range `{s}` needs step > 0 and stop >= start"
            ));
        }
        let n = ((stop - start) / step + 1e-9).floor();
        if n >= MAX_HEIGHTS as f64 {
            return Err(crate::input_err!(
                "`{flag}` range `{s}` has {} values; at most {}",
                n + 1.0,
                MAX_HEIGHTS
            ));
        }
        Ok(expand_range(start, stop, step))
    } else {
        let count = s.split(',').count();
        if count > MAX_HEIGHTS {
            return Err(crate::input_err!(
                "`{flag}` lists {count} values; at most {}",
                MAX_HEIGHTS
            ));
        }
        let v: Vec<f64> = s.split(',').map(num).collect::<crate::Result<_>>()?;
        if v.is_empty() {
            return Err(crate::input_err!("`{flag}` is empty"));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_parse() {
        assert_eq!(parse_grid("100").unwrap(), [100, 100]);
        assert_eq!(parse_grid("40x30").unwrap(), [40, 30]);
        assert!(parse_grid("1").is_err());
        assert!(parse_grid("4x").is_err());
        assert!(
            parse_grid("axb")
                .unwrap_err()
                .to_string()
                .contains("`--grid`")
        );
    }

    #[test]
    fn value_lists_and_ranges_parse() {
        assert_eq!(
            parse_values("--heights", "0,0.5,1").unwrap(),
            vec![0.0, 0.5, 1.0]
        );
        // 0:2.5:0.25 has 11 values, stop included (docs/ship-file.md default heights).
        let r = parse_values("--heights", "0:2.5:0.25").unwrap();
        assert_eq!(r.len(), 11);
        assert!((r[10] - 2.5).abs() < 1e-12);
        assert!(parse_values("--heights", "0:1:0").is_err());
        assert!(
            parse_values("--heights", "0,x")
                .unwrap_err()
                .to_string()
                .contains("`x`")
        );
    }
}
