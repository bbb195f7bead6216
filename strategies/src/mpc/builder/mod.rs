//! The problem builder: from the plan input (ego state, predicted lead, vehicle)
//! and the settings to the paper's mixed-integer problem (§Optimizing Vehicle
//! Speed and Powertrain Operation, §Problem Simplification), with every big-M,
//! McCormick box and torque bound derived from the reachable speeds.
//!
//! Per control step k (powertrain at the step's start speed v_k, Euler):
//! * dynamics d_{k+1} = d_k + v_k dt, v_{k+1} = v_k + a_k dt; jerk rows on
//!   a_k − a_{k−1}, a_{−1} = the ego's measured acceleration (see [`super::reach`]);
//! * v² by the SOS2 set λ over the active breakpoints ([`sos2`]);
//! * gears g_i, Σ g = 1 (an SOS1 set), with w = r_i v and T r_i = F_r =
//!   m a + F_b + f_φ + C q as big-M pairs ([`gear`]) or as the convex hull
//!   ([`hull`]) (eqs. simplify-powertrain-model, model-2);
//! * the torque envelope, piecewise over the same λ ([`envelope`]);
//! * max regeneration r_i T ≥ m a_reg (eq. simplify-reg-constraint, big-M, [`gear`]);
//! * the low-speed cutoff ([`cutoff`], see [`super::settings::CutoffForm`]);
//! * McCormick P_m ≈ w T (or v F_r) ([`mccormick`]), P_drv = p00 + p10 w + p01 T +
//!   p11 P_m, and P_b from P_drv ([`battery`], see
//!   [`super::settings::EtaPlacement`]) within the battery's power limits at the
//!   cycle's SOC (V_oc, R frozen per cycle);
//! * spacing rows with βσ and slacks for k = 1..=N and the cost ([`spacing`]),
//!   with the optional braking-safe rows ([`super::braking`]).
//!
//! Every formulation module writes its rows through [`Ctx`] from one [`Step`]
//! (the step's variables and the bounds derived from its reachable speeds), so
//! the rows of one concern are read, and tested, in one place. The order of the
//! calls in [`step_rows`] is the order of the problem's variables and rows.

mod battery;
mod cutoff;
mod envelope;
#[cfg(test)]
mod fixture;
mod gear;
mod hull;
mod input;
mod mccormick;
mod sos2;
mod spacing;
mod step;

use super::braking;
use super::layout::{CycleData, Layout};
use super::reach::{reach, Limits, Reach};
use super::settings::{BrakeSafeStop, GearForm, MpcOn};
use crate::error::Error;
use crate::milp::{Problem, VarKind};
use ecoshift_models::strategy::PlanInput;
use ecoshift_models::Vehicle;
use step::{Step, StepConst};

const INF: f64 = f64::INFINITY;
use super::layout::KW;

/// A built MPC problem: the sparse problem, where things are, and the cycle data.
#[derive(Debug, Clone)]
pub struct MpcProblem {
    pub problem: Problem,
    pub layout: Layout,
    pub data: CycleData,
}

struct Ctx {
    p: Problem,
}

impl Ctx {
    fn var(&mut self, name: String, lb: f64, ub: f64) -> usize {
        self.p.add_var(name, lb, ub, VarKind::Continuous)
    }
    /// base·x ≥ rhs − m_lo (1 − g) and/or base·x ≤ rhs + m_hi (1 − g); with
    /// `g = None` (the gear is the only admissible one) the rows are unconditional.
    #[allow(clippy::too_many_arguments)]
    fn disjunct(
        &mut self,
        name: &str,
        base: &[(usize, f64)],
        rhs: f64,
        g: Option<usize>,
        m_lo: Option<f64>,
        m_hi: Option<f64>,
    ) {
        let (lo_g, hi_g) = (g.zip(m_lo), g.zip(m_hi));
        if g.is_none() && m_lo.is_some() && m_hi.is_some() {
            self.p.add_row(name.to_owned(), base.to_vec(), rhs, rhs);
            return;
        }
        if m_lo.is_some() {
            let mut c = base.to_vec();
            let mut lo = rhs;
            if let Some((gi, m)) = lo_g.filter(|&(_, m)| m > 1e-9) {
                c.push((gi, -m));
                lo -= m;
            }
            self.p.add_row(format!("{name}_lo"), c, lo, INF);
        }
        if m_hi.is_some() {
            let mut c = base.to_vec();
            let mut hi = rhs;
            if let Some((gi, m)) = hi_g.filter(|&(_, m)| m > 1e-9) {
                c.push((gi, m));
                hi += m;
            }
            self.p.add_row(format!("{name}_hi"), c, -INF, hi);
        }
    }
}

/// Build the cycle's problem. `Err` only for bad input (the settings were
/// checked once, when they were resolved).
pub fn build(input: &PlanInput<'_>, s: MpcOn<'_>) -> Result<MpcProblem, Error> {
    input::check(input)?;
    let veh = input.vehicle;
    let cfg = &veh.config;
    let g = s.grid();
    let (n, dt, spacing) = (g.steps(), g.dt_s(), g.spacing);
    let ng = veh.n_gears();
    let ratios: Vec<f64> = (0..ng).map(|i| veh.ratio(i)).collect();
    let lim = Limits {
        v_max: cfg.limits.speed_max_m_s,
        a_min: cfg.limits.accel_min_m_s2,
        a_max: cfg.limits.accel_max_m_s2,
        j_min: cfg.limits.jerk_min_m_s3,
        j_max: cfg.limits.jerk_max_m_s3,
    };
    let ego = input.ego;
    let v0 = ego.speed_m_s.min(lim.v_max);
    let r = reach(v0, ego.accel_m_s2, &lim, dt, n);
    let pf = veh.power_fit;
    let (p_min, p_max) = veh.battery.power_limits(ego.soc.clamp(0.0, 1.0));
    let nb = s.n_breakpoints;
    let bp: Vec<f64> = (0..nb)
        .map(|j| lim.v_max * j as f64 / (nb - 1) as f64)
        .collect();
    let dv = bp[1] - bp[0];

    // Lead on the MPC grid, relative to the ego's position.
    let (mut lp, mut ls, mut lsig) = (vec![], vec![], vec![]);
    for k in 0..=n {
        let (p, v, sg) = input.lead.at(ego.time_s + k as f64 * dt);
        lp.push(p - ego.pos_m);
        ls.push(v.max(0.0));
        lsig.push(sg.max(0.0));
    }
    let mut d_z = lp[n] - 2.0 * spacing.h_min_s * ls[n];
    let mut dmax_floor = vec![];
    let braking = match s.lead_brake_m_s2 {
        Some(b_l) => {
            let (stop_accel, stop_jerk) = match s.brake_safe_stop {
                BrakeSafeStop::Service => (lim.a_min, lim.j_min),
                BrakeSafeStop::Friction => crate::emergency::friction_limits(veh),
            };
            let bi = braking::BrakingInput {
                lead_brake_m_s2: b_l,
                stop_brake_m_s2: -stop_accel,
                stop_jerk_m_s3: stop_jerk,
                accel_m_s2: (lim.a_min, lim.a_max),
                jerk_m_s3: (lim.j_min, lim.j_max),
                a_prev_m_s2: r.a_prev,
                dt_s: dt,
                d_min_m: spacing.d_min_m,
                period_steps: (g.period_s() / dt).round() as usize,
                lead_pos_m: lp[0],
                lead_speed_m_s: ls[0],
                v_lb: &r.v_lb,
                v_ub: &r.v_ub,
            };
            dmax_floor = (0..=n)
                .map(|k| braking::steady_gap_m(&bi, ls[k]) + s.beta * lsig[k])
                .collect();
            d_z = d_z.min(lp[n] - dmax_floor[n]);
            braking::rows(&bi)
        }
        None => vec![],
    };

    // The kinetic energy the plan ends with, at what regeneration returns of it
    // (linearised at v₀), so braking in the last seconds is not free energy.
    let terminal_speed_credit = if s.terminal_kinetic_value {
        s.w1 * veh.efficiency() * veh.mass() * v0
    } else {
        0.0
    };
    let mut cx = Ctx {
        p: Problem::new(&format!("ecoshift-mpc t={:.1}", ego.time_s)),
    };
    let mut lay = Layout {
        n,
        n_gears: ng,
        ..Default::default()
    };
    for k in 0..=n {
        let (lb, ub) = if k == 0 { (0.0, 0.0) } else { (-INF, INF) };
        lay.d.push(cx.var(format!("d_{k}"), lb, ub));
    }
    for k in 0..=n {
        let (lb, ub) = if k == 0 {
            (v0, v0)
        } else {
            (r.v_lb[k], r.v_ub[k])
        };
        lay.v.push(cx.var(format!("v_{k}"), lb, ub));
    }
    for k in 0..n {
        let (mut lb, mut ub) = (lim.a_min, lim.a_max);
        if k == 0 {
            lb = lb.max(r.a_prev + lim.j_min * dt);
            ub = ub.min(r.a_prev + lim.j_max * dt);
        }
        lay.a.push(cx.var(format!("a_{k}"), lb, ub));
    }
    for k in 0..n {
        let (d, v, a) = (lay.d[k], lay.v[k], lay.a[k]);
        cx.p.add_row(
            format!("dyn_d_{k}"),
            vec![(lay.d[k + 1], 1.0), (d, -1.0), (v, -dt)],
            0.0,
            0.0,
        );
        cx.p.add_row(
            format!("dyn_v_{k}"),
            vec![(lay.v[k + 1], 1.0), (v, -1.0), (a, -dt)],
            0.0,
            0.0,
        );
        if k > 0 {
            cx.p.add_row(
                format!("jerk_{k}"),
                vec![(a, 1.0), (lay.a[k - 1], -1.0)],
                lim.j_min * dt,
                lim.j_max * dt,
            );
        }
    }

    let c = StepConst {
        m: veh.mass(),
        c_wind: cfg.body.c_wind,
        f_phi: veh.f_phi_n(),
        w_max: cfg.motor.max_speed_rad_s,
        a_reg: -cfg.brakes.regen_max_decel_m_s2,
        v_lscp: cfg.brakes.regen_cutoff_speed_m_s,
        fb_max: cfg.brakes.friction_max_n,
        aux: cfg.auxiliary.power_w,
        eta: veh.efficiency(),
        p_min,
        p_max,
        pf: [pf.p00, pf.p10, pf.p01, pf.p11],
    };
    for k in 0..n {
        step_rows(&mut cx, &mut lay, veh, s, k, &r, &bp, dv, &ratios, c);
    }

    let data = CycleData {
        t0_s: ego.time_s,
        ego_pos_m: ego.pos_m,
        v0_m_s: v0,
        a_prev_m_s2: r.a_prev,
        a_prev_relaxed: r.a_prev_relaxed,
        soc: ego.soc,
        gear: ego.gear.min(ng - 1),
        lead_pos_m: lp,
        lead_speed_m_s: ls,
        lead_sigma_m: lsig,
        d_z_m: d_z,
        v_lb: r.v_lb.clone(),
        v_ub: r.v_ub.clone(),
        p_batt_min_w: p_min,
        p_batt_max_w: p_max,
        breakpoints_m_s: bp,
        braking,
        d_max_floor_m: dmax_floor,
        terminal_speed_credit,
    };
    spacing::rows(&mut cx, &mut lay, s, &data);
    cx.p.clean_tiny(1e-12, 1e-12);
    cx.p.validate()
        .map_err(|e| Error::BadInput(e.to_string()))?;
    Ok(MpcProblem {
        problem: cx.p,
        layout: lay,
        data,
    })
}

#[allow(clippy::too_many_arguments)]
fn step_rows(
    cx: &mut Ctx,
    lay: &mut Layout,
    veh: &Vehicle,
    s: MpcOn<'_>,
    k: usize,
    r: &Reach,
    bp: &[f64],
    dv: f64,
    ratios: &[f64],
    c: StepConst,
) {
    let env = &veh.envelope;
    let f = s.formulation;
    let ng = ratios.len();
    let (vl, vu) = (r.v_lb[k], r.v_ub[k]);
    let j0 = ((vl / dv).floor() as usize).min(bp.len() - 1);
    let j1 = ((vu / dv - 1e-12).ceil().max(0.0) as usize).clamp(j0, bp.len() - 1);
    let js: Vec<usize> = (j0..=j1).collect();
    // A gear is admissible if the motor can turn at the lowest reachable speed.
    let adm: Vec<bool> = ratios.iter().map(|&ri| ri * vl <= c.w_max).collect();
    let adm_idx: Vec<usize> = (0..ng).filter(|&i| adm[i]).collect();
    let table = |t: &dyn Fn(f64) -> f64| -> Vec<Vec<f64>> {
        (0..ng)
            .map(|i| match adm[i] {
                true => js.iter().map(|&j| t(ratios[i] * bp[j])).collect(),
                false => vec![],
            })
            .collect()
    };
    let tmax = table(&|w| env.t_max(w));
    let tmin = table(&|w| env.t_min(w));
    let t_hi = adm_idx
        .iter()
        .flat_map(|&i| tmax[i].iter())
        .copied()
        .fold(0.0, f64::max);
    let t_env_lo = adm_idx
        .iter()
        .flat_map(|&i| tmin[i].iter())
        .copied()
        .fold(0.0, f64::min);
    let t_reg_lo = adm_idx
        .iter()
        .map(|&i| c.m * c.a_reg / ratios[i])
        .fold(0.0, f64::min);
    let t_lo = t_env_lo.max(t_reg_lo);
    let r_adm_max = adm_idx.iter().map(|&i| ratios[i]).fold(0.0, f64::max);
    let r_adm_min = adm_idx.iter().map(|&i| ratios[i]).fold(INF, f64::min);
    let w_lo = (r_adm_min * vl).min(c.w_max);
    let w_hi = (r_adm_max * vu).min(c.w_max);

    let w = cx.var(format!("w_{k}"), w_lo, w_hi);
    let t = cx.var(format!("T_{k}"), t_lo, t_hi);
    let fb = cx.var(format!("Fb_{k}"), 0.0, c.fb_max);
    // The chord of v² lies above the parabola: bound q by the end breakpoints.
    let q = cx.var(format!("q_{k}"), bp[j0] * bp[j0], bp[j1] * bp[j1]);
    let pm = cx.var(format!("Pm_{k}"), -INF, INF);
    let pb = cx.var(format!("Pb_{k}"), c.p_min / KW, c.p_max / KW);
    lay.w.push(w);
    lay.t.push(t);
    lay.fb.push(fb);
    lay.q.push(q);
    lay.pm.push(pm);
    lay.pb.push(pb);
    lay.admissible.push(adm.clone());

    let lam = sos2::speed_square(cx, k, &js, bp, lay.v[k], q);
    lay.lam.push(lam.clone());
    let gs = gear::binaries(cx, k, &adm, adm_idx.len());
    lay.g.push(gs.clone());
    let lim = &veh.config.limits;
    let st = Step {
        k,
        c,
        bp,
        ratios,
        vl,
        vu,
        f_lo: c.m * lim.accel_min_m_s2 + c.f_phi + c.c_wind * vl * vl,
        f_hi: c.m * lim.accel_max_m_s2 + c.fb_max + c.f_phi + c.c_wind * vu * vu,
        js,
        adm_idx,
        tmax,
        tmin,
        t_hi,
        t_lo,
        r_adm_max,
        w_lo,
        w_hi,
        v: lay.v[k],
        a: lay.a[k],
        w,
        t,
        fb,
        q,
        pm,
        pb,
        lam,
        gs,
    };

    let hull = f.gear == GearForm::Hull && st.adm_idx.len() > 1;
    if hull {
        hull::rows(cx, &st);
    }
    for &i in &st.adm_idx {
        let big_m = gear::big_m(&st, i, f.big_m);
        if !hull {
            gear::link(cx, &st, i, &big_m);
        }
        envelope::rows(cx, &st, i);
        if !hull {
            gear::regen_max(cx, &st, i, &big_m);
        }
    }
    if let Some(cut) = cutoff::rows(cx, &st, f.cutoff) {
        match cut {
            cutoff::Written::Tau(tau) => lay.tau.push(tau),
            cutoff::Written::Binary(cb) => lay.cut.push(cb),
        }
    }
    mccormick::rows(cx, &st, f.mccormick);
    battery::rows(cx, &st, f.eta);
}
