//! SQP vs IPOPT on recorded MPC instances (feature `ipopt`): the agreement check
//! of the CI gate `.ci/checks/ipopt.sh` and the per-instance solve-time
//! measurement (median / p95 of each solver; figures for the report, not a check).
//!
//!   cargo run --release -p ecoshift-strategies --features ipopt \
//!       --example nmpc_ipopt_compare -- DIR [--tol 1e-4] [--min 20]
//!
//! Every `RecordedCycle` in DIR is solved with `vehicles/single-speed.toml`
//! (the paper's nmpc case) and `vehicles/three-speed.toml` in fixed gear 1
//! (32.3 rad/m; a ratio the single-speed case does not cover). Exit 1 unless at
//! least `--min` instances ran, all converged with both solvers and every
//! objective pair agrees within `--tol` relative (|a−b| / max(1, |a|, |b|)).

use ecoshift_models::recorded;
use ecoshift_models::Vehicle;
use ecoshift_strategies::nmpc::compare::compare;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn pct(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s.get(((s.len().max(1) - 1) as f64 * q).round() as usize)
        .copied()
        .unwrap_or(f64::NAN)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut dir, mut tol, mut min) = (None, 1e-4, 20usize);
    while let Some(a) = args.next() {
        let mut val = |name: &str| {
            args.next()
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or(name.to_string())
        };
        match a.as_str() {
            "--tol" => match val("--tol") {
                Ok(v) => tol = v,
                Err(e) => return usage(&e),
            },
            "--min" => match val("--min") {
                Ok(v) => min = v as usize,
                Err(e) => return usage(&e),
            },
            _ if dir.is_none() => dir = Some(PathBuf::from(a)),
            _ => return usage(&a),
        }
    }
    let Some(dir) = dir else { return usage("DIR") };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let load = |n: &str| Vehicle::load(&root.join(format!("vehicles/{n}.toml")));
    let (ss, ts) = match (load("single-speed"), load("three-speed")) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let recs = match recorded::read_dir(&dir) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    println!(
        "{:44} {:18} {:>6} {:>15} {:>15} {:>9} {:>5} {:>5} {:>8} {:>8} {:>3}",
        "instance",
        "situation",
        "veh",
        "sqp obj",
        "ipopt obj",
        "rel diff",
        "sqpit",
        "ipit",
        "sqp ms",
        "ipopt ms",
        "cut"
    );
    let (mut rels, mut t_sqp, mut t_ip, mut bad) = (vec![], vec![], vec![], vec![]);
    for rec in &recs {
        for (tag, veh, gear) in [("1-spd", &ss, 0usize), ("3-spd1", &ts, 0)] {
            let name = format!("{} {tag}", rec.id);
            let c = match compare(rec, veh, gear) {
                Ok(c) => c,
                Err(e) => {
                    println!("{name}: bad instance: {e}");
                    bad.push(name);
                    continue;
                }
            };
            let rel = c.rel_diff();
            println!(
                "{:44} {:18} {:>6} {:>15.8} {:>15.8} {:>9.2e} {:>5} {:>5} {:>8.2} {:>8.2} {:>3}{}",
                rec.id,
                rec.situation,
                tag,
                c.sqp.objective,
                c.ipopt.objective,
                rel,
                c.sqp.iterations,
                c.ipopt.iterations,
                c.sqp_s * 1e3,
                c.ipopt_s * 1e3,
                c.cutoff_steps,
                if c.both_converged() {
                    String::new()
                } else {
                    format!("  sqp {:?} ipopt {:?}", c.sqp.status, c.ipopt.status)
                }
            );
            t_sqp.push(c.sqp_s * 1e3);
            t_ip.push(c.ipopt_s * 1e3);
            if !(c.both_converged() && rel <= tol) {
                bad.push(name);
            }
            rels.push(rel);
        }
    }
    let max_rel = rels.iter().copied().fold(
        0.0,
        |m: f64, r| if r.is_nan() { f64::NAN } else { m.max(r) },
    );
    println!(
        "summary: {} instances ({} recorded cycles x 2 vehicles), max rel diff {:.2e} (tol {tol:.0e}), {} failing; \
         solve ms: sqp median {:.2} p95 {:.2} | ipopt median {:.2} p95 {:.2}",
        rels.len(),
        recs.len(),
        max_rel,
        bad.len(),
        pct(&t_sqp, 0.5),
        pct(&t_sqp, 0.95),
        pct(&t_ip, 0.5),
        pct(&t_ip, 0.95),
    );
    if rels.len() < min {
        println!("FAIL: {} instances < --min {min}", rels.len());
        return ExitCode::FAILURE;
    }
    if !bad.is_empty() {
        println!("FAIL: {}", bad.join(", "));
        return ExitCode::FAILURE;
    }
    println!("ok");
    ExitCode::SUCCESS
}

fn usage(what: &str) -> ExitCode {
    eprintln!("bad argument {what}; usage: nmpc_ipopt_compare DIR [--tol 1e-4] [--min 20]");
    ExitCode::FAILURE
}
