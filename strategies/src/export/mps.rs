//! Free-format MPS writer with `SOS` and `QUADOBJ` sections.
//!
//! Row types: `lo == hi` → E; only `lo` → G; only `hi` → L; both finite → L with
//! a RANGES entry (hi − lo). Integer columns sit between INTORG/INTEND markers
//! with explicit bounds. The SOS section uses the dialect SCIP reads and writes
//! (` S2 <name>` then `<var> <weight>` lines; the CPLEX `S1 SOS <name> <prio>` /
//! `var:weight` form is silently misread by SCIP 10 as unconstrained). QUADOBJ lists the upper triangle once: the objective is
//! cᵀx + ½ xᵀQx with Q symmetric, as our [`Problem`] stores it.

use super::{clean, num, write_sos, CONST_VAR};
use crate::milp::{Problem, VarKind};
use std::fmt::Write;

pub fn write_mps(p: &Problem) -> String {
    let mut o = String::new();
    let vn: Vec<String> = p.vars.iter().map(|v| clean(&v.name)).collect();
    let rn: Vec<String> = (0..p.rows.len())
        .map(|i| format!("r{i}_{}", clean(&p.rows[i].name)))
        .collect();
    let _ = writeln!(o, "NAME {}", clean(&p.name));
    let _ = writeln!(o, "OBJSENSE\n    MIN");
    let _ = writeln!(o, "ROWS\n N  obj");
    for (i, r) in p.rows.iter().enumerate() {
        let t = if r.is_equality() {
            "E"
        } else if r.hi.is_finite() {
            "L"
        } else {
            "G"
        };
        let _ = writeln!(o, " {t}  {}", rn[i]);
    }
    // Column-wise coefficients.
    let mut cols: Vec<Vec<(usize, f64)>> = vec![vec![]; p.n_vars()];
    for (i, r) in p.rows.iter().enumerate() {
        for &(j, a) in &r.coefs {
            if a != 0.0 {
                cols[j].push((i, a));
            }
        }
    }
    let _ = writeln!(o, "COLUMNS");
    let mut in_int = false;
    let mut marker = 0;
    for (j, v) in p.vars.iter().enumerate() {
        let int = v.kind == VarKind::Integer;
        if int != in_int {
            let kind = if int { "'INTORG'" } else { "'INTEND'" };
            let _ = writeln!(o, "    MARKER{marker} 'MARKER' {kind}");
            marker += 1;
            in_int = int;
        }
        let _ = writeln!(o, "    {} obj {}", vn[j], num(p.c[j]));
        for &(i, a) in &cols[j] {
            let _ = writeln!(o, "    {} {} {}", vn[j], rn[i], num(a));
        }
    }
    if in_int {
        let _ = writeln!(o, "    MARKER{marker} 'MARKER' 'INTEND'");
    }
    let _ = writeln!(o, "    {CONST_VAR} obj {}", num(p.c0));
    let _ = writeln!(o, "RHS");
    for (i, r) in p.rows.iter().enumerate() {
        let rhs = if r.is_equality() || r.hi.is_finite() {
            r.hi
        } else {
            r.lo
        };
        if rhs != 0.0 {
            let _ = writeln!(o, "    rhs {} {}", rn[i], num(rhs));
        }
    }
    let ranged: Vec<usize> = (0..p.rows.len())
        .filter(|&i| {
            !p.rows[i].is_equality() && p.rows[i].lo.is_finite() && p.rows[i].hi.is_finite()
        })
        .collect();
    if !ranged.is_empty() {
        let _ = writeln!(o, "RANGES");
        for i in ranged {
            let _ = writeln!(o, "    rng {} {}", rn[i], num(p.rows[i].hi - p.rows[i].lo));
        }
    }
    let _ = writeln!(o, "BOUNDS");
    for (j, v) in p.vars.iter().enumerate() {
        let n = &vn[j];
        if v.lb == v.ub {
            let _ = writeln!(o, " FX bnd {n} {}", num(v.lb));
            continue;
        }
        match (v.lb.is_finite(), v.ub.is_finite()) {
            (false, false) => {
                let _ = writeln!(o, " FR bnd {n}");
            }
            (false, true) => {
                let _ = writeln!(o, " MI bnd {n}");
                let _ = writeln!(o, " UP bnd {n} {}", num(v.ub));
            }
            (true, fin_ub) => {
                let _ = writeln!(o, " LO bnd {n} {}", num(v.lb));
                if fin_ub {
                    let _ = writeln!(o, " UP bnd {n} {}", num(v.ub));
                } else if v.kind == VarKind::Integer {
                    let _ = writeln!(o, " PL bnd {n}");
                }
            }
        }
    }
    let _ = writeln!(o, " FX bnd {CONST_VAR} 1");
    write_sos(
        &mut o,
        p,
        &vn,
        |o, name, t| {
            let _ = writeln!(o, " {t} {name}");
        },
        |o, var, w| {
            let _ = writeln!(o, "    {var} {w}");
        },
        "",
    );
    if !p.q.is_empty() {
        let _ = writeln!(o, "QUADOBJ");
        let mut q = std::collections::BTreeMap::new();
        for &(i, j, v) in &p.q {
            *q.entry((i, j)).or_insert(0.0) += v;
        }
        for ((i, j), v) in q {
            let _ = writeln!(o, "    {} {} {}", vn[i], vn[j], num(v));
        }
    }
    let _ = writeln!(o, "ENDATA");
    o
}
