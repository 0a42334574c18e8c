//! The validation message builder: file, key path, bad value and what would be valid.

use super::*;

/// Message builder: every message starts with the origin and names the key path.
pub(super) struct Check<'a> {
    pub(super) origin: &'a str,
}

impl Check<'_> {
    pub(super) fn err(&self, key: &str, what: impl std::fmt::Display) -> Error {
        input_err!("{}: `{key}` {what}", self.origin)
    }

    pub(super) fn finite(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be a finite number; found {v}")))
        }
    }

    pub(super) fn positive(&self, key: &str, v: f64) -> Result<f64> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be positive; found {v}")))
        }
    }

    pub(super) fn non_negative(&self, key: &str, v: f64) -> Result<f64> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be zero or positive; found {v}")))
        }
    }

    /// `v` in `(lo, hi]`.
    pub(super) fn in_open_closed(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
        if self.finite(key, v)? > lo && v <= hi {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be in ({lo}, {hi}]; found {v}")))
        }
    }

    pub(super) fn opt_positive(&self, key: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.positive(key, v)).transpose()
    }

    pub(super) fn opt_non_negative(&self, key: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.non_negative(key, v)).transpose()
    }

    /// Every element finite, naming the element's index.
    pub(super) fn finite_list(&self, key: &str, values: &[f64]) -> Result<()> {
        for (i, &v) in values.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), v)?;
        }
        Ok(())
    }

    /// Strictly increasing, in the style "found 30 after 35".
    pub(super) fn increasing(&self, key: &str, values: &[f64]) -> Result<()> {
        for w in values.windows(2) {
            if w[1] <= w[0] {
                return Err(self.err(
                    key,
                    format_args!("must be strictly increasing; found {} after {}", w[1], w[0]),
                ));
            }
        }
        Ok(())
    }

    /// `[lo, hi]` with both finite and lo < hi.
    pub(super) fn range(&self, key: &str, r: &[f64]) -> Result<[f64; 2]> {
        let &[lo, hi] = r else {
            return Err(self.err(
                key,
                format_args!("must be [low, high]; found {} values", r.len()),
            ));
        };
        let r = [lo, hi];
        self.finite_list(key, &r)?;
        if r[0] < r[1] {
            Ok(r)
        } else {
            Err(self.err(
                key,
                format_args!(
                    "must be [low, high] with low < high; found [{}, {}]",
                    r[0], r[1]
                ),
            ))
        }
    }
}

/// `hull.KEY` is required (without `[cross_curves]`), in serde's words so that the message
/// reads like the other missing keys.
pub(super) fn required(c: &Check, key: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| input_err!("{}: missing field `{key}` in `hull`", c.origin))
}
