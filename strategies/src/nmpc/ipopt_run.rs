//! The FFI side of [`super::ipopt::solve`]: the callback context, the
//! `extern "C"` callbacks and one `IpoptSolve` call (feature `ipopt` only).
//!
//! User data: `IpoptSolve` gets a pointer to a [`Ctx`] living on this function's
//! stack for the whole call; IPOPT calls back synchronously on the same thread
//! and never keeps the pointer after `IpoptSolve` returns, so the callbacks may
//! turn it back into `&Ctx` (shared; the caches use `RefCell`). Every callback
//! body runs inside `catch_unwind`: a panic (or a non-finite value, or a Jacobian
//! entry outside the declared sparsity) is recorded in the context and reported to
//! IPOPT as an evaluation failure (`FALSE`), never unwound into C.

use super::ffi::{self, Bool, Index, Number, UserDataPtr, FALSE, TRUE};
use super::ipopt::{IpoptResult, IpoptSettings, IpoptStatus};
use super::sqp::{grad_obj, quad_obj, violation, Nlp};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use std::time::Instant;

/// MUMPS (Debian's sequential build) keeps global state: one solve at a time.
static IPOPT_LOCK: Mutex<()> = Mutex::new(());

/// IPOPT's infinity (`nlp_lower_bound_inf` / `nlp_upper_bound_inf` default ±1e19).
const BIG: f64 = 1e20;

struct Ctx<'a, N: Nlp> {
    nlp: &'a N,
    n: usize,
    m: usize,
    q: Vec<(usize, usize, f64)>,
    cl: Vec<f64>,
    c0: f64,
    /// (row, col) → position, Jacobian and lower-triangular Hessian.
    jac_pos: HashMap<(usize, usize), usize>,
    hess_pos: HashMap<(usize, usize), usize>,
    jac_rc: Vec<(usize, usize)>,
    hess_rc: Vec<(usize, usize)>,
    /// `eval` at `cache.0`: (x, c, Jacobian triplets).
    cache: RefCell<(Vec<f64>, Vec<f64>, Vec<(usize, usize, f64)>)>,
    hess_buf: RefCell<Vec<(usize, usize, f64)>>,
    error: RefCell<Option<String>>,
    panicked: Cell<bool>,
    iterations: Cell<u64>,
    start: Instant,
    wall_limit_s: f64,
    timed_out: Cell<bool>,
}

impl<N: Nlp> Ctx<'_, N> {
    fn fail(&self, what: String) -> Bool {
        self.error.borrow_mut().get_or_insert(what);
        FALSE
    }
    /// Run `f` with panics caught; its `Err` is recorded.
    fn guarded(&self, f: impl FnOnce() -> Result<(), String>) -> Bool {
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(Ok(())) => TRUE,
            Ok(Err(e)) => self.fail(e),
            Err(_) => {
                self.panicked.set(true);
                self.fail("panic in an NLP callback".into())
            }
        }
    }
    fn x<'x>(&self, x: *const Number) -> &'x [f64] {
        // SAFETY: IPOPT passes arrays of length n (the n we created the problem with).
        unsafe { std::slice::from_raw_parts(x, self.n) }
    }
    fn ensure_eval(&self, x: &[f64]) -> Result<(), String> {
        let mut cache = self.cache.borrow_mut();
        let (cx, c, jac) = &mut *cache;
        if cx.as_slice() != x {
            jac.clear();
            self.nlp.eval(x, c, jac);
            cx.clear();
            cx.extend_from_slice(x);
        }
        if c.iter().all(|v| v.is_finite()) && jac.iter().all(|t| t.2.is_finite()) {
            Ok(())
        } else {
            cx.clear();
            Err("non-finite constraint value or Jacobian".into())
        }
    }
}

unsafe fn ctx<'a, N: Nlp>(p: UserDataPtr) -> &'a Ctx<'a, N> {
    // SAFETY: see the module docs: `p` is the `&Ctx<N>` given to IpoptSolve.
    &*(p as *const Ctx<'a, N>)
}

fn out<'o>(p: *mut Number, len: usize) -> &'o mut [f64] {
    // SAFETY: IPOPT passes output arrays of the sizes declared at creation.
    unsafe { std::slice::from_raw_parts_mut(p, len) }
}

extern "C" fn eval_f<N: Nlp>(
    _n: Index,
    x: *mut Number,
    _new: Bool,
    obj: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.guarded(|| {
        let f = quad_obj(&cx.q, &cx.cl, cx.c0, cx.x(x));
        if !f.is_finite() {
            return Err("non-finite objective".into());
        }
        out(obj, 1)[0] = f;
        Ok(())
    })
}

extern "C" fn eval_grad_f<N: Nlp>(
    _n: Index,
    x: *mut Number,
    _new: Bool,
    g: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.guarded(|| {
        out(g, cx.n).copy_from_slice(&grad_obj(&cx.q, &cx.cl, cx.x(x)));
        Ok(())
    })
}

extern "C" fn eval_g<N: Nlp>(
    _n: Index,
    x: *mut Number,
    _new: Bool,
    _m: Index,
    g: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.guarded(|| {
        cx.ensure_eval(cx.x(x))?;
        out(g, cx.m).copy_from_slice(&cx.cache.borrow().1);
        Ok(())
    })
}

/// Structure (`values` NULL) into `ir`/`jc`, else the triplets summed into `values`.
fn fill(
    rc: &[(usize, usize)],
    pos: &HashMap<(usize, usize), usize>,
    entries: impl Iterator<Item = ((usize, usize), f64)>,
    ir: *mut Index,
    jc: *mut Index,
    values: *mut Number,
) -> Result<(), String> {
    if values.is_null() {
        let (ir, jc) = (out_i(ir, rc.len()), out_i(jc, rc.len()));
        for (k, &(r, c)) in rc.iter().enumerate() {
            ir[k] = r as Index;
            jc[k] = c as Index;
        }
        return Ok(());
    }
    let vals = out(values, rc.len());
    vals.fill(0.0);
    for (key, v) in entries {
        match pos.get(&key) {
            Some(&k) => vals[k] += v,
            None if v == 0.0 => {}
            None => {
                return Err(format!(
                    "derivative entry {key:?} outside the declared sparsity"
                ))
            }
        }
    }
    Ok(())
}

fn out_i<'o>(p: *mut Index, len: usize) -> &'o mut [Index] {
    // SAFETY: IPOPT passes index arrays of length nele_jac / nele_hess.
    unsafe { std::slice::from_raw_parts_mut(p, len) }
}

#[allow(clippy::too_many_arguments)]
extern "C" fn eval_jac_g<N: Nlp>(
    _n: Index,
    x: *mut Number,
    _new: Bool,
    _m: Index,
    _nele: Index,
    ir: *mut Index,
    jc: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.guarded(|| {
        if values.is_null() {
            return fill(&cx.jac_rc, &cx.jac_pos, std::iter::empty(), ir, jc, values);
        }
        cx.ensure_eval(cx.x(x))?;
        let cache = cx.cache.borrow();
        let entries = cache.2.iter().map(|&(i, j, v)| ((i, j), v));
        fill(&cx.jac_rc, &cx.jac_pos, entries, ir, jc, values)
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn eval_h<N: Nlp>(
    _n: Index,
    x: *mut Number,
    _new: Bool,
    sigma: Number,
    _m: Index,
    lambda: *mut Number,
    _new_l: Bool,
    _nele: Index,
    ir: *mut Index,
    jc: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.guarded(|| {
        if values.is_null() {
            return fill(
                &cx.hess_rc,
                &cx.hess_pos,
                std::iter::empty(),
                ir,
                jc,
                values,
            );
        }
        // SAFETY: λ has length m.
        let lam = unsafe { std::slice::from_raw_parts(lambda, cx.m) };
        let mut h = cx.hess_buf.borrow_mut();
        h.clear();
        cx.nlp.hessian(cx.x(x), lam, &mut h);
        if h.iter().any(|t| !t.2.is_finite()) {
            return Err("non-finite Hessian".into());
        }
        // Lower triangle: (row, col) = (max, min).
        let lower = |(i, j): (usize, usize)| (i.max(j), i.min(j));
        let obj = cx.q.iter().map(|&(i, j, v)| (lower((i, j)), sigma * v));
        let con = h.iter().map(|&(i, j, v)| (lower((i, j)), v));
        fill(&cx.hess_rc, &cx.hess_pos, obj.chain(con), ir, jc, values)
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn intermediate<N: Nlp>(
    _mode: Index,
    iter: Index,
    _obj: Number,
    _inf_pr: Number,
    _inf_du: Number,
    _mu: Number,
    _d_norm: Number,
    _reg: Number,
    _a_du: Number,
    _a_pr: Number,
    _ls: Index,
    ud: UserDataPtr,
) -> Bool {
    let cx = unsafe { ctx::<N>(ud) };
    cx.iterations.set(iter.max(0) as u64);
    if cx.start.elapsed().as_secs_f64() > cx.wall_limit_s {
        cx.timed_out.set(true);
        return FALSE;
    }
    TRUE
}

/// Sorted, deduplicated structure and its position map.
fn structure(mut rc: Vec<(usize, usize)>) -> (Vec<(usize, usize)>, HashMap<(usize, usize), usize>) {
    rc.sort_unstable();
    rc.dedup();
    let pos = rc.iter().enumerate().map(|(k, &e)| (e, k)).collect();
    (rc, pos)
}

fn clamp_inf(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&b| b.clamp(-BIG, BIG)).collect()
}

pub(crate) fn solve<N: Nlp>(
    nlp: &mut N,
    x0: &[f64],
    s: &IpoptSettings,
    time_limit_s: f64,
) -> IpoptResult {
    if let Err(e) = s.validate() {
        return IpoptResult::not_run(IpoptStatus::Failed, x0, &e.to_string());
    }
    let (n, m) = (nlp.n(), nlp.m());
    let (lb, ub) = nlp.var_bounds();
    if x0.len() != n || lb.len() != n || ub.len() != n {
        return IpoptResult::not_run(
            IpoptStatus::Failed,
            x0,
            "start or bounds of the wrong length",
        );
    }
    let mut x: Vec<f64> = (0..n).map(|j| x0[j].max(lb[j]).min(ub[j])).collect();
    nlp.update(&x, 0);
    let nlp: &N = nlp;
    let (lo, hi) = nlp.con_bounds();
    let (q, cl, c0) = nlp.objective();
    let (jac_rc, jac_pos) = structure(nlp.jacobian_structure(&x));
    let lower = q.iter().map(|&(i, j, _)| (i.max(j), i.min(j)));
    let con = nlp
        .hessian_structure(&x)
        .into_iter()
        .map(|(i, j)| (i.max(j), i.min(j)));
    let (hess_rc, hess_pos) = structure(lower.chain(con).collect());
    let cx = Ctx {
        nlp,
        n,
        m,
        q: q.to_vec(),
        cl: cl.to_vec(),
        c0,
        jac_pos,
        hess_pos,
        jac_rc,
        hess_rc,
        cache: RefCell::new((vec![], vec![0.0; m], vec![])),
        hess_buf: RefCell::new(vec![]),
        error: RefCell::new(None),
        panicked: Cell::new(false),
        iterations: Cell::new(0),
        start: Instant::now(),
        wall_limit_s: time_limit_s,
        timed_out: Cell::new(false),
    };
    let (mut xl, mut xu, mut gl, mut gu) = (
        clamp_inf(&lb),
        clamp_inf(&ub),
        clamp_inf(&lo),
        clamp_inf(&hi),
    );
    let _guard = IPOPT_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    // SAFETY: arrays have the declared lengths (copied by IPOPT); callbacks match
    // the 3.11 typedefs (see ffi.rs).
    let prob = unsafe {
        ffi::CreateIpoptProblem(
            n as Index,
            xl.as_mut_ptr(),
            xu.as_mut_ptr(),
            m as Index,
            gl.as_mut_ptr(),
            gu.as_mut_ptr(),
            cx.jac_rc.len() as Index,
            cx.hess_rc.len() as Index,
            0,
            eval_f::<N>,
            eval_g::<N>,
            eval_grad_f::<N>,
            eval_jac_g::<N>,
            eval_h::<N>,
        )
    };
    if prob.is_null() {
        return IpoptResult::not_run(IpoptStatus::Failed, &x, "CreateIpoptProblem returned NULL");
    }
    let cpu = if time_limit_s.is_finite() && time_limit_s > 0.0 {
        time_limit_s
    } else {
        1e6
    };
    let opts: [(&str, Opt); 10] = [
        ("tol", Opt::Num(s.tol)),
        ("constr_viol_tol", Opt::Num(s.constr_viol_tol)),
        ("acceptable_tol", Opt::Num(s.acceptable_tol)),
        ("max_iter", Opt::Int(s.max_iter)),
        ("max_cpu_time", Opt::Num(cpu)),
        ("mu_strategy", Opt::Str(&s.mu_strategy)),
        ("print_level", Opt::Int(s.print_level)),
        ("hessian_approximation", Opt::Str("exact")),
        ("linear_solver", Opt::Str("mumps")),
        ("sb", Opt::Str("yes")),
    ];
    for (k, v) in opts {
        if !set_option(prob, k, v) {
            unsafe { ffi::FreeIpoptProblem(prob) };
            return IpoptResult::not_run(
                IpoptStatus::Failed,
                &x,
                &format!("IPOPT rejected option `{k}`"),
            );
        }
    }
    let (mut g, mut obj, mut mult_g) = (vec![0.0; m], f64::NAN, vec![0.0; m]);
    let (mut zl, mut zu) = (vec![0.0; n], vec![0.0; n]);
    // SAFETY: `cx` outlives the call; arrays have lengths n / m; the problem is freed once.
    let code = unsafe {
        ffi::SetIntermediateCallback(prob, intermediate::<N>);
        let code = ffi::IpoptSolve(
            prob,
            x.as_mut_ptr(),
            g.as_mut_ptr(),
            &mut obj,
            mult_g.as_mut_ptr(),
            zl.as_mut_ptr(),
            zu.as_mut_ptr(),
            &cx as *const Ctx<N> as UserDataPtr,
        );
        ffi::FreeIpoptProblem(prob);
        code
    };
    drop(_guard);
    use ffi::status as st;
    let finite = x.iter().all(|v| v.is_finite());
    let mut status = match code {
        _ if !finite => IpoptStatus::NaN,
        st::SOLVE_SUCCEEDED => IpoptStatus::Converged,
        st::SOLVED_TO_ACCEPTABLE_LEVEL => IpoptStatus::Acceptable,
        st::MAXIMUM_ITERATIONS_EXCEEDED => IpoptStatus::MaxIter,
        st::MAXIMUM_CPUTIME_EXCEEDED => IpoptStatus::TimeLimit,
        st::USER_REQUESTED_STOP if cx.timed_out.get() => IpoptStatus::TimeLimit,
        st::INFEASIBLE_PROBLEM_DETECTED | st::RESTORATION_FAILED => IpoptStatus::Infeasible,
        st::INVALID_NUMBER_DETECTED => IpoptStatus::NaN,
        _ => IpoptStatus::Failed,
    };
    // The point and its violation as we evaluate them (not IPOPT's scaled view).
    let final_eval = catch_unwind(AssertUnwindSafe(|| {
        let mut c = vec![0.0; m];
        let mut jac = vec![];
        nlp.eval(&x, &mut c, &mut jac);
        c
    }));
    let (objective, viol) = if let (true, Ok(c)) = (finite, final_eval) {
        // `violation` maps NaN rows to 0 (f64::max), so check them first.
        let v = if c.iter().all(|v| v.is_finite()) {
            violation(&c, &lo, &hi)
        } else {
            f64::NAN
        };
        (quad_obj(q, cl, c0, &x), v)
    } else {
        (f64::NAN, f64::NAN)
    };
    if cx.panicked.get() {
        status = IpoptStatus::Failed;
    } else if status == IpoptStatus::Converged && !(objective.is_finite() && viol.is_finite()) {
        status = IpoptStatus::NaN;
    }
    IpoptResult {
        status,
        return_code: Some(code),
        x,
        objective,
        violation: viol,
        multipliers: mult_g,
        iterations: cx.iterations.get(),
        callback_error: cx.error.into_inner(),
    }
}

enum Opt<'a> {
    Num(f64),
    Int(i32),
    Str(&'a str),
}

fn set_option(prob: ffi::IpoptProblem, key: &str, v: Opt<'_>) -> bool {
    let Ok(k) = CString::new(key) else {
        return false;
    };
    // SAFETY: IPOPT copies the strings; they stay alive for the call.
    unsafe {
        let kp = k.as_ptr() as *mut _;
        match v {
            Opt::Num(x) => ffi::AddIpoptNumOption(prob, kp, x) != FALSE,
            Opt::Int(x) => ffi::AddIpoptIntOption(prob, kp, x) != FALSE,
            Opt::Str(s) => match CString::new(s) {
                Ok(sv) => ffi::AddIpoptStrOption(prob, kp, sv.as_ptr() as *mut _) != FALSE,
                Err(_) => false,
            },
        }
    }
}
