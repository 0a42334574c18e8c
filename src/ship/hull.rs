//! The `[hull]`, `[bilge_keel]` and `[wind]` tables, validated: hull, bilge, bilge keels, windage.

use super::*;

/// `[wind]` (SI): the steady beam wind of IS Code 2008 A 2.3.2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Wind {
    /// Wind pressure P, Pa (default 504).
    #[serde(rename = "pressure_pa")]
    pub pressure: f64,
    /// Projected lateral area A above the waterline, m^2.
    #[serde(rename = "lateral_area_m2")]
    pub lateral_area: f64,
    /// Z: centre of A to the centre of the underwater lateral area, m.
    #[serde(rename = "lever_m")]
    pub lever: f64,
    /// Height of the centre of A above the baseline when the file gave it instead of Z
    /// (then Z = this - d/2), m.
    #[serde(rename = "centroid_height_m")]
    pub centroid_height: Option<f64>,
}

/// Bilge form, for the factor k of the weather criterion (IS Code 2008 A 2.3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bilge {
    /// Round bilge (the default).
    Round,
    /// Sharp (hard-chine) bilge: k = 0.7.
    Sharp,
}

impl Bilge {
    /// `"round"` or `"sharp"`.
    pub fn id(self) -> &'static str {
        match self {
            Bilge::Round => "round",
            Bilge::Sharp => "sharp",
        }
    }
}

/// Whether the roll equation carries a steady wind heeling moment (`waves.wind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WindMode {
    /// No wind moment (the default).
    None,
    /// The constant heeling moment W lw1 on the right side of the roll equation.
    Steady,
}

/// Hull dimensions and loading condition (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Hull {
    /// Length between perpendiculars, m.
    #[serde(rename = "lpp_m")]
    pub lpp: f64,
    /// Moulded breadth, m.
    #[serde(rename = "breadth_m")]
    pub breadth: f64,
    /// Depth, m.
    #[serde(rename = "depth_m")]
    pub depth: f64,
    /// Mean draught, m.
    #[serde(rename = "draft_m")]
    pub draft: f64,
    /// Block coefficient CB.
    pub block_coefficient: f64,
    /// Midship coefficient CM, if given.
    pub midship_coefficient: Option<f64>,
    /// Length over all, m (information only).
    #[serde(rename = "loa_m")]
    pub loa: Option<f64>,
    /// Waterline length, m (default lpp).
    #[serde(rename = "lwl_m")]
    pub lwl: f64,
    /// Displacement mass, kg (default rho * CB * Lpp * B * d).
    #[serde(rename = "displacement_kg")]
    pub displacement: f64,
    /// Water density, kg/m^3 (default 1025).
    #[serde(rename = "water_density_kg_m3")]
    pub water_density: f64,
    /// Ship speed, m/s (0 = dead ship).
    #[serde(rename = "speed_m_s")]
    pub speed: f64,
    /// Centre of gravity above keel, m.
    #[serde(rename = "kg_m")]
    pub kg: f64,
    /// Initial metacentric height GM (free-surface corrected), m.
    #[serde(rename = "gm_m")]
    pub gm: f64,
    /// Flooding angle, rad, if given (caps the area criteria).
    #[serde(rename = "flooding_angle_rad")]
    pub flooding_angle: Option<f64>,
    /// Free-surface correction FSM / displacement, m (a virtual rise of G; cross curves only).
    #[serde(rename = "free_surface_correction_m")]
    pub free_surface_correction: f64,
    /// KM from the hydrostatics, m (cross curves only).
    #[serde(rename = "km_m")]
    pub km: Option<f64>,
    /// Bilge form (default round).
    pub bilge: Bilge,
    /// Deck-edge immersion angle, rad, if given.
    #[serde(rename = "deck_edge_angle_rad")]
    pub deck_edge_angle: Option<f64>,
}

/// Bilge keel proportions in Ikeda's sense.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BilgeKeel {
    /// bBK / B.
    pub breadth_ratio: f64,
    /// lBK / Lpp.
    pub length_ratio: f64,
    /// Total area Ak of the weather criterion, m^2, if given (`bilge_keel.area_m2`).
    #[serde(rename = "area_m2")]
    pub area: Option<f64>,
}

impl BilgeKeel {
    /// Ak, m^2: as given, or two keels of lBK x bBK (2 lBK bBK).
    pub fn area(&self, lpp: f64, breadth: f64) -> f64 {
        self.area
            .unwrap_or(2.0 * (self.length_ratio * lpp) * (self.breadth_ratio * breadth))
    }
}

/// The hull and loading condition; with cross curves also the hydrostatics at the condition's
/// displacement (from `hull.displacement_t`, or `hull.draft_m` read backwards).
pub(super) fn hull(
    c: &Check,
    h: &HullFile,
    cross: Option<&CrossCurves>,
) -> Result<(Hull, Option<Hydrostatics>)> {
    let lpp = c.positive("hull.lpp_m", h.lpp_m)?;
    let breadth = c.positive("hull.breadth_m", h.breadth_m)?;
    let depth = c.positive("hull.depth_m", h.depth_m)?;
    let rho_t = c
        .opt_positive("hull.water_density_t_m3", h.water_density_t_m3)?
        .unwrap_or(DEFAULT_WATER_DENSITY_T_M3);
    let kg = c.positive("hull.kg_m", h.kg_m)?;
    let Some(cross) = cross else {
        if let Some(v) = h.free_surface_moment_t_m {
            return Err(c.err(
                "hull.free_surface_moment_t_m",
                format_args!(
                    "applies to `[cross_curves]` files; with a `[gz]` table give the free-surface corrected `hull.gm_m` and GZ; found {v}"
                ),
            ));
        }
        let draft = c.positive("hull.draft_m", required(c, "draft_m", h.draft_m)?)?;
        let cb = c.in_open_closed(
            "hull.block_coefficient",
            required(c, "block_coefficient", h.block_coefficient)?,
            0.0,
            1.0,
        )?;
        let gm = c.positive("hull.gm_m", required(c, "gm_m", h.gm_m)?)?;
        let hull = hull_rest(c, h, [lpp, breadth, depth, draft, cb, rho_t, kg, gm], None)?;
        return Ok((hull, None));
    };
    let (lo, hi) = cross.range();
    let displacement = match (h.displacement_t, h.draft_m) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                "hull.draft_m",
                "and `hull.displacement_t` both fix the condition with `[cross_curves]`; give one of them",
            ));
        }
        (None, None) => {
            return Err(c.err(
                "hull.displacement_t",
                "is missing: with `[cross_curves]` the condition needs `hull.displacement_t` or `hull.draft_m`",
            ));
        }
        (Some(v), None) => c.positive("hull.displacement_t", v)? * 1000.0,
        (None, Some(d)) => {
            let d = c.positive("hull.draft_m", d)?;
            cross.displacement_at_draft(d).ok_or_else(|| {
                c.err(
                    "hull.draft_m",
                    format_args!(
                        "= {d} lies outside the draughts of `cross_curves.draft_m` ({} to {} m)",
                        cross.draft[0],
                        cross.draft[cross.draft.len() - 1]
                    ),
                )
            })?
        }
    };
    let hydro = cross.at(displacement).ok_or_else(|| {
        c.err(
            "hull.displacement_t",
            format_args!(
                "= {} t lies outside `cross_curves.displacement_t` ({} to {} t); the cross curves are not extrapolated",
                displacement / 1000.0,
                lo / 1000.0,
                hi / 1000.0
            ),
        )
    })?;
    if let Some(v) = h.gm_m {
        return Err(c.err(
            "hull.gm_m",
            format_args!(
                "follows from `[cross_curves]` (KM - KG - FSM / displacement = {:.4} m); set `hull.kg_m` instead; found {v}",
                hydro.km - kg - h.free_surface_moment_t_m.unwrap_or(0.0) * 1000.0 / displacement
            ),
        ));
    }
    let (gm, fs) = condition_gm(c, h, kg, hydro.km, displacement, "")?;
    let draft = hydro.draft;
    let cb = match h.block_coefficient {
        Some(v) => c.in_open_closed("hull.block_coefficient", v, 0.0, 1.0)?,
        None => displacement / 1000.0 / (rho_t * lpp * breadth * draft),
    };
    if !(cb > 0.0 && cb <= 1.0) {
        return Err(c.err(
            "cross_curves.draft_m",
            format_args!(
                "gives a block coefficient displacement / (rho Lpp B d) = {cb:.3} at {:.1} t (draught {draft:.3} m); it must be in (0, 1]",
                displacement / 1000.0
            ),
        ));
    }
    let mut file = h.clone();
    file.displacement_t = Some(displacement / 1000.0);
    let mut hull = hull_rest(
        c,
        &file,
        [lpp, breadth, depth, draft, cb, rho_t, kg, gm],
        Some(hydro.km),
    )?;
    hull.free_surface_correction = fs;
    Ok((hull, Some(hydro)))
}

/// GM = KM - KG - FSM / displacement of a loading condition whose KM (m) comes from the cross
/// curves or the hull (`source`, written after the displacement in the message, e.g.
/// " (`[geometry]`)"), at `displacement` (kg), with the free-surface correction FSM /
/// displacement (m): an error naming `hull.kg_m` unless GM is positive.
pub(super) fn condition_gm(
    c: &Check,
    h: &HullFile,
    kg: f64,
    km: f64,
    displacement: f64,
    source: &str,
) -> Result<(f64, f64)> {
    let fsm = c
        .opt_non_negative("hull.free_surface_moment_t_m", h.free_surface_moment_t_m)?
        .unwrap_or(0.0);
    let fs = fsm * 1000.0 / displacement;
    let gm = km - kg - fs;
    if gm <= 0.0 || gm.is_nan() {
        return Err(c.err(
            "hull.kg_m",
            format_args!(
                "= {kg} gives GM = KM - KG - FSM / displacement = {km:.4} - {kg} - {fs:.4} = {gm:.4} m at {:.1} t{source}; GM must be positive",
                displacement / 1000.0
            ),
        ));
    }
    Ok((gm, fs))
}

/// The rest of the hull, once the condition's draught, CB and GM are known.
pub(super) fn hull_rest(
    c: &Check,
    h: &HullFile,
    [lpp, breadth, depth, draft, cb, rho_t, kg, gm]: [f64; 8],
    km: Option<f64>,
) -> Result<Hull> {
    if draft > depth {
        return Err(c.err(
            "hull.draft_m",
            format_args!("must not exceed `hull.depth_m` ({depth}); found {draft}"),
        ));
    }
    let cm = h
        .midship_coefficient
        .map(|v| c.in_open_closed("hull.midship_coefficient", v, 0.0, 1.0))
        .transpose()?;
    let loa = c.opt_positive("hull.loa_m", h.loa_m)?;
    let lwl = c.opt_positive("hull.lwl_m", h.lwl_m)?.unwrap_or(lpp);
    // Default displacement: rho CB Lpp B d (docs/ship-file.md), in t before conversion to kg.
    let displacement_t = match h.displacement_t {
        Some(v) => c.positive("hull.displacement_t", v)?,
        None => rho_t * cb * lpp * breadth * draft,
    };
    let speed_kn = c
        .opt_non_negative("hull.speed_kn", h.speed_kn)?
        .unwrap_or(0.0);
    let flooding_angle = h
        .flooding_angle_deg
        .map(|v| c.in_open_closed("hull.flooding_angle_deg", v, 0.0, 90.0))
        .transpose()?
        .map(f64::to_radians);
    let bilge = match h.bilge.as_deref() {
        None | Some("round") => Bilge::Round,
        Some("sharp") => Bilge::Sharp,
        Some(other) => {
            return Err(c.err(
                "hull.bilge",
                format_args!("must be \"round\" or \"sharp\"; found \"{other}\""),
            ));
        }
    };
    let deck_edge_angle = h
        .deck_edge_angle_deg
        .map(|v| c.in_open_closed("hull.deck_edge_angle_deg", v, 0.0, 90.0))
        .transpose()?
        .map(f64::to_radians);
    Ok(Hull {
        lpp,
        breadth,
        depth,
        draft,
        block_coefficient: cb,
        midship_coefficient: cm,
        loa,
        lwl,
        displacement: displacement_t * 1000.0,
        water_density: rho_t * 1000.0,
        speed: speed_kn * KNOT,
        kg,
        gm,
        flooding_angle,
        free_surface_correction: 0.0,
        km,
        bilge,
        deck_edge_angle,
    })
}

pub(super) fn wind(c: &Check, w: Option<&WindFile>, draft: f64) -> Result<Option<Wind>> {
    let Some(w) = w else {
        return Ok(None);
    };
    let lateral_area = c.positive("wind.lateral_area_m2", w.lateral_area_m2)?;
    let pressure = c
        .opt_positive("wind.pressure_pa", w.pressure_pa)?
        .unwrap_or(DEFAULT_WIND_PRESSURE_PA);
    let (lever, centroid_height) = match (w.lever_m, w.centroid_height_m) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                "wind",
                "takes `wind.lever_m` or `wind.centroid_height_m`, not both",
            ));
        }
        (None, None) => {
            return Err(c.err(
                "wind",
                "needs `wind.lever_m` (Z, centre of the windage to the centre of the underwater lateral area) or `wind.centroid_height_m` (centre of the windage above the baseline); found neither",
            ));
        }
        (Some(z), None) => (c.positive("wind.lever_m", z)?, None),
        (None, Some(hc)) => {
            let hc = c.finite("wind.centroid_height_m", hc)?;
            if hc <= draft {
                return Err(c.err(
                    "wind.centroid_height_m",
                    format_args!(
                        "must lie above the waterline (`hull.draft_m` = {draft} m): the windage is the area above it; found {hc}"
                    ),
                ));
            }
            (hc - 0.5 * draft, Some(hc))
        }
    };
    Ok(Some(Wind {
        pressure,
        lateral_area,
        lever,
        centroid_height,
    }))
}
