//! CPLEX LP writer. Ranged rows are written as two rows (`_lo`, `_hi`), the
//! quadratic objective as `[ ... ] / 2` with Q's entries (diagonal v x², off-
//! diagonal 2v x y inside the bracket so that ½·bracket is our ½ xᵀQx).

use super::{clean, num, write_sos, CONST_VAR};
use crate::milp::{Problem, VarKind};
use std::fmt::Write;

fn term(o: &mut String, coef: f64, var: &str) {
    if coef >= 0.0 {
        let _ = write!(o, " + {} {var}", num(coef));
    } else {
        let _ = write!(o, " - {} {var}", num(-coef));
    }
}

pub fn write_lp(p: &Problem) -> String {
    let mut o = String::new();
    let vn: Vec<String> = p.vars.iter().map(|v| clean(&v.name)).collect();
    let _ = writeln!(o, "\\ {}\nMinimize\n obj:", clean(&p.name));
    for (j, &c) in p.c.iter().enumerate() {
        if c != 0.0 {
            term(&mut o, c, &vn[j]);
        }
    }
    term(&mut o, p.c0, CONST_VAR);
    if !p.q.is_empty() {
        let _ = write!(o, " + [");
        let mut first = true;
        for &(i, j, v) in &p.q {
            let (c, t) = if i == j {
                (v, format!("{}^2", vn[i]))
            } else {
                (2.0 * v, format!("{} * {}", vn[i], vn[j]))
            };
            if first {
                let _ = write!(o, " {} {t}", num(c));
                first = false;
            } else {
                term(&mut o, c, &t);
            }
        }
        let _ = write!(o, " ] / 2");
    }
    let _ = writeln!(o, "\nSubject To");
    for (i, r) in p.rows.iter().enumerate() {
        let name = format!("r{i}_{}", clean(&r.name));
        let mut lhs = String::new();
        for &(j, a) in &r.coefs {
            term(&mut lhs, a, &vn[j]);
        }
        if lhs.is_empty() {
            lhs = " 0 obj_const".into();
        }
        if r.is_equality() {
            let _ = writeln!(o, " {name}:{lhs} = {}", num(r.lo));
        } else {
            if r.lo.is_finite() {
                let _ = writeln!(o, " {name}_lo:{lhs} >= {}", num(r.lo));
            }
            if r.hi.is_finite() {
                let _ = writeln!(o, " {name}_hi:{lhs} <= {}", num(r.hi));
            }
        }
    }
    let _ = writeln!(o, "Bounds");
    for (j, v) in p.vars.iter().enumerate() {
        let n = &vn[j];
        if v.lb == v.ub {
            let _ = writeln!(o, " {n} = {}", num(v.lb));
            continue;
        }
        let lo = if v.lb.is_finite() {
            num(v.lb)
        } else {
            "-inf".into()
        };
        let hi = if v.ub.is_finite() {
            num(v.ub)
        } else {
            "+inf".into()
        };
        let _ = writeln!(o, " {lo} <= {n} <= {hi}");
    }
    let _ = writeln!(o, " {CONST_VAR} = 1");
    let ints: Vec<&String> = (0..p.n_vars())
        .filter(|&j| p.vars[j].kind == VarKind::Integer)
        .map(|j| &vn[j])
        .collect();
    if !ints.is_empty() {
        let _ = writeln!(o, "General");
        for n in ints {
            let _ = writeln!(o, " {n}");
        }
    }
    write_sos(
        &mut o,
        p,
        &vn,
        |o, name, t| {
            let _ = write!(o, " {name}: {t}::");
        },
        |o, var, w| {
            let _ = write!(o, " {var}:{w}");
        },
        "\n",
    );
    let _ = writeln!(o, "End");
    o
}
