//! Evaluation of lead predictors: RMSE of the predicted lead position and speed
//! at horizons 1..10 s, and the empirical coverage of +-beta sigma, per
//! predictor, per suite, per connected-vehicle share.
//!
//! Protocol (stated, so numbers can be compared):
//! * The ego is not controlled here. It follows a reference built from the true
//!   lead: ego(t) = lead(t - `headway_s`) - `standstill_m` (1.5 s time headway,
//!   the paper's h_min, plus 5 m, its d_min), for every suite alike (SUMO runs
//!   drop the ego's own trace when the ego takes its place).
//! * Each predictor is fresh per scenario and per share, called every `cycle_s`
//!   (1 s) with `observe(scenario, t, ego)` — measurements up to t only — from the
//!   ego's start time; prediction times whose horizon reaches past the run's end
//!   are not scored.
//! * Connected share s: of the scenario's vehicles other than the lead (the lead
//!   is always sensed on board), round(s N) are connected, chosen by a seeded
//!   shuffle (SplitMix64 seeded from `seed`, the scenario id and the share), so
//!   the subsets are nested neither across shares nor random across runs of the
//!   evaluation: the same seed gives the same table.
//! * Coverage at horizon h: the fraction of predictions whose true lead position
//!   lies within `beta` sigma of the predicted one. beta defaults to 1.0 (the
//!   value the MPC's spacing constraint uses in our strategies' default config).

use crate::baseline::{ConstantAcceleration, ConstantSpeed, Oracle};
use crate::config::PwConfig;
use crate::ukf_pw::UkfPw;
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::prediction::Predictor;
use ecoshift_models::scenario::observe::observe;
use ecoshift_models::scenario::Scenario;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// A predictor the evaluation can also ask for fault counters.
pub trait EvalPredictor: Predictor {
    fn counters(&self) -> Vec<(&'static str, u64)> {
        vec![]
    }
}
impl EvalPredictor for ConstantSpeed {}
impl EvalPredictor for ConstantAcceleration {}
impl EvalPredictor for Oracle {}
impl EvalPredictor for crate::CfRollout {}
impl EvalPredictor for UkfPw {
    fn counters(&self) -> Vec<(&'static str, u64)> {
        UkfPw::counters(self).pairs()
    }
}

/// A named predictor factory (one fresh predictor per scenario and share).
pub struct PredictorSpec {
    pub name: String,
    pub make: Box<dyn Fn() -> Box<dyn EvalPredictor> + Send + Sync>,
}

/// `ukf-pw` with `cfg`, `constant-speed`, `constant-acceleration` and `cf-rollout`.
pub fn default_predictors(cfg: &PwConfig) -> Vec<PredictorSpec> {
    let c = cfg.clone();
    vec![
        PredictorSpec {
            name: "ukf-pw".into(),
            make: Box::new(move || Box::new(UkfPw::new(c.clone()))),
        },
        PredictorSpec {
            name: "constant-speed".into(),
            make: Box::new(|| Box::new(ConstantSpeed::default())),
        },
        PredictorSpec {
            name: "constant-acceleration".into(),
            make: Box::new(|| Box::new(ConstantAcceleration::default())),
        },
        PredictorSpec {
            name: "cf-rollout".into(),
            make: Box::new(|| Box::new(crate::CfRollout::default())),
        },
    ]
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalSettings {
    pub horizon_s: f64,
    /// Output grid of each prediction (the MPC's 0.2 s).
    pub dt_s: f64,
    /// Horizons scored [s].
    pub horizons_s: Vec<f64>,
    pub beta: f64,
    pub cycle_s: f64,
    pub headway_s: f64,
    pub standstill_m: f64,
}

impl Default for EvalSettings {
    fn default() -> Self {
        // Scored on the loop's prediction grid and period, with the reference
        // ego at the spacing limits (all the paper's values).
        let g = LoopGrid::PAPER;
        EvalSettings {
            horizon_s: g.prediction.horizon_s,
            dt_s: g.prediction.dt_s,
            horizons_s: (1..=10).map(f64::from).collect(),
            beta: 1.0,
            cycle_s: g.control_period_s,
            headway_s: g.spacing.h_min_s,
            standstill_m: g.spacing.d_min_m,
        }
    }
}

/// One (suite, predictor, share, horizon) cell of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalRow {
    pub suite: String,
    pub predictor: String,
    pub cv_share: f64,
    pub horizon_s: f64,
    /// Predictions scored.
    pub n: usize,
    pub rmse_pos_m: f64,
    pub rmse_speed_m_s: f64,
    pub mean_sigma_m: f64,
    /// Fraction with |error| <= beta sigma.
    pub coverage: f64,
}

/// Fault counters summed over a suite, per predictor and share.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CounterRow {
    pub suite: String,
    pub predictor: String,
    pub cv_share: f64,
    pub name: String,
    pub value: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalTable {
    pub settings: EvalSettings,
    pub seed: u64,
    pub scenarios: Vec<String>,
    pub rows: Vec<EvalRow>,
    pub counters: Vec<CounterRow>,
}

pub use ecoshift_models::rng::SplitMix64;

fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A copy of `sc` whose connected vehicles are round(share N) of its vehicles
/// other than the lead, chosen by a Fisher–Yates shuffle seeded from `seed`.
pub fn with_cv_share(sc: &Scenario, share: f64, seed: u64) -> Scenario {
    let mut ids: Vec<&String> = sc.vehicles.keys().filter(|k| **k != sc.lead_id).collect();
    let mut rng = SplitMix64(seed ^ fnv1a(&sc.id) ^ (share * 1e6).round() as u64);
    for i in (1..ids.len()).rev() {
        ids.swap(i, rng.below(i + 1));
    }
    let k = (share.clamp(0.0, 1.0) * ids.len() as f64).round() as usize;
    let mut out = sc.clone();
    out.connected = ids[..k].iter().map(|s| (*s).clone()).collect();
    out
}

#[derive(Default, Clone)]
struct Acc {
    n: usize,
    se_pos: f64,
    se_speed: f64,
    sigma: f64,
    covered: usize,
}

/// [`evaluate_with`] with [`EvalSettings::default`].
pub fn evaluate(
    scenarios: &[Scenario],
    predictors: &[PredictorSpec],
    cv_shares: &[f64],
    seed: u64,
) -> EvalTable {
    evaluate_with(
        scenarios,
        predictors,
        cv_shares,
        seed,
        &EvalSettings::default(),
    )
}

pub fn evaluate_with(
    scenarios: &[Scenario],
    predictors: &[PredictorSpec],
    cv_shares: &[f64],
    seed: u64,
    set: &EvalSettings,
) -> EvalTable {
    // (suite, predictor index, share index) -> per-horizon accumulators.
    let mut acc: BTreeMap<(String, usize, usize), Vec<Acc>> = BTreeMap::new();
    let mut counters: BTreeMap<(String, usize, usize), BTreeMap<&'static str, u64>> =
        BTreeMap::new();
    for sc in scenarios {
        for (si, &share) in cv_shares.iter().enumerate() {
            let scs = with_cv_share(sc, share, seed);
            for (pi, spec) in predictors.iter().enumerate() {
                let key = (sc.suite.clone(), pi, si);
                let a = acc
                    .entry(key.clone())
                    .or_insert_with(|| vec![Acc::default(); set.horizons_s.len()]);
                let mut p = (spec.make)();
                run_one(&scs, p.as_mut(), set, a);
                let c = counters.entry(key).or_default();
                for (name, v) in p.counters() {
                    *c.entry(name).or_default() += v;
                }
            }
        }
    }
    let mut rows = Vec::new();
    for ((suite, pi, si), accs) in &acc {
        for (a, &h) in accs.iter().zip(&set.horizons_s) {
            let n = a.n.max(1) as f64;
            rows.push(EvalRow {
                suite: suite.clone(),
                predictor: predictors[*pi].name.clone(),
                cv_share: cv_shares[*si],
                horizon_s: h,
                n: a.n,
                rmse_pos_m: (a.se_pos / n).sqrt(),
                rmse_speed_m_s: (a.se_speed / n).sqrt(),
                mean_sigma_m: a.sigma / n,
                coverage: a.covered as f64 / n,
            });
        }
    }
    let counters = counters
        .into_iter()
        .flat_map(|((suite, pi, si), c)| {
            let name = predictors[pi].name.clone();
            c.into_iter().map(move |(k, v)| CounterRow {
                suite: suite.clone(),
                predictor: name.clone(),
                cv_share: cv_shares[si],
                name: k.to_owned(),
                value: v,
            })
        })
        .collect();
    EvalTable {
        settings: set.clone(),
        seed,
        scenarios: scenarios.iter().map(|s| s.id.clone()).collect(),
        rows,
        counters,
    }
}

/// The reference ego state at time t (see the module docs).
pub fn ego_reference(sc: &Scenario, t: f64, set: &EvalSettings) -> (f64, f64) {
    let (p, v) = sc.lead.at(t - set.headway_s);
    (p - set.standstill_m, v)
}

fn run_one<P: Predictor + ?Sized>(sc: &Scenario, p: &mut P, set: &EvalSettings, acc: &mut [Acc]) {
    let t_start = sc.ego_start.time_s.max(sc.lead.start_time());
    let mut k = 0usize;
    loop {
        let t = t_start + k as f64 * set.cycle_s;
        if t > sc.end_time_s + 1e-9 {
            break;
        }
        k += 1;
        let (ep, ev) = ego_reference(sc, t, set);
        let obs = observe(sc, t, ep, ev);
        let pred = p.predict(&obs, set.horizon_s, set.dt_s);
        if t + set.horizon_s > sc.end_time_s + 1e-9 {
            continue;
        }
        for (a, &h) in acc.iter_mut().zip(&set.horizons_s) {
            let (pp, pv, ps) = pred.at(t + h);
            let (tp, tv) = sc.lead.at(t + h);
            let e = pp - tp;
            a.n += 1;
            a.se_pos += e * e;
            a.se_speed += (pv - tv).powi(2);
            a.sigma += ps;
            if e.abs() <= set.beta * ps {
                a.covered += 1;
            }
        }
    }
}

/// RMSE of the predicted lead at one horizon, pooled over `scenarios` as they
/// are (their own connected vehicles: what a closed-loop run on them sees, no
/// share redrawn), one fresh predictor from `make` per scenario, by the protocol
/// above (the reference ego, a prediction every `cycle_s`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HorizonRmse {
    pub horizon_s: f64,
    pub n: usize,
    pub rmse_pos_m: f64,
    pub rmse_speed_m_s: f64,
}

pub fn rmse_at(
    scenarios: &[&Scenario],
    make: &dyn Fn(&Scenario) -> Box<dyn Predictor>,
    horizon_s: f64,
    set: &EvalSettings,
) -> HorizonRmse {
    let one = EvalSettings {
        horizons_s: vec![horizon_s],
        ..set.clone()
    };
    let mut acc = [Acc::default()];
    for sc in scenarios {
        let mut p = make(sc);
        run_one(sc, p.as_mut(), &one, &mut acc);
    }
    let n = acc[0].n.max(1) as f64;
    HorizonRmse {
        horizon_s,
        n: acc[0].n,
        rmse_pos_m: (acc[0].se_pos / n).sqrt(),
        rmse_speed_m_s: (acc[0].se_speed / n).sqrt(),
    }
}

impl EvalTable {
    fn suites(&self) -> Vec<String> {
        let mut s: Vec<String> = self.rows.iter().map(|r| r.suite.clone()).collect();
        s.dedup();
        s
    }

    /// Markdown: per suite, position RMSE, speed RMSE, and coverage/mean sigma
    /// tables (rows: predictor x share; columns: horizons).
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        let hs = &self.settings.horizons_s;
        let head = |out: &mut String, what: &str| {
            let _ = write!(out, "| predictor | CV share | {what} |");
            for h in hs {
                let _ = write!(out, " {h} s |");
            }
            out.push_str("\n|---|---|---|");
            out.push_str(&"---:|".repeat(hs.len()));
            out.push('\n');
        };
        for suite in self.suites() {
            let rows: Vec<&EvalRow> = self.rows.iter().filter(|r| r.suite == suite).collect();
            let n = rows.first().map_or(0, |r| r.n);
            let _ = writeln!(
                out,
                "### {suite}\n\n{} scenario(s), {n} predictions per cell, beta = {}, seed {}\n",
                self.scenarios
                    .iter()
                    .filter(|s| s.split('/').next() == Some(&suite))
                    .count(),
                self.settings.beta,
                self.seed
            );
            let mut groups: Vec<(String, f64)> = Vec::new();
            for r in &rows {
                if !groups
                    .iter()
                    .any(|g| g.0 == r.predictor && g.1 == r.cv_share)
                {
                    groups.push((r.predictor.clone(), r.cv_share));
                }
            }
            type Get = fn(&EvalRow) -> String;
            let tables: [(&str, Get); 4] = [
                ("RMSE position [m]", |r| format!("{:.2}", r.rmse_pos_m)),
                ("RMSE speed [m/s]", |r| format!("{:.2}", r.rmse_speed_m_s)),
                ("coverage of ±βσ", |r| format!("{:.2}", r.coverage)),
                ("mean σ [m]", |r| format!("{:.2}", r.mean_sigma_m)),
            ];
            for (what, get) in tables {
                head(&mut out, what);
                for (pred, share) in &groups {
                    let _ = write!(out, "| {pred} | {:.0} % | |", share * 100.0);
                    for h in hs {
                        let cell = rows
                            .iter()
                            .find(|r| {
                                &r.predictor == pred && r.cv_share == *share && r.horizon_s == *h
                            })
                            .map_or("–".to_string(), |r| get(r));
                        let _ = write!(out, " {cell} |");
                    }
                    out.push('\n');
                }
                out.push('\n');
            }
            let faults: Vec<&CounterRow> = self
                .counters
                .iter()
                .filter(|c| c.suite == suite && c.value > 0)
                .collect();
            if !faults.is_empty() {
                out.push_str("Filter counters (summed over the suite):\n\n");
                for c in faults {
                    let _ = writeln!(
                        out,
                        "- {} @ {:.0} %: {} = {}",
                        c.predictor,
                        c.cv_share * 100.0,
                        c.name,
                        c.value
                    );
                }
                out.push('\n');
            }
        }
        out
    }
}
