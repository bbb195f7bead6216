//! Warm starts, the `pdas` step QPs and the objective convergence test change
//! how fast the SQP gets to an optimum, not which one: each is checked against
//! the plain solve on recorded control cycles. Also the failure mode behind
//! relaxed-nmpc's not-converged cycles, on the recorded cycles that showed it.

use ecoshift_models::recorded::{read, read_dir, RecordedCycle};
use ecoshift_models::strategy::{Plan, SolveStatus, Strategy};
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::qp::QpBackendKind;
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::{repo, scenario, vehicle};

fn instances() -> Vec<RecordedCycle> {
    read_dir(&repo().join("strategies/tests/data/nlp_instances")).unwrap()
}

fn objective(p: &Plan) -> f64 {
    assert_eq!(p.status, SolveStatus::Optimal, "{:?}", p.stats.extra);
    p.stats.objective.unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

fn with_backend(kind: QpBackendKind) -> NmpcSettings {
    let mut s = NmpcSettings::default();
    s.sqp.qp_backend = kind;
    s
}

#[test]
fn pdas_step_qps_reach_the_optimum_clarabel_step_qps_reach() {
    let veh = vehicle("single-speed");
    let mut worst: f64 = 0.0;
    for rec in instances() {
        let input = rec.plan_input(&veh);
        let a = objective(
            &Nmpc::new(
                with_backend(QpBackendKind::Clarabel)
                    .on_paper_loop()
                    .unwrap(),
            )
            .plan(&input),
        );
        let b = objective(
            &Nmpc::new(with_backend(QpBackendKind::Pdas).on_paper_loop().unwrap()).plan(&input),
        );
        assert!(rel(a, b) < 1e-5, "{}: clarabel {a} vs pdas {b}", rec.id);
        worst = worst.max(rel(a, b));
    }
    eprintln!("worst relative objective difference {worst:.2e}");
}

/// Wraps the warm-started strategy and solves every cycle's input cold too.
/// Per cycle: time, and per solve (warm, cold) its objective when it converged
/// and its count of steps regenerating below the cutoff speed.
type Pair = (f64, Option<f64>, Option<f64>, f64, f64);

struct WarmAndCold {
    warm: Nmpc,
    pairs: Vec<Pair>,
}

impl Strategy for WarmAndCold {
    fn plan(&mut self, input: &ecoshift_models::strategy::PlanInput<'_>) -> Plan {
        let p = self.warm.plan(input);
        let cold = Nmpc::default().plan(input);
        let ok = |p: &Plan| {
            p.stats
                .objective
                .filter(|_| p.status == SolveStatus::Optimal)
        };
        let cutoff = |p: &Plan| p.stats.extra.get("cutoff_violation_steps").copied();
        let (vw, vc) = (cutoff(&p).unwrap_or(0.0), cutoff(&cold).unwrap_or(0.0));
        self.pairs
            .push((input.ego.time_s, ok(&p), ok(&cold), vw, vc));
        p
    }
}

/// In the closed loop (one cycle per second behind the recorded lead), each
/// cycle's warm-started solve (primal and multipliers of the previous cycle,
/// shifted by 1 s) reaches the cold solve's optimum wherever both honour the
/// regeneration cutoff. Where they differ, the NLP's iterate-dependent cutoff
/// set (frozen after three iterations) left a slow step out of the cold
/// solve's set: its lower objective books regeneration below the cutoff speed,
/// which the plant does not deliver. A recorded cycle has no previous plan, so
/// the pairs come from the loop itself.
#[test]
fn a_warm_started_solve_equals_the_cold_one() {
    use ecoshift_strategies::mpc::testbed::closed_loop;
    let veh = vehicle("single-speed");
    let sc = scenario("paper-sumo/run-01");
    let mut s = WarmAndCold {
        warm: Nmpc::default(),
        pairs: vec![],
    };
    closed_loop(&veh, &sc, &mut s, 80.0, 1.0);
    let mut agree = 0;
    for &(t, warm, cold, vw, vc) in &s.pairs {
        let Some(w) = warm else {
            panic!("t = {t} s: the warm-started solve did not converge");
        };
        let Some(c) = cold else { continue };
        if vw == 0.0 && vc == 0.0 {
            assert!(rel(w, c) < 1e-5, "t = {t} s: warm {w} vs cold {c}");
            agree += 1;
        } else if rel(w, c) >= 1e-5 {
            assert!(
                vc > 0.0 && c < w,
                "t = {t} s: warm {w} ({vw} cutoff steps) vs cold {c} ({vc})"
            );
        }
    }
    assert!(
        agree >= 60,
        "only {agree} of {} cycles compared",
        s.pairs.len()
    );
}

/// The objective test stops where the step test would, to the objective's
/// tolerance: both settings give the same optimum on every recorded cycle.
#[test]
fn the_objective_test_stops_at_the_step_tests_optimum() {
    let veh = vehicle("single-speed");
    for rec in instances() {
        let input = rec.plan_input(&veh);
        let mut step_only = NmpcSettings::default();
        step_only.sqp.obj_tol = 0.0;
        let a = objective(&Nmpc::new(step_only.on_paper_loop().unwrap()).plan(&input));
        let b = objective(&Nmpc::default().plan(&input));
        assert!(
            rel(a, b) < 1e-5,
            "{}: step test {a} vs objective test {b}",
            rec.id
        );
    }
}

/// The failure mode behind relaxed-nmpc's not-converged cycles (13 % in the
/// reference report): the fixed-schedule re-solve reaches a feasible point
/// (violation ~1e-13) whose KKT residual (4e-5 to 1e-4) sits just above the step
/// test's `kkt_tol` 1e-5 — the accuracy of an interior-point step QP on an
/// objective of 10³ — and the line search then finds no decrease (status
/// LineSearchFailed). These three cycles did that with Clarabel step QPs and
/// the step test alone; with the objective test each converges, with either
/// step-QP backend.
#[test]
fn relaxed_nmpc_converges_where_the_interior_point_steps_stalled() {
    let veh = vehicle("three-speed");
    for id in [
        "paper-sumo-run-01-c0045",
        "cycles-udds-c0713",
        "paper-sumo-run-07-c0097",
    ] {
        let rec = read(&repo().join(format!("benches/instances/{id}.json"))).unwrap();
        for kind in [QpBackendKind::Clarabel, QpBackendKind::Pdas] {
            let mut s = RelaxedNmpcSettings::default();
            s.nmpc.sqp.qp_backend = kind;
            let p = RelaxedNmpc::new(s.on_paper_loop().unwrap()).plan(&rec.plan_input(&veh));
            assert_eq!(
                p.status,
                SolveStatus::Optimal,
                "{id} with {kind:?}: {:?}",
                p.stats.extra
            );
        }
    }
}

/// relaxed-nmpc never plans a shift inside the control period the plant runs.
#[test]
fn relaxed_nmpc_holds_its_gear_over_the_first_control_period() {
    let veh = vehicle("three-speed");
    for rec in instances() {
        let p = RelaxedNmpc::new(RelaxedNmpcSettings::default().on_paper_loop().unwrap())
            .plan(&rec.plan_input(&veh));
        let first: Vec<usize> = p.gear.iter().take(5).copied().collect();
        assert!(
            first.windows(2).all(|w| w[0] == w[1]),
            "{}: {first:?}",
            rec.id
        );
    }
}

/// Cold solves of the recorded cycles start their first step QPs far from the
/// optimum, where the block exchange alone does not settle (before the
/// augmented-Lagrangian stage, the first three to five QPs of a cold cycle went
/// to Clarabel). That stage solves them on the same factorization, certified
/// by the exact working-set solve: at most two QPs in a hundred may still go to
/// Clarabel (2 of 166 when this was written), and every cycle's optimum is the
/// Clarabel-stepped one (the test above).
#[test]
fn the_augmented_lagrangian_stage_replaces_the_interior_point_fallback() {
    let veh = vehicle("single-speed");
    let (mut fallbacks, mut qps) = (0.0, 0.0);
    for rec in instances() {
        let p = Nmpc::new(with_backend(QpBackendKind::Pdas).on_paper_loop().unwrap())
            .plan(&rec.plan_input(&veh));
        fallbacks += p
            .stats
            .extra
            .get("qp_fallbacks")
            .copied()
            .unwrap_or(f64::NAN);
        qps += p.stats.iterations as f64;
    }
    eprintln!("{fallbacks} of {qps} step QPs went to Clarabel");
    assert!(
        fallbacks <= 0.02 * qps,
        "{fallbacks} of {qps} step QPs went to Clarabel"
    );
}

/// The one cycle of `bench nmpc-speed` that relaxed-nmpc did not converge
/// (th55-like run-01, three-speed, t = 452.5 s, crawling at 3.4 m/s), recorded
/// with the three cycles before it so the replay starts warm as in the loop:
/// both fixed-gear candidate SQPs took steps of 1/64 to 1/16 for all 40
/// iterations, the ℓ1 merit rejecting every full step (the Maratos effect).
/// The second-order correction takes the corrected full step instead.
#[test]
fn the_second_order_correction_ends_the_maratos_crawl() {
    let veh = vehicle("three-speed");
    let chain = read_dir(&repo().join("strategies/tests/data/relaxed_th55_452")).unwrap();
    assert_eq!(chain.len(), 4);
    let last = |soc: bool| {
        let mut s = RelaxedNmpcSettings::default();
        s.nmpc.sqp.second_order_correction = soc;
        let mut r = RelaxedNmpc::new(s.on_paper_loop().unwrap());
        let mut plans: Vec<Plan> = chain.iter().map(|c| r.plan(&c.plan_input(&veh))).collect();
        plans.pop().unwrap()
    };
    let without = last(false);
    assert_eq!(
        without.status,
        SolveStatus::NotConverged,
        "the failure mode is gone: {:?}",
        without.stats.extra
    );
    assert_eq!(without.stats.extra["sqp_status"], 1.0, "max iterations");
    let with = last(true);
    assert_eq!(with.status, SolveStatus::Optimal, "{:?}", with.stats.extra);
    assert!(
        with.stats.iterations < 40,
        "{} SQP iterations",
        with.stats.iterations
    );
    let (a, b) = (
        with.stats.objective.unwrap(),
        without.stats.objective.unwrap(),
    );
    assert!(a <= b + 1e-6 * b.abs(), "converged {a} vs crawled {b}");
}

/// The one relaxed-nmpc cycle of `bench all` that still does not converge
/// (th55-like run-02, three-speed, t = 1198.2 s; the data's README says how it
/// stalls), with the three cycles before it. It pins down what the strategy
/// does then: the chain before it converges, and the stalled cycle returns
/// the strategy's own usable fallback plan with status `not-converged` (not a
/// numerical failure, not an unusable plan for the harness to replace). When a
/// change makes it converge, this test says so: update it and the README.
#[test]
fn the_open_low_speed_stall_falls_back_with_its_own_status() {
    let veh = vehicle("three-speed");
    let chain = read_dir(&repo().join("strategies/tests/data/relaxed_th55r2_1198")).unwrap();
    assert_eq!(chain.len(), 4);
    let mut r = RelaxedNmpc::new(RelaxedNmpcSettings::default().on_paper_loop().unwrap());
    let mut plans: Vec<Plan> = chain.iter().map(|c| r.plan(&c.plan_input(&veh))).collect();
    let stalled = plans.pop().unwrap();
    for (p, c) in plans.iter().zip(&chain) {
        assert_eq!(
            p.status,
            SolveStatus::Optimal,
            "{}: {:?}",
            c.id,
            p.stats.extra
        );
    }
    assert_eq!(
        stalled.status,
        SolveStatus::NotConverged,
        "the stall is gone (update this test and its README): {:?}",
        stalled.stats.extra
    );
    assert_eq!(stalled.stats.extra["sqp_status"], 1.0, "max iterations");
    assert_eq!(stalled.stats.extra["fallback"], 1.0);
    let n = stalled.accel_m_s2.len();
    assert!(n > 0 && stalled.gear.len() == n && stalled.friction_brake_n.len() == n);
    assert!(stalled
        .accel_m_s2
        .iter()
        .chain(&stalled.friction_brake_n)
        .all(|v| v.is_finite()));
    assert!(stalled.gear.iter().all(|&g| g < veh.n_gears()));
}
