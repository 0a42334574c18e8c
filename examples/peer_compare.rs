//! Speed and agreement of capsize against the independent C solver `peer_c2` on the canonical
//! case of docs/method.md 12.1, same machine, same run.
//!
//! Compiles the peer's source, named by the environment variable `PEER_C2_SRC` (peer_c2.c is an
//! independent solver kept outside this repository), with
//! `gcc -O3 -march=native -fopenmp`, then for m0 = 1e6 and 0 N m and 1 and 2 threads runs both
//! solvers (best of three runs each; peer's own loop timer, capsize's `basin::compute` wall time)
//! and prints one table row per case. Both run with the step capsize actually uses (forced:
//! the largest step <= 0.1 s that divides the wave period, docs/method.md "Time step of forced
//! basins"; calm: 0.1 s), so they solve the same discrete problem.
//!
//! Run: `PEER_C2_SRC=/path/to/peer_c2.c cargo run --release --example peer_compare`

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use capsize::basin;

const RUNS: usize = 3;

fn main() {
    if let Err(e) = run() {
        eprintln!("peer_compare: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let src = std::env::var_os("PEER_C2_SRC").map(PathBuf::from).ok_or(
        "set PEER_C2_SRC to the path of peer_c2.c, the independent C solver's source (it is not part of this repository)",
    )?;
    if !src.is_file() {
        return Err(format!("peer source `{}` not found", src.display()));
    }
    let exe = std::env::temp_dir().join(format!("peer_c2_{}", std::process::id()));
    let status = Command::new("gcc")
        .args(["-O3", "-march=native", "-fopenmp"])
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .status()
        .map_err(|e| format!("cannot run `gcc` (is it installed?): {e}"))?;
    if !status.success() {
        return Err(format!("`gcc` failed to compile `{}`", src.display()));
    }

    let (_, grid, integ) = basin::canonical_case(0.0);
    println!("isa: {:?}", basin::Isa::detect());
    println!(
        "{:>8} {:>7} {:>8} {:>10} {:>7} {:>10} {:>13} {:>14}",
        "m0_N_m",
        "threads",
        "peer_s",
        "capsize_s",
        "ratio",
        "peer_safe",
        "capsize_safe",
        "point_steps"
    );
    for m0 in [1e6, 0.0] {
        let (eq, _, _) = basin::canonical_case(m0);
        let dt = basin::step_used(&eq, &integ).map_err(|e| e.to_string())?.dt;
        for threads in [1, 2] {
            let (peer_s, peer_safe) = best_peer(&exe, m0, dt, threads)?;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| e.to_string())?;
            let mut best = f64::INFINITY;
            let mut result = None;
            for _ in 0..RUNS {
                let t0 = Instant::now();
                let b = pool
                    .install(|| basin::compute(&eq, &grid, &integ))
                    .map_err(|e| e.to_string())?;
                best = best.min(t0.elapsed().as_secs_f64());
                result = Some(b);
            }
            let b = result.expect("RUNS > 0");
            println!(
                "{:>8.0e} {:>7} {:>8.3} {:>10.3} {:>7.2} {:>10} {:>13} {:>14.3e}",
                m0,
                threads,
                peer_s,
                best,
                best / peer_s,
                peer_safe,
                b.safe_cells,
                b.point_steps as f64
            );
        }
    }
    let _ = std::fs::remove_file(&exe);
    Ok(())
}

/// Best of [`RUNS`] peer runs: (its loop seconds, its safe cells).
fn best_peer(exe: &PathBuf, m0: f64, dt: f64, threads: usize) -> Result<(f64, u64), String> {
    let mut best = (f64::INFINITY, 0);
    for _ in 0..RUNS {
        let m0 = format!("{m0}");
        // Shortest round-trip decimal: `atof` reads back the same double.
        let dt = format!("{dt}");
        let out = Command::new(exe)
            .env("OMP_NUM_THREADS", threads.to_string())
            .args([
                "1.1e7",
                "6.867e6",
                "5.78e5",
                "1.1e6",
                &m0,
                "0.5254",
                "-1.5",
                "1.5",
                "-0.8",
                "0.8",
                "200",
                "200",
                "2000",
                &dt,
                "1.2155244750478769",
                "0",
                "0.44226",
                "0",
                "-0.29933",
            ])
            .output()
            .map_err(|e| format!("cannot run peer: {e}"))?;
        let text = String::from_utf8_lossy(&out.stdout);
        let json: serde_json::Value = serde_json::from_str(text.trim())
            .map_err(|e| format!("unexpected peer output {text:?}: {e}"))?;
        let secs = json["seconds"]
            .as_f64()
            .ok_or("peer output lacks `seconds`")?;
        let safe = json["safe_cells"]
            .as_u64()
            .ok_or("peer output lacks `safe_cells`")?;
        if secs < best.0 {
            best = (secs, safe);
        }
    }
    Ok(best)
}
