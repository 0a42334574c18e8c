//! The offsets table as a naval architect writes it: stations along the ship, waterlines up from
//! the base line, and the half-breadth of the (symmetric) hull at each pair.

use super::HullError;

/// A validated offsets table (m). `stations` increase from the aft perpendicular, `waterlines`
/// increase from the base line up to the deck (the top waterline closes every section),
/// `half_breadths[i][j]` is the half-breadth at station i and waterline j, finite and >= 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Offsets {
    stations: Vec<f64>,
    waterlines: Vec<f64>,
    half_breadths: Vec<Vec<f64>>,
}

fn increasing(key: &'static str, values: &[f64]) -> Result<(), HullError> {
    if values.len() < 2 {
        return Err(HullError::TooFew {
            key,
            min: 2,
            found: values.len(),
        });
    }
    for (index, &value) in values.iter().enumerate() {
        if !value.is_finite() {
            return Err(HullError::NotFinite { key, index, value });
        }
        if index > 0 && value <= values[index - 1] {
            return Err(HullError::NotIncreasing {
                key,
                index,
                value,
                previous: values[index - 1],
            });
        }
    }
    Ok(())
}

impl Offsets {
    /// Validate a table. Errors name the key, the row and column and the value: fewer than two
    /// stations or waterlines, a non-finite or non-increasing station or waterline, a row count
    /// other than one per station, a ragged row, a negative or non-finite half-breadth.
    pub fn new(
        stations: Vec<f64>,
        waterlines: Vec<f64>,
        half_breadths: Vec<Vec<f64>>,
    ) -> Result<Self, HullError> {
        increasing("geometry.stations_m", &stations)?;
        increasing("geometry.waterlines_m", &waterlines)?;
        if half_breadths.len() != stations.len() {
            return Err(HullError::RowCount {
                expected: stations.len(),
                found: half_breadths.len(),
            });
        }
        for (row, values) in half_breadths.iter().enumerate() {
            if values.len() != waterlines.len() {
                return Err(HullError::RaggedRow {
                    row,
                    x_m: stations[row],
                    expected: waterlines.len(),
                    found: values.len(),
                });
            }
            for (column, &value) in values.iter().enumerate() {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(HullError::BadBreadth {
                        row,
                        column,
                        x_m: stations[row],
                        z_m: waterlines[column],
                        value,
                    });
                }
            }
        }
        Ok(Self {
            stations,
            waterlines,
            half_breadths,
        })
    }

    /// Stations, m from the aft perpendicular, strictly increasing.
    pub fn stations(&self) -> &[f64] {
        &self.stations
    }

    /// Waterlines, m above the base line, strictly increasing; the last is the deck.
    pub fn waterlines(&self) -> &[f64] {
        &self.waterlines
    }

    /// Half-breadths, m: one row per station, one value per waterline.
    pub fn half_breadths(&self) -> &[Vec<f64>] {
        &self.half_breadths
    }

    /// Half-breadth at station `i` and height `z` by linear interpolation between waterlines;
    /// zero below the lowest and above the top waterline (there is no hull there).
    pub fn half_breadth_at(&self, i: usize, z: f64) -> f64 {
        let w = &self.waterlines;
        let row = &self.half_breadths[i];
        let n = w.len();
        if !(z >= w[0] && z <= w[n - 1]) {
            return 0.0;
        }
        // First waterline at or above z (binary search; the table is sorted).
        let j = w.partition_point(|&wj| wj < z).clamp(1, n - 1);
        let t = (z - w[j - 1]) / (w[j] - w[j - 1]);
        row[j - 1] + t * (row[j] - row[j - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        (
            vec![0.0, 5.0, 10.0],
            vec![0.0, 1.0, 2.0],
            vec![vec![1.0, 2.0, 3.0]; 3],
        )
    }

    #[test]
    fn a_good_table_is_kept_and_interpolated() {
        let (s, w, h) = table();
        let o = Offsets::new(s, w, h).unwrap();
        assert_eq!(o.half_breadth_at(1, 1.5), 2.5);
        assert_eq!(o.half_breadth_at(1, 2.0), 3.0);
        assert_eq!(o.half_breadth_at(1, 0.0), 1.0);
        assert_eq!(o.half_breadth_at(1, 2.5), 0.0);
        assert_eq!(o.half_breadth_at(1, -0.1), 0.0);
        assert_eq!(o.half_breadth_at(1, f64::NAN), 0.0);
    }

    #[test]
    fn every_bad_table_is_an_error_naming_row_column_and_value() {
        let msg = |r: Result<Offsets, HullError>| r.unwrap_err().to_string();
        let (s, w, h) = table();

        let mut h2 = h.clone();
        h2[1].pop();
        assert_eq!(
            msg(Offsets::new(s.clone(), w.clone(), h2)),
            "`geometry.half_breadths_m[1]` (station x = 5 m) must have one value per waterline of \
             `geometry.waterlines_m` (3); found 2"
        );

        let mut h2 = h.clone();
        h2[2][1] = -0.5;
        assert_eq!(
            msg(Offsets::new(s.clone(), w.clone(), h2)),
            "`geometry.half_breadths_m[2][1]` (x = 10 m, z = 1 m) must be finite and zero or \
             positive; found -0.5"
        );
        let mut h2 = h.clone();
        h2[0][2] = f64::NAN;
        assert!(msg(Offsets::new(s.clone(), w.clone(), h2)).contains("[0][2]"));

        assert_eq!(
            msg(Offsets::new(vec![0.0, 5.0, 5.0], w.clone(), h.clone())),
            "`geometry.stations_m` must be strictly increasing; found 5 at index 2 after 5"
        );
        assert_eq!(
            msg(Offsets::new(s.clone(), vec![0.0, 2.0, 1.0], h.clone())),
            "`geometry.waterlines_m` must be strictly increasing; found 1 at index 2 after 2"
        );
        assert_eq!(
            msg(Offsets::new(
                s.clone(),
                vec![0.0, f64::INFINITY, 3.0],
                h.clone()
            )),
            "`geometry.waterlines_m[1]` must be finite; found inf"
        );
        assert_eq!(
            msg(Offsets::new(vec![1.0], w.clone(), vec![vec![1.0; 3]])),
            "`geometry.stations_m` must list at least 2 values; found 1"
        );
        assert_eq!(
            msg(Offsets::new(s.clone(), w.clone(), h[..2].to_vec())),
            "`geometry.half_breadths_m` must have one row per station of `geometry.stations_m` \
             (3); found 2 rows"
        );
    }
}
