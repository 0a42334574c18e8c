//! The hull floating at any heel, in calm water or quasi-statically on a regular wave: the
//! waterline balanced for the displacement (and, with free trim, for the longitudinal moment),
//! the centre of buoyancy, KN and GZ, and GM in waves (docs/hull.md 4 and 5).
//!
//! Froude-Krylov hydrostatics only: the pressure is hydrostatic below the undisturbed wave
//! profile. The Smith effect (the reduction of pressure under a crest by the orbital motion) and
//! any dynamic or radiation force are not modelled.

use super::HullError;
use super::hydrostatics::{Hull, Sweep, waterplane};
use super::solve::{brent, newton_bracketed};

/// How the trim is found at each heel and wave position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trim {
    /// Trim held at this slope of the waterline along the ship (m/m, positive by the bow:
    /// the waterline stands higher, relative to the hull, at the bow). 0 is even keel.
    Fixed {
        /// Waterline slope dz/dx, m/m.
        slope: f64,
    },
    /// Trim free: the slope that puts the centre of buoyancy at the centre of gravity along the
    /// ship (balance of the longitudinal moment).
    Free {
        /// Longitudinal centre of gravity, m from the aft perpendicular.
        lcg_m: f64,
    },
}

/// A loading condition as far as the hull needs it: displaced volume, KG and the trim rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loading {
    /// Displaced volume, m^3 (displacement / rho).
    pub volume_m3: f64,
    /// Centre of gravity above the base line, m (on the centre line).
    pub kg_m: f64,
    /// Trim rule.
    pub trim: Trim,
}

impl Loading {
    /// The upright, even-keel condition at `draught_m` with centre of gravity `kg_m`: trim held
    /// at even keel, or (with `free_trim`) free with LCG at the upright LCB, so the ship floats
    /// at even keel upright in calm water and trims as it heels or meets a wave.
    pub fn at_draught(
        hull: &Hull,
        draught_m: f64,
        kg_m: f64,
        free_trim: bool,
    ) -> Result<Self, HullError> {
        let h = hull.upright(draught_m, 1.0)?;
        Self::new(
            h.volume_m3,
            kg_m,
            if free_trim {
                Trim::Free { lcg_m: h.lcb_m }
            } else {
                Trim::Fixed { slope: 0.0 }
            },
        )
    }

    /// A checked loading: positive finite volume, finite KG, finite trim slope or LCG.
    pub fn new(volume_m3: f64, kg_m: f64, trim: Trim) -> Result<Self, HullError> {
        let bad = |name, rule, value| Err(HullError::BadParameter { name, rule, value });
        if !(volume_m3.is_finite() && volume_m3 > 0.0) {
            return bad("volume", "must be finite and positive (m^3)", volume_m3);
        }
        if !kg_m.is_finite() {
            return bad("kg", "must be finite (m)", kg_m);
        }
        match trim {
            Trim::Fixed { slope } if !slope.is_finite() => {
                return bad("trim", "must be finite (m/m)", slope);
            }
            Trim::Free { lcg_m } if !lcg_m.is_finite() => {
                return bad("lcg", "must be finite (m)", lcg_m);
            }
            _ => {}
        }
        Ok(Self {
            volume_m3,
            kg_m,
            trim,
        })
    }
}

/// A regular wave travelling along the ship, as a profile frozen in place: the free surface is
/// z = a cos(k (x - x_crest)) about the mean waterline. Linear (Airy) theory; the profile is
/// the same in any depth, only the dispersion relation (not used here) depends on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// Amplitude a = H / 2, m.
    pub amplitude_m: f64,
    /// Wave number k = 2 pi / lambda, rad/m.
    pub wave_number_rad_m: f64,
    /// Position of a crest, m from the aft perpendicular.
    pub crest_x_m: f64,
}

impl Wave {
    /// The wave of length `length_m` and height `height_m` (crest to trough) with a crest at
    /// `crest_x_m`.
    pub fn new(length_m: f64, height_m: f64, crest_x_m: f64) -> Result<Self, HullError> {
        let bad = |name, rule, value| Err(HullError::BadParameter { name, rule, value });
        if !(length_m.is_finite() && length_m > 0.0) {
            return bad("wave_length", "must be finite and positive (m)", length_m);
        }
        if !(height_m.is_finite() && height_m >= 0.0) {
            return bad(
                "wave_height",
                "must be finite and zero or positive (m)",
                height_m,
            );
        }
        if !crest_x_m.is_finite() {
            return bad("crest_at", "must be finite (m)", crest_x_m);
        }
        Ok(Self {
            amplitude_m: 0.5 * height_m,
            wave_number_rad_m: 2.0 * std::f64::consts::PI / length_m,
            crest_x_m,
        })
    }

    /// Elevation of the free surface above the mean waterline at x, m.
    pub fn elevation(&self, x: f64) -> f64 {
        self.amplitude_m * (self.wave_number_rad_m * (x - self.crest_x_m)).cos()
    }
}

/// The balanced hull at one heel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floating {
    /// Heel, rad, positive to starboard.
    pub heel_rad: f64,
    /// Height of the mean waterline plane above the keel point K (y = 0, z = 0) at the reference
    /// station [`Hull::x_ref_m`], measured along the upward normal of the inclined waterline, m.
    /// Upright and even keel this is the draught.
    pub height_m: f64,
    /// Waterline slope along the ship, m/m, positive by the bow.
    pub trim_slope: f64,
    /// Immersed volume, m^3.
    pub volume_m3: f64,
    /// Centre of buoyancy: x from the aft perpendicular, y to starboard, z above the base line, m
    /// (hull axes).
    pub centre_of_buoyancy_m: [f64; 3],
    /// KN = y_B cos(phi) + z_B sin(phi), m: the lever of the buoyancy about K, perpendicular to
    /// the buoyancy force in the section plane.
    pub kn_m: f64,
    /// GZ = KN - KG sin(phi), m.
    pub gz_m: f64,
}

/// GZ on one regular wave over crest positions along one wave length.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveGz {
    /// Wave length, m.
    pub wave_length_m: f64,
    /// Wave height, m.
    pub wave_height_m: f64,
    /// Heels, rad.
    pub heel_rad: Vec<f64>,
    /// Crest positions, m from the aft perpendicular: x_ref + j lambda / n, j = 0 .. n - 1
    /// (the first crest amidships of the stations).
    pub crest_x_m: Vec<f64>,
    /// GZ, m: one row per crest position, one value per heel.
    pub gz_m: Vec<Vec<f64>>,
    /// GM in the wave, m, per crest position.
    pub gm_m: Vec<f64>,
}

impl WaveGz {
    /// Smallest GM over the crest positions, m.
    pub fn gm_min_m(&self) -> f64 {
        self.gm_m.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Largest GM over the crest positions, m.
    pub fn gm_max_m(&self) -> f64 {
        self.gm_m.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

fn describe(heel: f64, wave: Option<&Wave>) -> String {
    match wave {
        None => format!("heel {:.3} deg, calm water", heel.to_degrees()),
        Some(w) => format!(
            "heel {:.3} deg, wave height {} m, length {} m, crest at x = {} m",
            heel.to_degrees(),
            2.0 * w.amplitude_m,
            2.0 * std::f64::consts::PI / w.wave_number_rad_m,
            w.crest_x_m
        ),
    }
}

impl Hull {
    /// The waterline height that displaces the loading's volume at `heel` with trim slope
    /// `slope`, and the sweep there. `eta` is the wave elevation per station; the search starts
    /// at `guess` when that lies inside the bracket (NaN: its middle).
    fn balance_heave(
        &self,
        volume: f64,
        ny: f64,
        nz: f64,
        slope: f64,
        eta: &[f64],
        extents: &[(f64, f64)],
        guess: f64,
    ) -> (f64, Sweep) {
        let xs = self.offsets().stations();
        let offset: Vec<f64> = (0..xs.len())
            .map(|i| eta[i] + slope * (xs[i] - self.x_ref_m()))
            .collect();
        // Below `lo` every station is dry, above `hi` every one is wholly immersed.
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, &(a, b)) in extents.iter().enumerate() {
            lo = lo.min(a - offset[i]);
            hi = hi.max(b - offset[i]);
        }
        let scale = (hi - lo).max(1e-300);
        let c0 = newton_bracketed(
            |c| {
                let s = self.sweep(ny, nz, c, &offset);
                (s.volume - volume, s.waterplane)
            },
            lo,
            hi,
            guess,
            1e-14 * scale,
            1e-14 * volume,
        );
        (c0, self.sweep(ny, nz, c0, &offset))
    }

    /// Free trim by Newton's method on (c0, s) together, with the exact Jacobian of the volume
    /// and its x-moment (the chords, `Sweep`), starting from the heave balance at even keel.
    /// None when it does not converge within 30 steps (a kink at a deck edge, a singular
    /// waterplane): the caller then falls back to the nested, bracketed search.
    fn balance_free_newton(
        &self,
        volume: f64,
        lcg: f64,
        ny: f64,
        nz: f64,
        eta: &[f64],
        extents: &[(f64, f64)],
    ) -> Option<(f64, f64, Sweep)> {
        let xs = self.offsets().stations();
        let x_ref = self.x_ref_m();
        let (mut c0, _) = self.balance_heave(volume, ny, nz, 0.0, eta, extents, f64::NAN);
        let mut s = 0.0;
        let length = self.length_m();
        let mut offset = vec![0.0; xs.len()];
        for _ in 0..30 {
            for i in 0..xs.len() {
                offset[i] = eta[i] + s * (xs[i] - x_ref);
            }
            let sw = self.sweep(ny, nz, c0, &offset);
            let f1 = sw.volume - volume;
            let f2 = sw.moment_x - lcg * volume;
            if f1.abs() <= 1e-13 * volume && f2.abs() <= 1e-13 * volume * length {
                return Some((c0, s, sw));
            }
            let (a, b, c, d) = (
                sw.waterplane,
                sw.waterplane_r,
                sw.waterplane_x,
                sw.waterplane_xr,
            );
            let det = a * d - b * c;
            if !(det.is_finite() && det > 0.0) {
                return None;
            }
            let dc = (d * f1 - b * f2) / det;
            let ds = (a * f2 - c * f1) / det;
            c0 -= dc;
            s -= ds;
            if !(c0.is_finite() && s.is_finite()) {
                return None;
            }
            if dc.abs() <= 1e-15 * (1.0 + c0.abs()) && ds.abs() <= 1e-15 {
                // Converged to rounding: the sums at the final (c0, s).
                for i in 0..xs.len() {
                    offset[i] = eta[i] + s * (xs[i] - x_ref);
                }
                return Some((c0, s, self.sweep(ny, nz, c0, &offset)));
            }
        }
        None
    }

    /// The hull balanced at `heel_rad` for `loading`, in calm water (`wave` None) or on the
    /// wave. Heave always; trim as the loading says (fixed slope, or free: LCB = LCG by a joint
    /// Newton iteration on height and slope with the exact Jacobian, and where that does not
    /// converge by Brent's method on the slope with the heave balanced at every trial slope).
    pub fn float(
        &self,
        loading: &Loading,
        heel_rad: f64,
        wave: Option<&Wave>,
    ) -> Result<Floating, HullError> {
        self.float_with(loading, heel_rad, wave, true)
    }

    /// [`Hull::float`], with free trim by the joint Newton iteration first (`newton`) or by the
    /// nested bracketed search alone (the fallback, kept callable so tests compare the two).
    pub(super) fn float_with(
        &self,
        loading: &Loading,
        heel_rad: f64,
        wave: Option<&Wave>,
        newton: bool,
    ) -> Result<Floating, HullError> {
        if !heel_rad.is_finite() {
            return Err(HullError::BadParameter {
                name: "heel",
                rule: "must be finite (rad)",
                value: heel_rad,
            });
        }
        let volume = loading.volume_m3;
        if volume > self.capacity_m3() {
            return Err(HullError::CannotFloat {
                what: describe(heel_rad, wave),
                volume_m3: volume,
                capacity_m3: self.capacity_m3(),
            });
        }
        let (ny, nz) = (-heel_rad.sin(), heel_rad.cos());
        let xs = self.offsets().stations();
        let eta: Vec<f64> = xs
            .iter()
            .map(|&x| wave.map_or(0.0, |w| w.elevation(x)))
            .collect();
        let extents: Vec<(f64, f64)> = self.sections().iter().map(|s| s.extent(ny, nz)).collect();
        // The last height found starts the next search (the trim iteration changes it little).
        let last = std::cell::Cell::new(f64::NAN);
        let heave = |slope: f64| {
            let (c0, s) = self.balance_heave(volume, ny, nz, slope, &eta, &extents, last.get());
            last.set(c0);
            (c0, s)
        };
        let (slope, (c0, s)) = match loading.trim {
            Trim::Fixed { slope } => (slope, heave(slope)),
            Trim::Free { lcg_m } => {
                if newton
                    && let Some((c0, slope, s)) =
                        self.balance_free_newton(volume, lcg_m, ny, nz, &eta, &extents)
                {
                    return Ok(self.floating(loading, heel_rad, c0, slope, s));
                }
                let lcb = |slope: f64| -> Result<f64, HullError> {
                    let (_, s) = heave(slope);
                    Ok(s.moment_x / s.volume - lcg_m)
                };
                // Bracket the slope, widening from (depth + beam) / length; LCB moves forward
                // as the bow sinks, so g(slope) = LCB - LCG increases.
                let w = self.offsets().waterlines();
                let beam = 2.0
                    * self
                        .offsets()
                        .half_breadths()
                        .iter()
                        .flatten()
                        .copied()
                        .fold(0.0, f64::max);
                let mut reach = (w[w.len() - 1] - w[0] + beam) / self.length_m();
                let (mut ga, mut gb) = (lcb(-reach)?, lcb(reach)?);
                let mut tries = 0;
                while ga * gb > 0.0 && tries < 6 {
                    reach *= 2.0;
                    (ga, gb) = (lcb(-reach)?, lcb(reach)?);
                    tries += 1;
                }
                if ga * gb > 0.0 || !(ga.is_finite() && gb.is_finite()) {
                    return Err(HullError::NoTrimBalance {
                        what: describe(heel_rad, wave),
                        lcg_m,
                        lcb_lo_m: ga + lcg_m,
                        lcb_hi_m: gb + lcg_m,
                    });
                }
                let slope = brent(lcb, -reach, reach, ga, gb, 1e-13)?;
                (slope, heave(slope))
            }
        };
        Ok(self.floating(loading, heel_rad, c0, slope, s))
    }

    fn floating(
        &self,
        loading: &Loading,
        heel_rad: f64,
        c0: f64,
        slope: f64,
        s: Sweep,
    ) -> Floating {
        let v = s.volume;
        let centre = [s.moment_x / v, s.moment_y / v, s.moment_z / v];
        let kn = centre[1] * heel_rad.cos() + centre[2] * heel_rad.sin();
        Floating {
            heel_rad,
            height_m: c0,
            trim_slope: slope,
            volume_m3: v,
            centre_of_buoyancy_m: centre,
            kn_m: kn,
            gz_m: kn - loading.kg_m * heel_rad.sin(),
        }
    }

    /// GZ at each heel (rad), m, in calm water or on the wave.
    pub fn gz_curve(
        &self,
        loading: &Loading,
        heels_rad: &[f64],
        wave: Option<&Wave>,
    ) -> Result<Vec<f64>, HullError> {
        heels_rad
            .iter()
            .map(|&phi| Ok(self.float(loading, phi, wave)?.gz_m))
            .collect()
    }

    /// GM upright in calm water or on the wave, m: KB + I_T / V - KG, with I_T = int (2/3) y^3
    /// dx over the half-breadths y at the local waterline of each station (zero where a station
    /// is dry or wholly immersed), linear between stations as upright; the initial slope of the
    /// GZ curve on that wave.
    pub fn gm(&self, loading: &Loading, wave: Option<&Wave>) -> Result<f64, HullError> {
        let f = self.float(loading, 0.0, wave)?;
        let xs = self.offsets().stations();
        let y: Vec<f64> = (0..xs.len())
            .map(|i| {
                let z = f.height_m
                    + f.trim_slope * (xs[i] - self.x_ref_m())
                    + wave.map_or(0.0, |w| w.elevation(xs[i]));
                self.offsets().half_breadth_at(i, z)
            })
            .collect();
        let (_, _, _, it) = waterplane(xs, &y);
        Ok(f.centre_of_buoyancy_m[2] + it / f.volume_m3 - loading.kg_m)
    }

    /// Cross curves: KN (m) for each displaced volume (rows, m^3) and heel (columns, rad) in
    /// calm water, as a stability booklet tabulates them and `[cross_curves]` reads them. Trim
    /// fixed at even keel, or free with LCG at the upright even-keel LCB of each volume.
    pub fn cross_curves(
        &self,
        volumes_m3: &[f64],
        heels_rad: &[f64],
        free_trim: bool,
    ) -> Result<Vec<Vec<f64>>, HullError> {
        volumes_m3
            .iter()
            .map(|&v| {
                let draught = self.draught_for_volume(v)?;
                let loading = Loading::at_draught(self, draught, 0.0, free_trim)?;
                heels_rad
                    .iter()
                    .map(|&phi| Ok(self.float(&loading, phi, None)?.kn_m))
                    .collect()
            })
            .collect()
    }

    /// GZ over `heels_rad` and GM on the regular wave of `wave_length_m` and `wave_height_m`,
    /// for `crest_positions` crests spread evenly over one wave length from amidships.
    pub fn gz_in_waves(
        &self,
        loading: &Loading,
        wave_length_m: f64,
        wave_height_m: f64,
        heels_rad: &[f64],
        crest_positions: usize,
    ) -> Result<WaveGz, HullError> {
        if crest_positions == 0 {
            return Err(HullError::BadParameter {
                name: "crest_positions",
                rule: "must be at least 1",
                value: 0.0,
            });
        }
        let crest_x_m: Vec<f64> = (0..crest_positions)
            .map(|j| self.x_ref_m() + j as f64 * wave_length_m / crest_positions as f64)
            .collect();
        let mut gz_m = Vec::with_capacity(crest_positions);
        let mut gm_m = Vec::with_capacity(crest_positions);
        for &xc in &crest_x_m {
            let wave = Wave::new(wave_length_m, wave_height_m, xc)?;
            gz_m.push(self.gz_curve(loading, heels_rad, Some(&wave))?);
            gm_m.push(self.gm(loading, Some(&wave))?);
        }
        Ok(WaveGz {
            wave_length_m,
            wave_height_m,
            heel_rad: heels_rad.to_vec(),
            crest_x_m,
            gz_m,
            gm_m,
        })
    }
}
