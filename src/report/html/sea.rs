//! The irregular-sea section of report.html: the sea, its statistics per Hs and the
//! survival-probability maps.

use super::*;

/// The irregular sea (docs/method.md 11): the sea in words, per significant height the spread of
/// survivability over the realisations and the upright ship's capsizes, then the
/// survival-probability maps with what they mean.
pub(super) fn sea_section(s: &mut String, sea: &SeaReport) {
    let study = sea.study;
    let n = study.sea.realisations;
    let _ = writeln!(
        s,
        "<h3>Irregular sea</h3>\n<p>{}.</p>\n<table>\n<tr><th>Hs (m)</th><th>mean %</th>\
         <th>p10 %</th><th>p50 %</th><th>p90 %</th><th>GIM</th><th>GIM p10</th><th>GIM p90</th>\
         <th>upright capsized</th><th>rate (1/h)</th><th>P<sub>c</sub>(T)</th>\
         <th>&sigma;<sub>&phi;</sub> linear (deg)</th></tr>",
        esc(sea.convention)
    );
    for h in &study.heights {
        let r = h.row();
        let rate = esc(&h.rate.rate_text());
        let _ = writeln!(
            s,
            "<tr><td class=\"num\">{:.3}</td><td class=\"num\">{:.2}</td><td class=\"num\">{:.2}</td>\
             <td class=\"num\">{:.2}</td><td class=\"num\">{:.2}</td><td class=\"num\">{:.3}</td>\
             <td class=\"num\">{:.3}</td><td class=\"num\">{:.3}</td><td class=\"num\">{}/{}</td>\
             <td class=\"num\">{rate}</td><td class=\"num\">{}</td><td class=\"num\">{:.2}</td></tr>",
            r.significant_height_m,
            r.mean_pct,
            r.mean_pct_p10,
            r.mean_pct_p50,
            r.mean_pct_p90,
            r.gim,
            r.gim_p10,
            r.gim_p90,
            r.upright_capsized,
            r.realisations,
            h.rate.probability_text(),
            r.sigma_phi_spectral_rad.to_degrees(),
        );
    }
    let (exposure, transient) = study.heights.first().map_or((f64::NAN, f64::NAN), |h| {
        (h.rate.exposure, h.rate.transient)
    });
    let _ = writeln!(
        s,
        "</table>\n<p><code>mean %</code> and GIM (the real ship's safe area over its calm-water \
         area) over the {n} realisations, with their 10, 50 and 90 % quantiles. <code>upright \
         capsized</code>: realisations in which the upright ship at rest at t = 0 capsized within \
         T = {exposure:.0} s (<code>basin.duration_s</code>); rate: the Poisson capsize rate fitted \
         to the capsizes after the start-up transient of {transient:.0} s over the time at risk, \
         in brackets its one-sided 95 % upper bound when none was seen; P<sub>c</sub>(T) = 1 - \
         exp(-rate T) (Belenky et al.). &sigma;<sub>&phi;</sub>: the roll standard deviation of \
         the linear spectral prediction (equivalent stochastic linearisation).</p>"
    );
    let _ = writeln!(
        s,
        "<div class=\"newpage\"><h3>Survival-probability maps</h3>\n<p>At each cell of the basin \
         grid (initial roll angle in deg, initial roll rate in deg/s, at t = 0 of the wave train) \
         P<sub>s</sub> is the share of the {n} realisations (seed {seed}) in which the real ship \
         started there does not capsize within T = {exposure:.0} s: white 0 % (capsizes in every \
         wave train) to dark blue 100 % (survives every one). With {n} realisations a cell's \
         P<sub>s</sub> has the standard error sqrt(P<sub>s</sub> (1 - P<sub>s</sub>) / {n}), \
         {se:.1} percentage points at P<sub>s</sub> = 50 %.</p>\n<div class=\"basins\">",
        seed = study.sea.seed,
        se = 50.0 / (n.max(1) as f64).sqrt(),
    );
    for (hs, png) in sea.probability_pngs {
        let _ = writeln!(
            s,
            "<figure>{}<figcaption>Hs = {hs:.2} m, P<sub>s</sub> over {n} realisations</figcaption></figure>",
            img(png, &format!("survival probability at Hs = {hs:.2} m"))
        );
    }
    s.push_str("</div>\n</div>\n");
}
