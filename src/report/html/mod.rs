//! `report.html`: one self-contained page a naval architect can file. Inline CSS, every picture
//! embedded as a base64 PNG data URI, no script, no external resource, so it opens anywhere and
//! prints cleanly to PDF (print CSS: A4 margins, no section split across a page where avoidable,
//! each basin picture on its own page half).
//!
//! Sections: inputs and their provenance (loading condition, `--set` and other command-line
//! overrides), the IS Code 2.2 criteria with margins, the GZ picture, the 2.3 weather criterion
//! when `[wind]` is given, the roll model, survivability with its caveats, the limit search and
//! the calm-water explanation, in an irregular sea the realisation statistics and the
//! survival-probability maps, the basin pictures, every warning.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use base64::Engine as _;

use crate::basin::Grid;
use crate::roll::RollModel;
use crate::ship::{GzInput, Ship};
use crate::stability::criteria::CriteriaReport;
use crate::stability::weather::WeatherReport;
use crate::study::assess::{LimitSearch, SeaStudy};
use crate::study::survival::Survivability;

mod sea;
mod weather;
use sea::sea_section;
use weather::weather_section;

/// Everything the report shows; built by the `assess` command from its results.
pub struct ReportInput<'a> {
    /// Program version.
    pub version: &'a str,
    /// When the report was written, UTC (RFC 3339; [`generated_utc`]).
    pub generated_utc: &'a str,
    /// SHA-256 of the ship file's bytes.
    pub ship_sha256: &'a str,
    /// `--prepared-by`, for the signature block.
    pub prepared_by: Option<&'a str>,
    /// `--checked-by`, for the signature block.
    pub checked_by: Option<&'a str>,
    /// The ship file as given on the command line.
    pub ship_file: &'a str,
    /// The `[[condition]]` assessed, when the file lists conditions.
    pub condition: Option<&'a str>,
    /// Command-line overrides (flag, or `--set KEY`, -> value).
    pub overrides: &'a BTreeMap<String, String>,
    /// The validated ship.
    pub ship: &'a Ship,
    /// The resolved roll model.
    pub model: &'a RollModel,
    /// The criteria check.
    pub criteria: &'a CriteriaReport,
    /// IS Code 2008 A 2.3, when the ship file gives `[wind]`.
    pub weather: Option<&'a WeatherReport>,
    /// Why `weather` is absent.
    pub no_weather: &'a str,
    /// The basin grid as computed (an "auto" window resolved).
    pub grid: Grid,
    /// Survivability rows, limit and verdict.
    pub survivability: &'a Survivability,
    /// The limit search past the configured heights, when it ran.
    pub search: Option<&'a LimitSearch>,
    /// The wave number the wave slopes k H / 2 are measured with, rad/m (k_p in an irregular
    /// sea; docs/method.md 3.3).
    pub slope_wave_number: f64,
    /// The irregular-sea study, when `[waves]` gives a spectrum.
    pub sea: Option<SeaReport<'a>>,
    /// Why the ship loses area in calm water although it passes the criteria, if it does.
    pub calm_explanation: Option<&'a str>,
    /// What the percentages are measured against.
    pub reference: &'a str,
    /// The forcing and grid conventions.
    pub conventions: &'a str,
    /// Every warning of the run.
    pub warnings: &'a [String],
    /// `gz.png`.
    pub gz_png: &'a [u8],
    /// `weather.png`, with `[wind]`.
    pub weather_png: Option<&'a [u8]>,
    /// `survivability.png`.
    pub survivability_png: &'a [u8],
    /// (wave height m, `basin_H*.png`) per height.
    pub basin_pngs: &'a [(f64, Vec<u8>)],
}

/// The irregular-sea part of the report (docs/method.md 11).
pub struct SeaReport<'a> {
    /// Every realisation per significant height.
    pub study: &'a SeaStudy,
    /// The sea in words: spectrum, peak period, components, seed, realisations, heading.
    pub convention: &'a str,
    /// (Hs m, `probability_Hs*.png`) per positive significant height.
    pub probability_pngs: &'a [(f64, Vec<u8>)],
}

/// Escape text for HTML.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn img(png: &[u8], alt: &str) -> String {
    format!(
        "<img src=\"data:image/png;base64,{}\" alt=\"{}\">",
        base64::engine::general_purpose::STANDARD.encode(png),
        esc(alt)
    )
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "&ndash;".to_string(), |v| format!("{v:.digits$}"))
}

/// How the report names the hull of a `[geometry]` file, whose KN, KM and GZ are computed from it.
const OFFSETS: &str = "the offsets table ([geometry])";

const CSS: &str = "
:root { --ink: #1a1a1a; --rule: #c8c8c8; --pass: #0b6e3a; --fail: #b3261e; --muted: #555; }
* { box-sizing: border-box; }
body { font: 14px/1.45 'DejaVu Sans', 'Helvetica Neue', Arial, sans-serif; color: var(--ink);
       max-width: 1000px; margin: 2em auto; padding: 0 1.5em; background: #fff; }
h1 { font-size: 1.7em; margin: 0 0 .2em; }
h2 { font-size: 1.25em; border-bottom: 2px solid var(--ink); padding-bottom: .15em; margin-top: 1.8em; }
h3 { font-size: 1.05em; margin: 1.2em 0 .4em; }
.sub { color: var(--muted); margin: 0 0 1em; }
.verdict { font-size: 1.1em; padding: .6em .9em; border-left: 6px solid var(--ink); background: #f3f3f3; }
.verdict.pass { border-color: var(--pass); } .verdict.fail { border-color: var(--fail); }
table { border-collapse: collapse; width: 100%; margin: .4em 0 1em; font-size: .92em; }
th, td { border-bottom: 1px solid var(--rule); padding: .28em .5em; text-align: left; vertical-align: top; }
th { background: #ececec; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td:first-child { min-width: 11em; }
.PASS { color: var(--pass); font-weight: bold; } .FAIL { color: var(--fail); font-weight: bold; }
.NA { color: var(--muted); font-weight: bold; }
figure { margin: 1em 0; text-align: center; break-inside: avoid; page-break-inside: avoid; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--rule); }
figcaption { color: var(--muted); font-size: .9em; }
.basins { display: grid; grid-template-columns: 1fr 1fr; gap: .6em; }
.basins figure { margin: 0; }
ul.warnings li { margin: .2em 0; }
table.document th { text-align: left; padding-right: 1em; }
.signatures td.blank { min-width: 12em; height: 2.6em; border-bottom: 1px solid var(--ink, #000); }
.caveat { background: #fff8e1; border: 1px solid #e6c200; padding: .5em .8em; }
code { font-family: 'DejaVu Sans Mono', monospace; font-size: .92em; }
pre.working { font: .78em/1.35 'DejaVu Sans Mono', monospace; white-space: pre-wrap;
               background: #f7f7f7; border: 1px solid var(--rule); padding: .5em .7em; }
section { break-inside: auto; }
.verdict, .caveat, tr { break-inside: avoid; page-break-inside: avoid; }
h2, h3 { break-after: avoid; page-break-after: avoid; }
@page { size: A4; margin: 16mm 14mm; }
@media print {
  body { max-width: none; margin: 0; padding: 0; font-size: 10.5pt; }
  h2 { margin-top: 1.2em; }
  .newpage { break-before: page; page-break-before: always; }
  .basins { grid-template-columns: 1fr 1fr; }
  a { color: inherit; text-decoration: none; }
}
";

/// The whole page.
/// The time a report is written, UTC, to the second (RFC 3339): now, or `SOURCE_DATE_EPOCH`
/// (seconds since 1970, the reproducible-builds convention) when it is set, so that two runs
/// can give byte-identical reports. A set but malformed value is an error (the convention asks
/// tools not to fall back to the current time silently).
pub fn generated_utc() -> crate::Result<String> {
    utc_of(std::env::var("SOURCE_DATE_EPOCH").ok().as_deref())
}

/// [`generated_utc`] for a given value of `SOURCE_DATE_EPOCH` (`None`: not set).
fn utc_of(epoch: Option<&str>) -> crate::Result<String> {
    let at = match epoch {
        None => std::time::SystemTime::now(),
        Some(s) => {
            let secs: u64 = s.trim().parse().map_err(|_| {
                crate::input_err!(
                    "the environment variable `SOURCE_DATE_EPOCH` = `{s}` is not a whole number of seconds since 1970-01-01 UTC (the time report.html is dated with); unset it or give e.g. 1700000000"
                )
            })?;
            std::time::UNIX_EPOCH + std::time::Duration::from_secs(secs)
        }
    };
    Ok(humantime::format_rfc3339_seconds(at).to_string())
}

pub fn report_html(r: &ReportInput) -> String {
    let ship = r.ship;
    let m = r.model;
    let h = &ship.hull;
    let mut s = String::with_capacity(1 << 20);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>capsize report: {name}</title>\n<style>{CSS}</style>\n</head>\n<body>\n\
         <h1>Survivability from capsizing: {name}</h1>\n\
         <p class=\"sub\">capsize {version} &middot; ship file <code>{file}</code> &middot; \
         method: Hasanudin &amp; Chen (2015), safe basins of the roll equation against the IMO \
         minimum ship; formulas in docs/method.md of the capsize repository</p>\n",
        name = esc(&ship.name),
        version = esc(r.version),
        file = esc(r.ship_file),
    );
    document_table(&mut s, r);
    let weather_pass = r.weather.is_none_or(|w| w.all_pass);
    let all_pass = r.criteria.all_pass && weather_pass;
    let weather_line = match r.weather {
        Some(w) => {
            let mut line = format!(
                "{} (b/a = {}, phi0 = {} deg)",
                if w.all_pass { "PASS" } else { "FAIL" },
                w.ratio_b_a.map_or("-".into(), |x| format!("{x:.3}")),
                w.phi0_deg.map_or("-".into(), |x| format!("{x:.2}"))
            );
            if !w.all_pass {
                line = format!("{line}; {}", w.verdict());
            }
            line
        }
        None => r.no_weather.to_string(),
    };
    let _ = writeln!(
        s,
        "<p class=\"verdict {cls}\"><b>IS Code 2008 Part A 2.2:</b> {crit}<br>\
         <b>IS Code 2008 Part A 2.3:</b> {weather}<br>\
         <b>Survivability</b> ({reference}): {verdict}{warned}</p>",
        cls = if all_pass { "pass" } else { "fail" },
        crit = esc(&r.criteria.verdict()),
        weather = esc(&weather_line),
        reference = esc(r.reference),
        verdict = esc(&r.survivability.verdict),
        warned = match r.warnings.len() {
            0 => String::new(),
            1 => "<br><b>With 1 warning</b>, listed below.".to_string(),
            n => format!("<br><b>With {n} warnings</b>, listed below."),
        },
    );
    // Warnings first: a reader meets them with the verdict, not after it.
    s.push_str("<section>\n<h2>Warnings</h2>\n");
    if r.warnings.is_empty() {
        s.push_str("<p>None.</p>\n");
    } else {
        s.push_str("<ul class=\"warnings\">\n");
        for w in r.warnings {
            let _ = writeln!(s, "<li>{}</li>", esc(w));
        }
        s.push_str("</ul>\n");
    }
    s.push_str("</section>\n");

    // Inputs and provenance.
    s.push_str("<section>\n<h2>1. Inputs and their provenance</h2>\n<table>\n<tr><th>quantity</th><th>value</th><th>unit</th><th>source</th></tr>\n");
    let given = "ship file";
    // Where a loading-condition value comes from: `--set` beats the condition beats the file.
    let provenance = |key: &str| -> String {
        if let Some(v) = r.overrides.get(&format!("--set {key}")) {
            format!("command line: --set {key}={v}")
        } else if let Some(c) = r.condition {
            format!("condition \"{c}\" of the ship file")
        } else {
            given.to_string()
        }
    };
    let mut row = |q: &str, v: String, unit: &str, src: &str| {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>",
            esc(q),
            v,
            esc(unit),
            esc(src)
        );
    };
    if let Some(c) = r.condition {
        row(
            "loading condition",
            esc(c),
            "-",
            "[[condition]] of the ship file (one report per condition)",
        );
    }
    row(
        "length between perpendiculars Lpp",
        format!("{:.3}", h.lpp),
        "m",
        given,
    );
    row("breadth B", format!("{:.3}", h.breadth), "m", given);
    row("depth", format!("{:.3}", h.depth), "m", given);
    row(
        "draught d",
        format!("{:.3}", h.draft),
        "m",
        &if ship.geometry.is_some() {
            format!(
                "{}; with KN computed from {OFFSETS} at the displacement",
                provenance("hull.draft_m")
            )
        } else if ship.cross_curves.is_some() {
            format!(
                "{}; with cross curves read at the displacement",
                provenance("hull.draft_m")
            )
        } else {
            provenance("hull.draft_m")
        },
    );
    row(
        "block coefficient CB",
        format!("{:.3}", h.block_coefficient),
        "-",
        given,
    );
    row(
        "midship coefficient CM",
        opt(h.midship_coefficient, 3),
        "-",
        if h.midship_coefficient.is_some() {
            given
        } else {
            "not given (the damping model assumes 0.98)"
        },
    );
    row(
        "displacement",
        format!("{:.1}", h.displacement / 1000.0),
        "t",
        &format!("{} (or rho CB Lpp B d)", provenance("hull.displacement_t")),
    );
    row("KG", format!("{:.3}", h.kg), "m", &provenance("hull.kg_m"));
    if h.free_surface_correction != 0.0 {
        row(
            "free-surface correction FSM / displacement",
            format!("{:.3}", h.free_surface_correction),
            "m",
            &provenance("hull.free_surface_moment_t_m"),
        );
    }
    let gm_src = match h.km {
        Some(km) if ship.geometry.is_some() => {
            format!("KM - KG - FSM / displacement, KM = {km:.3} m computed from {OFFSETS}")
        }
        Some(km) => format!("KM - KG - FSM / displacement, KM = {km:.3} m from the cross curves"),
        None if ship.kg_shift() != 0.0 => format!(
            "{}; moved with KG: GM and GZ of the ship file less {:+.3} m (KG - reference KG)",
            provenance("hull.gm_m"),
            ship.kg_shift()
        ),
        None => provenance("hull.gm_m"),
    };
    row(
        "GM (free-surface corrected)",
        format!("{:.3}", h.gm),
        "m",
        &gm_src,
    );
    row(
        "flooding angle",
        opt(h.flooding_angle.map(f64::to_degrees), 1),
        "deg",
        if h.flooding_angle.is_some() {
            given
        } else {
            "not given"
        },
    );
    row(
        "speed",
        format!("{:.2}", h.speed * 3600.0 / 1852.0),
        "kn",
        given,
    );
    match ship.bilge_keel {
        Some(bk) => row(
            "bilge keels bBK/B, lBK/Lpp",
            format!("{:.4}, {:.3}", bk.breadth_ratio, bk.length_ratio),
            "-",
            given,
        ),
        None => row("bilge keels", "none".into(), "-", given),
    }
    let gz_src = match &ship.gz {
        GzInput::Table {
            heel, fit_degree, ..
        } if ship.geometry.is_some() => format!(
            "KN computed from {OFFSETS} at {} heels, fitted by an odd polynomial of degree \
             {fit_degree} (geometry.fit_degree) with c1 = GM",
            heel.len()
        ),
        GzInput::Table {
            heel, fit_degree, ..
        } => format!(
            "table of {} points, fitted by an odd polynomial of degree {fit_degree} with c1 = GM",
            heel.len()
        ),
        GzInput::Polynomial(c) => format!("polynomial of {} odd coefficients", c.len()),
    };
    row("righting lever GZ", "&ndash;".into(), "m", &gz_src);
    let g = r.grid;
    row(
        "basin grid",
        format!("{} &times; {}", g.n_phi, g.n_rate),
        "cells",
        &format!(
            "roll [{:.4}, {:.4}] rad, rate [{:.4}, {:.4}] rad/s, {} s, step {} s",
            g.phi_range[0],
            g.phi_range[1],
            g.rate_range[0],
            g.rate_range[1],
            ship.basin.duration,
            ship.basin.time_step
        ),
    );
    s.push_str("</table>\n");
    if !r.overrides.is_empty() {
        s.push_str("<p>Command-line overrides: ");
        let list: Vec<String> = r
            .overrides
            .iter()
            .map(|(k, v)| match k.strip_prefix("--set ") {
                Some(key) => format!("<code>--set {}={}</code>", esc(key), esc(v)),
                None => format!("<code>{} {}</code>", esc(k), esc(v)),
            })
            .collect();
        s.push_str(&list.join(", "));
        s.push_str(".</p>\n");
    }
    let _ = writeln!(s, "<p>Conventions: {}.</p>\n</section>", esc(r.conventions));

    // Criteria.
    s.push_str("<section>\n<h2>2. IMO 2008 IS Code Part A 2.2 criteria</h2>\n<table>\n<tr><th>id</th><th>clause</th><th>criterion</th><th>required</th><th>actual</th><th>unit</th><th>result</th><th>margin</th></tr>\n");
    for c in &r.criteria.results {
        let (cls, word) = match c.pass {
            Some(true) => ("PASS", "PASS"),
            Some(false) => ("FAIL", "FAIL"),
            None => ("NA", "N/A"),
        };
        let digits = c.decimals(if c.unit == "deg" { 1 } else { 4 });
        let _ = writeln!(
            s,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}{}</td><td class=\"num\">{:.digits$}</td>\
             <td class=\"num\">{}</td><td>{}</td><td class=\"{cls}\">{word}</td><td class=\"num\">{}</td></tr>",
            esc(&c.id),
            esc(&c.clause),
            esc(&c.description),
            c.note
                .as_deref()
                .map(|n| format!("<br><small>{}</small>", esc(n)))
                .unwrap_or_default(),
            c.required,
            opt(c.actual, digits),
            esc(&c.unit),
            c.margin
                .map_or_else(|| "&ndash;".into(), |v| format!("{v:+.digits$}")),
        );
    }
    let _ = writeln!(
        s,
        "</table>\n<p><small>{}</small></p>",
        esc(&r.criteria.method)
    );
    let _ = writeln!(
        s,
        "<figure>{}<figcaption>GZ of the real ship (table and fit) and of the IMO minimum ship; \
         criterion areas shaded under the curve the criteria integrate, GM tangent, flooding angle \
         and angles of vanishing stability marked.</figcaption></figure>\n</section>",
        img(r.gz_png, "GZ curves")
    );
    gz_table(&mut s, ship);
    weather_section(&mut s, r.weather, r.no_weather, r.weather_png);

    // Roll model.
    s.push_str("<section class=\"newpage\">\n<h2>3. Roll model</h2>\n<p><code>(I44 + A44) &phi;'' + B1 &phi;' + B2 &phi;'|&phi;'| + W GZ(&phi;) = M0 cos(&omega;<sub>e</sub> t)</code></p>\n<table>\n<tr><th>quantity</th><th>value</th><th>unit</th><th>source</th></tr>\n");
    let mut mrow = |q: &str, v: String, unit: &str, src: &str| {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>",
            esc(q),
            // A list of coefficients, one per line, keeps the value column narrow.
            v.replace(", ", ",<br>"),
            esc(unit),
            esc(src)
        );
    };
    mrow(
        "weight W = Δ g",
        format!("{:.4e}", m.weight),
        "N",
        "displacement x 9.81",
    );
    mrow(
        "roll inertia I44 + A44",
        format!("{:.4e}", m.inertia.value),
        m.inertia.unit,
        &m.inertia.source,
    );
    mrow(
        "radius of gyration k'",
        format!("{:.3}", m.radius_of_gyration),
        "m",
        &format!("k'/B = {:.3}", m.radius_of_gyration / m.breadth),
    );
    for (who, rm) in [("real ship", &m.real), ("IMO minimum ship", &m.imo)] {
        let coeffs: Vec<String> = rm
            .gz
            .polynomial
            .coefficients
            .iter()
            .map(|c| format!("{c:.6}"))
            .collect();
        mrow(
            &format!("{who}: GZ coefficients c1, c3, ..."),
            coeffs.join(", "),
            "m",
            &rm.gz.source,
        );
        mrow(
            &format!("{who}: angle of vanishing stability"),
            format!("{:.2}", rm.gz.phi_v.to_degrees()),
            "deg",
            "first positive root of the polynomial",
        );
        mrow(
            &format!("{who}: natural roll period"),
            format!("{:.3}", rm.period_n),
            "s",
            &format!("omega_n = {:.4} rad/s", rm.omega_n),
        );
    }
    let d = &m.damping;
    mrow(
        "linear damping B1",
        format!("{:.4e}", d.b1.value),
        d.b1.unit,
        &d.b1.source,
    );
    mrow(
        "quadratic damping B2",
        format!("{:.4e}", d.b2.value),
        d.b2.unit,
        &d.b2.source,
    );
    mrow(
        "cubic damping B3",
        format!("{:.4e}", d.b3.value),
        d.b3.unit,
        &d.b3.source,
    );
    match &d.fit_error {
        Some(e) => mrow(
            "damping fit: largest error against Ikeda",
            format!("{:.2}", e.max_pct),
            "%",
            &format!(
                "largest |B_eq(fit) - B_eq(Ikeda)| / B_eq(Ikeda) over {:.1} to {:.1} deg (5 deg to 0.8 phi_v), at {:.1} deg{}",
                e.range_deg[0],
                e.range_deg[1],
                e.at_deg,
                if e.max_pct > crate::roll::ikeda::FIT_WARNING_PCT {
                    "; above 15 %, see the warnings"
                } else {
                    ""
                }
            ),
        ),
        None => mrow(
            "damping fit: largest error against Ikeda",
            "-".to_string(),
            "%",
            "no coefficient from Ikeda (all given or measured)",
        ),
    }
    mrow(
        "damping ratio (real ship)",
        format!("{:.4}", d.damping_ratio),
        "-",
        &format!(
            "at {:.1} deg, {}",
            d.reference_amplitude.to_degrees(),
            d.components_included
        ),
    );
    let e = &m.excitation;
    mrow(
        "wave period",
        format!("{:.3}", e.wave_period.value),
        "s",
        &e.wave_period.source,
    );
    mrow(
        "wave length",
        format!("{:.1}", e.wave_length),
        "m",
        "deep water, 2 pi g / omega^2",
    );
    mrow(
        "heading",
        format!("{:.0}", e.heading.to_degrees()),
        "deg",
        "90 = beam seas",
    );
    mrow(
        "exciting moment per metre of wave height",
        format!("{:.4e}", e.moment_per_height.value),
        e.moment_per_height.unit,
        &e.moment_per_height.source,
    );
    s.push_str("</table>\n</section>\n");

    // Survivability.
    let surv = r.survivability;
    let _ = write!(
        s,
        "<section class=\"newpage\">\n<h2>4. Survivability</h2>\n<p><b>Limit:</b> {}.</p>\n\
         <p>Reference: {}. <code>total</code> = safe area of the real ship over the reference \
         area, <code>covered</code> = the part of the reference basin the real ship keeps, \
         <code>mean</code> their average; the ship survives while mean &ge; 100 %. GIM and LIM \
         are the global and local integrity measures (Soliman &amp; Thompson).</p>\n",
        esc(&surv.verdict),
        esc(r.reference)
    );
    {
        use crate::roll::wave_slope as ws;
        let k = r.slope_wave_number;
        let basis = ws::slope_basis(r.sea.is_some());
        let limit = ws::LINEAR_SLOPE_LIMIT_DEG;
        let (class, text) = match surv.limiting_height {
            Some(h) => {
                let v = ws::slope_deg(k, h);
                if ws::in_linear_range(v) {
                    (
                        "",
                        format!(
                            "{v:.1} deg at the limit, within the {limit} deg the linear wave excitation is meant for"
                        ),
                    )
                } else {
                    (
                        " class=\"caveat\"",
                        format!(
                            "{v:.1} deg at the limit, above the {limit} deg the linear wave excitation is meant for: the limit describes the model there, not the ship"
                        ),
                    )
                }
            }
            None => (
                " class=\"caveat\"",
                format!(
                    "no limit; above a height of {:.2} m the slope exceeds the {limit} deg the linear wave excitation is meant for, so survival there describes the model, not the ship",
                    ws::linear_limit_height(k)
                ),
            ),
        };
        let _ = writeln!(
            s,
            "<p{class}><b>Wave slope</b> ({}): {}.</p>",
            esc(basis),
            esc(&text)
        );
    }
    if let Some(why) = r.calm_explanation {
        let _ = writeln!(s, "<p class=\"caveat\"><b>Calm water.</b> {}</p>", esc(why));
    }
    if let Some(search) = r.search {
        search_table(&mut s, search, surv.limiting_height, surv.zero_height);
    }
    let (caption, height) = match &r.sea {
        None => ("Survivability against wave height.", "H"),
        Some(_) => (
            "Mean survivability over the realisations against the significant height Hs, its 10 \
             and 90 % quantiles, and the same ship in regular waves of height H = Hs and period \
             T = T_p.",
            "Hs",
        ),
    };
    let _ = writeln!(
        s,
        "<figure>{}<figcaption>{caption}</figcaption></figure>",
        img(r.survivability_png, "survivability curves")
    );
    if r.sea.is_some() {
        s.push_str(
            "<p>In an irregular sea each row is the mean over the realisations \
             (<code>survivability.csv</code>); their spread is in the next table.</p>\n",
        );
    }
    let _ = write!(
        s,
        "<table>\n<tr><th>{height} (m)</th><th>A ship (rad&sup2;/s)</th><th>A IMO</th><th>A covered</th><th>total %</th><th>covered %</th><th>mean %</th><th>GIM</th><th>LIM</th><th>wave slope (deg)</th></tr>\n"
    );
    for row in &surv.rows {
        let slope = crate::roll::wave_slope::slope_deg(r.slope_wave_number, row.wave_height_m);
        let mark = if crate::roll::wave_slope::in_linear_range(slope) {
            ""
        } else {
            " *"
        };
        let _ = writeln!(
            s,
            "<tr><td class=\"num\">{:.3}</td><td class=\"num\">{:.5}</td><td class=\"num\">{:.5}</td>\
             <td class=\"num\">{:.5}</td><td class=\"num\">{:.2}</td><td class=\"num\">{:.2}</td>\
             <td class=\"num\">{:.2}</td><td class=\"num\">{:.3}</td><td class=\"num\">{:.3}</td>\
             <td class=\"num\">{slope:.2}{mark}</td></tr>",
            row.wave_height_m,
            row.safe_area_ship,
            row.safe_area_imo,
            row.covered_area,
            row.total_pct,
            row.covered_pct,
            row.mean_pct,
            row.gim,
            row.lim
        );
    }
    s.push_str("</table>\n");
    let _ = writeln!(
        s,
        "<p>* wave slope above {} deg: beyond the range the linear wave excitation is meant for (docs/method.md 3.3).</p>",
        crate::roll::wave_slope::LINEAR_SLOPE_LIMIT_DEG
    );
    if let Some(sea) = &r.sea {
        sea_section(&mut s, sea);
        s.push_str(SEA_CAVEAT);
    } else {
        s.push_str(REGULAR_CAVEAT);
    }
    s.push_str("</section>\n");
    basins_section(&mut s, r);

    signature_block(&mut s, r);
    s.push_str("</body>\n</html>\n");
    s
}

/// What the report is about and how it was made: the ship file and its SHA-256, the loading
/// condition, the program version and the time it was written.
fn document_table(s: &mut String, r: &ReportInput) {
    s.push_str("<table class=\"document\">\n");
    let mut row = |k: &str, v: String| {
        let _ = writeln!(s, "<tr><th>{}</th><td>{v}</td></tr>", esc(k));
    };
    row("ship file", format!("<code>{}</code>", esc(r.ship_file)));
    row(
        "SHA-256 of the ship file",
        format!("<code>{}</code>", esc(r.ship_sha256)),
    );
    if let Some(c) = r.condition {
        row("loading condition", esc(c));
    }
    row("program", format!("capsize {}", esc(r.version)));
    row("written (UTC)", esc(r.generated_utc));
    if r.ship.allow_implausible {
        row(
            "impossible inputs",
            "accepted as warnings by <code>--allow-implausible</code> (see Warnings)".into(),
        );
    }
    s.push_str("</table>\n");
}

/// The GZ table as the ship file gives it and as the criteria and the fit use it at this
/// loading condition's KG: GZ - (KG - KG_ref) sin(phi) (docs/method.md section 7).
fn gz_table(s: &mut String, ship: &Ship) {
    let GzInput::Table { heel, gz, .. } = &ship.gz else {
        return;
    };
    let shift = ship.kg_shift();
    let given = if ship.geometry.is_some() {
        format!("KN computed from {OFFSETS} at this displacement")
    } else if ship.cross_curves.is_some() {
        "KN of the cross curves at this displacement".to_string()
    } else {
        "as given".to_string()
    };
    let _ = writeln!(
        s,
        "<h3>GZ table</h3>\n<p>The lever given for KG<sub>ref</sub> = {:.3} m, used at this \
         condition's KG = {:.3} m (solid; free-surface correction {:.3} m): GZ used = GZ given \
         - ({shift:+.4} m) sin(&phi;), the shift being the rise of G with the free-surface \
         correction as a virtual rise.</p>\n<table>\n<tr><th>heel (deg)</th>\
         <th>GZ, {given} (m)</th><th>GZ used (m)</th></tr>",
        ship.gz_reference_kg, ship.hull.kg, ship.hull.free_surface_correction
    );
    for (&p, &g) in heel.iter().zip(gz) {
        let _ = writeln!(
            s,
            "<tr><td class=\"num\">{:.1}</td><td class=\"num\">{g:.4}</td><td class=\"num\">{:.4}</td></tr>",
            p.to_degrees(),
            g - shift * p.sin()
        );
    }
    s.push_str("</table>\n");
}

/// Prepared by / checked by, with the names given on the command line or blank lines to sign.
fn signature_block(s: &mut String, r: &ReportInput) {
    s.push_str("<section class=\"signatures\">\n<h2>Signatures</h2>\n<table>\n<tr><th></th><th>name</th><th>date</th><th>signature</th></tr>\n");
    for (role, name) in [("Prepared by", r.prepared_by), ("Checked by", r.checked_by)] {
        let _ = writeln!(
            s,
            "<tr><td>{role}</td><td>{}</td><td class=\"blank\"></td><td class=\"blank\"></td></tr>",
            name.map_or_else(String::new, esc)
        );
    }
    s.push_str("</table>\n</section>\n");
}

const REGULAR_CAVEAT: &str = "<p class=\"caveat\"><b>Caveats.</b> Regular waves of one period and heading, a \
         one-degree-of-freedom roll model with estimated (equivalent-linearised) damping and a \
         long-wave excitation: the result compares this ship with the IMO minimum ship under the \
         same conditions; it is not a probability of capsize in a real sea. A limit beyond the \
         breaking limit (about one seventh of the wave length) means the model survives every \
         regular wave of this period, not survival in a storm; and above a wave slope k H/2 of \
         10 deg (H about one eighteenth of the wave length) the linear excitation is outside the \
         range it is meant for, so what the model says there describes the model, not the ship. Safe basins depend on the forcing \
         phase at t = 0 and on the grid; their eroded edges are fractal.</p>\n";

const SEA_CAVEAT: &str = "<p class=\"caveat\"><b>Caveats.</b> A long-crested irregular sea of \
     one spectrum, peak period and heading, sampled by a finite number of realisations: the \
     realisation mean, its quantiles and the capsize counts carry a sampling error (the mean's of \
     order (p90 - p10)/sqrt(R) for R realisations), and the limiting Hs is interpolated between \
     the configured heights, not searched. A one-degree-of-freedom roll model with estimated \
     (equivalent-linearised) damping and a long-wave excitation; every start begins at t = 0 of \
     its wave train. The survivability compares this ship with the IMO minimum ship under the \
     same conditions; P<sub>c</sub>(T) is the probability that the upright ship at rest capsizes \
     within the simulated time T in this sea, not over a voyage or a ship's life. Safe basins \
     depend on the grid; their eroded edges are fractal.</p>\n";

/// The basin pictures, one per height; in an irregular sea those of one wave train.
fn basins_section(s: &mut String, r: &ReportInput) {
    s.push_str("<section class=\"newpage\">\n<h2>5. Safe basins</h2>\n<p>White: capsize for both ships; green (or yellow): safe for the real ship only; blue: safe for both; red (or vermillion): safe for the IMO minimum ship only. Axes in deg and deg/s.");
    let (height, train) = match &r.sea {
        None => ("H", String::new()),
        Some(sea) => {
            let _ = write!(
                s,
                " In the irregular sea each picture is the basin of one wave train (realisation 1, \
                 seed {}) of that significant height; the survival-probability maps of section 4 \
                 combine all {}.",
                sea.study.sea.seed, sea.study.sea.realisations
            );
            ("Hs", ", realisation 1".to_string())
        }
    };
    s.push_str("</p>\n<div class=\"basins\">\n");
    for (h, png) in r.basin_pngs {
        let _ = writeln!(
            s,
            "<figure>{}<figcaption>{height} = {h:.2} m{train}</figcaption></figure>",
            img(png, &format!("safe basins at {height} = {h:.2} m"))
        );
    }
    s.push_str("</div>\n</section>\n");
}

/// The limit search past the configured heights (docs/method.md 13): the refined limit, the
/// bracket it lies in, the breaking height that caps the scan, and the zero-survivability bracket.
fn search_table(s: &mut String, l: &LimitSearch, limit: Option<f64>, zero: Option<f64>) {
    let m = |v: Option<f64>| opt(v, 3);
    // A long list (a scan to the breaking height) is summarised; summary.json has every value.
    let list = |v: &[f64]| match v {
        [] => "none".to_string(),
        [a, .., b] if v.len() > 4 => format!("{} heights, {a:.3} to {b:.3}", v.len()),
        _ => v
            .iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
    };
    let _ = writeln!(
        s,
        "<h3>Limit search</h3>\n<p>{}.</p>\n<table>\n<tr><th>quantity</th><th>value</th><th>unit</th></tr>\n\
         <tr><td>limiting wave height <code>limiting_wave_height_m</code> (mean &lt; 100 % above it)</td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>how far the limit can move with the grid <code>limit_uncertainty_m</code> (a grid with half the cells)</td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>survivability undefined from (empty reference basin)</td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>bracket: mean &ge; 100 % computed at <code>lower_m</code></td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>bracket: mean &lt; 100 % computed at <code>upper_m</code></td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>bisection tolerance</td><td class=\"num\">{:.3}</td><td>m</td></tr>\n\
         <tr><td>breaking height of these waves, H = &lambda;/7 (ceiling of the scan)</td><td class=\"num\">{:.3}</td><td>m</td></tr>\n\
         <tr><td>scan step past the configured heights</td><td class=\"num\">{:.3}</td><td>m</td></tr>\n\
         <tr><td>zero-survivability height (mean reaches 0 %)</td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>zero bracket: mean &gt; 0 at / &le; 0 at</td><td class=\"num\">{} / {}</td><td>m</td></tr>\n\
         <tr><td>heights above the limit where mean is back at &ge; 100 %</td><td class=\"num\">{}</td><td>m</td></tr>\n\
         <tr><td>heights the search added; basins it computed</td><td class=\"num\">{}; {}</td><td>m; -</td></tr>\n</table>",
        esc(&l.rule),
        limit.map_or_else(
            || m(None),
            |h| crate::study::limit::with_uncertainty(h, l.limit_uncertainty_m)
        ),
        m(l.limit_uncertainty_m),
        m(l.undefined_from_m),
        m(l.lower_m),
        m(l.upper_m),
        l.tolerance_m,
        l.breaking_height_m,
        l.scan_step_m,
        m(zero),
        m(l.zero_lower_m),
        m(l.zero_upper_m),
        list(&l.recoveries_m),
        list(&l.added_heights_m),
        l.basins,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn source_date_epoch_dates_the_report_and_a_malformed_one_is_refused() {
        // 1700000000 s after 1970-01-01T00:00:00Z is 2023-11-14T22:13:20Z (by hand:
        // 19675 days = 2023-11-14, remainder 80000 s = 22:13:20).
        assert_eq!(utc_of(Some("1700000000")).unwrap(), "2023-11-14T22:13:20Z");
        assert_eq!(utc_of(Some(" 0 ")).unwrap(), "1970-01-01T00:00:00Z");
        for bad in ["yesterday", "-5", "1.5", ""] {
            let e = utc_of(Some(bad)).unwrap_err().to_string();
            assert!(
                e.contains("SOURCE_DATE_EPOCH") && e.contains(&format!("`{bad}`")),
                "{e}"
            );
        }
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(esc("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
    }

    #[test]
    fn report_shows_condition_overrides_weather_limit_search_and_calm_water() {
        // The 52 m coaster (it has `[wind]`) as one `[[condition]]` with a `--set` KG: every
        // provenance, the 2.3 verdict ids, the search bracket to 3 decimals, the calm-water text
        // and each warning must appear, escaped.
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/ships/coaster52.toml"))
                .expect("ship file");
        let ship = crate::ship::parse_str(&text, "coaster52.toml").expect("valid ship");
        let model = RollModel::build(&ship).expect("roll model");
        let weather = model
            .weather
            .as_ref()
            .expect("[wind] gives the weather criterion");
        let overrides = BTreeMap::from([("--set hull.kg_m".to_string(), "3.1".to_string())]);
        let survivability = Survivability {
            rows: Vec::new(),
            limiting_height: Some(2.4871),
            zero_height: None,
            verdict: "survives up to H = 2.49 m".into(),
        };
        let search = LimitSearch {
            lower_m: Some(2.484),
            upper_m: Some(2.492),
            tolerance_m: 0.01,
            basins: 9,
            breaking_height_m: 6.8512,
            scan_step_m: 0.25,
            zero_lower_m: None,
            zero_upper_m: None,
            recoveries_m: vec![],
            undefined_from_m: None,
            limit_uncertainty_m: Some(0.02),
            resolution_coarse_mean_pct: Some(100.4),
            resolution_delta_pct: Some(0.5),
            resolution_coarse_grid: Some([50, 50]),
            added_heights_m: vec![2.75, 3.0],
            rule: "first crossing of 100 %".into(),
            limiting_height: Some(2.4871),
            zero_height: None,
        };
        let warnings = vec!["`hull.kg_m` <high> & odd".to_string()];
        let html = report_html(&ReportInput {
            version: "0",
            generated_utc: "2026-12-18T00:00:00Z",
            ship_sha256: "abc",
            prepared_by: Some("A <Surveyor>"),
            checked_by: None,
            ship_file: "coaster52.toml",
            condition: Some("Arrival & 10 %"),
            overrides: &overrides,
            ship: &ship,
            model: &model,
            criteria: &model.criteria,
            weather: Some(weather),
            no_weather: "no wind",
            grid: crate::study::assess::grid_of(&ship, &model),
            survivability: &survivability,
            search: Some(&search),
            slope_wave_number: 0.1309,
            sea: None,
            calm_explanation: Some("phi_v < IMO"),
            reference: "calm",
            conventions: "c",
            warnings: &warnings,
            gz_png: b"",
            weather_png: None,
            survivability_png: b"",
            basin_pngs: &[],
        });
        for needle in [
            "<td>loading condition</td><td class=\"num\">Arrival &amp; 10 %</td>",
            "command line: --set hull.kg_m=3.1",
            "<code>--set hull.kg_m=3.1</code>",
            "condition &quot;Arrival &amp; 10 %&quot; of the ship file",
            "<code>weather_area_b_a</code>",
            "<code>weather_phi0_16</code>",
            "<code>weather_phi0_deck_edge</code>",
            "lw2 = 1.5 lw1",
            "<code>limiting_wave_height_m</code>",
            // The limit to the first digit of its uncertainty (0.02 m in this input).
            "<td class=\"num\">2.49 +- 0.02</td>",
            "<code>limit_uncertainty_m</code>",
            "<td class=\"num\">2.484</td>",
            "<td class=\"num\">2.492</td>",
            "<td class=\"num\">6.851</td>",
            "2.750, 3.000; 9",
            "<b>Calm water.</b> phi_v &lt; IMO",
            "<li>`hull.kg_m` &lt;high&gt; &amp; odd</li>",
            // The surveyor's items: the file's hash, the time, the signature block, the GZ
            // table at the condition's KG (3.1 m against the file's 2.9 m: 0.405 - 0.2 sin 30
            // deg = 0.3050 m at 30 deg), the wind inputs and the 2.3 verdict in the headline.
            "<tr><th>SHA-256 of the ship file</th><td><code>abc</code></td></tr>",
            "<tr><th>written (UTC)</th><td>2026-12-18T00:00:00Z</td></tr>",
            "<tr><td>Prepared by</td><td>A &lt;Surveyor&gt;</td>",
            "<tr><td>Checked by</td><td></td>",
            "<th>GZ used (m)</th>",
            "Wind inputs: lateral windage area A =",
            "<b>IS Code 2008 Part A 2.3:</b> PASS (b/a = ",
            "<b>With 1 warning</b>, listed below.",
        ] {
            assert!(html.contains(needle), "missing {needle}");
        }
        let (warn, inputs) = (
            html.find("<h2>Warnings</h2>").unwrap(),
            html.find("<h2>1. Inputs").unwrap(),
        );
        assert!(warn < inputs, "warnings come before the inputs");
        // Without `[wind]` the section says why.
        let html = report_html(&ReportInput {
            version: "0",
            generated_utc: "2026-12-18T00:00:00Z",
            ship_sha256: "abc",
            prepared_by: Some("A <Surveyor>"),
            checked_by: None,
            ship_file: "coaster52.toml",
            condition: None,
            overrides: &BTreeMap::new(),
            ship: &ship,
            model: &model,
            criteria: &model.criteria,
            weather: None,
            no_weather: "not evaluated: no `[wind]`",
            grid: crate::study::assess::grid_of(&ship, &model),
            survivability: &survivability,
            search: None,
            slope_wave_number: 0.1309,
            sea: None,
            calm_explanation: None,
            reference: "calm",
            conventions: "c",
            warnings: &[],
            gz_png: b"",
            weather_png: None,
            survivability_png: b"",
            basin_pngs: &[],
        });
        assert!(html.contains("not evaluated: no `[wind]`."));
        assert!(!html.contains("Limit search") && !html.contains("Calm water."));
        // Regular waves: their caveats, and no irregular-sea statistics or probability maps.
        assert!(html.contains("Regular waves of one period"));
        assert!(!html.contains("Irregular sea") && !html.contains("Survival-probability maps"));
        assert!(!html.contains("loading condition"));
        assert!(html.contains("<p>None.</p>"), "no warnings");
    }

    #[test]
    fn pictures_are_data_uris() {
        // base64 of the 3 bytes "png" is "cG5n" (RFC 4648).
        let tag = img(b"png", "x");
        assert!(tag.contains("src=\"data:image/png;base64,cG5n\""), "{tag}");
    }
}
