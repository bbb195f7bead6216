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

/// A committed vehicle with one number changed, as a sweep point does it
/// (e.g. the paper experiment's `three-speed@eta=0.93`:
/// `vehicle_variant("three-speed", "transmission.efficiency", 0.93)`).
pub fn vehicle_variant(name: &str, field: &str, value: f64) -> Vehicle {
    use ecoshift_models::vehicle_override::{load_with_overrides, FieldOverride};
    let path = repo().join(format!("vehicles/{name}.toml"));
    let o = [FieldOverride {
        field: field.to_owned(),
        value: toml::Value::Float(value),
    }];
    load_with_overrides(&path, &o).unwrap_or_else(|e| panic!("{e}"))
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

/// min ½(x0² + x1² + x2²) − x0 − 2 x1  s.t. x0 + x1 + x2 = `sum`, x0 − x1 ≤ 0.2,
/// 0 ≤ x ≤ 1: the QP backends' small problem (feasible for `sum` ≤ 2.2, e.g. 1,
/// with optimum (0, 1, 0), −1.5; infeasible for `sum` = 5).
pub fn small_qp(sum: f64) -> ecoshift_strategies::qp::QpData {
    ecoshift_strategies::qp::QpData {
        n: 3,
        p: vec![(0, 0, 1.0), (1, 1, 1.0), (2, 2, 1.0)],
        q: vec![-1.0, -2.0, 0.0],
        a: vec![
            (0, 0, 1.0),
            (0, 1, 1.0),
            (0, 2, 1.0),
            (1, 0, 1.0),
            (1, 1, -1.0),
            (2, 0, 1.0),
            (3, 1, 1.0),
            (4, 2, 1.0),
        ],
        l: vec![sum, f64::NEG_INFINITY, 0.0, 0.0, 0.0],
        u: vec![sum, 0.2, 1.0, 1.0, 1.0],
    }
}

/// Every way to satisfy every SOS set of `p` (SOS1: one member; SOS2: one
/// adjacent pair), as lists of members forced to zero: what brute-force
/// enumeration over a small problem's set choices solves.
pub fn sos_choices(p: &ecoshift_strategies::milp::Problem) -> Vec<Vec<usize>> {
    use ecoshift_strategies::milp::SosKind;
    let mut out: Vec<Vec<usize>> = vec![vec![]];
    for s in &p.sets {
        let n = s.vars.len();
        let keeps: Vec<Vec<usize>> = match s.kind {
            SosKind::Sos1 => (0..n).map(|i| vec![i]).collect(),
            SosKind::Sos2 => (0..n.saturating_sub(1)).map(|i| vec![i, i + 1]).collect(),
        };
        let mut next = vec![];
        for base in &out {
            for keep in &keeps {
                let mut z = base.clone();
                z.extend((0..n).filter(|i| !keep.contains(i)).map(|i| s.vars[i]));
                next.push(z);
            }
        }
        out = next;
    }
    out
}

/// min (x−2)² + (y−2)²  s.t. x² + y² ≤ r, −10 ≤ x, y ≤ 10: the NLP solvers'
/// small problem (r = 1: optimum (1/√2, 1/√2); r < 0: infeasible). `poison`
/// makes its constraint `"nan"` or `"panic"` (fault handling).
pub struct Circle {
    pub r: f64,
    pub poison: Option<&'static str>,
}

impl Circle {
    /// r = 1, no poison.
    pub fn unit() -> Circle {
        Circle {
            r: 1.0,
            poison: None,
        }
    }
}

impl ecoshift_strategies::nmpc::sqp::Nlp for Circle {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        1
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-10.0; 2], vec![10.0; 2])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![f64::NEG_INFINITY], vec![self.r])
    }
    fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
        (&[(0, 0, 2.0), (1, 1, 2.0)], &[-4.0, -4.0], 8.0)
    }
    fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
        c[0] = x[0] * x[0] + x[1] * x[1];
        match self.poison {
            Some("nan") => c[0] = f64::NAN,
            Some("panic") => panic!("injected"),
            _ => {}
        }
        jac.push((0, 0, 2.0 * x[0]));
        jac.push((0, 1, 2.0 * x[1]));
    }
    fn hessian(&self, _x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>) {
        h.push((0, 0, 2.0 * y[0]));
        h.push((1, 1, 2.0 * y[0]));
    }
    fn jacobian_structure(&self, _x: &[f64]) -> Vec<(usize, usize)> {
        vec![(0, 0), (0, 1)]
    }
}

/// Adds to `p` the `k`-th gear-like choice of the branch-and-bound tests: a
/// continuous x_k in [−2, 2] and three binaries g_k that sum to 1, as an SOS1
/// set (weights 1, 2, 3). Returns (x_k, g_k); the caller ties them (a cap row).
pub fn add_gear_choice(
    p: &mut ecoshift_strategies::milp::Problem,
    k: usize,
) -> (usize, Vec<usize>) {
    use ecoshift_strategies::milp::{SosKind, SosSet, VarKind};
    let x = p.add_var(format!("x{k}"), -2.0, 2.0, VarKind::Continuous);
    let g: Vec<usize> = (0..3)
        .map(|i| p.add_var(format!("g{k}_{i}"), 0.0, 1.0, VarKind::Integer))
        .collect();
    p.add_row(
        format!("sum{k}"),
        g.iter().map(|&j| (j, 1.0)).collect(),
        1.0,
        1.0,
    );
    p.sets.push(SosSet {
        name: format!("gear{k}"),
        kind: SosKind::Sos1,
        vars: g.clone(),
        weights: vec![1.0, 2.0, 3.0],
    });
    (x, g)
}

/// The plan input at t = 0 with the ego at 0 m, `speed_m_s`, at rest in
/// acceleration, SOC 0.6, in gear 0, no signals, within `time_limit_s`.
pub fn start_input<'a>(
    vehicle: &'a Vehicle,
    lead: &'a ecoshift_models::prediction::LeadPrediction,
    speed_m_s: f64,
    time_limit_s: f64,
) -> PlanInput<'a> {
    PlanInput {
        ego: ecoshift_models::plant::EgoState {
            time_s: 0.0,
            pos_m: 0.0,
            speed_m_s,
            accel_m_s2: 0.0,
            soc: 0.6,
            gear: 0,
        },
        lead,
        vehicle,
        signals: &[],
        time_limit_s,
        oracle: None,
    }
}
