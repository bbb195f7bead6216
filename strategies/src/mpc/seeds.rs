//! Incumbent seeds for the MIQP's branch-and-bound: gear schedules that fast
//! strategies choose on the same input, and per-step gear polishing of an
//! incumbent. Each becomes a gear restriction that the search dives from; a
//! seed's plan is kept only if it beats the incumbent on the MIQP's own
//! objective, so seeds can make the applied plan better, never worse.
//!
//! * [`ScheduleSeed`]: a strategy run on the same [`PlanInput`] as the MIQP
//!   (the predicted lead, never the oracle), whose plan's gear per step is the
//!   seed; its time is part of the MIQP's solve time. Two are built in:
//!   `dp-mpc` with the paper's P_drv fit as its stage cost (the `paper-fit`
//!   preset: the model the MIQP itself optimises) and `relaxed-nmpc` (the
//!   continuous-ratio NLP), both on the MPC's horizon, step, weights and spacing.
//! * [`polish`]: given an incumbent's motor speed and torque per step, the gear
//!   whose P_drv fit is lowest at the same wheel speed and force (ω T, the
//!   mechanical power, is the same in every gear, so only p₀₀ + p₁₀ r v +
//!   p₀₁ F / r differs), among the gears admissible at that step. Re-solved with
//!   those gears fixed and repeated until the schedule stops changing.
//!
//! Why: on three speeds one relaxation of the full horizon costs ~80 ms, so a
//! 1 s cycle sees about a dozen; the tree alone rarely leaves the start gear
//! (issue 24: 196.2 Wh/km on paper-sumo 01/02, above the non-eco follower).

use super::builder::MpcProblem;
use super::settings::MpcOn;
use crate::dp::stage_cost::StageCost;
use crate::dp_mpc::{DpMpc, DpMpcSettings};
use crate::nmpc::relaxed::{RelaxedNmpc, RelaxedNmpcSettings};
use crate::nmpc::NmpcSettings;
use crate::settings::resolve;
use ecoshift_models::strategy::{PlanInput, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use serde::{Deserialize, Serialize};

/// Which seeds the MIQP dives from besides the previous plan and the constant
/// gears (defaults: all on).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SeedSettings {
    /// Dive from the gear schedule of `dp-mpc` paper-fit on the same input.
    pub dp_mpc: bool,
    /// Dive from the gear schedule of `relaxed-nmpc` on the same input.
    pub relaxed_nmpc: bool,
    /// Rounds of per-step gear polishing of the incumbent (0 = off).
    pub polish_rounds: u32,
}

impl Default for SeedSettings {
    fn default() -> Self {
        SeedSettings {
            dp_mpc: true,
            relaxed_nmpc: true,
            polish_rounds: 2,
        }
    }
}

/// A strategy whose plan's gear schedule seeds the MIQP.
pub struct ScheduleSeed {
    name: &'static str,
    strategy: Box<dyn Strategy>,
}

impl ScheduleSeed {
    /// `dp-mpc` paper-fit on the MPC's grid and spacing; `Err` when its grid
    /// cannot express them (e.g. a horizon that is not a whole number of 1 s
    /// stages).
    pub fn dp_mpc(s: MpcOn<'_>) -> Result<Self, crate::error::Error> {
        let grid = s.grid();
        let settings = DpMpcSettings {
            horizon_s: Some(grid.plan.horizon_s),
            plan_dt_s: Some(grid.plan.dt_s),
            beta: s.beta,
            d_min_m: Some(grid.spacing.d_min_m),
            h_min_s: Some(grid.spacing.h_min_s),
            d_max_m: s.d_max_m,
            cost_model: StageCost::PaperFit,
            ..DpMpcSettings::default()
        };
        let dp = DpMpc::new(resolve(settings, &grid.on)?)?;
        Ok(ScheduleSeed {
            name: "dp-mpc",
            strategy: Box::new(dp),
        })
    }

    /// `relaxed-nmpc` on the MIQP's own settings (without its shift rows, which
    /// the NLP cannot hold).
    pub fn relaxed_nmpc(s: MpcOn<'_>) -> Result<Self, crate::error::Error> {
        let mut mpc = (*s).clone();
        mpc.gear_change = Default::default();
        let settings = RelaxedNmpcSettings {
            nmpc: NmpcSettings {
                mpc,
                ..NmpcSettings::default()
            },
            ..RelaxedNmpcSettings::default()
        };
        let settings = resolve(settings, &s.grid().on)?;
        Ok(ScheduleSeed {
            name: "relaxed-nmpc",
            strategy: Box::new(RelaxedNmpc::new(settings)),
        })
    }

    /// The seeds `s.seeds` turns on that can be built (the names of those
    /// that cannot are in the `Err` list).
    pub fn all(s: MpcOn<'_>) -> (Vec<ScheduleSeed>, Vec<String>) {
        let mut built = vec![];
        let mut failed = vec![];
        type Make = fn(MpcOn<'_>) -> Result<ScheduleSeed, crate::error::Error>;
        let wanted: [(bool, &str, Make); 2] = [
            (s.seeds.dp_mpc, "dp-mpc", Self::dp_mpc),
            (s.seeds.relaxed_nmpc, "relaxed-nmpc", Self::relaxed_nmpc),
        ];
        for (on, name, make) in wanted {
            if on {
                match make(s) {
                    Ok(seed) => built.push(seed),
                    Err(e) => failed.push(format!("{name} seed: {e}")),
                }
            }
        }
        (built, failed)
    }

    pub fn name(&self) -> &'static str {
        self.name
    }

    /// Build the strategy's data if needed (part of the MIQP's build time).
    pub fn prepare(&mut self, input: &PlanInput<'_>) {
        self.strategy.prepare(input);
    }

    /// The strategy's gear per MPC step (`n` steps, the last held), or `None`
    /// if its plan is not a solution (a fallback or a failure).
    pub fn schedule(&mut self, input: &PlanInput<'_>, n: usize) -> Option<Vec<usize>> {
        let plan = self.strategy.plan(input);
        let usable = matches!(plan.status, SolveStatus::Optimal | SolveStatus::GapReached);
        if !usable || plan.gear.is_empty() {
            return None;
        }
        let last = *plan.gear.last()?;
        Some((0..n).map(|k| *plan.gear.get(k).unwrap_or(&last)).collect())
    }
}

/// The polished gear schedule of incumbent `x` (see the module doc), or `None`
/// when it equals the incumbent's own.
pub fn polish(mp: &MpcProblem, veh: &Vehicle, x: &[f64]) -> Option<Vec<usize>> {
    let l = &mp.layout;
    let pf = veh.power_fit;
    let current = l.gears(x);
    let ratio = |g: usize| veh.ratio(g);
    let mut changed = false;
    let polished: Vec<usize> = (0..l.n)
        .map(|k| {
            let g = current[k];
            let (w, t) = (x[l.w[k]], x[l.t[k]]);
            // Wheel speed and force are the same in every gear: ω' = ω r'/r,
            // T' = T r/r'.
            let cost = |h: usize| {
                let s = ratio(h) / ratio(g);
                pf.eval(w * s, t / s)
            };
            let best = (0..l.n_gears)
                .filter(|&h| l.admissible[k].get(h).copied().unwrap_or(false))
                .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
                .unwrap_or(g);
            // Keep the incumbent's gear on ties (no pointless shifts).
            let best = if cost(best) < cost(g) - 1e-9 { best } else { g };
            changed |= best != g;
            best
        })
        .collect();
    changed.then_some(polished)
}
