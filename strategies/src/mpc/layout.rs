//! Where each quantity of the MPC problem lives in the variable vector, and the
//! per-cycle data it was built from (kept for plans, statistics and export).

use crate::bnb::Restriction;
use serde::{Deserialize, Serialize};

/// P_m and P_b are in kW inside the problem (better conditioning for the
/// interior-point method); multiply by this to get W.
pub const KW: f64 = 1000.0;

/// Variable indices. Control steps k = 0..N-1 (powertrain at the step's start
/// speed v_k), states k = 0..=N; slacks for k = 1..=N (index k-1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    pub n: usize,
    pub n_gears: usize,
    pub d: Vec<usize>,
    pub v: Vec<usize>,
    pub a: Vec<usize>,
    /// g[k][i]: gear i engaged at step k.
    pub g: Vec<Vec<usize>>,
    pub w: Vec<usize>,
    pub t: Vec<usize>,
    pub fb: Vec<usize>,
    pub pm: Vec<usize>,
    pub pb: Vec<usize>,
    /// q_k ≈ v_k² from the SOS2 set.
    pub q: Vec<usize>,
    /// lam[k]: (breakpoint index, variable) for the active breakpoints of step k.
    pub lam: Vec<Vec<(usize, usize)>>,
    /// tau[k]: the cutoff's own SOS2 set (empty unless `CutoffForm::Sos2`).
    pub tau: Vec<Vec<(usize, usize)>>,
    /// cut[k]: the cutoff binary (only `CutoffForm::Binary`).
    pub cut: Vec<usize>,
    pub smax: Vec<usize>,
    pub smin: Vec<usize>,
    /// admissible[k][i]: gear i can run at every reachable speed of step k.
    pub admissible: Vec<Vec<bool>>,
}

impl Layout {
    /// Fix the gear of every step to `schedule[k]` (0-based). Steps where that
    /// gear is not admissible are left free.
    pub fn gear_restriction(&self, schedule: &[usize]) -> Restriction {
        let mut r = vec![];
        for k in 0..self.n {
            let Some(&gk) = schedule.get(k).or(schedule.last()) else {
                continue;
            };
            if !self.admissible[k].get(gk).copied().unwrap_or(false) {
                continue;
            }
            for i in 0..self.n_gears {
                let val = if i == gk { 1.0 } else { 0.0 };
                r.push((self.g[k][i], val, val));
            }
        }
        r
    }

    /// The engaged gear per step of a solution (largest binary).
    pub fn gears(&self, x: &[f64]) -> Vec<usize> {
        self.g
            .iter()
            .map(|gs| {
                (0..gs.len())
                    .max_by(|&a, &b| x[gs[a]].total_cmp(&x[gs[b]]))
                    .unwrap_or(0)
            })
            .collect()
    }
}

/// What the builder computed from the plan input, in the MPC's own frame
/// (positions relative to the ego's position at the start of the cycle).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleData {
    pub t0_s: f64,
    pub ego_pos_m: f64,
    pub v0_m_s: f64,
    pub a_prev_m_s2: f64,
    pub a_prev_relaxed: bool,
    pub soc: f64,
    /// Engaged gear at the start of the cycle (0-based).
    pub gear: usize,
    /// Lead position (relative), speed and σ on the MPC grid k = 0..=N.
    pub lead_pos_m: Vec<f64>,
    pub lead_speed_m_s: Vec<f64>,
    pub lead_sigma_m: Vec<f64>,
    pub d_z_m: f64,
    pub v_lb: Vec<f64>,
    pub v_ub: Vec<f64>,
    pub p_batt_min_w: f64,
    pub p_batt_max_w: f64,
    pub breakpoints_m_s: Vec<f64>,
    /// The braking-safe rows ([`super::braking`]); empty unless set.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub braking: Vec<super::braking::BrakingRow>,
    /// Per step k = 0..=N, the least d_max the braking-safe rows allow
    /// ([`super::braking::steady_gap_m`]); empty without them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub d_max_floor_m: Vec<f64>,
    /// The cost's credit per m/s of terminal speed v_N
    /// ([`super::MpcSettings::terminal_kinetic_value`]); 0 without it.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub terminal_speed_credit: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl CycleData {
    /// The max-spacing limit at step k: the settings' d_max (+ headway), never
    /// below what the braking-safe rows ask at the lead's speed.
    pub fn d_max_m(&self, s: &super::MpcSettings, k: usize) -> f64 {
        let paper = s.d_max_m + s.d_max_headway_s * self.lead_speed_m_s[k];
        paper.max(self.d_max_floor_m.get(k).copied().unwrap_or(0.0))
    }
}
