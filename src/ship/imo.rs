//! The `[imo]` table, validated: the IMO minimum ship and the reference of survivability.

use super::*;

/// What the survivability percentages are measured against (docs/method.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The IMO minimum ship in calm water (the paper's reading).
    Calm,
    /// The IMO minimum ship in the same waves.
    SameWaves,
}

/// `[imo]`.
#[derive(Debug, Clone, Serialize)]
pub struct ImoSettings {
    /// Criteria that define the IMO minimum polynomial (default area_0_30, area_0_40).
    pub criteria: Vec<Criterion>,
    /// Survivability reference.
    pub reference: Reference,
}

pub(super) fn imo(c: &Check, i: Option<&ImoFile>) -> Result<ImoSettings> {
    let criteria = match i.and_then(|i| i.criteria.as_ref()) {
        // Paper eq. (5): the degree-3 curve from the two area criteria.
        None => vec![Criterion::Area0To30, Criterion::Area0To40],
        Some(ids) => {
            let valid = || {
                Criterion::ALL
                    .iter()
                    .map(|k| format!("`{}`", k.id()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            if ids.is_empty() {
                return Err(c.err(
                    "imo.criteria",
                    format_args!("must name at least one criterion; valid ids: {}", valid()),
                ));
            }
            let mut out = Vec::with_capacity(ids.len());
            for id in ids {
                let Some(k) = Criterion::from_id(id) else {
                    return Err(c.err(
                        "imo.criteria",
                        format_args!("has unknown id `{id}`; valid ids: {}", valid()),
                    ));
                };
                if out.contains(&k) {
                    return Err(c.err("imo.criteria", format_args!("lists `{id}` twice")));
                }
                out.push(k);
            }
            out
        }
    };
    let reference = match i.and_then(|i| i.reference.as_deref()) {
        None | Some("calm") => Reference::Calm,
        Some("same-waves") => Reference::SameWaves,
        Some(other) => {
            return Err(c.err(
                "imo.reference",
                format_args!("must be \"calm\" or \"same-waves\"; found \"{other}\""),
            ));
        }
    };
    Ok(ImoSettings {
        criteria,
        reference,
    })
}
