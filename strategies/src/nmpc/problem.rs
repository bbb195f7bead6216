//! The paper's MPC as a smooth NLP (no McCormick, no SOS2, no binaries), on the
//! data the MIQP builder prepared ([`crate::mpc::CycleData`]: lead on the MPC
//! grid, reachable speeds, battery power limits, jerk link).
//!
//! Variables (units chosen for conditioning): d_k, v_k (k = 0..=N) [m, m/s];
//! a_k [m/s²], F_b,k [kN], P_b,k [kW], r_k [rad/m] (k = 0..N−1); slacks s_max,k,
//! s_min,k [m] (k = 1..=N). The ratio r_k is fixed (lb = ub) for `nmpc` and free
//! in [r_min, r_max] for `relaxed-nmpc`.
//!
//! Per control step, with F_r = m a + F_b + f_φ + C v² (exact v²) and the motor at
//! w = r v, T = F_r / r, so P_m = w T = v F_r exactly:
//! * P_drv = p00 + p10 r v + p01 F_r / r + p11 v F_r (the fitted polynomial);
//! * η on the correct side (`EtaPlacement::Split`): P_b ≥ P_aux + P_drv/η and
//!   P_b ≥ P_aux + η P_drv, P_drv ≥ (P_min − P_aux)/η; or the paper's
//!   P_b = P_aux + P_drv/η (`Paper`);
//! * torque envelope r T_min(r v) ≤ F_r ≤ r T_max(r v), max regeneration
//!   F_r ≥ m a_reg, motor speed r v ≤ w_max;
//! * low-speed cutoff F_r ≥ 0 at the steps whose speed *in the previous iterate*
//!   is below v_lscp (decided in [`Nlp::update`] during the first
//!   `cutoff_freeze_iter` iterations, then frozen so the merit function is fixed).
//!
//! Spacing rows with βσ and slacks (and the optional braking-safe rows,
//! [`crate::mpc::braking`]), bounds and cost are those of the MIQP builder.

use super::sqp::Nlp;
use crate::mpc::layout::KW;
use crate::mpc::{CycleData, EtaPlacement, MpcOn};
use ecoshift_models::efficiency::battery_side_power_w;
use ecoshift_models::Vehicle;

const INF: f64 = f64::INFINITY;
/// Number of nonlinear rows per control step.
const NL: usize = 8;

#[derive(Debug, Clone)]
pub struct NmpcNlp {
    pub n_steps: usize,
    dt: f64,
    m: f64,
    c_wind: f64,
    f_phi: f64,
    eta: f64,
    aux: f64,
    a_reg: f64,
    v_lscp: f64,
    w_max: f64,
    /// Jerk limits [m/s³] (for the starting point).
    jerk: (f64, f64),
    pf: [f64; 4],
    env: ecoshift_models::motor::TorqueEnvelope,
    lb: Vec<f64>,
    ub: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    q: Vec<(usize, usize, f64)>,
    c: Vec<f64>,
    c0: f64,
    /// Linear rows (constant Jacobian), after which the NL rows follow.
    lin: Vec<Vec<(usize, f64)>>,
    cutoff_freeze_iter: usize,
    pub cutoff_active: Vec<bool>,
    /// Per row: (row family, control step), to shift multipliers in time.
    row_key: Vec<(u8, usize)>,
}

/// Variable indices.
impl NmpcNlp {
    pub fn d(&self, k: usize) -> usize {
        k
    }
    pub fn v(&self, k: usize) -> usize {
        self.n_steps + 1 + k
    }
    pub fn a(&self, k: usize) -> usize {
        2 * self.n_steps + 2 + k
    }
    pub fn fb(&self, k: usize) -> usize {
        3 * self.n_steps + 2 + k
    }
    pub fn pb(&self, k: usize) -> usize {
        4 * self.n_steps + 2 + k
    }
    pub fn r(&self, k: usize) -> usize {
        5 * self.n_steps + 2 + k
    }
    /// Slack of state k = 1..=N.
    pub fn smax(&self, k: usize) -> usize {
        6 * self.n_steps + 1 + k
    }
    pub fn smin(&self, k: usize) -> usize {
        7 * self.n_steps + 1 + k
    }

    /// `ratio_bounds[k]` = (r_lo, r_hi) per control step.
    pub fn new(
        data: &CycleData,
        veh: &Vehicle,
        s: MpcOn<'_>,
        ratio_bounds: &[(f64, f64)],
        cutoff_freeze_iter: usize,
    ) -> Self {
        let cfg = &veh.config;
        let grid = *s.grid();
        let (n, dt, spacing) = (grid.steps(), grid.dt_s(), grid.spacing);
        let pf = veh.power_fit;
        let lim = &cfg.limits;
        let nv = 8 * n + 2;
        let mut p = NmpcNlp {
            n_steps: n,
            dt,
            m: veh.mass(),
            c_wind: cfg.body.c_wind,
            f_phi: veh.f_phi_n(),
            eta: veh.efficiency(),
            aux: cfg.auxiliary.power_w,
            a_reg: -cfg.brakes.regen_max_decel_m_s2,
            v_lscp: cfg.brakes.regen_cutoff_speed_m_s,
            w_max: cfg.motor.max_speed_rad_s,
            jerk: (lim.jerk_min_m_s3, lim.jerk_max_m_s3),
            pf: [pf.p00, pf.p10, pf.p01, pf.p11],
            env: veh.envelope.clone(),
            lb: vec![-INF; nv],
            ub: vec![INF; nv],
            lo: vec![],
            hi: vec![],
            q: vec![],
            c: vec![0.0; nv],
            c0: 0.0,
            lin: vec![],
            cutoff_freeze_iter,
            cutoff_active: vec![false; n],
            row_key: vec![],
        };
        let (d0, v0) = (p.d(0), p.v(0));
        p.lb[d0] = 0.0;
        p.ub[d0] = 0.0;
        p.lb[v0] = data.v0_m_s;
        p.ub[v0] = data.v0_m_s;
        for k in 1..=n {
            let v = p.v(k);
            p.lb[v] = data.v_lb[k];
            p.ub[v] = data.v_ub[k];
        }
        for k in 0..n {
            let (a, fb, pb, r) = (p.a(k), p.fb(k), p.pb(k), p.r(k));
            p.lb[a] = lim.accel_min_m_s2;
            p.ub[a] = lim.accel_max_m_s2;
            if k == 0 {
                p.lb[a] = p.lb[a].max(data.a_prev_m_s2 + lim.jerk_min_m_s3 * dt);
                p.ub[a] = p.ub[a].min(data.a_prev_m_s2 + lim.jerk_max_m_s3 * dt);
            }
            p.lb[fb] = 0.0;
            p.ub[fb] = cfg.brakes.friction_max_n / KW;
            p.lb[pb] = data.p_batt_min_w / KW;
            p.ub[pb] = data.p_batt_max_w / KW;
            let (rl, rh) = ratio_bounds[k.min(ratio_bounds.len() - 1)];
            p.lb[r] = rl;
            p.ub[r] = rh;
        }
        for k in 1..=n {
            let (a, b) = (p.smax(k), p.smin(k));
            p.lb[a] = 0.0;
            p.lb[b] = 0.0;
            p.ub[b] = s.slack_cap_m.unwrap_or(INF);
        }
        // Linear rows.
        let row = |p: &mut NmpcNlp, key: (u8, usize), coefs: Vec<(usize, f64)>, lo, hi| {
            p.lin.push(coefs);
            p.lo.push(lo);
            p.hi.push(hi);
            p.row_key.push(key);
        };
        for k in 0..n {
            let c = vec![(p.d(k + 1), 1.0), (p.d(k), -1.0), (p.v(k), -dt)];
            row(&mut p, (0, k), c, 0.0, 0.0);
            let c = vec![(p.v(k + 1), 1.0), (p.v(k), -1.0), (p.a(k), -dt)];
            row(&mut p, (1, k), c, 0.0, 0.0);
            if k > 0 {
                let c = vec![(p.a(k), 1.0), (p.a(k - 1), -1.0)];
                let (lo, hi) = (lim.jerk_min_m_s3 * dt, lim.jerk_max_m_s3 * dt);
                row(&mut p, (2, k), c, lo, hi);
            }
        }
        for k in 1..=n {
            let (lp, sg) = (data.lead_pos_m[k], data.lead_sigma_m[k]);
            let dmax = data.d_max_m(&s, k);
            let bs = s.beta * sg;
            let c = vec![(p.d(k), 1.0), (p.smax(k), 1.0)];
            row(&mut p, (3, k), c, lp + bs - dmax, INF);
            let c = vec![(p.d(k), 1.0), (p.v(k), spacing.h_min_s), (p.smin(k), -1.0)];
            row(&mut p, (4, k), c, -INF, lp - bs - spacing.d_min_m);
        }
        for b in &data.braking {
            let c = vec![
                (p.d(b.k), 1.0),
                (p.v(b.k), b.v_coef),
                (p.a(b.k - 1), b.a_coef),
                (p.smin(b.k), -1.0),
            ];
            row(&mut p, (5, b.k), c, -INF, b.hi);
        }
        // Nonlinear rows: bounds (the cutoff row's lower bound is set by `update`).
        let split = s.formulation.eta == EtaPlacement::Split;
        for k in 0..n {
            let chg = (data.p_batt_min_w - p.aux) / p.eta / KW;
            let wmax_hi = if k == 0 {
                p.w_max.max(ratio_bounds[0].0 * data.v0_m_s + 1e-6)
            } else {
                p.w_max
            } / 100.0;
            let rows: [(f64, f64); NL] = [
                if split { (0.0, INF) } else { (0.0, 0.0) },
                if split { (0.0, INF) } else { (-INF, INF) },
                if split { (chg, INF) } else { (-INF, INF) },
                (0.0, INF),
                (0.0, INF),
                (0.0, INF),
                (-INF, INF),
                (-INF, wmax_hi),
            ];
            for (q, (lo, hi)) in rows.into_iter().enumerate() {
                p.lo.push(lo);
                p.hi.push(hi);
                p.row_key.push((8 + q as u8, k));
            }
        }
        // Cost (½ convention for Q).
        let dn = p.d(n);
        p.q.push((dn, dn, 2.0 * s.w0));
        p.c[dn] = -2.0 * s.w0 * data.d_z_m;
        p.c0 = s.w0 * data.d_z_m * data.d_z_m;
        for k in 0..n {
            let pb = p.pb(k);
            p.c[pb] = s.w1 * dt * KW;
            p.q.push((p.a(k), p.a(k), 2.0 * s.w2 * dt));
        }
        for k in 1..=n {
            p.q.push((p.smax(k), p.smax(k), 2.0 * s.w_max));
            p.q.push((p.smin(k), p.smin(k), 2.0 * s.w_min));
        }
        let vn = p.v(n);
        p.c[vn] -= data.terminal_speed_credit;
        if s.w_terminal_speed > 0.0 {
            let ls = data.lead_speed_m_s[n];
            p.q.push((vn, vn, 2.0 * s.w_terminal_speed));
            p.c[vn] += -2.0 * s.w_terminal_speed * ls;
            p.c0 += s.w_terminal_speed * ls * ls;
        }
        p
    }

    fn nl_row(&self, k: usize) -> usize {
        self.lin.len() + NL * k
    }

    /// F_r [N] and P_drv [W] with gradients in (v, a, F_b[kN], r).
    fn step(&self, x: &[f64], k: usize) -> Step {
        let (v, a, fb, r) = (x[self.v(k)], x[self.a(k)], x[self.fb(k)], x[self.r(k)]);
        let [p00, p10, p01, p11] = self.pf;
        let f = self.m * a + KW * fb + self.f_phi + self.c_wind * v * v;
        let fv = 2.0 * self.c_wind * v;
        let pd = p00 + p10 * r * v + p01 * f / r + p11 * v * f;
        let u = p01 / r + p11 * v;
        let dp = [
            p10 * r + p11 * f + u * fv,
            u * self.m,
            u * KW,
            p10 * v - p01 * f / (r * r),
        ];
        Step {
            v,
            r,
            f,
            fv,
            pd,
            dp,
        }
    }

    fn env_d(&self, max: bool, w: f64) -> (f64, f64) {
        let e = |w: f64| {
            if max {
                self.env.t_max(w)
            } else {
                self.env.t_min(w)
            }
        };
        let h = 0.5;
        (
            e(w),
            (e(w + h) - e((w - h).max(0.0))) / (w + h - (w - h).max(0.0)),
        )
    }

    /// Steps where `x` regenerates (F_r < 0 by more than 1 N) below the cutoff
    /// speed: the NLP allows that wherever its iterate-dependent cutoff set
    /// (frozen after `cutoff_freeze_iter` iterations) left the step out, so a
    /// solution with a count > 0 books regeneration the drive unit cannot give.
    pub fn cutoff_violations(&self, x: &[f64]) -> usize {
        (0..self.n_steps)
            .filter(|&k| x[self.v(k)] < self.v_lscp && self.step(x, k).f < -1.0)
            .count()
    }

    /// The battery power of a step [W] at `x` (the max of the two η rows).
    pub fn battery_power_w(&self, x: &[f64], k: usize) -> f64 {
        let st = self.step(x, k);
        self.aux + battery_side_power_w(st.pd, self.eta, EtaPlacement::Split)
    }

    /// Multipliers `y` of a solve `steps` control steps earlier, seen from now:
    /// each row takes the multiplier of the same row family `steps` later (the
    /// last step's held past the horizon, as [`super::Warm::shifted`] holds the
    /// primal). `None` when `y` does not fit this NLP's rows.
    pub fn shift_multipliers(&self, y: &[f64], steps: usize) -> Option<Vec<f64>> {
        if y.len() != self.row_key.len() {
            return None;
        }
        let index: std::collections::HashMap<(u8, usize), usize> = self
            .row_key
            .iter()
            .enumerate()
            .map(|(i, &key)| (key, i))
            .collect();
        let mut last = std::collections::HashMap::new();
        for &(fam, k) in &self.row_key {
            let e = last.entry(fam).or_insert(k);
            *e = (*e).max(k);
        }
        Some(
            self.row_key
                .iter()
                .map(|&(fam, k)| {
                    let src = (k + steps).min(last[&fam]);
                    index.get(&(fam, src)).map_or(0.0, |&i| y[i])
                })
                .collect(),
        )
    }

    /// A starting point from acceleration, friction (kN) and ratio sequences:
    /// accelerations clamped to the limits and jerk link, speeds and positions
    /// integrated, P_b and slacks set to their smallest feasible values.
    pub fn guess(&self, acc: &[f64], fb: &[f64], r: &[f64]) -> Vec<f64> {
        let n = self.n_steps;
        let mut x = vec![0.0; 8 * n + 2];
        let (mut v, mut d) = (self.lb[self.v(0)], 0.0);
        let mut a_prev = f64::NAN;
        for k in 0..n {
            let mut a = acc.get(k).copied().unwrap_or(0.0);
            if a_prev.is_finite() {
                a = a.clamp(
                    a_prev + self.jerk.0 * self.dt,
                    a_prev + self.jerk.1 * self.dt,
                );
            }
            a = a.clamp(self.lb[self.a(k)], self.ub[self.a(k)]);
            let vn = (v + a * self.dt).clamp(self.lb[self.v(k + 1)], self.ub[self.v(k + 1)]);
            a = (vn - v) / self.dt;
            x[self.d(k)] = d;
            x[self.v(k)] = v;
            x[self.a(k)] = a;
            x[self.fb(k)] = fb
                .get(k)
                .copied()
                .unwrap_or(0.0)
                .clamp(self.lb[self.fb(k)], self.ub[self.fb(k)]);
            x[self.r(k)] = r
                .get(k)
                .copied()
                .unwrap_or(self.lb[self.r(k)])
                .clamp(self.lb[self.r(k)], self.ub[self.r(k)]);
            d += v * self.dt;
            v = vn;
            a_prev = a;
        }
        x[self.d(n)] = d;
        x[self.v(n)] = v;
        for k in 0..n {
            let pb = self.battery_power_w(&x, k) / KW;
            x[self.pb(k)] = pb.clamp(self.lb[self.pb(k)], self.ub[self.pb(k)]);
        }
        // Slacks from the spacing rows (families 3 and 4) and the braking-safe
        // rows (5), which share s_min.
        for (i, &(fam, k)) in self.row_key.iter().enumerate().take(self.lin.len()) {
            match fam {
                3 => x[self.smax(k)] = (self.lo[i] - x[self.d(k)]).max(0.0),
                4 | 5 => {
                    // d, v (and a) terms: every coefficient but the slack's.
                    let act: f64 = self.lin[i]
                        .iter()
                        .filter(|&&(j, _)| j != self.smin(k))
                        .map(|&(j, c)| c * x[j])
                        .sum();
                    let need = (act - self.hi[i]).max(0.0).min(self.ub[self.smin(k)]);
                    x[self.smin(k)] = x[self.smin(k)].max(need);
                }
                _ => {}
            }
        }
        x
    }
}

struct Step {
    v: f64,
    r: f64,
    f: f64,
    fv: f64,
    pd: f64,
    /// ∂P_drv/∂(v, a, F_b, r).
    dp: [f64; 4],
}

impl Nlp for NmpcNlp {
    fn n(&self) -> usize {
        8 * self.n_steps + 2
    }
    fn m(&self) -> usize {
        self.lin.len() + NL * self.n_steps
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lb.clone(), self.ub.clone())
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lo.clone(), self.hi.clone())
    }
    fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
        (&self.q, &self.c, self.c0)
    }
    fn update(&mut self, x: &[f64], iter: usize) {
        if iter > self.cutoff_freeze_iter {
            return;
        }
        for k in 0..self.n_steps {
            let act = x[self.v(k)] < self.v_lscp;
            self.cutoff_active[k] = act;
            let i = self.nl_row(k) + 6;
            self.lo[i] = if act { 0.0 } else { -INF };
        }
    }
    /// `eval` skips zero derivatives (e.g. a flat envelope segment), so the
    /// structure is stated: linear rows as built, and per nonlinear row every one
    /// of (v, a, F_b, r), plus P_b in the two battery rows.
    fn jacobian_structure(&self, _x: &[f64]) -> Vec<(usize, usize)> {
        let mut rc: Vec<(usize, usize)> = self
            .lin
            .iter()
            .enumerate()
            .flat_map(|(i, row)| row.iter().map(move |&(j, _)| (i, j)))
            .collect();
        for k in 0..self.n_steps {
            let vars = [self.v(k), self.a(k), self.fb(k), self.r(k)];
            for q in 0..NL {
                let i = self.nl_row(k) + q;
                rc.extend(vars.iter().map(|&j| (i, j)));
                if q < 2 {
                    rc.push((i, self.pb(k)));
                }
            }
        }
        rc
    }
    fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
        for (i, coefs) in self.lin.iter().enumerate() {
            c[i] = coefs.iter().map(|&(j, a)| a * x[j]).sum();
            jac.extend(coefs.iter().map(|&(j, a)| (i, j, a)));
        }
        for k in 0..self.n_steps {
            let st = self.step(x, k);
            let i = self.nl_row(k);
            let vars = [self.v(k), self.a(k), self.fb(k), self.r(k)];
            let pb = self.pb(k);
            let (eta, aux) = (self.eta, self.aux);
            // F_r gradient in (v, a, F_b, r).
            let df = [st.fv, self.m, KW, 0.0];
            let mut put = |row: usize, val: f64, g: [f64; 4], pbc: f64, c: &mut [f64]| {
                c[row] = val;
                for (q, &j) in vars.iter().enumerate() {
                    if g[q] != 0.0 {
                        jac.push((row, j, g[q]));
                    }
                }
                if pbc != 0.0 {
                    jac.push((row, pb, pbc));
                }
            };
            let sc = |g: [f64; 4], f: f64| g.map(|x| x * f);
            put(
                i,
                x[pb] - (aux + st.pd / eta) / KW,
                sc(st.dp, -1.0 / eta / KW),
                1.0,
                c,
            );
            put(
                i + 1,
                x[pb] - (aux + eta * st.pd) / KW,
                sc(st.dp, -eta / KW),
                1.0,
                c,
            );
            put(i + 2, st.pd / KW, sc(st.dp, 1.0 / KW), 0.0, c);
            let w = st.r * st.v;
            let (emax, demax) = self.env_d(true, w);
            let (emin, demin) = self.env_d(false, w);
            // r E(r v) − F_r and F_r − r E_min(r v).
            let ge = |e: f64, de: f64| [st.r * st.r * de, 0.0, 0.0, e + w * de];
            let gmx = ge(emax, demax);
            let gmn = ge(emin, demin);
            put(
                i + 3,
                (st.r * emax - st.f) / KW,
                [(gmx[0] - df[0]) / KW, -df[1] / KW, -df[2] / KW, gmx[3] / KW],
                0.0,
                c,
            );
            put(
                i + 4,
                (st.f - st.r * emin) / KW,
                [(df[0] - gmn[0]) / KW, df[1] / KW, df[2] / KW, -gmn[3] / KW],
                0.0,
                c,
            );
            put(
                i + 5,
                (st.f - self.m * self.a_reg) / KW,
                sc(df, 1.0 / KW),
                0.0,
                c,
            );
            put(i + 6, st.f / KW, sc(df, 1.0 / KW), 0.0, c);
            put(
                i + 7,
                w / 100.0,
                [st.r / 100.0, 0.0, 0.0, st.v / 100.0],
                0.0,
                c,
            );
        }
    }
    fn hessian(&self, x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>) {
        let [_, p10, p01, p11] = self.pf;
        for k in 0..self.n_steps {
            let i = self.nl_row(k);
            let st = self.step(x, k);
            let (v, a, fb, r) = (self.v(k), self.a(k), self.fb(k), self.r(k));
            // ∇²P_drv over (v, a, F_b, r).
            let u = p01 / st.r + p11 * st.v;
            let r2 = st.r * st.r;
            let hp = [
                (v, v, 2.0 * p11 * st.fv + u * 2.0 * self.c_wind),
                (v, a, p11 * self.m),
                (v, fb, p11 * KW),
                (v, r, p10 - p01 * st.fv / r2),
                (a, r, -p01 * self.m / r2),
                (fb, r, -p01 * KW / r2),
                (r, r, 2.0 * p01 * st.f / (r2 * st.r)),
            ];
            let wp = (-y[i] / self.eta - y[i + 1] * self.eta + y[i + 2]) / KW;
            for &(p, q, val) in &hp {
                h.push((p.min(q), p.max(q), wp * val));
            }
            // ∇²F_r = 2C at (v, v); envelope rows: r E(r v) has (v,r) 2rE', (r,r) 2vE'.
            let wf = (-y[i + 3] + y[i + 4] + y[i + 5] + y[i + 6]) / KW;
            h.push((v, v, wf * 2.0 * self.c_wind));
            let w = st.r * st.v;
            let (_, demax) = self.env_d(true, w);
            let (_, demin) = self.env_d(false, w);
            let we = (y[i + 3] * 1.0, -y[i + 4]);
            let e_vr = (we.0 * 2.0 * st.r * demax + we.1 * 2.0 * st.r * demin) / KW;
            let e_rr = (we.0 * 2.0 * st.v * demax + we.1 * 2.0 * st.v * demin) / KW;
            h.push((v.min(r), v.max(r), e_vr + y[i + 7] / 100.0));
            h.push((r, r, e_rr));
        }
    }
}
