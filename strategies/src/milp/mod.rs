//! A sparse mixed-integer problem with a convex quadratic objective: the one
//! representation the MPC builder fills, the branch-and-bound solver reads and the
//! exporters write.
//!
//!   minimize    ½ xᵀ Q x + cᵀ x + c0
//!   subject to  row_lo ≤ A x ≤ row_hi,   lb ≤ x ≤ ub,
//!               x_j integer for integer variables,
//!               SOS1 / SOS2 conditions on the listed sets.
//!
//! `Q` is stored as upper-triangular triplets (i ≤ j) with the ½ convention, so a
//! term `w x²` in the cost is the triplet `(i, i, 2w)`. Rows hold sparse
//! coefficient lists; an equality row has `lo == hi`. Bounds may be infinite.
//! The MPC builder makes a new problem every control cycle (its layout is the
//! same from cycle to cycle); within a solve, branch-and-bound changes only
//! variable bounds.

use serde::{Deserialize, Serialize};

pub mod outer;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum VarKind {
    Continuous,
    /// Integer with its bounds (binaries are integers in [0, 1]).
    Integer,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Var {
    pub name: String,
    #[serde(with = "inf_f64")]
    pub lb: f64,
    #[serde(with = "inf_f64")]
    pub ub: f64,
    pub kind: VarKind,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub name: String,
    /// (variable index, coefficient), each variable at most once.
    pub coefs: Vec<(usize, f64)>,
    #[serde(with = "inf_f64")]
    pub lo: f64,
    #[serde(with = "inf_f64")]
    pub hi: f64,
}

impl Row {
    pub fn is_equality(&self) -> bool {
        self.lo == self.hi
    }
    pub fn activity(&self, x: &[f64]) -> f64 {
        self.coefs.iter().map(|&(j, a)| a * x[j]).sum()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SosKind {
    /// At most one member nonzero.
    Sos1,
    /// At most two members nonzero, and they must be adjacent in the order.
    Sos2,
}

/// An ordered special set; `weights` define the order (strictly increasing).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SosSet {
    pub name: String,
    pub kind: SosKind,
    pub vars: Vec<usize>,
    pub weights: Vec<f64>,
}

impl SosSet {
    /// Members whose value exceeds `tol` in magnitude, as positions in the set.
    pub fn support(&self, x: &[f64], tol: f64) -> Vec<usize> {
        (0..self.vars.len())
            .filter(|&p| x[self.vars[p]].abs() > tol)
            .collect()
    }
    /// Whether `x` satisfies the set's condition with nonzero threshold `tol`.
    pub fn satisfied(&self, x: &[f64], tol: f64) -> bool {
        let s = self.support(x, tol);
        match self.kind {
            SosKind::Sos1 => s.len() <= 1,
            SosKind::Sos2 => s.len() <= 1 || (s.len() == 2 && s[1] == s[0] + 1),
        }
    }
}

/// ½xᵀQx from upper-triangular triplets with full values (the convention of
/// every quadratic objective in this crate: diagonal entries are halved,
/// off-diagonal ones count once for both halves of the symmetric matrix).
pub fn quad_form(q: &[(usize, usize, f64)], x: &[f64]) -> f64 {
    q.iter()
        .map(|&(i, j, v)| {
            if i == j {
                0.5 * v * x[i] * x[i]
            } else {
                v * x[i] * x[j]
            }
        })
        .sum()
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    pub name: String,
    pub vars: Vec<Var>,
    pub rows: Vec<Row>,
    /// Linear objective, one entry per variable.
    pub c: Vec<f64>,
    /// Upper-triangular (i <= j) triplets of Q with the ½ convention.
    pub q: Vec<(usize, usize, f64)>,
    pub c0: f64,
    pub sets: Vec<SosSet>,
}

impl Problem {
    pub fn new(name: &str) -> Self {
        Problem {
            name: name.to_owned(),
            ..Default::default()
        }
    }
    pub fn n_vars(&self) -> usize {
        self.vars.len()
    }
    pub fn add_var(&mut self, name: String, lb: f64, ub: f64, kind: VarKind) -> usize {
        self.vars.push(Var { name, lb, ub, kind });
        self.c.push(0.0);
        self.vars.len() - 1
    }
    pub fn add_row(&mut self, name: String, coefs: Vec<(usize, f64)>, lo: f64, hi: f64) -> usize {
        self.rows.push(Row {
            name,
            coefs,
            lo,
            hi,
        });
        self.rows.len() - 1
    }
    /// Add `w x_i x_j` to the cost (i == j gives `w x_i²`).
    pub fn add_quad(&mut self, i: usize, j: usize, w: f64) {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        let v = if a == b { 2.0 * w } else { w };
        self.q.push((a, b, v));
    }

    pub fn objective(&self, x: &[f64]) -> f64 {
        let lin: f64 = self.c.iter().zip(x).map(|(c, x)| c * x).sum();
        self.c0 + lin + quad_form(&self.q, x)
    }

    /// Largest violation of rows and bounds (absolute), ignoring integrality.
    pub fn max_violation(&self, x: &[f64]) -> f64 {
        let mut v: f64 = 0.0;
        for (j, var) in self.vars.iter().enumerate() {
            v = v.max(var.lb - x[j]).max(x[j] - var.ub);
        }
        for r in &self.rows {
            let a = r.activity(x);
            v = v.max(r.lo - a).max(a - r.hi);
        }
        v
    }

    /// Whether `x` meets integrality (within `int_tol`) and every SOS set.
    pub fn is_integral(&self, x: &[f64], int_tol: f64, sos_tol: f64) -> bool {
        self.vars
            .iter()
            .enumerate()
            .all(|(j, v)| v.kind == VarKind::Continuous || (x[j] - x[j].round()).abs() <= int_tol)
            && self.sets.iter().all(|s| s.satisfied(x, sos_tol))
    }

    /// Remove round-off noise: row coefficients below `rel` times the row's
    /// largest, and bounds or right-hand sides below `abs` in magnitude, become
    /// exact zeros (external presolvers mis-handle 1e-16 coefficients).
    pub fn clean_tiny(&mut self, rel: f64, abs: f64) {
        let snap = |x: &mut f64| {
            if x.abs() < abs {
                *x = 0.0;
            }
        };
        for r in &mut self.rows {
            let big = r.coefs.iter().map(|c| c.1.abs()).fold(0.0, f64::max);
            r.coefs.retain(|c| c.1.abs() > rel * big);
            snap(&mut r.lo);
            snap(&mut r.hi);
        }
        for v in &mut self.vars {
            snap(&mut v.lb);
            snap(&mut v.ub);
        }
    }

    /// Index of a variable by name (linear scan: for tests and tools).
    pub fn var_index(&self, name: &str) -> Option<usize> {
        self.vars.iter().position(|v| v.name == name)
    }

    /// Check the structure: indices in range, finite coefficients, lb <= ub.
    pub fn validate(&self) -> Result<(), crate::error::Error> {
        let bad = |reason: String| Err(crate::error::Error::solver("milp", reason));
        let n = self.vars.len();
        if self.c.len() != n {
            return bad(format!(
                "objective has {} entries for {n} variables",
                self.c.len()
            ));
        }
        for v in &self.vars {
            if v.lb.is_nan() || v.ub.is_nan() || v.lb > v.ub {
                return bad(format!("variable {}: bounds [{}, {}]", v.name, v.lb, v.ub));
            }
        }
        for r in &self.rows {
            if r.lo.is_nan() || r.hi.is_nan() || r.lo > r.hi {
                return bad(format!("row {}: range [{}, {}]", r.name, r.lo, r.hi));
            }
            if let Some(&(j, a)) = r.coefs.iter().find(|&&(j, a)| j >= n || !a.is_finite()) {
                return bad(format!("row {}: coefficient ({j}, {a})", r.name));
            }
        }
        for &(i, j, v) in &self.q {
            if i > j || j >= n || !v.is_finite() {
                return bad(format!("objective Q entry ({i}, {j}, {v})"));
            }
        }
        if self.c.iter().any(|c| !c.is_finite()) || !self.c0.is_finite() {
            return bad("objective: non-finite linear coefficient".into());
        }
        for s in &self.sets {
            if s.vars.len() != s.weights.len() || s.vars.iter().any(|&j| j >= n) {
                return bad(format!("set {}: bad members", s.name));
            }
        }
        Ok(())
    }
}

/// Bounds may be infinite, which JSON numbers cannot hold: write "inf"/"-inf".
mod inf_f64 {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_infinite() {
            s.serialize_str(if *v > 0.0 { "inf" } else { "-inf" })
        } else {
            s.serialize_f64(*v)
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum NumOrStr {
        Num(f64),
        Str(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match NumOrStr::deserialize(d)? {
            NumOrStr::Num(x) => Ok(x),
            NumOrStr::Str(s) if s == "inf" => Ok(f64::INFINITY),
            NumOrStr::Str(s) if s == "-inf" => Ok(f64::NEG_INFINITY),
            NumOrStr::Str(s) => Err(serde::de::Error::custom(format!(
                "expected a number, \"inf\" or \"-inf\", found \"{s}\""
            ))),
        }
    }
}
