//! From a solution vector to a [`Plan`] and its statistics (McCormick gap, active
//! slacks, modelled energy), and the safe fallback plan.

use super::builder::MpcProblem;
use super::layout::KW;
use super::settings::EtaPlacement;
use crate::bnb::BnbOutcome;
use ecoshift_models::efficiency::battery_side_power_w;
use ecoshift_models::strategy::{Plan, SolveStats, SolveStatus};

/// A slack counts as active above this [m].
pub const SLACK_ACTIVE_M: f64 = 1e-3;

/// Per-step diagnostics of a solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// |w_m T_m − P_m| per control step [W].
    pub mccormick_gap_w: Vec<f64>,
    pub slack_active_steps: u32,
    pub slack_max_m: f64,
    pub slack_min_m: f64,
    /// Modelled battery energy over the horizon [J] (Σ P_b dt).
    pub model_energy_j: f64,
    /// Battery energy with P_m replaced by the true product w T [J].
    pub model_energy_bilinear_j: f64,
    pub gear_shifts: u32,
}

pub fn diagnostics(
    mp: &MpcProblem,
    x: &[f64],
    dt: f64,
    eta: f64,
    placement: EtaPlacement,
    aux: f64,
    pf: [f64; 4],
) -> Diagnostics {
    let l = &mp.layout;
    let gaps: Vec<f64> = (0..l.n)
        .map(|k| (x[l.w[k]] * x[l.t[k]] - KW * x[l.pm[k]]).abs())
        .collect();
    let smax = l.smax.iter().map(|&j| x[j]).fold(0.0, f64::max);
    let smin = l.smin.iter().map(|&j| x[j]).fold(0.0, f64::max);
    let active = l
        .smax
        .iter()
        .zip(&l.smin)
        .filter(|(&a, &b)| x[a] > SLACK_ACTIVE_M || x[b] > SLACK_ACTIVE_M)
        .count() as u32;
    let energy: f64 = l.pb.iter().map(|&j| KW * x[j] * dt).sum();
    let true_pb = |k: usize| {
        let (w, t) = (x[l.w[k]], x[l.t[k]]);
        let p = pf[0] + pf[1] * w + pf[2] * t + pf[3] * w * t;
        aux + battery_side_power_w(p, eta, placement)
    };
    let energy_bil: f64 = (0..l.n).map(|k| true_pb(k) * dt).sum();
    let gears = l.gears(x);
    let shifts = gears.windows(2).filter(|w| w[0] != w[1]).count() as u32;
    Diagnostics {
        mccormick_gap_w: gaps,
        slack_active_steps: active,
        slack_max_m: smax,
        slack_min_m: smin,
        model_energy_j: energy,
        model_energy_bilinear_j: energy_bil,
        gear_shifts: shifts,
    }
}

pub fn median(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    Some(if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    })
}

/// The plan of a solution, with the solver's counters.
pub fn plan_from(
    mp: &MpcProblem,
    x: &[f64],
    out: &BnbOutcome,
    diag: &Diagnostics,
    dt: f64,
) -> Plan {
    let l = &mp.layout;
    let mut stats = base_stats(out);
    stats.mccormick_gap_max_w = Some(diag.mccormick_gap_w.iter().copied().fold(0.0, f64::max));
    stats.mccormick_gap_median_w = median(&diag.mccormick_gap_w);
    stats.slack_active_steps = Some(diag.slack_active_steps);
    let e = &mut stats.extra;
    e.insert("slack_max_m".into(), diag.slack_max_m);
    e.insert("slack_min_m".into(), diag.slack_min_m);
    e.insert("model_energy_j".into(), diag.model_energy_j);
    e.insert(
        "model_energy_bilinear_j".into(),
        diag.model_energy_bilinear_j,
    );
    e.insert("plan_gear_shifts".into(), diag.gear_shifts as f64);
    e.insert(
        "jerk_link_relaxed".into(),
        mp.data.a_prev_relaxed as u8 as f64,
    );
    Plan {
        dt_s: dt,
        accel_m_s2: l.a.iter().map(|&j| x[j]).collect(),
        gear: l.gears(x),
        friction_brake_n: l.fb.iter().map(|&j| x[j].max(0.0)).collect(),
        status: out.status.into(),
        stats,
    }
}

pub fn base_stats(out: &BnbOutcome) -> SolveStats {
    let mut s = SolveStats {
        objective: out.objective,
        nodes: out.nodes,
        relaxations: out.relaxations,
        iterations: out.iterations,
        mip_gap: out.gap,
        ..Default::default()
    };
    s.extra.insert("bound".into(), out.bound);
    s.extra
        .insert("failed_relaxations".into(), out.failed_relaxations as f64);
    s
}

/// A safe plan when no solve succeeded: constant-time-gap following of the
/// predicted lead (the prediction is used only if finite), braking at most at the
/// vehicle's limit, in the lowest gear that does not over-rev.
pub fn fallback_plan(
    input: &ecoshift_models::strategy::PlanInput<'_>,
    grid: &crate::settings::PlanGrid,
    status: SolveStatus,
    stats: SolveStats,
) -> Plan {
    let (n, dt) = (grid.steps(), grid.dt_s());
    let (h_min, d_min) = (grid.spacing.h_min_s, grid.spacing.d_min_m);
    let veh = input.vehicle;
    let lim = &veh.config.limits;
    let ego = input.ego;
    let finite = |x: f64| if x.is_finite() { Some(x) } else { None };
    let (mut v, mut d) = (finite(ego.speed_m_s).unwrap_or(0.0).max(0.0), 0.0);
    let mut a_prev = finite(ego.accel_m_s2)
        .unwrap_or(0.0)
        .clamp(lim.accel_min_m_s2, lim.accel_max_m_s2);
    let (mut acc, mut gear) = (vec![], vec![]);
    for k in 0..n {
        let t = finite(ego.time_s).unwrap_or(0.0) + k as f64 * dt;
        let (lp, lv, _) = if input.lead.is_empty() {
            (f64::NAN, f64::NAN, 0.0)
        } else {
            input.lead.at(t)
        };
        let want = match (finite(lp - finite(ego.pos_m).unwrap_or(0.0)), finite(lv)) {
            (Some(gap), Some(lv)) => 0.3 * (gap - d - d_min - h_min * v) + 0.8 * (lv - v),
            _ => lim.accel_min_m_s2 * 0.5, // nothing to follow: slow down gently
        };
        let a = want
            .clamp(lim.accel_min_m_s2, lim.accel_max_m_s2)
            .clamp(
                a_prev + lim.jerk_min_m_s3 * dt,
                a_prev + lim.jerk_max_m_s3 * dt,
            )
            .max(-v / dt);
        let wmax = veh.config.motor.max_speed_rad_s;
        gear.push(
            (0..veh.n_gears())
                .find(|&g| veh.ratio(g) * v <= wmax)
                .unwrap_or(veh.n_gears() - 1),
        );
        acc.push(a);
        d += v * dt;
        v = (v + a * dt).max(0.0);
        a_prev = a;
    }
    Plan {
        dt_s: dt,
        accel_m_s2: acc,
        gear,
        friction_brake_n: vec![0.0; n],
        status,
        stats,
    }
}
