//! The weather-criterion section of report.html (IS Code 2008 A 2.3): the wind inputs and every
//! factor of the roll-back and heel angles.

use super::*;

/// The IS Code 2008 A 2.3 weather criterion: its verdicts with margins, then the whole working
/// (levers, factors, angles, areas) as `capsize criteria` prints it.
pub(super) fn weather_section(
    s: &mut String,
    weather: Option<&WeatherReport>,
    no_weather: &str,
    picture: Option<&[u8]>,
) {
    let Some(w) = weather else {
        let _ = writeln!(
            s,
            "<h3>IS Code 2008 Part A 2.3 (severe wind and rolling)</h3>\n<p>{}.</p>",
            esc(no_weather)
        );
        return;
    };
    let wi = &w.input;
    let _ = writeln!(
        s,
        "<p>Wind inputs: lateral windage area A = {:.1} m<sup>2</sup>, lever Z = {:.3} m{}, \
         wind pressure P = {:.0} Pa; displacement {:.1} t, B = {:.3} m, d = {:.3} m, Lwl = \
         {:.3} m, CB = {:.3}, KG = {:.3} m, GM = {:.3} m, bilge keel area {:.2} m<sup>2</sup>.</p>",
        wi.wind.lateral_area,
        wi.wind.lever,
        wi.wind
            .centroid_height
            .map_or_else(String::new, |z| format!(
                " (centroid {z:.3} m above the base line less half the draught)"
            )),
        wi.wind.pressure,
        wi.displacement / 1000.0,
        wi.breadth,
        wi.draft,
        wi.lwl,
        wi.block_coefficient,
        wi.kg,
        wi.gm,
        wi.bilge_keel_area
    );
    let _ = writeln!(
        s,
        "<h3>{} <span class=\"{cls}\">{word}</span></h3>\n<table>\n<tr><th>id</th><th>clause</th><th>criterion</th><th>required</th><th>actual</th><th>unit</th><th>result</th><th>margin</th></tr>",
        esc(&w.title),
        cls = if w.all_pass { "PASS" } else { "FAIL" },
        word = if w.all_pass { "PASS" } else { "FAIL" },
    );
    for v in &w.verdicts {
        let (cls, word) = match v.pass {
            Some(true) => ("PASS", "PASS"),
            Some(false) => ("FAIL", "FAIL"),
            None => ("NA", "N/A"),
        };
        let digits = if v.unit == "deg" { 2 } else { 4 };
        let _ = writeln!(
            s,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}{}</td><td class=\"num\">{} {}</td>\
             <td class=\"num\">{}</td><td>{}</td><td class=\"{cls}\">{word}</td><td class=\"num\">{}</td></tr>",
            esc(v.id),
            esc(&v.clause),
            esc(&v.description),
            v.note
                .as_deref()
                .map(|n| format!("<br><small>{}</small>", esc(n)))
                .unwrap_or_default(),
            esc(v.relation),
            if v.limit.is_nan() {
                "undefined".to_string()
            } else {
                format!("{:.digits$}", v.limit)
            },
            opt(v.actual, digits),
            esc(v.unit),
            v.margin
                .map_or_else(|| "&ndash;".into(), |m| format!("{m:+.digits$}")),
        );
    }
    s.push_str("</table>\n");
    if let Some(png) = picture {
        let _ = writeln!(
            s,
            "<figure>{}<figcaption>The weather criterion: GZ, the wind levers lw1 and lw2, the \
             roll back to windward and the areas a and b.</figcaption></figure>",
            img(png, "weather criterion")
        );
    }
    let _ = writeln!(
        s,
        "<p>The working (heel positive to leeward, levers in m, areas in m rad):</p>\n<pre class=\"working\">{}</pre>",
        esc(w.to_table().trim_end())
    );
}
