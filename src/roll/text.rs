//! The text of `capsize coefficients`: the roll model's inputs as used, then every derived value
//! with its unit and source.

use std::f64::consts::PI;
use std::fmt::Write as _;

use super::{DEFAULT_MIDSHIP_COEFFICIENT, RollModel, ikeda};
use crate::G;
use crate::ship::Ship;

impl RollModel {
    /// A readable, unit-labelled report of the model (the `coefficients` command): the inputs
    /// as used (after defaults), then every derived value with its unit and source.
    pub fn to_text(&self, ship: &Ship) -> String {
        let mut s = String::new();
        let deg = 180.0 / PI;
        let _ = writeln!(s, "Roll model of {}", self.ship_name);
        let _ = writeln!(
            s,
            "  equation: (I44 + A44) phi'' + B1 phi' + B2 phi'|phi'| + W GZ(phi{}) = M0 cos(omega_e t), phase 0 at t = 0; SI units, angles in rad{}",
            if self.wave_restoring.is_some() {
                ", t"
            } else {
                ""
            },
            match &self.wave_restoring {
                Some(w) if w.crest_phase != 0.0 => {
                    "; GZ(phi, t) = GZ(phi) + dGZ(phi, omega_e t), the lever on the passing wave, crest amidships a quarter encounter period before t = 0 (omega_e t = -pi/2), the moment's peak at t = 0 being the wave slope's (docs/method.md, \"Restoring in waves\")"
                }
                Some(_) => {
                    "; GZ(phi, t) = GZ(phi) + dGZ(phi, omega_e t), the lever on the passing wave, crest amidships at t = 0 (docs/method.md, \"Restoring in waves\")"
                }
                None => "",
            }
        );
        let h = &ship.hull;
        let _ = writeln!(s, "\nInputs as used (after defaults)");
        let _ = writeln!(
            s,
            "  Lpp {:.3} m, B {:.3} m, D {:.3} m, d {:.3} m, Lwl {:.3} m, CB {:.4}, CM {}",
            h.lpp,
            h.breadth,
            h.depth,
            h.draft,
            h.lwl,
            h.block_coefficient,
            h.midship_coefficient.map_or_else(
                || format!("{DEFAULT_MIDSHIP_COEFFICIENT} (assumed)"),
                |c| format!("{c:.4}")
            )
        );
        let _ = writeln!(
            s,
            "  KG {:.3} m, GM {:.3} m, OG = d - KG = {:.3} m (positive down), rho {:.1} kg/m^3, speed {:.3} m/s",
            h.kg,
            h.gm,
            h.draft - h.kg,
            h.water_density,
            h.speed
        );
        let _ = writeln!(
            s,
            "  bilge keels: {}",
            ship.bilge_keel.map_or_else(
                || "none".to_string(),
                |b| format!(
                    "bBK/B = {:.4} ({:.3} m), lBK/Lpp = {:.4} ({:.2} m)",
                    b.breadth_ratio,
                    b.breadth_ratio * h.breadth,
                    b.length_ratio,
                    b.length_ratio * h.lpp
                )
            )
        );
        let _ = writeln!(s, "\nMass and inertia");
        let _ = writeln!(
            s,
            "  displacement            {:>14.1} t",
            self.displacement / 1000.0
        );
        let _ = writeln!(
            s,
            "  weight W = Delta g      {:>14.5e} N   (g = {G})",
            self.weight
        );
        let _ = writeln!(s, "  GM                      {:>14.4} m", self.gm);
        let _ = writeln!(
            s,
            "  I44 + A44               {:>14.5e} kg m^2   {}",
            self.inertia.value, self.inertia.source
        );
        let _ = writeln!(
            s,
            "  virtual radius k'       {:>14.4} m   (= {:.3} B)",
            self.radius_of_gyration,
            self.radius_of_gyration / self.breadth
        );
        for (label, r) in [("real ship", &self.real), ("IMO minimum ship", &self.imo)] {
            let _ = writeln!(s, "\nGZ curve, {label}: {}", r.gz.source);
            let coeffs: Vec<String> =
                r.gz.polynomial
                    .coefficients
                    .iter()
                    .enumerate()
                    .map(|(i, c)| format!("c{} = {c:.7}", 2 * i + 1))
                    .collect();
            let _ = writeln!(s, "  GZ(phi) [m, phi in rad]: {}", coeffs.join(", "));
            let _ = writeln!(
                s,
                "  phi_v                   {:>14.5} rad ({:.2} deg)",
                r.gz.phi_v,
                r.gz.phi_v * deg
            );
            if let (Some(rms), Some(max)) = (r.gz.rms_residual, r.gz.max_residual) {
                let _ = writeln!(
                    s,
                    "  fit residual            {rms:>14.4} m RMS, {max:.4} m max"
                );
            }
            if let Some(cond) = r.gz.condition_number {
                let _ = writeln!(s, "  criteria matrix cond.   {cond:>14.4e}");
            }
            let _ = writeln!(
                s,
                "  omega_n                 {:>14.5} rad/s   T_n = {:.4} s",
                r.omega_n, r.period_n
            );
        }
        let d = &self.damping;
        let _ = writeln!(s, "\nDamping ({})", d.components_included);
        if let Some(split) = &d.ikeda {
            let _ = writeln!(
                s,
                "  simplified Ikeda at omega = {:.5} rad/s (omega^ = {:.4}), two amplitudes:",
                d.frequency, split.at_full.frequency_hat
            );
            let _ = writeln!(
                s,
                "  {:<12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
                "phi_a [deg]", "B_F", "B_W", "B_E", "B_BK", "B_L", "total"
            );
            for at in [&split.at_half, &split.at_full] {
                let n = &at.nondimensional;
                let _ = writeln!(
                    s,
                    "  {:<12.2} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}   (nondimensional B44^)",
                    at.roll_amplitude * deg,
                    n.friction,
                    n.wave,
                    n.eddy,
                    n.bilge_keel,
                    n.lift,
                    n.total()
                );
                let m = &at.dimensional;
                let _ = writeln!(
                    s,
                    "  {:<12} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}   (N m s/rad)",
                    "",
                    m.friction,
                    m.wave,
                    m.eddy,
                    m.bilge_keel,
                    m.lift,
                    m.total()
                );
            }
        }
        if let Some(split) = d.ikeda.as_ref().filter(|s| !s.equivalent_curve.is_empty()) {
            let _ = writeln!(
                s,
                "  B_eq(phi_a) [N m s/rad]: simplified Ikeda against the fitted B1 + (8/(3 pi)) omega phi_a B2 + (3/4) omega^2 phi_a^2 B3"
            );
            for p in &split.equivalent_curve {
                let _ = writeln!(
                    s,
                    "  {:>8.2} deg   Ikeda {:>12.5e}   fit {:>12.5e}   ({:+.1} %)",
                    p.amplitude_deg,
                    p.ikeda_n_m_s_rad,
                    p.fit_n_m_s_rad,
                    100.0 * (p.fit_n_m_s_rad - p.ikeda_n_m_s_rad) / p.ikeda_n_m_s_rad
                );
            }
        }
        let _ = writeln!(
            s,
            "  B1                      {:>14.5e} N m s/rad   {}",
            d.b1.value, d.b1.source
        );
        let _ = writeln!(
            s,
            "  B2                      {:>14.5e} N m s^2/rad^2   {}",
            d.b2.value, d.b2.source
        );
        let _ = writeln!(
            s,
            "  B3                      {:>14.5e} N m s^3/rad^3   {}",
            d.b3.value, d.b3.source
        );
        match &d.fit_error {
            Some(e) => {
                let _ = writeln!(
                    s,
                    "  fit max error           {:>14.2} %   largest |B_eq(fit) - B_eq(Ikeda)| / B_eq(Ikeda) over {:.1} to {:.1} deg (5 deg to 0.8 phi_v), at {:.1} deg{}",
                    e.max_pct,
                    e.range_deg[0],
                    e.range_deg[1],
                    e.at_deg,
                    if e.max_pct > ikeda::FIT_WARNING_PCT {
                        " (above 15 %: see the warnings)"
                    } else {
                        ""
                    }
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "  fit max error           {:>14}     no coefficient from Ikeda (all given or measured)",
                    "-"
                );
            }
        }
        let _ = writeln!(
            s,
            "  B_eq at {:.1} deg        {:>14.5e} N m s/rad   damping ratio {:.4} (IMO minimum ship at its omega_n: {:.4})",
            d.reference_amplitude * deg,
            d.equivalent_linear,
            d.damping_ratio,
            d.damping_ratio_imo
        );
        let e = &self.excitation;
        let _ = writeln!(s, "\nWave excitation (regular waves, effective wave slope)");
        let _ = writeln!(
            s,
            "  wave period             {:>14.4} s   {}",
            e.wave_period.value, e.wave_period.source
        );
        let _ = writeln!(
            s,
            "  wave frequency          {:>14.5} rad/s   k = {:.5} rad/m, lambda = {:.2} m",
            e.wave_frequency, e.wave_number, e.wave_length
        );
        let _ = writeln!(
            s,
            "  heading                 {:>14.2} deg (90 = beam seas)   encounter omega_e = {:.5} rad/s",
            e.heading * deg,
            e.encounter_frequency
        );
        let _ = writeln!(
            s,
            "  r                       {:>14.4}",
            e.effective_slope_coefficient
        );
        let _ = writeln!(
            s,
            "  ship-length factor      {:>14.4}   sin(X)/X, X = k Lwl cos(mu) / 2 = {:.4} (Lwl = {:.2} m; 1 in beam seas){}",
            e.length_factor,
            0.5 * e.wave_number * e.waterline_length * e.heading.cos(),
            e.waterline_length,
            if e.slope_moment.is_none() {
                "; not applied: `waves.excitation_per_height` is given"
            } else {
                ""
            }
        );
        let _ = writeln!(
            s,
            "  short-wave factor S     {:>14.4}   min(1, F / F_R){}: F = {:.4}, the Froude-Krylov moment of a box B x d with this GM in this wave over its long-wave limit; F_R = {:.4} in the beam wave of the natural roll period (lambda_R = {:.2} m), where r applies (docs/method.md 3.3)",
            e.short_wave_factor,
            if e.slope_moment.is_none() {
                ", not applied: `waves.excitation_per_height` is given"
            } else {
                ""
            },
            e.section_factor,
            e.reference_section_factor,
            2.0 * PI / e.reference_wave_number
        );
        let _ = writeln!(
            s,
            "  M0 per metre of H       {:>14.5e} N m/m   {}",
            e.moment_per_height.value, e.moment_per_height.source
        );
        match &self.wind {
            Some(w) => {
                let heel = |h: Option<f64>| {
                    h.map_or("none (capsizes)".into(), |h| format!("{:.2} deg", h * deg))
                };
                let _ = writeln!(
                    s,
                    "  steady wind moment      {:>14.5e} N m   W lw1, lw1 = {:.4} m (IS Code 2008 A 2.3.2); static heel: real ship {}, IMO minimum ship {}",
                    w.moment,
                    w.lever,
                    heel(w.heel_real),
                    heel(w.heel_imo)
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "  steady wind moment      none (`waves.wind` not \"steady\")"
                );
            }
        }
        if self.warnings.is_empty() {
            let _ = writeln!(s, "\nWarnings: none");
        } else {
            let _ = writeln!(s, "\nWarnings:");
            for w in &self.warnings {
                let _ = writeln!(s, "  - {w}");
            }
        }
        s
    }
}
