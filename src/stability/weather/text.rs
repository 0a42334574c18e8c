//! The weather criterion report as text (`capsize criteria`).

use std::fmt::Write as _;

use super::{Rules, WeatherReport};
use crate::ship::Bilge;
use crate::stability::criteria::{aligned_lines, shortfall, signed, verdict_word};

impl WeatherReport {
    /// The report as text: levers, every factor, the angles, the areas and the verdict table.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let f = &self.factors;
        let inp = &self.input;
        let w = &inp.wind;
        let opt = |v: Option<f64>, dec: usize| v.map_or("-".to_string(), |x| format!("{x:.dec$}"));
        let _ = writeln!(s, "{}", self.title);
        let _ = writeln!(s, "method: {}", self.method);
        let _ = writeln!(
            s,
            "units: heel in deg, positive to leeward (windward negative); levers in m; areas in m rad"
        );
        let _ = writeln!(s);
        let z_source = w.centroid_height.map_or(String::new(), |hc| {
            format!(" (centroid {hc:.3} m above base - d/2)")
        });
        let _ = writeln!(
            s,
            "  lw1 = P A Z / (1000 g Delta) = {:.1} Pa x {:.1} m^2 x {:.3} m{z_source} / (1000 x 9.81 m/s^2 x {:.1} t) = {:.4} m",
            w.pressure,
            w.lateral_area,
            w.lever,
            inp.displacement / 1000.0,
            self.lw1_m
        );
        let _ = writeln!(s, "  lw2 = 1.5 lw1 = {:.4} m", self.lw2_m);
        let _ = writeln!(s, "  phi1 = 109 k X1 X2 sqrt(r s):");
        let _ = writeln!(
            s,
            "    X1 = {:.4}   (Table 2.3.4-1 at B/d = {:.3})",
            f.x1, f.breadth_draft_ratio
        );
        let _ = writeln!(
            s,
            "    X2 = {:.4}   (Table 2.3.4-2 at CB = {:.3})",
            f.x2, f.block_coefficient
        );
        let k_source = match (f.bilge, f.bilge_keel_area_m2 > 0.0) {
            (Bilge::Sharp, _) => "sharp bilge".to_string(),
            (Bilge::Round, false) => "round bilge, no bilge keels".to_string(),
            (Bilge::Round, true) => format!(
                "Table 2.3.4-3 at Ak 100/(Lwl B) = {:.3}, Ak = {:.2} m^2",
                f.bilge_keel_area_pct, f.bilge_keel_area_m2
            ),
        };
        let _ = writeln!(s, "    k  = {:.4}   ({k_source})", f.k);
        let _ = writeln!(
            s,
            "    r  = {:.4}   (0.73 + 0.6 OG/d, OG = KG - d = {:.3} m, KG = {:.3} m as in `hull.kg_m`)",
            f.r, f.og_m, inp.kg
        );
        let _ = writeln!(
            s,
            "    C  = {:.4}   (0.373 + 0.023 B/d - 0.043 Lwl/100)",
            f.c
        );
        let _ = writeln!(
            s,
            "    T  = {} s   (2 C B / sqrt(GM), GM = {:.3} m)",
            opt(f.period_s, 3),
            inp.gm
        );
        let table = match self.rules {
            Rules::IsCode2008 => "Table 2.3.4-4",
            Rules::SgiscDeadShipL1 => "extended SGISC Level 1 table, recalled",
        };
        let _ = writeln!(s, "    s  = {}   ({table} at T)", opt(f.s, 4));
        let _ = writeln!(
            s,
            "    phi1 = {} deg   ({})",
            opt(self.phi1_deg, 2),
            self.phi1_source
        );
        let _ = writeln!(
            s,
            "  phi0  = {} deg   (first intercept of lw1 with GZ: heel under steady wind)",
            opt(self.phi0_deg, 2)
        );
        let _ = writeln!(
            s,
            "  phiR  = {} deg   (phi0 - phi1: rolled to windward)",
            opt(self.phi_r_deg, 2)
        );
        let _ = writeln!(
            s,
            "  phic1 = {} deg   (first intercept of lw2 with GZ)",
            opt(self.phi_c1_deg, 2)
        );
        let _ = writeln!(
            s,
            "  phic  = {} deg   (second intercept of lw2 with GZ{})",
            opt(self.phi_c_deg, 2),
            if self.phi_c_deg.is_none() {
                ": none within the GZ data"
            } else {
                ""
            }
        );
        let _ = writeln!(
            s,
            "  phi2  = {} deg   (min(50 deg, flooding angle, phic){})",
            opt(self.phi2_deg, 2),
            self.phi2_limited_by
                .as_ref()
                .map_or(String::new(), |l| format!(", set by {l}"))
        );
        let _ = writeln!(
            s,
            "  deck edge {:.2} deg: {}",
            self.deck_edge_angle_deg, self.deck_edge_source
        );
        let _ = writeln!(
            s,
            "  a = {} m rad, b = {} m rad, b/a = {}",
            opt(self.area_a_m_rad, 4),
            opt(self.area_b_m_rad, 4),
            opt(self.ratio_b_a, 3)
        );
        let _ = writeln!(s);
        let header = [
            "id",
            "clause",
            "requirement",
            "actual",
            "unit",
            "result",
            "margin",
        ];
        let rows: Vec<[String; 7]> = self
            .verdicts
            .iter()
            .map(|v| {
                let dec = if v.unit == "deg" { 2 } else { 4 };
                let what = match v.id {
                    "weather_area_b_a" if v.limit.is_nan() => "b >= a (a undefined)".to_string(),
                    "weather_area_b_a" => format!("b >= a = {:.dec$}", v.limit),
                    "weather_phi0_16" => format!("phi0 <= {:.dec$}", v.limit),
                    _ => format!(
                        "phi0 <= 0.8 x {:.2} = {:.dec$}",
                        self.deck_edge_angle_deg, v.limit
                    ),
                };
                [
                    v.id.to_string(),
                    v.clause.clone(),
                    what,
                    v.actual.map_or("-".into(), |a| format!("{a:.dec$}")),
                    v.unit.to_string(),
                    verdict_word(v.pass).to_string(),
                    v.margin.map_or("-".into(), |m| signed(m, dec)),
                ]
            })
            .collect();
        let numeric = [false, false, false, true, false, false, true];
        for line in aligned_lines(header, &rows, numeric) {
            let _ = writeln!(s, "{line}");
        }
        let _ = writeln!(
            s,
            "  (margin > 0 passes: actual - limit for >=, limit - actual for <=)"
        );
        let notes: Vec<String> = self
            .verdicts
            .iter()
            .filter_map(|v| v.note.as_ref().map(|n| format!("  {}: {n}", v.id)))
            .chain(self.warnings.iter().map(|w| format!("  {w}")))
            .collect();
        if !notes.is_empty() {
            let _ = writeln!(s, "\nnotes and warnings:");
            for n in notes {
                let _ = writeln!(s, "{n}");
            }
        }
        let _ = writeln!(s, "\n{}", self.verdict());
        s
    }

    /// One line: PASS, or which verdicts failed or could not be evaluated.
    pub fn verdict(&self) -> String {
        let label = match self.rules {
            Rules::IsCode2008 => "weather criterion (IS Code 2008 A 2.3)",
            Rules::SgiscDeadShipL1 => "dead-ship Level 1 (MSC.1/Circ.1627)",
        };
        if self.all_pass {
            return format!(
                "verdict {label}: PASS (b/a = {:.3})",
                self.ratio_b_a.unwrap_or(f64::INFINITY)
            );
        }
        let results: Vec<(&str, Option<bool>)> =
            self.verdicts.iter().map(|v| (v.id, v.pass)).collect();
        format!("verdict {label}: FAIL ({})", shortfall(&results))
    }
}
