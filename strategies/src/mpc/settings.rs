//! MPC settings: every choice the paper leaves open, with its default and reason,
//! and the named formulation options.
//!
//! Cost units: the objective is in "kJ-equivalents": `w1 = 1e-3 /J` turns battery
//! energy into kJ, and the other weights are scaled against that (a 1 m terminal
//! miss costs `w0`, 1 m/s² held for 1 s costs `w2`, a 1 m slack for one step
//! costs `w_max`/`w_min`). The paper publishes none of these values.

use super::seeds::SeedSettings;
use super::shifting::ShiftSettings;
use crate::bnb::{BnbSettings, ClarabelOptions};
use crate::error::Error;
use crate::qp::{QpBackendKind, QpOptions};
use crate::settings::{
    non_negative, planning_grid, positive, PlanGrid, Resolved, StrategySettings,
};
use ecoshift_models::grid::{field_in, LoopGrid};
use serde::{Deserialize, Serialize};

/// How the gear disjunction (w = r_g v, T r_g = F_r, max regen) is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BigMRule {
    /// The paper's constants: r_i v_max, w_ub, F_rmax + T_max r_i, T_max r_i −
    /// F_rmin, with v_max, w_ub, F_r bounds taken from the reachable speeds of
    /// this horizon (not generic constants).
    Paper,
    /// The smallest valid constants: when gear j is engaged, w − r_i v =
    /// (r_j − r_i) v and F_r − r_i T = (r_j − r_i) T, so M = max_j |r_j − r_i|
    /// times the reachable speed (or torque) bound. Same feasible set, tighter
    /// relaxation. The default (big-M constants decide the solve time: each is
    /// derived from the tightest valid bound, never a generic large constant).
    Tight,
}

/// How the gear disjunction itself is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GearForm {
    /// The paper: big-M pairs per gear (constants by [`BigMRule`]).
    BigM,
    /// Convex hull (disaggregated): per-gear copies v_i, T_i with
    /// g_i v_lb ≤ v_i ≤ g_i v_ub, g_i T_lo ≤ T_i ≤ g_i T_hi, v = Σ v_i, T = Σ T_i,
    /// w = Σ r_i v_i, F_r = Σ r_i T_i and r_i T_i ≥ m a_reg g_i. The torque
    /// envelope (over the shared λ) keeps its big-M rows.
    Hull,
}

/// The low-speed regeneration cutoff (T ≥ 0 below v_lscp).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CutoffForm {
    /// The paper: its own SOS2 set τ over the 33 breakpoints, T ≥ Σ τ_j L_j with
    /// L_j = 0 at breakpoints ≤ v_lscp and the step's torque floor above.
    Sos2,
    /// The same piecewise-linear bound on the v² set λ (one SOS2 set per step
    /// instead of two; equal at integer-feasible points because both sets
    /// represent the same v on the same breakpoints).
    SharedSos2,
    /// One binary per step: c = 1 allows regeneration and forces v ≥ v_lscp
    /// (exact step function).
    Binary,
}

/// Where the powertrain efficiency η enters P_b; defined beside
/// [`ecoshift_models::efficiency::battery_side_power_w`], which every strategy's
/// bookkeeping of P_b shares.
pub use ecoshift_models::efficiency::EtaPlacement;

/// Which bilinear product the McCormick envelope relaxes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum McCormickForm {
    /// The paper: P_m = w_m T_m over the step's (w, T) box.
    MotorBox,
    /// P_m = v · F_r (equal to w_m T_m in every gear since w_m = r v and
    /// T_m r = F_r) over the step's (v, F_r) box: no gear-dependence in the box.
    SpeedForce,
    /// Piecewise McCormick over the SOS2 speed segments: P_m = Σ_j v_j z_j with
    /// z_j ≈ λ_j F_r (a McCormick envelope per breakpoint, Σ z_j = F_r). Exact at
    /// breakpoints; between two adjacent breakpoints the error is at most
    /// Δv (F_max − F_min) / 4, against (v_max − v_min)(F_max − F_min) / 4 for the box.
    Piecewise,
}

/// Which stop the braking-safe rows ([`super::braking`]) keep possible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BrakeSafeStop {
    /// At the service limits the plan itself is held to (default).
    #[default]
    Service,
    /// At the friction brakes' limits ([`crate::emergency::friction_limits`]):
    /// a stop only a strategy with `emergency_braking` will make, so pair them.
    Friction,
}

impl BrakeSafeStop {
    fn is_service(&self) -> bool {
        *self == BrakeSafeStop::Service
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Formulation {
    pub gear: GearForm,
    pub big_m: BigMRule,
    pub cutoff: CutoffForm,
    pub eta: EtaPlacement,
    pub mccormick: McCormickForm,
}

impl Formulation {
    /// The default: tight big-M gears, the cutoff on the v² set λ, η on the
    /// correct side, McCormick over (v, F_r). Measured against [`Self::paper`] on
    /// recorded full-horizon instances (`examples/miqp_probe.rs`) and in closed loop
    /// (`experiments/realtime.toml`): the root relaxation gap to the incumbent
    /// falls from 1–20 % to 0.1–3 %, the McCormick gap p50 from 47 to 31 kW, and
    /// the three-speed plant energy from 158 to 126 Wh/km (nmpc in gear 2: 131).
    /// Both changes keep the MIQP's integer-feasible set: the shared cutoff
    /// represents the same v on the same breakpoints, and v·F_r equals w_m·T_m in
    /// every gear; only the relaxation changes (and loses a third of its variables).
    pub fn speed_force() -> Self {
        Formulation {
            cutoff: CutoffForm::SharedSos2,
            mccormick: McCormickForm::SpeedForce,
            ..Self::paper()
        }
    }
    /// The paper's structure with tight big-M and η on the correct side: McCormick
    /// over the motor's (w, T) box and the cutoff's own SOS2 set (the default until
    /// the real-time work; named preset `paper-structure`).
    pub fn paper() -> Self {
        Formulation {
            gear: GearForm::BigM,
            big_m: BigMRule::Tight,
            cutoff: CutoffForm::Sos2,
            eta: EtaPlacement::Split,
            mccormick: McCormickForm::MotorBox,
        }
    }
    /// The paper as written, including its P_drv/η for regeneration, its big-M,
    /// its McCormick box over (w, T) and the cutoff's own SOS2 set.
    pub fn paper_literal() -> Self {
        Formulation {
            big_m: BigMRule::Paper,
            eta: EtaPlacement::Paper,
            ..Self::paper()
        }
    }
    /// A short name for results tables, e.g. `tight-m/cutoff-shared/eta-split/mc-vf`.
    pub fn label(&self) -> String {
        let big_m = match (self.gear, self.big_m) {
            (GearForm::Hull, _) => "hull",
            (_, BigMRule::Paper) => "paper-m",
            (_, BigMRule::Tight) => "tight-m",
        };
        let cutoff = match self.cutoff {
            CutoffForm::Sos2 => "cutoff-sos2",
            CutoffForm::SharedSos2 => "cutoff-shared",
            CutoffForm::Binary => "cutoff-binary",
        };
        let eta = match self.eta {
            EtaPlacement::Paper => "eta-paper",
            EtaPlacement::Split => "eta-split",
        };
        let mc = match self.mccormick {
            McCormickForm::MotorBox => "mc-wt",
            McCormickForm::SpeedForce => "mc-vf",
            McCormickForm::Piecewise => "mc-pw",
        };
        format!("{big_m}/{cutoff}/{eta}/{mc}")
    }
}

impl Default for Formulation {
    fn default() -> Self {
        Self::speed_force()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MpcSettings {
    /// Prediction horizon [s]; none (default) = the loop's (paper: 10 s). May
    /// only be shorter ([`crate::settings`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub horizon_s: Option<f64>,
    /// Euler step [s]; none (default) = the loop's prediction step (paper:
    /// 0.2 s). May only be coarser.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Terminal position weight [1/m²] (our choice).
    pub w0: f64,
    /// Battery energy weight [1/J] (our choice: cost in kJ).
    pub w1: f64,
    /// Comfort weight on a² [s³/m²] (our choice).
    pub w2: f64,
    /// Max-spacing slack weight per step [1/m²] (our choice).
    pub w_max: f64,
    /// Min-spacing slack weight per step [1/m²] (our choice: 10x w_max, safety).
    pub w_min: f64,
    /// Optional terminal speed weight (v_N − v_lead,N)² [s²/m²]; 0 = paper
    /// (without it a plan brakes hard in its last seconds; only the first second is applied).
    pub w_terminal_speed: f64,
    /// Price the plan's terminal speed at what its kinetic energy would give
    /// back by regenerative braking (w1 · η · m · v₀ per m/s, linear in v_N):
    /// without it the plan's last seconds regenerate kinetic energy the
    /// objective counts as free (our choice; false = paper).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub terminal_kinetic_value: bool,
    /// Confidence factor on the prediction's σ (our choice: 1, ~84 % one-sided).
    pub beta: f64,
    /// Minimum spacing [m]; none (default) = the loop's (paper: 5). May only be larger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_min_m: Option<f64>,
    /// Maximum spacing [m] (paper: 40).
    pub d_max_m: f64,
    /// Optional speed-dependent growth of d_max: d_max + this · v_lead [s]; 0 = paper.
    pub d_max_headway_s: f64,
    /// Minimum time headway [s]; none (default) = the loop's (paper: 1.5). May only be larger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_min_s: Option<f64>,
    /// Number of equally spaced speed breakpoints from 0 to v_lim (paper: 33).
    pub n_breakpoints: usize,
    /// Optional hard cap on the min-spacing slack [m] (None = paper, always
    /// feasible). With a cap, an unavoidable violation is reported `Infeasible`.
    pub slack_cap_m: Option<f64>,
    /// The lead's assumed hardest braking [m/s²]: set, the plan's executed first
    /// control period keeps the ego able to stop, at its own service limit, d_min
    /// behind where the lead as sensed now would stop at this braking
    /// ([`super::braking`]); None (default, the paper) = no such rows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead_brake_m_s2: Option<f64>,
    /// The ego's stop those rows keep possible; ignored without `lead_brake_m_s2`.
    #[serde(default, skip_serializing_if = "BrakeSafeStop::is_service")]
    pub brake_safe_stop: BrakeSafeStop,
    pub formulation: Formulation,
    /// Branch-and-bound settings (its time limit is replaced per cycle by the
    /// harness's `PlanInput::time_limit_s`).
    pub bnb: BnbSettings,
    pub clarabel: ClarabelOptions,
    /// Which QP solver solves the relaxations: `clarabel` (default; its options
    /// are `clarabel`) or `osqp` (options in `qp`; bounds made safe by
    /// `qp::bound`).
    pub relaxation_backend: QpBackendKind,
    /// Options of a non-Clarabel relaxation backend (tolerance preset, iterations).
    pub qp: QpOptions,
    /// Start a dive from the previous plan's gear schedule shifted by `shift_s`.
    pub warm_start: bool,
    /// Start a dive from every constant-gear schedule.
    pub fixed_gear_starts: bool,
    /// With a previous plan to warm-start from, still dive from every constant
    /// gear (true) or only from the engaged one (false, the default: each dive is a
    /// relaxation or two, ~40 ms each on the full horizon, and the shifted previous
    /// schedule is almost always the better start).
    pub fixed_gear_starts_when_warm: bool,
    /// Shift penalty and minimum dwell ([`super::shifting`]); default none (paper).
    #[serde(default)]
    pub gear_change: ShiftSettings,
    /// Incumbent seeds of `miqp` ([`super::seeds`]): the `dp-mpc` paper-fit gear
    /// schedule and per-step gear polishing; ignored by `enum`.
    #[serde(default)]
    pub seeds: SeedSettings,
}

impl Default for MpcSettings {
    fn default() -> Self {
        // Grid and spacing are the loop's unless overridden (`crate::settings`).
        MpcSettings {
            horizon_s: None,
            dt_s: None,
            w0: 0.05,
            w1: 1e-3,
            w2: 0.5,
            w_max: 1.0,
            w_min: 10.0,
            w_terminal_speed: 0.0,
            terminal_kinetic_value: false,
            beta: 1.0,
            d_min_m: None,
            d_max_m: 40.0,
            d_max_headway_s: 0.0,
            h_min_s: None,
            n_breakpoints: 33,
            slack_cap_m: None,
            lead_brake_m_s2: None,
            brake_safe_stop: BrakeSafeStop::Service,
            formulation: Formulation::default(),
            bnb: BnbSettings::default(),
            clarabel: ClarabelOptions::default(),
            relaxation_backend: QpBackendKind::Clarabel,
            qp: QpOptions::default(),
            warm_start: true,
            fixed_gear_starts: true,
            fixed_gear_starts_when_warm: false,
            gear_change: ShiftSettings::default(),
            seeds: SeedSettings::default(),
        }
    }
}

impl MpcSettings {
    /// The plan grid and spacing on loop `g`; `prefix` is where these settings
    /// sit in the strategy's table (for errors).
    pub fn plan_grid_in(&self, g: &LoopGrid, prefix: &str) -> Result<PlanGrid, Error> {
        let grid = planning_grid(
            g,
            prefix,
            [("horizon_s", self.horizon_s), ("dt_s", self.dt_s)],
            [self.d_min_m, self.h_min_s],
        )?;
        let (p, at) = (grid.plan, |f| field_in(prefix, f));
        positive(&at("horizon_s"), p.horizon_s)?;
        positive(&at("dt_s"), p.dt_s)?;
        non_negative(&at("d_min_m"), grid.spacing.d_min_m)?;
        non_negative(&at("h_min_s"), grid.spacing.h_min_s)?;
        let n = p.horizon_s / p.dt_s;
        if (n - n.round()).abs() > 1e-6 || n.round() < 1.0 {
            return Err(Error::setting(
                at("horizon_s"),
                format!(
                    "{} is not a whole number of dt_s = {} steps",
                    p.horizon_s, p.dt_s
                ),
            ));
        }
        Ok(grid)
    }

    /// Check every value but the grid's (which [`Self::plan_grid_in`] checks);
    /// the error names the field.
    pub fn validate(&self) -> Result<(), Error> {
        let (pos, nonneg) = (positive, non_negative);
        nonneg("w0", self.w0)?;
        pos("w1", self.w1)?;
        nonneg("w2", self.w2)?;
        pos("w_max", self.w_max)?;
        pos("w_min", self.w_min)?;
        nonneg("w_terminal_speed", self.w_terminal_speed)?;
        nonneg("beta", self.beta)?;
        pos("d_max_m", self.d_max_m)?;
        nonneg("d_max_headway_s", self.d_max_headway_s)?;
        if self.n_breakpoints < 2 {
            return Err(Error::setting("n_breakpoints", "expected at least 2"));
        }
        if let Some(c) = self.slack_cap_m {
            nonneg("slack_cap_m", c)?;
        }
        if let Some(b) = self.lead_brake_m_s2 {
            pos("lead_brake_m_s2", b)?;
        }
        nonneg("bnb.rel_gap", self.bnb.rel_gap)?;
        self.gear_change.validate()
    }

    pub fn builder() -> MpcSettingsBuilder {
        MpcSettingsBuilder(MpcSettings::default())
    }
}

/// Validated construction:
/// `MpcSettings::builder().w1(2e-3).horizon_s(6.0).build()?` (on the paper's
/// loop) or `.build_on(&grid)?`.
pub struct MpcSettingsBuilder(MpcSettings);

macro_rules! setters {
    (overrides: $($o:ident),*; values: $($f:ident: $t:ty),*) => {
        impl MpcSettingsBuilder {
            $(pub fn $o(mut self, v: f64) -> Self { self.0.$o = Some(v); self })*
            $(pub fn $f(mut self, v: $t) -> Self { self.0.$f = v; self })*
            /// Resolved on the paper's loop ([`LoopGrid::PAPER`]).
            pub fn build(self) -> Result<Resolved<MpcSettings>, Error> {
                self.build_on(&LoopGrid::PAPER)
            }
            pub fn build_on(self, g: &LoopGrid) -> Result<Resolved<MpcSettings>, Error> {
                crate::settings::resolve(self.0, g)
            }
        }
    };
}
setters!(overrides: horizon_s, dt_s, d_min_m, h_min_s;
    values: w0: f64, w1: f64, w2: f64, w_max: f64, w_min: f64,
    w_terminal_speed: f64, terminal_kinetic_value: bool, beta: f64, d_max_m: f64, d_max_headway_s: f64,
    n_breakpoints: usize, slack_cap_m: Option<f64>, lead_brake_m_s2: Option<f64>,
    brake_safe_stop: BrakeSafeStop,
    formulation: Formulation,
    bnb: BnbSettings, clarabel: ClarabelOptions, relaxation_backend: QpBackendKind,
    qp: QpOptions, warm_start: bool, fixed_gear_starts: bool, fixed_gear_starts_when_warm: bool,
    gear_change: ShiftSettings, seeds: SeedSettings);

/// MPC settings resolved on a loop (or a part of a larger strategy's, e.g.
/// `nmpc`'s `mpc` table): what the builder and the solvers take.
pub type MpcOn<'a> = Resolved<&'a MpcSettings>;

impl StrategySettings for MpcSettings {
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        self.plan_grid_in(g, "")
    }
    fn validate_on(&self, _: &PlanGrid) -> Result<(), Error> {
        self.validate()
    }
}
