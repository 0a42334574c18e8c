//! The hull built from an offsets table, its upright hydrostatics at a draught and the draught
//! for a displacement (docs/hull.md 3).

use super::HullError;
use super::offsets::Offsets;
use super::section::Section;
use super::solve::newton_bracketed;

/// A hull ready for integration: one polygon per station and the weights along x.
#[derive(Debug, Clone)]
pub struct Hull {
    offsets: Offsets,
    sections: Vec<Section>,
    weights: Vec<f64>,
    x_weights: Vec<f64>,
    x_ref: f64,
    capacity: f64,
}

/// Sums over the stations of one waterline (section quantities linear in x between stations):
/// the immersed volume, its moments, and the waterplane area (the chords) with the moments that
/// make the Jacobian of (volume, moment_x) in (height, trim slope): with r = x - x_ref,
/// d volume / d c0 = waterplane, d volume / d s = waterplane_r, d moment_x / d c0 = waterplane_x,
/// d moment_x / d s = waterplane_xr.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Sweep {
    pub volume: f64,
    pub moment_x: f64,
    pub moment_y: f64,
    pub moment_z: f64,
    pub waterplane: f64,
    pub waterplane_r: f64,
    pub waterplane_x: f64,
    pub waterplane_xr: f64,
}

/// Upright hydrostatics at one draught, SI. Lengths in m from the aft perpendicular (x = 0 of the
/// stations) and from the base line (z = 0 of the waterlines).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Draught above the base line, m.
    pub draught_m: f64,
    /// Immersed volume, m^3.
    pub volume_m3: f64,
    /// Displacement, kg (rho V).
    pub displacement_kg: f64,
    /// Vertical centre of buoyancy above the base line, m.
    pub kb_m: f64,
    /// Longitudinal centre of buoyancy from the aft perpendicular, m.
    pub lcb_m: f64,
    /// Waterplane area, m^2.
    pub waterplane_area_m2: f64,
    /// Longitudinal centre of flotation from the aft perpendicular, m.
    pub lcf_m: f64,
    /// Transverse metacentric radius I_T / V, m.
    pub bm_m: f64,
    /// Longitudinal metacentric radius I_L / V (I_L about the centre of flotation), m.
    pub bml_m: f64,
    /// Transverse metacentre above the base line, KB + BM, m.
    pub km_m: f64,
    /// Longitudinal metacentre above the base line, KB + BM_L, m.
    pub kml_m: f64,
    /// Largest waterline breadth, m.
    pub breadth_m: f64,
    /// Length used for CB and MCT: the span of the stations, m (the length between
    /// perpendiculars when the table runs from the aft to the forward perpendicular).
    pub length_m: f64,
    /// Block coefficient V / (L B T) with the length, breadth and draught above.
    pub block_coefficient: f64,
    /// Mass per metre of parallel sinkage, rho A_w, kg/m.
    pub immersion_kg_per_m: f64,
    /// Moment to change trim by one metre over the length, Delta BM_L / L, kg m/m (the usual
    /// approximation GM_L ~ BM_L; see [`Hydrostatics::mct_t_m_cm_with_kg`]).
    pub mct_kg_m_per_m: f64,
}

impl Hydrostatics {
    /// Tonnes per centimetre immersion, t/cm.
    pub fn tpc_t_cm(&self) -> f64 {
        self.immersion_kg_per_m * 1e-5
    }

    /// Moment to change trim 1 cm, t m/cm, MCT = Delta GM_L / (100 L) with GM_L ~ BM_L.
    pub fn mct_t_m_cm(&self) -> f64 {
        self.mct_kg_m_per_m * 1e-5
    }

    /// The same with GM_L = KB + BM_L - KG, for a known KG (m); the two differ by the factor
    /// (KB - KG) / BM_L, well under 1 % for ships.
    pub fn mct_t_m_cm_with_kg(&self, kg_m: f64) -> f64 {
        self.displacement_kg * (self.kml_m - kg_m) / self.length_m * 1e-5
    }
}

/// Weights along x for a quantity q known at the stations and linear in x between them (the
/// hull is the ruled surface through the offsets, docs/hull.md 2): int q dx = sum w_i q_i (the
/// trapezoidal rule) and int x q dx = sum wx_i q_i, both exact for that piecewise-linear q.
/// On an interval [a, b] of length h, int x q = h (q_a (2a + b) + q_b (a + 2b)) / 6.
fn linear_weights(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let (mut w, mut wx) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n - 1 {
        let (a, b) = (x[i], x[i + 1]);
        let h = b - a;
        w[i] += 0.5 * h;
        w[i + 1] += 0.5 * h;
        wx[i] += h * (2.0 * a + b) / 6.0;
        wx[i + 1] += h * (a + 2.0 * b) / 6.0;
    }
    (w, wx)
}

/// The waterplane of half-breadths `y` at stations `x`, linear between stations, integrated
/// interval by interval: (area, int x dA, int x^2 dA) exactly, I_T = (2/3) int y^3 dx by the
/// trapezoidal rule.
pub(crate) fn waterplane(x: &[f64], y: &[f64]) -> (f64, f64, f64, f64) {
    let (mut area, mut mx, mut mxx, mut it) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..x.len() - 1 {
        let (a, b, ya, yb) = (x[i], x[i + 1], y[i], y[i + 1]);
        let h = b - a;
        area += h * (ya + yb);
        mx += 2.0 * h * (ya * (2.0 * a + b) + yb * (a + 2.0 * b)) / 6.0;
        // int x^2 (ya (b - x) + yb (x - a)) / h dx over [a, b].
        mxx += 2.0
            * h
            * (ya * (3.0 * a * a + 2.0 * a * b + b * b) + yb * (a * a + 2.0 * a * b + 3.0 * b * b))
            / 12.0;
        // I_T by the trapezoidal rule on y^3, not exactly for y linear: the heeled sections are
        // integrated by the trapezoidal rule, and the initial slope of that GZ curve is KB +
        // (2/3) sum w_i y_i^3 / V - KG, so this keeps GM = KM - KG equal to it.
        it += 2.0 / 3.0 * h * 0.5 * (ya * ya * ya + yb * yb * yb);
    }
    (area, mx, mxx, it)
}

pub(crate) fn check_density(rho: f64) -> Result<f64, HullError> {
    if rho.is_finite() && rho > 0.0 {
        Ok(rho)
    } else {
        Err(HullError::BadParameter {
            name: "water_density",
            rule: "must be finite and positive (kg/m^3)",
            value: rho,
        })
    }
}

impl Hull {
    /// The hull of an offsets table; an error if the table encloses no volume.
    pub fn new(offsets: Offsets) -> Result<Self, HullError> {
        let sections = offsets
            .half_breadths()
            .iter()
            .map(|row| Section::new(offsets.waterlines(), row))
            .collect();
        let (weights, x_weights) = linear_weights(offsets.stations());
        let s = offsets.stations();
        let x_ref = 0.5 * (s[0] + s[s.len() - 1]);
        let mut hull = Self {
            offsets,
            sections,
            weights,
            x_weights,
            x_ref,
            capacity: 0.0,
        };
        let top = hull.top();
        hull.capacity = hull.sweep(0.0, 1.0, top, &[]).volume;
        if hull.capacity.is_nan() || hull.capacity <= 0.0 {
            return Err(HullError::NoVolume);
        }
        Ok(hull)
    }

    /// The offsets table.
    pub fn offsets(&self) -> &Offsets {
        &self.offsets
    }

    /// Volume of the whole hull up to the deck (top waterline), m^3.
    pub fn capacity_m3(&self) -> f64 {
        self.capacity
    }

    /// Span of the stations, m.
    pub fn length_m(&self) -> f64 {
        let s = self.offsets.stations();
        s[s.len() - 1] - s[0]
    }

    /// Reference station for the waterline height and trim: mid-way along the stations, m.
    pub fn x_ref_m(&self) -> f64 {
        self.x_ref
    }

    pub(crate) fn top(&self) -> f64 {
        let w = self.offsets.waterlines();
        w[w.len() - 1]
    }

    pub(crate) fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// The waterline `ny y + nz z = c0 + offset_i` in station i (an empty `offset` is zero
    /// everywhere), summed along x.
    pub(crate) fn sweep(&self, ny: f64, nz: f64, c0: f64, offset: &[f64]) -> Sweep {
        let xs = self.offsets.stations();
        let mut s = Sweep::default();
        for (i, section) in self.sections.iter().enumerate() {
            let c = c0 + offset.get(i).copied().unwrap_or(0.0);
            let cut = section.cut(ny, nz, c);
            let w = self.weights[i];
            s.volume += w * cut.area;
            s.moment_x += self.x_weights[i] * cut.area;
            s.moment_y += w * cut.moment_y;
            s.moment_z += w * cut.moment_z;
            s.waterplane += w * cut.chord;
            let r = xs[i] - self.x_ref;
            s.waterplane_r += w * cut.chord * r;
            s.waterplane_x += self.x_weights[i] * cut.chord;
            s.waterplane_xr += self.x_weights[i] * cut.chord * r;
        }
        s
    }

    /// Upright, even-keel hydrostatics at `draught_m` above the base line, in water of density
    /// `rho` (kg/m^3). The draught must lie above the lowest and at or below the top waterline.
    pub fn upright(&self, draught_m: f64, rho: f64) -> Result<Hydrostatics, HullError> {
        let rho = check_density(rho)?;
        let w = self.offsets.waterlines();
        if !(draught_m > w[0] && draught_m <= self.top()) {
            return Err(HullError::BadParameter {
                name: "draught",
                rule: "must lie above the lowest and at or below the top waterline",
                value: draught_m,
            });
        }
        let s = self.sweep(0.0, 1.0, draught_m, &[]);
        let v = s.volume;
        if v.is_nan() || v <= 0.0 {
            return Err(HullError::BadParameter {
                name: "draught",
                rule: "immerses no volume",
                value: draught_m,
            });
        }
        // The waterplane from the half-breadths at the draught, linear between stations.
        let xs = self.offsets.stations();
        let y: Vec<f64> = (0..xs.len())
            .map(|i| self.offsets.half_breadth_at(i, draught_m))
            .collect();
        let (area, mx, mxx, it) = waterplane(xs, &y);
        let ymax = y.iter().copied().fold(0.0, f64::max);
        if area.is_nan() || area <= 0.0 {
            return Err(HullError::BadParameter {
                name: "draught",
                rule: "has no waterplane (zero breadth at every station)",
                value: draught_m,
            });
        }
        let lcf = mx / area;
        let il = mxx - area * lcf * lcf;
        let kb = s.moment_z / v;
        let (bm, bml) = (it / v, il / v);
        let length = self.length_m();
        let breadth = 2.0 * ymax;
        let mass = rho * v;
        Ok(Hydrostatics {
            draught_m,
            volume_m3: v,
            displacement_kg: mass,
            kb_m: kb,
            lcb_m: s.moment_x / v,
            waterplane_area_m2: area,
            lcf_m: lcf,
            bm_m: bm,
            bml_m: bml,
            km_m: kb + bm,
            kml_m: kb + bml,
            breadth_m: breadth,
            length_m: length,
            block_coefficient: v / (length * breadth * draught_m),
            immersion_kg_per_m: rho * area,
            mct_kg_m_per_m: mass * bml / length,
        })
    }

    /// The upright, even-keel draught at which the hull displaces `volume_m3`; an error if that
    /// needs more than the hull up to its top waterline.
    pub fn draught_for_volume(&self, volume_m3: f64) -> Result<f64, HullError> {
        if !(volume_m3.is_finite() && volume_m3 > 0.0) {
            return Err(HullError::BadParameter {
                name: "volume",
                rule: "must be finite and positive (m^3)",
                value: volume_m3,
            });
        }
        if volume_m3 > self.capacity {
            return Err(HullError::CannotFloat {
                what: "upright".into(),
                volume_m3,
                capacity_m3: self.capacity,
            });
        }
        let w = self.offsets.waterlines();
        let (lo, hi) = (w[0], self.top());
        Ok(newton_bracketed(
            |t| {
                let s = self.sweep(0.0, 1.0, t, &[]);
                (s.volume - volume_m3, s.waterplane)
            },
            lo,
            hi,
            0.5 * (lo + hi),
            1e-13 * (hi - lo),
            1e-14 * volume_m3,
        ))
    }

    /// The upright draught for a displacement `mass_kg` in water of density `rho`.
    pub fn draught_for_displacement(&self, mass_kg: f64, rho: f64) -> Result<f64, HullError> {
        let rho = check_density(rho)?;
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(HullError::BadParameter {
                name: "displacement",
                rule: "must be finite and positive (kg)",
                value: mass_kg,
            });
        }
        self.draught_for_volume(mass_kg / rho)
    }
}
