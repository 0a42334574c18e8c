//! Studies split over several processes or machines (a Slurm job array), merged back exactly.
//!
//! A study is a list of independent cases: the cases of a sweep, the wave periods of a diagram.
//! `--shard I/N` computes the I-th of N contiguous blocks of cases (0-based), the blocks balanced
//! by an estimated cost, and writes a [`Partial`]: its shard, the study definition, SHA-256 hashes
//! of the ship file and of the resolved inputs, and the per-case results. [`merge`] checks that a
//! set of partials is one study, complete and without duplicates, and returns the results in case
//! order. Each command writes its files from such a merged list only, and its unsharded run is
//! the merge of one shard of 1 in memory, so shards + merge give the unsharded files byte for byte.
//!
//! Partial results are JSON. Numbers are written as their shortest round-trip decimal and parsed
//! back exactly (serde_json's `float_roundtrip`); values that may be NaN or infinite go through
//! [`Exact`], which writes them as strings.

use std::fmt;
use std::ops::Range;

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use sha2::{Digest, Sha256};

use crate::{Result, input_err};

/// Names the file layout of a partial result; a merge refuses any other.
pub const FORMAT: &str = "capsize-partial-2";

/// Most shards one study can be split into.
pub const MAX_SHARDS: usize = 100_000;

/// Which block of a study's cases a run computes: block `index` of `count`, 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// 0-based block index, below `count`.
    pub index: usize,
    /// Number of blocks the study is split into.
    pub count: usize,
}

impl Shard {
    /// The whole study as one block: what a run without `--shard` computes.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (0 <= I < N).
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = |why: &str| {
            input_err!(
                "`--shard` must be `I/N`, block I (0-based) of N, with 0 <= I < N <= {MAX_SHARDS}; found `{s}`{why}"
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(|| bad(""))?;
        let num = |t: &str| t.trim().parse::<usize>().map_err(|_| bad(""));
        let (index, count) = (num(i)?, num(n)?);
        if count == 0 || count > MAX_SHARDS {
            return Err(bad(""));
        }
        if index >= count {
            return Err(bad(&format!(
                " (shards of {count} are numbered 0 to {})",
                count - 1
            )));
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Split cases of the given estimated costs into `count` contiguous blocks, balanced: block k
/// holds the cases whose cost midpoint lies in [k T / N, (k + 1) T / N), T the total cost. A
/// block then costs at most T / N plus one case; a block can be empty when there are fewer
/// cases than blocks or one case dominates. Integer arithmetic, so every shard of a study
/// computes the same blocks. Zero costs count as 1.
pub fn partition(costs: &[u128], count: usize) -> Vec<Range<usize>> {
    let count = count.max(1);
    let costs: Vec<u128> = costs.iter().map(|&c| c.max(1)).collect();
    let total: u128 = costs.iter().sum();
    let mut blocks = vec![0..0; count];
    let mut before = 0u128;
    let mut start = 0;
    let mut block = 0;
    for (i, &c) in costs.iter().enumerate() {
        // Block of this case's midpoint: floor(N (2 before + c) / (2 T)).
        let k = ((count as u128 * (2 * before + c)) / (2 * total)) as usize;
        let k = k.min(count - 1);
        while block < k {
            blocks[block] = start..i;
            start = i;
            block += 1;
        }
        before += c;
    }
    blocks[block] = start..costs.len();
    for b in &mut blocks[block + 1..] {
        *b = costs.len()..costs.len();
    }
    blocks
}

/// Lower-case hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Where a partial result sits in its study.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cases {
    /// First case of this shard (0-based).
    pub start: usize,
    /// One past the last case of this shard.
    pub end: usize,
    /// Cases in the whole study.
    pub total: usize,
}

/// What a partial result says about itself and its inputs; compared between shards by [`merge`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// [`FORMAT`].
    pub format: String,
    /// "capsize".
    pub program: String,
    /// Program version; shards of different versions are not merged.
    pub version: String,
    /// The sharded command ("sweep", ...).
    pub command: String,
    /// This shard.
    pub shard: Shard,
    /// Its cases.
    pub cases: Cases,
    /// The ship file as named on the command line.
    pub ship_file: String,
    /// SHA-256 of the ship file's bytes.
    pub ship_sha256: String,
    /// SHA-256 of the study definition and every case's validated inputs, as the program
    /// resolved them: equal hashes mean the same computation.
    pub inputs_sha256: String,
}

impl Header {
    /// The header of block `range` of a study of `total` cases of `command`, run on the ship
    /// file named `ship_file` with bytes `ship_text`.
    pub fn new(
        command: &str,
        shard: Shard,
        range: &std::ops::Range<usize>,
        total: usize,
        ship_file: &str,
        ship_text: &str,
        inputs_sha256: String,
    ) -> Header {
        Header {
            format: FORMAT.into(),
            program: "capsize".into(),
            version: crate::VERSION.into(),
            command: command.into(),
            shard,
            cases: Cases {
                start: range.start,
                end: range.end,
                total,
            },
            ship_file: ship_file.into(),
            ship_sha256: sha256_hex(ship_text.as_bytes()),
            inputs_sha256,
        }
    }
}

/// Wall time and basin counts of one shard: written to `timings.json`, never to the files that
/// must be identical whatever the sharding.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// This shard.
    pub shard: Shard,
    /// Cases computed.
    pub cases: usize,
    /// Wall time of the shard's run, s.
    pub wall_s: f64,
    /// Basins the shard computed.
    pub basins_computed: usize,
    /// Basin requests it answered from its cache.
    pub basins_reused: usize,
    /// Worker threads of its basin grids (results do not depend on it).
    pub threads: usize,
}

impl Timing {
    /// The timing of `shard`'s `cases` cases, run since `start`, with the basin counts of its
    /// cache, on the current thread pool.
    pub fn new(
        shard: Shard,
        cases: usize,
        start: std::time::Instant,
        basins_computed: usize,
        basins_reused: usize,
    ) -> Timing {
        Timing {
            shard,
            cases,
            wall_s: start.elapsed().as_secs_f64(),
            basins_computed,
            basins_reused,
            threads: rayon::current_num_threads(),
        }
    }
}

/// One shard's results: `partial.json` of a `--shard` run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Partial<S, R> {
    /// Identity of the shard and its inputs.
    pub header: Header,
    /// The study definition (command-specific), equal in every shard of a study.
    pub study: S,
    /// One result per case, in case order.
    pub results: Vec<R>,
    /// How long it took (not part of the merged results).
    pub timing: Timing,
}

/// Partial results put back together, in case order.
#[derive(Debug)]
pub struct Merged<S, R> {
    /// The header of shard 0 (its ship file name is the one the outputs cite).
    pub header: Header,
    /// The study definition.
    pub study: S,
    /// Every case's result, in case order.
    pub results: Vec<R>,
    /// Each shard's timing, by shard index.
    pub timings: Vec<Timing>,
}

/// The whole study computed in one run: the merge of one shard of 1, without a file between.
pub fn whole<S, R>(partial: Partial<S, R>) -> Result<Merged<S, R>>
where
    S: PartialEq + Serialize,
{
    merge(vec![("(this run)".to_string(), partial)])
}

/// Check that `parts` (each named by the directory it came from) are the shards of one study,
/// each once, none missing, and return their results in case order. Every refusal is an input
/// error naming the directories concerned.
pub fn merge<S, R>(parts: Vec<(String, Partial<S, R>)>) -> Result<Merged<S, R>>
where
    S: PartialEq + Serialize,
{
    let Some((first_name, first)) = parts.first() else {
        return Err(input_err!(
            "`merge` needs at least one partial result directory"
        ));
    };
    for (name, p) in &parts {
        let h = &p.header;
        let f = &first.header;
        if h.format != FORMAT {
            return Err(input_err!(
                "`{name}` is a partial result in format `{}`; this capsize reads `{FORMAT}`",
                h.format
            ));
        }
        if h.command != f.command {
            return Err(input_err!(
                "`{first_name}` is a shard of `{}` but `{name}` a shard of `{}`: not one study",
                f.command,
                h.command
            ));
        }
        if h.version != f.version {
            return Err(input_err!(
                "`{first_name}` was computed by capsize {} but `{name}` by {}: recompute the shards with one version",
                f.version,
                h.version
            ));
        }
        if h.ship_sha256 != f.ship_sha256 {
            return Err(input_err!(
                "shards of different ship files: `{first_name}` has `{}` (sha256 {}) but `{name}` has `{}` (sha256 {})",
                f.ship_file,
                &f.ship_sha256[..f.ship_sha256.len().min(12)],
                h.ship_file,
                &h.ship_sha256[..h.ship_sha256.len().min(12)]
            ));
        }
        if p.study != first.study || h.inputs_sha256 != f.inputs_sha256 {
            return Err(input_err!(
                "shards of different studies of `{}`: `{first_name}` and `{name}` differ in {}",
                f.ship_file,
                study_difference(&first.study, &p.study)
            ));
        }
        if h.shard.count != f.shard.count || h.cases.total != f.cases.total {
            return Err(input_err!(
                "`{first_name}` is shard {} of {} cases but `{name}` is shard {} of {} cases: one study is split one way",
                f.shard,
                f.cases.total,
                h.shard,
                h.cases.total
            ));
        }
        if p.results.len() != h.cases.end.saturating_sub(h.cases.start) {
            return Err(input_err!(
                "`{name}` holds {} results for cases {}..{}: the partial result is damaged",
                p.results.len(),
                h.cases.start,
                h.cases.end
            ));
        }
    }
    let count = first.header.shard.count;
    let total = first.header.cases.total;
    let mut slots: Vec<Option<usize>> = vec![None; count];
    for (i, (name, p)) in parts.iter().enumerate() {
        let k = p.header.shard.index;
        if k >= count {
            return Err(input_err!(
                "`{name}` claims shard {}: the partial result is damaged",
                p.header.shard
            ));
        }
        if let Some(j) = slots[k] {
            return Err(input_err!(
                "shard {} is given twice: `{}` and `{name}`",
                p.header.shard,
                parts[j].0
            ));
        }
        slots[k] = Some(i);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| slots[k].is_none())
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        let have: Vec<String> = parts
            .iter()
            .map(|(n, p)| format!("{} in `{n}`", p.header.shard))
            .collect();
        return Err(input_err!(
            "missing shard{} {} of the study of `{}` (given: {})",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            first.header.ship_file,
            have.join(", ")
        ));
    }
    let mut parts: Vec<Option<(String, Partial<S, R>)>> = parts.into_iter().map(Some).collect();
    let mut results = Vec::with_capacity(total);
    let mut timings = Vec::with_capacity(count);
    let mut header = None;
    let mut study = None;
    for slot in slots {
        let (name, p) = parts[slot.expect("every shard present")]
            .take()
            .expect("each part taken once");
        if p.header.cases.start != results.len() {
            return Err(input_err!(
                "`{name}` (shard {}) starts at case {} where case {} was expected: the partial results do not tile the study",
                p.header.shard,
                p.header.cases.start,
                results.len()
            ));
        }
        results.extend(p.results);
        timings.push(p.timing);
        if header.is_none() {
            header = Some(p.header);
            study = Some(p.study);
        }
    }
    if results.len() != total {
        return Err(input_err!(
            "the shards hold {} of the study's {total} cases: the partial results are damaged",
            results.len()
        ));
    }
    Ok(Merged {
        header: header.expect("at least one shard"),
        study: study.expect("at least one shard"),
        results,
        timings,
    })
}

/// Which basin requests of a whole study, in case order, one cache would have answered from
/// earlier ones: per case, per request (each named by the SHA-256 of its cache key), `true` when
/// reused. The count of `false` is the number of distinct basins, what an unsharded run
/// computes, so counts taken from this table do not depend on how the study was split.
pub fn reuse<'a, C, K>(cases: C) -> Vec<Vec<bool>>
where
    C: IntoIterator<Item = K>,
    K: IntoIterator<Item = &'a str>,
{
    let mut seen = std::collections::HashSet::new();
    cases
        .into_iter()
        .map(|keys| keys.into_iter().map(|k| !seen.insert(k)).collect())
        .collect()
}

/// (distinct basins, reused requests) of a [`reuse`] table.
pub fn reuse_counts(reuse: &[Vec<bool>]) -> (usize, usize) {
    let requests: usize = reuse.iter().map(Vec::len).sum();
    let reused = reuse.iter().flatten().filter(|&&r| r).count();
    (requests - reused, reused)
}

/// The first top-level field in which two study definitions differ, with both values.
fn study_difference<S: Serialize>(a: &S, b: &S) -> String {
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return "their definitions".into();
    };
    for (key, va) in &a {
        let vb = b.get(key).unwrap_or(&serde_json::Value::Null);
        if va != vb {
            let short = |v: &serde_json::Value| {
                let s = v.to_string();
                if s.chars().count() > 120 {
                    format!("{}...", s.chars().take(117).collect::<String>())
                } else {
                    s
                }
            };
            return format!("`{key}` ({} against {})", short(va), short(vb));
        }
    }
    "their resolved inputs (the inputs hash)".into()
}

/// An `f64` that survives JSON exactly, NaN and infinities included: finite values as numbers,
/// the others as the strings "NaN", "inf", "-inf".
#[derive(Debug, Clone, Copy)]
pub struct Exact(pub f64);

impl PartialEq for Exact {
    /// Bit equality (so NaN equals NaN).
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}

impl Serialize for Exact {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let v = self.0;
        if v.is_finite() {
            s.serialize_f64(v)
        } else if v.is_nan() {
            s.serialize_str("NaN")
        } else if v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Exact;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or one of \"NaN\", \"inf\", \"-inf\"")
            }
            fn visit_f64<E>(self, v: f64) -> std::result::Result<Exact, E> {
                Ok(Exact(v))
            }
            fn visit_u64<E>(self, v: u64) -> std::result::Result<Exact, E> {
                Ok(Exact(v as f64))
            }
            fn visit_i64<E>(self, v: i64) -> std::result::Result<Exact, E> {
                Ok(Exact(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<Exact, E> {
                match v {
                    "NaN" => Ok(Exact(f64::NAN)),
                    "inf" => Ok(Exact(f64::INFINITY)),
                    "-inf" => Ok(Exact(f64::NEG_INFINITY)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn shards_parse_and_name_the_flag() {
        assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
        assert_eq!(Shard::parse("0/1").unwrap(), Shard::WHOLE);
        assert_eq!(Shard::parse("2/5").unwrap().to_string(), "2/5");
        for bad in ["5/5", "1/0", "0/0", "a/2", "1", "-1/3", "1/2/3", "0/100001"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.contains("`--shard`") && e.contains(bad), "{bad}: {e}");
        }
        assert!(
            Shard::parse("3/3")
                .unwrap_err()
                .to_string()
                .contains("numbered 0 to 2")
        );
    }

    #[test]
    fn equal_costs_split_evenly_and_a_heavy_case_stands_alone() {
        assert_eq!(partition(&[1, 1, 1, 1], 2), vec![0..2, 2..4]);
        assert_eq!(partition(&[5; 6], 3), vec![0..2, 2..4, 4..6]);
        // Total 14: the heavy first case fills one block by itself.
        assert_eq!(partition(&[10, 1, 1, 1, 1], 2), vec![0..1, 1..5]);
        // More blocks than cases: some blocks are empty, every case is in one.
        assert_eq!(partition(&[1, 1], 3), vec![0..1, 1..1, 1..2]);
        assert_eq!(partition(&[7], 1), vec![0..1]);
        assert_eq!(partition(&[], 2), vec![0..0, 0..0]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The blocks tile the cases in order, and each costs at most T/N plus its largest case.
        #[test]
        fn blocks_tile_the_cases_and_are_balanced(
            costs in proptest::collection::vec(1u128..1_000_000, 0..60),
            count in 1usize..20,
        ) {
            let blocks = partition(&costs, count);
            prop_assert_eq!(blocks.len(), count);
            let mut next = 0;
            for b in &blocks {
                prop_assert_eq!(b.start, next);
                prop_assert!(b.end >= b.start);
                next = b.end;
            }
            prop_assert_eq!(next, costs.len());
            let total: u128 = costs.iter().sum();
            for b in &blocks {
                let cost: u128 = costs[b.clone()].iter().sum();
                let largest = costs[b.clone()].iter().copied().max().unwrap_or(0);
                // N cost <= T + N largest, in integers.
                prop_assert!(count as u128 * cost <= total + count as u128 * largest);
            }
        }

        /// Any f64, NaN and infinities included, comes back from a partial result's JSON with
        /// the same bits (NaN as a NaN).
        #[test]
        fn numbers_survive_json_exactly(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            let text = serde_json::to_string(&(Exact(x), vec![Exact(x)])).unwrap();
            let (a, b): (Exact, Vec<Exact>) = serde_json::from_str(&text).unwrap();
            if x.is_nan() {
                prop_assert!(a.0.is_nan() && b[0].0.is_nan());
            } else {
                prop_assert_eq!(a.0.to_bits(), bits);
                prop_assert_eq!(b[0].0.to_bits(), bits);
            }
            // Plain finite f64 fields too (serde_json's float_roundtrip).
            if x.is_finite() {
                let v: serde_json::Value = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
                let y: f64 = serde_json::from_value(v).unwrap();
                prop_assert_eq!(y.to_bits(), bits);
            }
        }
    }

    fn part(
        index: usize,
        count: usize,
        start: usize,
        end: usize,
        study: &str,
    ) -> Partial<String, u32> {
        Partial {
            header: Header {
                format: FORMAT.into(),
                program: "capsize".into(),
                version: crate::VERSION.into(),
                command: "sweep".into(),
                shard: Shard { index, count },
                cases: Cases {
                    start,
                    end,
                    total: 4,
                },
                ship_file: "ship.toml".into(),
                ship_sha256: sha256_hex(b"ship"),
                inputs_sha256: sha256_hex(study.as_bytes()),
            },
            study: study.into(),
            results: (start as u32..end as u32).collect(),
            timing: Timing {
                shard: Shard { index, count },
                cases: end - start,
                wall_s: 1.0,
                basins_computed: 0,
                basins_reused: 0,
                threads: 1,
            },
        }
    }

    #[test]
    fn a_complete_set_merges_in_case_order_whatever_the_order_given() {
        let m = merge(vec![
            ("b".into(), part(1, 2, 3, 4, "s")),
            ("a".into(), part(0, 2, 0, 3, "s")),
        ])
        .unwrap();
        assert_eq!(m.results, vec![0, 1, 2, 3]);
        assert_eq!(m.header.shard.index, 0);
        assert_eq!(m.timings.len(), 2);
    }

    #[test]
    fn incomplete_duplicated_or_foreign_sets_are_refused_by_name() {
        let err = |parts: Vec<(&str, Partial<String, u32>)>| {
            merge(parts.into_iter().map(|(n, p)| (n.to_string(), p)).collect())
                .unwrap_err()
                .to_string()
        };
        let e = err(vec![("a", part(0, 2, 0, 3, "s"))]);
        assert!(
            e.contains("missing shard 1/2") && e.contains("0/2 in `a`"),
            "{e}"
        );
        let e = err(vec![
            ("a", part(0, 2, 0, 3, "s")),
            ("b", part(0, 2, 0, 3, "s")),
        ]);
        assert!(e.contains("shard 0/2 is given twice: `a` and `b`"), "{e}");
        let e = err(vec![
            ("a", part(0, 2, 0, 3, "s")),
            ("b", part(1, 2, 3, 4, "t")),
        ]);
        assert!(
            e.contains("different studies") && e.contains("`a` and `b`"),
            "{e}"
        );
        let mut other_ship = part(1, 2, 3, 4, "s");
        other_ship.header.ship_sha256 = sha256_hex(b"another ship");
        other_ship.header.ship_file = "other.toml".into();
        let e = err(vec![("a", part(0, 2, 0, 3, "s")), ("b", other_ship)]);
        assert!(
            e.contains("different ship files")
                && e.contains("ship.toml")
                && e.contains("other.toml"),
            "{e}"
        );
        let e = err(vec![
            ("a", part(0, 2, 0, 3, "s")),
            ("b", part(1, 3, 3, 4, "s")),
        ]);
        assert!(e.contains("shard 0/2") && e.contains("shard 1/3"), "{e}");
        let e = err(vec![
            ("a", part(0, 2, 0, 2, "s")),
            ("b", part(1, 2, 3, 4, "s")),
        ]);
        assert!(e.contains("do not tile"), "{e}");
    }
}
