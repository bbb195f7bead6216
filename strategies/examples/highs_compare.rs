//! Measurement, not a check: our branch-and-bound against HiGHS (feature
//! `highs`) on exported instances.
//!
//! ```text
//! cargo run --release -p ecoshift-strategies --features highs --example highs_compare -- DIR_OR_JSON...
//! ```
//!
//! Each argument is an instance JSON (`export::Instance`) or a directory of them
//! (e.g. the ~96 written by `export_crosscheck_set`, see `.ci/checks/scip.sh`).
//! Per instance: our B&B re-solved cold (Clarabel, rel. gap 1e-6, no MPC warm
//! starts, one thread) with its status, time and nodes; HiGHS's lower bound L
//! and the true objective U at its point (`highs_oa`, defaults), its time and
//! cut rounds; the relative position of our optimum in [L, U]; and the largest
//! row/bound violation (`viol`) and integrality/SOS residual (`int`) of our point. Exits non-zero if an instance cannot be
//! read, HiGHS does not converge, or our optimum falls outside the bracket by
//! more than 1e-5 relative (our B&B's integrality tolerances, see tests/highs_oa.rs).

use ecoshift_strategies::bnb::{self, BnbSettings, BnbStatus, ClarabelBackend, ClarabelOptions};
use ecoshift_strategies::export::read_instance;
use ecoshift_strategies::highs_oa::{self, OaSettings, OaStatus};
use ecoshift_strategies::milp::{Problem, SosKind, VarKind};
use std::path::PathBuf;
use std::time::Instant;

fn files(args: &[String]) -> Result<Vec<PathBuf>, String> {
    let mut out = vec![];
    for a in args {
        let p = PathBuf::from(a);
        if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(&p)
                .map_err(|e| format!("{a}: {e}"))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == "json"))
                .collect();
            v.sort();
            out.extend(v);
        } else {
            out.push(p);
        }
    }
    Ok(out)
}

/// How far `x` is from integral: the largest |x − round(x)| of an integer
/// variable, and the largest mass of a set outside its best allowed support.
fn int_residual(p: &Problem, x: &[f64]) -> f64 {
    let mut r: f64 = 0.0;
    for (j, v) in p.vars.iter().enumerate() {
        if v.kind == VarKind::Integer {
            r = r.max((x[j] - x[j].round()).abs());
        }
    }
    for s in &p.sets {
        let m: Vec<f64> = s.vars.iter().map(|&j| x[j].abs()).collect();
        let total: f64 = m.iter().sum();
        let keep = match s.kind {
            SosKind::Sos1 => m.iter().cloned().fold(0.0, f64::max),
            SosKind::Sos2 => m.windows(2).map(|w| w[0] + w[1]).fold(m[0], f64::max),
        };
        r = r.max(total - keep);
    }
    r
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let list = match files(&args) {
        Ok(l) if !l.is_empty() => l,
        Ok(_) => {
            eprintln!("usage: highs_compare INSTANCE.json|DIR ...");
            std::process::exit(2);
        }
        Err(e) => {
            eprintln!("highs_compare: {e}");
            std::process::exit(2);
        }
    };
    println!(
        "{:44} {:>14} {:>8} {:>8} {:>6} | {:>14} {:>14} {:>8} {:>4} | {:>9} {:>9}",
        "instance",
        "ours",
        "status",
        "ms",
        "nodes",
        "HiGHS L",
        "HiGHS U",
        "ms",
        "rnd",
        "(o-L)/s",
        "(U-o)/s"
    );
    let (mut failures, mut worst) = (0, 0.0f64);
    let (mut t_ours, mut t_highs) = (vec![], vec![]);
    for f in &list {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let inst = match read_instance(f) {
            Ok(i) => i,
            Err(e) => {
                eprintln!("{e}");
                failures += 1;
                continue;
            }
        };
        let p = &inst.problem;
        let t0 = Instant::now();
        let our = ClarabelBackend::new(p, ClarabelOptions::default()).map(|mut be| {
            let s = BnbSettings {
                rel_gap: 1e-6,
                time_limit_s: 60.0,
                ..Default::default()
            };
            bnb::solve(p, &mut be, &s, &[])
        });
        let our_ms = t0.elapsed().as_secs_f64() * 1e3;
        let oa = highs_oa::solve(p, &OaSettings::default());
        let (our, oa) = match (our, oa) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => {
                eprintln!("{}: {e}", f.display());
                failures += 1;
                continue;
            }
        };
        t_ours.push(our_ms);
        t_highs.push(oa.time_s * 1e3);
        let status = format!("{:?}", our.status);
        let fmt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:14.6}"));
        let (mut lo_rel, mut hi_rel) = (f64::NAN, f64::NAN);
        match (our.objective, oa.lower_bound, oa.true_objective, oa.status) {
            (Some(o), Some(l), Some(u), OaStatus::Converged) => {
                let s = u.abs().max(1.0);
                lo_rel = (o - l) / s;
                hi_rel = (u - o) / s;
                worst = worst.max(-lo_rel).max(-hi_rel);
                if lo_rel < -1e-5 || hi_rel < -1e-5 {
                    failures += 1;
                }
            }
            (None, _, _, OaStatus::Infeasible) if our.status == BnbStatus::Infeasible => {}
            _ => {
                eprintln!(
                    "{name}: ours {status}, HiGHS {:?} ({})",
                    oa.status, oa.highs_status
                );
                failures += 1;
            }
        }
        println!(
            "{:44} {:>14} {:>8} {:8.1} {:6} {:8.1e} {:8.1e} | {:>14} {:>14} {:8.1} {:4} | {:9.1e} {:9.1e}",
            name,
            fmt(our.objective),
            &status[..status.len().min(8)],
            our_ms,
            our.nodes,
            our.x.as_ref().map_or(f64::NAN, |x| p.max_violation(x)),
            our.x.as_ref().map_or(f64::NAN, |x| int_residual(p, x)),
            fmt(oa.lower_bound),
            fmt(oa.true_objective),
            oa.time_s * 1e3,
            oa.rounds,
            lo_rel,
            hi_rel
        );
    }
    println!(
        "\n{} instances; median time ours {:.1} ms, HiGHS {:.1} ms; worst bracket violation {:.1e} (relative); {} failures",
        t_ours.len(),
        median(&mut t_ours),
        median(&mut t_highs),
        worst,
        failures
    );
    if failures > 0 {
        std::process::exit(1);
    }
}
