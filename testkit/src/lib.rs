//! Fixtures shared by the strategies' integration tests and examples and by the
//! workspace tests (`tests/`), so a fixture is written once there. `models` and
//! `prediction` cannot use it (it depends on `strategies`) and keep their own.
//!
//! * [`repo`], [`vehicle`], [`scenario`]: the committed inputs.
//! * [`Situation`]: the standard control cycle of the tests: the ego a given
//!   gap behind a scenario's lead at its speed, with a constant-speed prediction
//!   of the lead from its true state (σ = 0) on the paper's grid.
//! * [`synthetic_scenario`]: a scenario around a given lead trajectory, for
//!   closed loops on traffic made up by the test.
//! * [`concave_pull`]: the small SOS2 instance whose optimum is known by hand.
//!
//! A dev-dependency of `ecoshift-strategies` although it depends on it: Cargo
//! links integration tests, benches and examples against the one library, so
//! the types agree (unit tests inside the library cannot use it).

use ecoshift_models::grid::LoopGrid;
use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::scenario::{manifest::load_scenario, EgoStart, Scenario, Trajectory};
use ecoshift_models::strategy::PlanInput;
use ecoshift_models::Vehicle;
use ecoshift_strategies::milp::{Problem, SosKind, SosSet, VarKind};
use ecoshift_strategies::mpc::testbed::constant_speed_prediction;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// The repository root (vehicles/, scenarios/, experiments/, data/).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A committed vehicle by name (`vehicles/<name>.toml`).
pub fn vehicle(name: &str) -> Vehicle {
    let path = repo().join(format!("vehicles/{name}.toml"));
    Vehicle::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A committed scenario by id (`scenarios/<suite>/<run>/manifest.toml`).
pub fn scenario(id: &str) -> Scenario {
    let path = repo().join(format!("scenarios/{id}/manifest.toml"));
    load_scenario(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A scenario whose only vehicle is `lead` (positions of its rear bumper), the
/// ego starting `gap0_m` behind the lead's start at `v0_m_s`, ending at
/// `duration_s`; no signals, no connected vehicles, V2X range 500 m.
pub fn synthetic_scenario(
    id: &str,
    lead: Trajectory,
    v0_m_s: f64,
    gap0_m: f64,
    duration_s: f64,
) -> Scenario {
    let start = lead.pos.first().copied().unwrap_or(0.0);
    let mut vehicles = BTreeMap::new();
    vehicles.insert("lead".to_string(), lead.clone());
    Scenario {
        id: id.into(),
        suite: id.split('/').next().unwrap_or(id).into(),
        source: PathBuf::new(),
        lead_id: "lead".into(),
        lead,
        lead_length_m: 0.0,
        vehicles,
        connected: BTreeSet::new(),
        signals: vec![],
        ego_start: EgoStart {
            time_s: 0.0,
            pos_m: start - gap0_m,
            speed_m_s: v0_m_s,
        },
        end_time_s: duration_s,
        v2x_range_m: 500.0,
        seed: None,
        provenance: BTreeMap::new(),
        perturbations: Default::default(),
    }
}

/// One control cycle's state and prediction, owned, so a test can borrow a
/// [`PlanInput`] from it.
#[derive(Debug, Clone)]
pub struct Situation {
    pub ego: EgoState,
    pub lead: LeadPrediction,
}

impl Situation {
    /// The ego `gap_m` behind `sc`'s lead at `t`, at the lead's speed, in `gear`
    /// (0-based), SOC 0.8, the lead predicted at constant speed from its truth.
    pub fn behind_lead(sc: &Scenario, t: f64, gap_m: f64, gear: usize) -> Self {
        let (lp, lv) = sc.lead.at(t);
        let grid = LoopGrid::PAPER.prediction;
        Situation {
            ego: EgoState {
                time_s: t,
                pos_m: lp - gap_m,
                speed_m_s: lv,
                accel_m_s2: 0.0,
                soc: 0.8,
                gear,
            },
            lead: constant_speed_prediction(sc, t, grid.horizon_s, grid.dt_s),
        }
    }

    /// The strategy's input for this situation: no signals, no oracle.
    pub fn input<'a>(&'a self, vehicle: &'a Vehicle, time_limit_s: f64) -> PlanInput<'a> {
        PlanInput {
            ego: self.ego,
            lead: &self.lead,
            vehicle,
            signals: &[],
            time_limit_s,
            oracle: None,
        }
    }
}

/// An SOS2 instance: v = 1.5 on breakpoints 0..=3, cost −q + 0.1 v² with
/// q = Σ λ_j b_j²; the concave pull of −q would like non-adjacent λ, SOS2 forbids
/// it, so the optimum is λ on {1, 2}: −2.5 + 0.225 (by hand).
pub fn concave_pull() -> Problem {
    let mut p = Problem::new("sos2-pull");
    let v = p.add_var("v".into(), 1.5, 1.5, VarKind::Continuous);
    let q = p.add_var("q".into(), 0.0, 100.0, VarKind::Continuous);
    let bp = [0.0, 1.0, 2.0, 3.0];
    let lam: Vec<usize> = (0..4)
        .map(|j| p.add_var(format!("l{j}"), 0.0, 1.0, VarKind::Continuous))
        .collect();
    p.add_row(
        "sum".into(),
        lam.iter().map(|&l| (l, 1.0)).collect(),
        1.0,
        1.0,
    );
    let mut r: Vec<(usize, f64)> = lam.iter().zip(bp).map(|(&l, b)| (l, b)).collect();
    r.push((v, -1.0));
    p.add_row("v".into(), r, 0.0, 0.0);
    let mut r: Vec<(usize, f64)> = lam.iter().zip(bp).map(|(&l, b)| (l, b * b)).collect();
    r.push((q, -1.0));
    p.add_row("q".into(), r, 0.0, 0.0);
    p.c[q] = -1.0;
    p.add_quad(v, v, 0.1);
    p.sets.push(SosSet {
        name: "lam".into(),
        kind: SosKind::Sos2,
        vars: lam,
        weights: bp.to_vec(),
    });
    p
}
