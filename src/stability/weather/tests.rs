//! Checks of the weather criterion against values computed independently: a wall-sided box
//! barge with its exact GZ and closed-form areas, a cubic GZ with analytic roots and areas, and
//! the factor tables evaluated by hand.

use super::*;

/// Box barge 100 x 20 x 6 m, depth 10 m, KG 7.5 m, sea water: Delta = 12 300 t, KB = 3 m,
/// BM = B^2 / (12 d) = 5.5556 m, GM = 1.0556 m. Windage 1500 m^2 at Z = 10 m.
const L: f64 = 100.0;
const B: f64 = 20.0;
const D: f64 = 6.0;
const DEPTH: f64 = 10.0;
const KG: f64 = 7.5;
const BM: f64 = B * B / (12.0 * D);
const GM: f64 = D / 2.0 + BM - KG;

/// Exact wall-sided GZ = sin(phi) (GM + BM tan^2(phi) / 2) (odd in phi).
fn box_gz(phi: f64) -> f64 {
    phi.sin() * (GM + BM * phi.tan().powi(2) / 2.0)
}

/// Its primitive, even in phi: -GM cos(phi) + BM/2 (sec(phi) + cos(phi)), since
/// the integral of sin tan^2 = sin sec^2 - sin is sec + cos.
fn box_primitive(phi: f64) -> f64 {
    -GM * phi.cos() + BM / 2.0 * (1.0 / phi.cos() + phi.cos())
}

fn box_input() -> WeatherInput {
    WeatherInput {
        wind: Wind {
            pressure: 504.0,
            lateral_area: 1500.0,
            lever: 10.0,
            centroid_height: None,
        },
        displacement: 1025.0 * L * B * D,
        breadth: B,
        draft: D,
        lwl: L,
        block_coefficient: 1.0,
        kg: KG,
        gm: GM,
        bilge: Bilge::Round,
        bilge_keel_area: 0.0,
        roll_back_angle: None,
        flooding_angle: None,
        deck_edge_angle: wall_sided_deck_edge(DEPTH, D, B),
        deck_edge_estimated: true,
    }
}

/// The exact GZ tabulated every 1 deg from 0 to 60 deg.
fn box_table() -> GzInput {
    let heel: Vec<f64> = (0..=60).map(|d| (d as f64).to_radians()).collect();
    let gz = heel.iter().map(|&h| box_gz(h)).collect();
    GzInput::Table {
        heel,
        gz,
        fit_degree: 5,
        from: crate::ship::TableSource::Gz,
    }
}

/// Root of f on [a, b] by bisection (f(a), f(b) of opposite sign).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) < 0.0) == (fa < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn a_nan_argument_gives_nan_not_a_panic() {
    // A degenerate input upstream (e.g. a mutated ship file) may reach a table as NaN: the
    // lookup must propagate it, not index row -1.
    for t in [&X1_TABLE[..], &X2_TABLE[..], &K_TABLE[..], &S_TABLE[..]] {
        assert!(lookup(t, f64::NAN).is_nan());
    }
}

#[test]
fn factor_tables_by_hand() {
    // Linear interpolation between rows, end rows beyond (IS Code 2008 A 2.3.4): values worked
    // by hand from the tables, to 1e-12.
    type Row<'a> = (&'a [(f64, f64)], f64, f64);
    let cases: [Row; 14] = [
        (&X1_TABLE, 2.0, 1.00),
        (&X1_TABLE, 2.45, 0.99),
        (&X1_TABLE, 3.35, 0.83),
        (&X1_TABLE, 4.0, 0.80),
        (&X2_TABLE, 0.62, 0.958),
        (&X2_TABLE, 0.30, 0.75),
        (&X2_TABLE, 0.80, 1.00),
        (&K_TABLE, 1.25, 0.965),
        (&K_TABLE, 5.0, 0.70),
        (&S_TABLE, 10.0, 0.079),
        (&S_TABLE, 25.0, 0.035),
        (&S_TABLE_SGISC, 25.0, 0.024),
        (&S_TABLE_SGISC, 35.0, 0.020),
        (&S_TABLE_SGISC, 17.0, 0.041),
    ];
    for (table, x, want) in cases {
        let got = lookup(table, x);
        assert!((got - want).abs() < 1e-12, "at {x}: {got} vs {want}");
    }
    // The two steepness tables agree up to 18 s and part at 20 s (0.035 against 0.032).
    for t in [6.0, 7.5, 12.0, 15.0, 18.0] {
        assert_eq!(lookup(&S_TABLE, t), lookup(&S_TABLE_SGISC, t));
    }
    assert_eq!(Rules::IsCode2008.steepness_table().len(), 8);
    assert_eq!(
        lookup(Rules::SgiscDeadShipL1.steepness_table(), 20.0),
        0.032
    );
    // C and r of the paper's coaster (L 45, B 9, d 2.6; docs/method.md "Inertia"): C = 0.4333.
    assert!((period_coefficient(9.0, 2.6, 45.0) - 0.433_265).abs() < 1e-6);
    assert!((effective_slope_coefficient(2.9, 2.6) - (0.73 + 0.6 * 0.3 / 2.6)).abs() < 1e-15);
}

#[test]
fn box_barge_factor_chain() {
    // Hand evaluation: B/d = 3.3333 -> X1 = 0.84 - 0.02/3 = 0.83333; CB = 1 -> X2 = 1; no
    // keels, round bilge -> k = 1; OG = 1.5 m -> r = 0.73 + 0.6 x 0.25 = 0.88;
    // C = 0.373 + 0.023 x 3.3333 - 0.043 = 0.40667; T = 2 C B / sqrt(GM) = 15.8328 s;
    // s = 0.053 - 0.009 x 1.8328/2 = 0.044752; phi1 = 109 x 0.83333 x sqrt(0.88 s) = 18.0258 deg.
    let mut warnings = Vec::new();
    let f = roll_back_factors(&box_input(), Rules::IsCode2008, &mut warnings).unwrap();
    assert!((f.x1 - 0.84 + 0.02 / 3.0).abs() < 1e-12);
    assert_eq!((f.x2, f.k), (1.0, 1.0));
    assert!((f.r - 0.88).abs() < 1e-12);
    assert!((f.c - 0.406_666_666_666_667).abs() < 1e-12);
    let t = 2.0 * f.c * B / GM.sqrt();
    assert!((f.period_s.unwrap() - t).abs() < 1e-12 && (t - 15.832_81).abs() < 1e-5);
    let s = 0.053 - 0.009 * (t - 14.0) / 2.0;
    assert!((f.s.unwrap() - s).abs() < 1e-12);
    assert!((f.phi1_formula_deg.unwrap() - 18.025_80).abs() < 1e-4);
    assert!(warnings.is_empty(), "inside the 2.3.5 band: {warnings:?}");

    // With two bilge keels of 30 m x 0.5 m: Ak = 30 m^2, Ak 100/(L B) = 1.5 -> k = 0.95.
    let mut keels = box_input();
    keels.bilge_keel_area = 30.0;
    let f = roll_back_factors(&keels, Rules::IsCode2008, &mut warnings).unwrap();
    assert!((f.bilge_keel_area_pct - 1.5).abs() < 1e-12 && (f.k - 0.95).abs() < 1e-12);
    // Sharp bilge: k = 0.7, and with keels a warning that the Code does not cover it.
    keels.bilge = Bilge::Sharp;
    let f = roll_back_factors(&keels, Rules::IsCode2008, &mut warnings).unwrap();
    assert_eq!(f.k, 0.7);
    assert!(warnings.iter().any(|w| w.contains("sharp-bilged")));
}

#[test]
fn box_barge_against_closed_form() {
    let inp = box_input();
    let r = evaluate(&inp, &Lever::new(&box_table()), Rules::IsCode2008).unwrap();
    // lw1 = 504 x 1500 x 10 / (9.81 x 12 300 000 kg) = 0.0626538 m (IS Code 2008 A 2.3.2).
    let lw1 = 504.0 * 1500.0 * 10.0 / (1000.0 * 9.81 * 12_300.0);
    assert!((r.lw1_m - lw1).abs() < 1e-12 && (lw1 - 0.062_653_8).abs() < 1e-7);
    assert!((r.lw2_m - 1.5 * lw1).abs() < 1e-15);
    // Independent angles: bisection on the exact GZ; areas from its primitive.
    let lw2 = 1.5 * lw1;
    let phi0 = bisect(|p| box_gz(p) - lw1, 1e-9, 0.5);
    let phic1 = bisect(|p| box_gz(p) - lw2, 1e-9, 0.5);
    let phi1 = r.phi1_deg.unwrap().to_radians();
    let phir = phi0 - phi1;
    let phi2 = 50f64.to_radians();
    let a = lw2 * (phic1 - phir) - (box_primitive(phic1) - box_primitive(phir));
    let b = box_primitive(phi2) - box_primitive(phic1) - lw2 * (phi2 - phic1);
    // The same numbers from a separate hand script: phi0 3.37202, phic1 5.00667,
    // phiR -14.65378 deg, a 0.0655533, b 0.850609 m rad.
    assert!((phi0.to_degrees() - 3.372_02).abs() < 1e-5);
    assert!((a - 0.065_553_3).abs() < 1e-7 && (b - 0.850_609).abs() < 1e-6);
    // The 1 deg table through PCHIP: angles within 0.002 deg (measured 4.4e-5 deg on phi0),
    // areas within 0.05 % (measured 5.0e-6 relative on a, 9e-8 on b).
    let near = |got: Option<f64>, want: f64| (got.unwrap() - want.to_degrees()).abs() < 2e-3;
    assert!(near(r.phi0_deg, phi0), "{:?}", r.phi0_deg);
    assert!(near(r.phi_c1_deg, phic1), "{:?}", r.phi_c1_deg);
    assert!(near(r.phi_r_deg, phir), "{:?}", r.phi_r_deg);
    assert_eq!(r.phi_c_deg, None, "the box GZ never falls back below lw2");
    assert_eq!(r.phi2_deg, Some(50.0));
    assert_eq!(r.phi2_limited_by.as_deref(), Some("50 deg"));
    let rel = |got: Option<f64>, want: f64| ((got.unwrap() - want) / want).abs();
    assert!(
        rel(r.area_a_m_rad, a) < 5e-4,
        "a {:?} vs {a}",
        r.area_a_m_rad
    );
    assert!(
        rel(r.area_b_m_rad, b) < 5e-4,
        "b {:?} vs {b}",
        r.area_b_m_rad
    );
    assert!(rel(r.ratio_b_a, b / a) < 1e-3);
    // Verdicts: b >= a, phi0 3.37 <= 16, phi0 <= 0.8 atan(0.4) = 17.44 deg.
    assert!(r.all_pass, "{}", r.to_table());
    let v = &r.verdicts;
    assert_eq!(v[0].id, "weather_area_b_a");
    assert!((v[0].margin.unwrap() - (b - a)).abs() < 1e-3);
    assert!((v[1].margin.unwrap() - (16.0 - phi0.to_degrees())).abs() < 2e-3);
    assert!((v[2].limit - 0.8 * 0.4f64.atan().to_degrees()).abs() < 1e-12);
    assert!(v[2].note.as_deref().unwrap().contains("estimate"));
    assert!(r.deck_edge_source.contains("estimated"));
}

#[test]
fn area_a_reaches_into_windward_heel() {
    // The mirroring pitfall: area a runs from phiR < 0 to phic1. On the odd extension the
    // windward part is lw2 |phiR| + integral_0^|phiR| GZ (GZ is negative there, so lw2 - GZ
    // exceeds lw2). Integrating from 0 only, or mirroring GZ evenly, gives a far smaller a.
    let inp = box_input();
    let lever = Lever::new(&box_table());
    for deg in [5.0, 10.0, 20.0, 40.0] {
        let x = f64::to_radians(deg);
        assert_eq!(lever.eval(-x), -lever.eval(x));
        assert!((lever.eval(-x) - box_gz(-x)).abs() < 1e-3);
        assert_eq!(lever.primitive(-x), lever.primitive(x));
    }
    let r = evaluate(&inp, &lever, Rules::IsCode2008).unwrap();
    let (lw2, phic1) = (r.lw2_m, r.phi_c1_deg.unwrap().to_radians());
    let phir = r.phi_r_deg.unwrap().to_radians();
    assert!(phir < -0.2, "the box rolls well to windward: {phir}");
    let from_zero = lw2 * phic1 - (box_primitive(phic1) - box_primitive(0.0));
    let windward = lw2 * -phir + (box_primitive(-phir) - box_primitive(0.0));
    let even = from_zero + lw2 * -phir - (box_primitive(-phir) - box_primitive(0.0));
    let a = r.area_a_m_rad.unwrap();
    // Hand script: a = 0.0655533 = 0.0041443 (0 to phic1) + 0.0614090 (windward); the even
    // mirror would give -0.0091923, the from-zero integral 0.0041443.
    assert!((a - (from_zero + windward)).abs() < 5e-5, "{a}");
    assert!((windward - 0.061_409).abs() < 1e-6);
    assert!(a > 10.0 * from_zero && even < 0.0);
}

/// GZ = c1 phi + c3 phi^3 with c1 = 1.0, c3 = -0.8: analytic roots and areas.
const C1: f64 = 1.0;
const C3: f64 = -0.8;

fn cubic_input(lw1: f64) -> WeatherInput {
    let mut inp = box_input();
    // Delta chosen so that P A Z / (g Delta) = lw1 exactly.
    inp.displacement = 504.0 * 1500.0 * 10.0 / (G * lw1);
    inp.gm = C1;
    inp.roll_back_angle = Some(20f64.to_radians());
    inp
}

fn cubic_primitive(x: f64) -> f64 {
    C1 * x * x / 2.0 + C3 * x.powi(4) / 4.0
}

#[test]
fn cubic_gz_second_intercept_flooding_and_given_roll_back() {
    let cubic = GzInput::Polynomial(vec![C1, C3]);
    let gz = |x: f64| C1 * x + C3 * x.powi(3);
    // Maximum at sqrt(-c1 / (3 c3)) = 0.6455 rad, GZmax = 0.4303 m; lw1 = 0.24 m, lw2 = 0.36 m.
    let (lw1, lw2) = (0.24, 0.36);
    let xm = (-C1 / (3.0 * C3)).sqrt();
    let phi0 = bisect(|x| gz(x) - lw1, 0.0, xm);
    let phic1 = bisect(|x| gz(x) - lw2, 0.0, xm);
    let phic = bisect(|x| gz(x) - lw2, xm, 1.0);
    let r = evaluate(&cubic_input(lw1), &Lever::new(&cubic), Rules::IsCode2008).unwrap();
    assert!((r.lw1_m - lw1).abs() < 1e-12);
    // Intercepts to 1e-9 deg (bisection to rounding on an exact polynomial).
    assert!((r.phi0_deg.unwrap() - phi0.to_degrees()).abs() < 1e-9);
    assert!((r.phi_c1_deg.unwrap() - phic1.to_degrees()).abs() < 1e-9);
    assert!((r.phi_c_deg.unwrap() - phic.to_degrees()).abs() < 1e-9);
    // phic = 48.60 deg < 50 deg sets phi2 (hand script); phi1 = 20 deg as given.
    assert!((phic.to_degrees() - 48.599_43).abs() < 1e-5);
    assert_eq!(
        r.phi2_limited_by.as_deref(),
        Some("the second intercept phic")
    );
    assert!(r.phi1_source.contains("roll.roll_back_angle_deg"));
    let phir = phi0 - 20f64.to_radians();
    let a = lw2 * (phic1 - phir) - (cubic_primitive(phic1) - cubic_primitive(phir));
    let b = cubic_primitive(phic) - cubic_primitive(phic1) - lw2 * (phic - phic1);
    assert!((r.area_a_m_rad.unwrap() - a).abs() < 1e-9);
    assert!((r.area_b_m_rad.unwrap() - b).abs() < 1e-9);
    // phi0 = 14.49 deg passes 16 deg and 0.8 x 21.8 = 17.4 deg.
    assert!(r.verdicts[1].pass == Some(true) && r.verdicts[2].pass == Some(true));
    assert_eq!(r.verdicts[0].pass, Some(b >= a));

    // A flooding angle of 30 deg cuts b at 30 deg.
    let mut flooded = cubic_input(lw1);
    flooded.flooding_angle = Some(30f64.to_radians());
    let r = evaluate(&flooded, &Lever::new(&cubic), Rules::IsCode2008).unwrap();
    let d30 = 30f64.to_radians();
    let b30 = cubic_primitive(d30) - cubic_primitive(phic1) - lw2 * (d30 - phic1);
    assert_eq!(r.phi2_limited_by.as_deref(), Some("the flooding angle"));
    assert!((r.area_b_m_rad.unwrap() - b30).abs() < 1e-9);

    // lw1 above GZmax: no equilibrium, every verdict fails with the reason.
    let r = evaluate(&cubic_input(0.5), &Lever::new(&cubic), Rules::IsCode2008).unwrap();
    assert!(r.phi0_deg.is_none() && !r.all_pass);
    assert!(r.verdicts.iter().all(|v| v.pass == Some(false)));
    assert!(
        r.verdicts[1]
            .note
            .as_deref()
            .unwrap()
            .contains("no equilibrium")
    );
    // Heel above 16 deg fails its own verdict: lw1 = 0.3 m gives phi0 = 18.6 deg.
    let r = evaluate(&cubic_input(0.3), &Lever::new(&cubic), Rules::IsCode2008).unwrap();
    let p0 = bisect(|x| gz(x) - 0.3, 0.0, xm).to_degrees();
    assert!((r.verdicts[1].margin.unwrap() - (16.0 - p0)).abs() < 1e-9);
    assert_eq!(r.verdicts[1].pass, Some(false));
}

#[test]
fn sgisc_table_and_validity_band() {
    // A long roll period: GM 0.1 m on the box gives T = 2 x 0.40667 x 20 / sqrt(0.1) = 51.4 s,
    // beyond both tables (s = 0.035 IS, 0.020 SGISC) and the 2.3.5 band.
    let mut inp = box_input();
    inp.gm = 0.1;
    let lever = Lever::new(&box_table()).with_kg_shift(GM - 0.1);
    let is = evaluate(&inp, &lever, Rules::IsCode2008).unwrap();
    let l1 = evaluate(&inp, &lever, Rules::SgiscDeadShipL1).unwrap();
    assert_eq!(is.factors.s, Some(0.035));
    assert_eq!(l1.factors.s, Some(0.020));
    let ratio = l1.phi1_deg.unwrap() / is.phi1_deg.unwrap();
    assert!((ratio - (0.020f64 / 0.035).sqrt()).abs() < 1e-12);
    assert!(
        is.warnings
            .iter()
            .any(|w| w.contains("2.3.5") && w.contains("T ="))
    );
    assert!(l1.warnings.iter().any(|w| w.contains("MSC.1/Circ.1627")));
    assert!(l1.to_table().contains("recalled"));
    assert!(l1.verdicts[0].clause.starts_with("MSC.1/Circ.1627"));
    // B/d = 4 and KG/d - 1 = 0.8: both flagged.
    let mut wide = box_input();
    wide.draft = 5.0;
    wide.kg = 9.0;
    let mut w = Vec::new();
    roll_back_factors(&wide, Rules::IsCode2008, &mut w).unwrap();
    assert!(w.iter().any(|m| m.contains("B/d = 4.000")));
    assert!(w.iter().any(|m| m.contains("KG/d - 1 = 0.800")));
}

#[test]
fn kg_shift_moves_gz_gm_and_r() {
    // The box with KG raised 0.5 m is the box with GM 0.5556 m: the wall-sided GZ with the
    // new GM is exact, so the shifted lever must match it (to the table's PCHIP error).
    let shifted = Lever::new(&box_table()).with_kg_shift(0.5);
    for deg in [-30.0, -5.0, 10.0, 25.0, 45.0] {
        let x = f64::to_radians(deg);
        let exact = x.sin() * (GM - 0.5 + BM * x.tan().powi(2) / 2.0);
        assert!((shifted.eval(x) - exact).abs() < 1e-3, "{deg}");
    }
    let x = 40f64.to_radians();
    let exact = -(GM - 0.5) * x.cos() + BM / 2.0 * (1.0 / x.cos() + x.cos()) + (GM - 0.5) - BM;
    assert!((shifted.primitive(x) - exact).abs() < 1e-4);
}

#[test]
fn verdict_margins_and_text() {
    let r = evaluate(&box_input(), &Lever::new(&box_table()), Rules::IsCode2008).unwrap();
    let t = r.to_table();
    for needle in [
        "X1 = 0.8333",
        "X2 = 1.0000",
        "k  = 1.0000",
        "r  = 0.8800",
        "C  = 0.4067",
        "T  = 15.833 s",
        "s  = 0.0448",
        "lw1 = P A Z",
        "phiR",
        "phic1",
        "weather_area_b_a",
        "weather_phi0_16",
        "weather_phi0_deck_edge",
        "verdict weather criterion (IS Code 2008 A 2.3): PASS",
    ] {
        assert!(t.contains(needle), "missing {needle}:\n{t}");
    }
    let json = serde_json::to_value(&r).unwrap();
    for key in [
        "lw1_m",
        "phi0_deg",
        "phi_r_deg",
        "area_a_m_rad",
        "ratio_b_a",
    ] {
        assert!(json[key].is_number(), "{key}");
    }
    assert!((json["factors"]["x1"].as_f64().unwrap() - 0.833_333_333).abs() < 1e-9);
    assert_eq!(json["rules"], "is-code-2008");
}

#[test]
fn a_second_hump_past_the_vanishing_angle_offers_no_equilibrium() {
    // GZ rises to 0.08 m at 20 deg, vanishes between 30 and 40 deg (0.04 m to -0.05 m: the
    // monotone interpolant crosses zero once there) and rises again to 0.40 m at 70 deg. Read
    // over the whole table, lw1 = 0.10 m and lw2 = 0.09 m meet that second rise near 52 deg; the
    // ship capsizes long before it gets there.
    let deg = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0];
    let gz = [0.0, 0.05, 0.08, 0.04, -0.05, 0.05, 0.30, 0.40];
    let table = GzInput::Table {
        heel: deg.iter().map(|d: &f64| d.to_radians()).collect(),
        gz: gz.to_vec(),
        fit_degree: 5,
        from: crate::ship::TableSource::Gz,
    };
    let lever = Lever::new(&table);
    let v = lever.positive_end().to_degrees();
    assert!(v > 30.0 && v < 40.0, "vanishing angle {v} deg");
    assert!(lever.eval(v.to_radians()).abs() < 1e-12);

    // lw1 = 0.10 m is above the first hump: no equilibrium, and the reason names the range.
    let mut inp = cubic_input(0.10);
    inp.gm = 0.3;
    let r = evaluate(&inp, &lever, Rules::IsCode2008).unwrap();
    assert!(r.phi0_deg.is_none() && r.phi_c1_deg.is_none(), "{r:?}");
    assert!(r.verdicts.iter().all(|v| v.pass == Some(false)));
    let note = r.verdicts[1].note.as_deref().unwrap();
    assert!(
        note.contains("no equilibrium") && note.contains("angle of vanishing stability 3"),
        "{note}"
    );

    // lw1 = 0.06 m heels the ship on the first rise (between 10 and 20 deg, where the
    // interpolant passes 0.06 m once); lw2 = 0.09 m exceeds the first hump: no area b.
    let r = evaluate(&cubic_input(0.06), &lever, Rules::IsCode2008).unwrap();
    let phi0 = r.phi0_deg.unwrap();
    assert!(phi0 > 10.0 && phi0 < 20.0, "phi0 {phi0} deg");
    assert!((lever.eval(phi0.to_radians()) - 0.06).abs() < 1e-12);
    assert!(r.phi_c1_deg.is_none());
    assert_eq!(r.verdicts[0].pass, Some(false));
    let note = r.verdicts[0].note.as_deref().unwrap();
    assert!(
        note.contains("exceeds GZ up to the angle of vanishing"),
        "{note}"
    );
    // Without phic1 there is no area a: the requirement is undefined (NaN, null in JSON), and
    // the table says so instead of "b >= a = 0.0000" (session 22).
    assert!(r.verdicts[0].limit.is_nan());
    let table = r.to_table();
    assert!(table.contains("b >= a (a undefined)"), "{table}");
    assert!(!table.contains("b >= a = 0.0000"), "{table}");
    let json = serde_json::to_value(&r.verdicts[0]).unwrap();
    assert!(json["limit"].is_null(), "{json}");
}
