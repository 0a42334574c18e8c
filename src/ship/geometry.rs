//! The `[geometry]` table, validated: the hull as an offsets table, and the loading condition's
//! hydrostatics and cross curves computed from it (docs/hull.md, docs/ship-file.md).
//!
//! The seam with the rest of capsize is the cross curves: the hull gives KN over heel and
//! displacement (rows at a fixed set of draughts plus the condition's own displacement, exact),
//! the draught and KM per row, exactly what a `[cross_curves]` table gives. The loading condition,
//! `[[condition]]`s and `kg-limit`'s curve then follow the cross-curve path unchanged.
//!
//! Trim: where the hull is symmetric fore and aft (stations and rows mirror about mid-length) the
//! ship heels at even keel, which is then also the free-trim balance; otherwise the trim is free
//! at every heel with the centre of gravity along the ship at the upright even-keel LCB of each
//! displacement (the ship floats at even keel upright).

use super::*;
use crate::hull::{self, HullError, Offsets};
use file::GeometryFile;

/// Default heel angles of the computed KN / GZ table, deg: 0 to 90 every 5.
pub const DEFAULT_GEOMETRY_HEELS_DEG: (f64, f64, usize) = (0.0, 5.0, 19);

/// Fractions of the depth of the offsets table (lowest to top waterline) at which the cross
/// curves get a row, beside the loading condition's own displacement.
const ROW_DRAUGHT_FRACTIONS: [f64; 9] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];

/// Relative difference above which a given `hull.displacement_t`, `hull.block_coefficient` or
/// `hull.gm_m` is reported as disagreeing with the value computed from the hull.
const DISAGREE: f64 = 0.01;

/// The validated hull geometry with the settings of its computed tables.
#[derive(Debug, Clone, Serialize)]
pub struct Geometry {
    /// The hull ready for integration (not written to summaries: the offsets are in the file).
    #[serde(skip)]
    pub hull: hull::Hull,
    /// Number of stations.
    pub stations: usize,
    /// Number of waterlines.
    pub waterlines: usize,
    /// Whether the trim is free at heel (the hull is not symmetric fore and aft).
    pub free_trim: bool,
}

impl Geometry {
    /// The loading condition `condition` on this hull: its displaced volume at its draught, KG
    /// with the free-surface correction, and the trim held at even keel or (with `free`) free
    /// with the centre of gravity along the ship at the upright even-keel LCB.
    pub fn loading(
        &self,
        condition: &Hull,
        free: bool,
    ) -> std::result::Result<hull::Loading, HullError> {
        let up = self
            .hull
            .upright(condition.draft, condition.water_density)?;
        let trim = if free {
            hull::Trim::Free { lcg_m: up.lcb_m }
        } else {
            hull::Trim::Fixed { slope: 0.0 }
        };
        hull::Loading::new(
            up.volume_m3,
            condition.kg + condition.free_surface_correction,
            trim,
        )
    }
}

/// An offsets-table error of the core, prefixed by the file name (the message names the key).
pub(super) fn hull_err(c: &Check, e: HullError) -> Error {
    input_err!("{}: {e}", c.origin)
}

/// Validate `[geometry]`: the offsets table, its heels and fit degree.
pub(super) fn validate(c: &Check, g: &GeometryFile) -> Result<(Geometry, Vec<f64>, usize)> {
    let offsets = Offsets::new(
        g.stations_m.clone(),
        g.waterlines_m.clone(),
        g.half_breadths_m.clone(),
    )
    .map_err(|e| hull_err(c, e))?;
    let free_trim = !symmetric_fore_and_aft(&offsets);
    let hull = hull::Hull::new(offsets).map_err(|e| hull_err(c, e))?;
    let heel_deg: Vec<f64> = match &g.heel_deg {
        Some(h) => h.clone(),
        None => {
            let (start, step, n) = DEFAULT_GEOMETRY_HEELS_DEG;
            (0..n).map(|k| start + step * k as f64).collect()
        }
    };
    let key = "geometry.heel_deg";
    if heel_deg.len() < 2 {
        return Err(c.err(
            key,
            format_args!("needs at least 2 angles; found {}", heel_deg.len()),
        ));
    }
    c.finite_list(key, &heel_deg)?;
    if heel_deg[0] < 0.0 {
        return Err(c.err(
            key,
            format_args!("must start at 0 or above; found {}", heel_deg[0]),
        ));
    }
    c.increasing(key, &heel_deg)?;
    if heel_deg[heel_deg.len() - 1] > 180.0 {
        return Err(c.err(
            key,
            format_args!(
                "must not exceed 180; found {}",
                heel_deg[heel_deg.len() - 1]
            ),
        ));
    }
    let fit_degree = match g.fit_degree {
        None => DEFAULT_FIT_DEGREE,
        Some(d) if (3..=15).contains(&d) && d % 2 == 1 => d as usize,
        Some(d) => {
            return Err(c.err(
                "geometry.fit_degree",
                format_args!("must be odd and in 3..=15; found {d}"),
            ));
        }
    };
    let free = (fit_degree - 1) / 2;
    let informative = heel_deg.iter().filter(|&&h| h > 0.0).count();
    if informative < free {
        return Err(c.err(
            key,
            format_args!(
                "has {informative} angles above 0 deg; a fit of degree {fit_degree} (`geometry.fit_degree`) needs at least {free}"
            ),
        ));
    }
    let stations = hull.offsets().stations().len();
    let waterlines = hull.offsets().waterlines().len();
    Ok((
        Geometry {
            hull,
            stations,
            waterlines,
            free_trim,
        },
        heel_deg.iter().map(|h| h.to_radians()).collect(),
        fit_degree,
    ))
}

/// Stations mirrored about mid-length and each row equal to its mirror (to 1e-9 relative).
fn symmetric_fore_and_aft(o: &Offsets) -> bool {
    let (x, rows) = (o.stations(), o.half_breadths());
    let n = x.len();
    let (sum, span) = (x[0] + x[n - 1], x[n - 1] - x[0]);
    (0..n).all(|i| {
        let j = n - 1 - i;
        let scale = rows[i]
            .iter()
            .chain(&rows[j])
            .fold(1e-300_f64, |m, v| m.max(v.abs()));
        (x[i] + x[j] - sum).abs() <= 1e-9 * span
            && rows[i]
                .iter()
                .zip(&rows[j])
                .all(|(a, b)| (a - b).abs() <= 1e-9 * scale)
    })
}

/// The loading condition from the hull: the draught (`hull.draft_m`, or from
/// `hull.displacement_t`), the hydrostatics there, GM = KM - KG - FSM / displacement, and the
/// cross curves. Returns the hull, the condition's KN row and the cross curves, and the
/// warnings for given values that disagree with the hull.
pub(super) fn condition(
    c: &Check,
    h: &HullFile,
    g: &Geometry,
    heel: Vec<f64>,
    fit_degree: usize,
) -> Result<(Hull, Hydrostatics, CrossCurves, Vec<String>)> {
    let lpp = c.positive("hull.lpp_m", h.lpp_m)?;
    let breadth = c.positive("hull.breadth_m", h.breadth_m)?;
    let depth = c.positive("hull.depth_m", h.depth_m)?;
    let rho_t = c
        .opt_positive("hull.water_density_t_m3", h.water_density_t_m3)?
        .unwrap_or(DEFAULT_WATER_DENSITY_T_M3);
    let rho = rho_t * 1000.0;
    let kg = c.positive("hull.kg_m", h.kg_m)?;
    let hull = &g.hull;
    let mut warnings = Vec::new();
    let draft = match (h.draft_m, h.displacement_t) {
        (Some(d), _) => c.positive("hull.draft_m", d)?,
        (None, Some(t)) => {
            let t = c.positive("hull.displacement_t", t)?;
            hull.draught_for_displacement(t * 1000.0, rho)
                .map_err(|e| c.err("hull.displacement_t", format_args!("= {t} t: {e}")))?
        }
        (None, None) => {
            return Err(c.err(
                "hull.draft_m",
                "is missing: with `[geometry]` the condition needs `hull.draft_m` or `hull.displacement_t`",
            ));
        }
    };
    let w = hull.offsets().waterlines();
    let up = hull.upright(draft, rho).map_err(|e| {
        c.err(
            "hull.draft_m",
            format_args!(
                "= {draft} m: {e} (`geometry.waterlines_m` spans {} to {} m)",
                w[0],
                w[w.len() - 1]
            ),
        )
    })?;
    let displacement = up.displacement_kg;
    if h.draft_m.is_some()
        && let Some(t) = h.displacement_t
    {
        let t = c.positive("hull.displacement_t", t)?;
        if (t * 1000.0 - displacement).abs() > DISAGREE * displacement {
            warnings.push(format!(
                "`hull.displacement_t` = {t} t disagrees with the hull's {:.1} t at `hull.draft_m` = {draft} m (`[geometry]`); the hull's value is used",
                displacement / 1000.0
            ));
        }
    }
    let (gm, fs) = super::hull::condition_gm(c, h, kg, up.km_m, displacement, " (`[geometry]`)")?;
    if let Some(v) = h.gm_m {
        let v = c.positive("hull.gm_m", v)?;
        if (v - gm).abs() > DISAGREE * gm {
            warnings.push(format!(
                "`hull.gm_m` = {v} m disagrees with GM = KM - KG - FSM / displacement = {:.4} m from the hull (`[geometry]`); the hull's value is used",
                gm
            ));
        }
    }
    let cb = displacement / (rho * lpp * breadth * draft);
    if !(cb > 0.0 && cb <= 1.0) {
        return Err(c.err(
            "hull.breadth_m",
            format_args!(
                "and `hull.lpp_m` give a block coefficient displacement / (rho Lpp B d) = {cb:.3} for the hull of `[geometry]` at draught {draft} m; it must be in (0, 1]: are Lpp and B those of the offsets?"
            ),
        ));
    }
    if let Some(v) = h.block_coefficient {
        let v = c.in_open_closed("hull.block_coefficient", v, 0.0, 1.0)?;
        if (v - cb).abs() > DISAGREE * cb {
            warnings.push(format!(
                "`hull.block_coefficient` = {v} disagrees with displacement / (rho Lpp B d) = {cb:.4} from the hull (`[geometry]`); the hull's value is used"
            ));
        }
    }
    let cross = cross_curves(c, g, rho, (displacement, draft, up.km_m), heel, fit_degree)?;
    let row = cross
        .displacement
        .iter()
        .position(|&d| d == displacement)
        .expect("the condition's displacement is a row of its cross curves");
    let hydro = Hydrostatics {
        draft,
        km: up.km_m,
        kn: cross.kn[row].clone(),
    };
    let mut file = h.clone();
    file.displacement_t = Some(displacement / 1000.0);
    let mut ship_hull = hull_rest(
        c,
        &file,
        [lpp, breadth, depth, draft, cb, rho_t, kg, gm],
        Some(up.km_m),
    )?;
    ship_hull.free_surface_correction = fs;
    Ok((ship_hull, hydro, cross, warnings))
}

/// KN over the heels for the condition's displacement and for the rows at
/// [`ROW_DRAUGHT_FRACTIONS`] of the table's depth (rows within 0.1 % of the condition's are left
/// out, so the condition's row is exact and the displacements increase strictly).
fn cross_curves(
    c: &Check,
    g: &Geometry,
    rho: f64,
    condition: (f64, f64, f64),
    heel: Vec<f64>,
    fit_degree: usize,
) -> Result<CrossCurves> {
    let hull = &g.hull;
    let displacement = condition.0;
    let w = hull.offsets().waterlines();
    let (lo, top) = (w[0], w[w.len() - 1]);
    let mut rows: Vec<(f64, f64, f64)> = Vec::new(); // (displacement kg, draught, KM)
    for f in ROW_DRAUGHT_FRACTIONS {
        let d = lo + f * (top - lo);
        // A draught with no waterplane (a keel below the hull's bottom) gives no row.
        if let Ok(u) = hull.upright(d, rho)
            && (u.displacement_kg - displacement).abs() > 1e-3 * displacement
        {
            rows.push((u.displacement_kg, d, u.km_m));
        }
    }
    rows.push(condition);
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Each row at its own draught: KN of the upright even-keel condition there.
    let kn = rows
        .iter()
        .map(|r| {
            let loading = hull::Loading::at_draught(hull, r.1, 0.0, g.free_trim)?;
            heel.iter()
                .map(|&phi| Ok(hull.float(&loading, phi, None)?.kn_m))
                .collect::<std::result::Result<Vec<f64>, HullError>>()
        })
        .collect::<std::result::Result<Vec<_>, HullError>>()
        .map_err(|e| c.err("geometry", format_args!("gives no cross curves: {e}")))?;
    Ok(CrossCurves {
        heel,
        displacement: rows.iter().map(|r| r.0).collect(),
        kn,
        draft: rows.iter().map(|r| r.1).collect(),
        km: rows.iter().map(|r| r.2).collect(),
        fit_degree,
    })
}

#[cfg(test)]
mod tests {
    use super::super::parse_str;

    /// A box 60 x 12 x 7 m as offsets (exact: KB = d/2, BM = B^2 / (12 d)), draught 4 m.
    fn box_file(extra_hull: &str, stations: &str, rows: &str) -> String {
        format!(
            "name = \"box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\ndraft_m = 4.0\nkg_m = 4.0\n{extra_hull}\n[roll]\nradius_of_gyration_m = 4.8\nlinear_damping = 4.0e6\nquadratic_damping = 2.0e7\n[geometry]\nstations_m = {stations}\nwaterlines_m = [0.0, 7.0]\nhalf_breadths_m = {rows}\n"
        )
    }

    const TWO: &str = "[0.0, 60.0]";
    const ROWS: &str = "[[6.0, 6.0], [6.0, 6.0]]";

    #[test]
    fn a_box_condition_is_the_closed_form() {
        // Delta = 1025 * 60 * 12 * 4 = 2 952 000 kg; KM = 2 + 144 / 48 = 5; GM = 1; CB = 1.
        let s = parse_str(&box_file("", TWO, ROWS), "t.toml").unwrap();
        assert!((s.hull.displacement - 2_952_000.0).abs() < 1e-6);
        assert!((s.hull.gm - 1.0).abs() < 1e-12, "{}", s.hull.gm);
        assert!((s.hull.block_coefficient - 1.0).abs() < 1e-12);
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        let g = s.geometry.as_ref().unwrap();
        assert!(!g.free_trim, "a box is symmetric fore and aft");
        let x = s.cross_curves.as_ref().unwrap();
        // Rows at 0.7, 1.4, ..., 6.3 m and the condition's 4.0 m: 10, increasing.
        assert_eq!(x.displacement.len(), 10);
        assert!(x.displacement.windows(2).all(|w| w[1] > w[0]));
        assert!(x.displacement.contains(&s.hull.displacement));
    }

    #[test]
    fn given_values_that_disagree_are_warnings_naming_both() {
        let s = parse_str(
            &box_file(
                "gm_m = 1.2\ndisplacement_t = 3000.0\nblock_coefficient = 0.9",
                TWO,
                ROWS,
            ),
            "t.toml",
        )
        .unwrap();
        let all = s.warnings.join("\n");
        for f in [
            "`hull.gm_m` = 1.2 m",
            "1.0000 m",
            "`hull.displacement_t` = 3000 t",
            "2952.0 t",
            "`hull.block_coefficient` = 0.9",
            "1.0000",
        ] {
            assert!(all.contains(f), "`{f}` not in {all}");
        }
        // Within 1 %: no warning.
        let s = parse_str(&box_file("gm_m = 1.005", TWO, ROWS), "t.toml").unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    }

    #[test]
    fn an_asymmetric_hull_trims_freely() {
        // Three stations, the aft one narrower: not symmetric fore and aft.
        let s = parse_str(
            &box_file(
                "",
                "[0.0, 30.0, 60.0]",
                "[[4.0, 4.0], [6.0, 6.0], [6.0, 6.0]]",
            ),
            "t.toml",
        )
        .unwrap();
        assert!(s.geometry.as_ref().unwrap().free_trim);
    }

    #[test]
    fn the_condition_and_the_lever_are_checked() {
        let e = parse_str(
            &box_file("", TWO, ROWS).replace("draft_m = 4.0\n", ""),
            "t.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`hull.draft_m` is missing: with `[geometry]`"),
            "{e}"
        );
        let e = parse_str(
            &format!(
                "{}[gz]\npolynomial = [1.0, -0.5]\n",
                box_file("", TWO, ROWS)
            ),
            "t.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`gz` and `[geometry]` both give the righting lever"),
            "{e}"
        );
        let e = parse_str(
            &box_file("", TWO, ROWS).replace("kg_m = 4.0", "kg_m = 5.5"),
            "t.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`hull.kg_m` = 5.5 gives GM") && e.contains("5.0000 - 5.5"),
            "{e}"
        );
        let e = parse_str(
            &box_file("", TWO, ROWS).replace("draft_m = 4.0", "draft_m = 7.5"),
            "t.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("t.toml: `hull.draft_m` = 7.5 m"), "{e}");
    }
}
