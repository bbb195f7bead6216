//! The MPC problem solved by `miqp`: a short-horizon instance against brute-force
//! enumeration, integral gears, and bad input ending in clear statuses.

use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::strategy::{PlanInput, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::bnb::{ClarabelBackend, ClarabelOptions, RelaxStatus, RelaxationBackend};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::solve::{solve_cycle, solve_once};
use ecoshift_strategies::mpc::{build, BigMRule, GearForm, MpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::{Path, PathBuf};

fn vehicle(name: &str) -> Vehicle {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    Vehicle::load(&root.join(Path::new("vehicles")).join(name)).unwrap()
}

fn lead(t0: f64, p0: f64, v: f64, n: usize) -> LeadPrediction {
    LeadPrediction {
        t0_s: t0,
        dt_s: 0.1,
        pos_m: (0..=n).map(|k| p0 + v * 0.1 * k as f64).collect(),
        speed_m_s: vec![v; n + 1],
        sigma_pos_m: (0..=n).map(|k| 0.05 * k as f64).collect(),
        source: "test".into(),
    }
}

fn ego(v: f64, a: f64, gear: usize) -> EgoState {
    EgoState {
        time_s: 3.0,
        pos_m: 100.0,
        speed_m_s: v,
        accel_m_s2: a,
        soc: 0.7,
        gear,
    }
}

fn input<'a>(e: EgoState, l: &'a LeadPrediction, veh: &'a Vehicle, tl: f64) -> PlanInput<'a> {
    PlanInput {
        ego: e,
        lead: l,
        vehicle: veh,
        signals: &[],
        time_limit_s: tl,
        oracle: None,
    }
}

#[test]
fn short_horizon_optimum_matches_enumeration() {
    let veh = vehicle("three-speed.toml");
    let l = lead(3.0, 140.0, 11.0, 20);
    let s = MpcSettings::builder().horizon_s(0.6).build().unwrap();
    let inp = input(ego(10.5, 0.3, 1), &l, &veh, 30.0);
    let mp = build(&inp, s.as_ref()).unwrap();
    let p = &mp.problem;
    let all = ecoshift_testkit::sos_choices(p);
    assert!(
        all.len() >= 27,
        "expected the 27 gear schedules at least, got {}",
        all.len()
    );
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let mut best = f64::INFINITY;
    for z in &all {
        let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
        let mut ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
        for &j in z {
            ub[j] = 0.0;
        }
        let r = be.solve(&lb, &ub, 10.0);
        if r.status == RelaxStatus::Solved {
            best = best.min(r.objective);
        }
    }
    // Every gear formulation describes the same feasible set: same optimum.
    for (gear, big_m) in [
        (GearForm::BigM, BigMRule::Tight),
        (GearForm::BigM, BigMRule::Paper),
        (GearForm::Hull, BigMRule::Tight),
    ] {
        let mut s2 = s.settings().clone();
        s2.bnb.rel_gap = 1e-7;
        s2.formulation.gear = gear;
        s2.formulation.big_m = big_m;
        let s2 = s2.on_paper_loop().unwrap();
        let (_mp, sol) = solve_once(&inp, s2.as_ref(), 30.0).unwrap();
        let f = sol.outcome.objective.expect("an incumbent");
        eprintln!(
            "{}: enumerated {} combinations: best {best}; bnb {f} ({:?}, {} nodes)",
            s2.formulation.label(),
            all.len(),
            sol.outcome.status,
            sol.outcome.nodes
        );
        assert!(
            (f - best).abs() <= 1e-5 * best.abs().max(1.0),
            "{gear:?}/{big_m:?}: bnb {f} vs enumeration {best}"
        );
        assert!(sol.outcome.bound <= best + 1e-5 * best.abs().max(1.0));
    }
}

#[test]
fn gear_binaries_end_integral_and_sets_hold() {
    let veh = vehicle("three-speed.toml");
    let l = lead(3.0, 130.0, 8.0, 100);
    let s = MpcSettings::builder().horizon_s(2.0).build().unwrap();
    let inp = input(ego(9.0, -0.2, 0), &l, &veh, 30.0);
    let (mp, sol) = solve_once(&inp, s.as_ref(), 30.0).unwrap();
    let x = sol.outcome.x.expect("an incumbent");
    for gs in &mp.layout.g {
        let vals: Vec<f64> = gs.iter().map(|&j| x[j]).collect();
        assert!(
            vals.iter()
                .all(|g| g.abs() < 1e-5 || (g - 1.0).abs() < 1e-5),
            "fractional gear {vals:?}"
        );
        assert!((vals.iter().sum::<f64>() - 1.0).abs() < 1e-6);
    }
    for set in &mp.problem.sets {
        assert!(set.satisfied(&x, 1e-5), "set {} violated", set.name);
    }
    let plan = sol.plan.unwrap();
    assert_eq!(plan.accel_m_s2.len(), 10);
    assert!(plan.stats.mccormick_gap_max_w.is_some());
}

#[test]
fn lead_stopped_two_metres_ahead() {
    let veh = vehicle("three-speed.toml");
    let l = lead(3.0, 102.0, 0.0, 100);
    // Paper settings: the slacks keep it feasible, and the violation is reported.
    let mut m = Miqp::new(MpcSettings::default().on_paper_loop().unwrap());
    let inp = input(ego(0.0, 0.0, 0), &l, &veh, 20.0);
    let plan = m.plan(&inp);
    assert!(plan.status.is_success(), "{:?}", plan.status);
    assert!(plan.stats.slack_active_steps.unwrap() > 0);
    assert!(plan.stats.extra["slack_min_m"] > 2.0);
    assert!(
        plan.accel_m_s2[0] <= 1e-6,
        "must not drive into the stopped lead"
    );
    // With a hard cap on the slack it is infeasible, and says so.
    let s = MpcSettings::builder()
        .slack_cap_m(Some(0.5))
        .build()
        .unwrap();
    let mut m = Miqp::new(s);
    let plan = m.plan(&inp);
    assert_eq!(plan.status, SolveStatus::Infeasible);
    assert_eq!(plan.accel_m_s2.len(), 50);
}

#[test]
fn nan_in_the_prediction_is_a_status() {
    let veh = vehicle("three-speed.toml");
    let mut l = lead(3.0, 130.0, 10.0, 100);
    l.pos_m[37] = f64::NAN;
    let mut m = Miqp::default();
    let inp = input(ego(10.0, 0.0, 1), &l, &veh, 1.0);
    m.prepare(&inp);
    let plan = m.plan(&inp);
    assert_eq!(plan.status, SolveStatus::Fallback);
    assert_eq!(plan.stats.extra["bad_input"], 1.0);
    assert!(plan.accel_m_s2.iter().all(|a| a.is_finite()));
}

#[test]
fn zero_time_limit_is_a_status() {
    let veh = vehicle("three-speed.toml");
    let l = lead(3.0, 130.0, 10.0, 100);
    let mut m = Miqp::default();
    let plan = m.plan(&input(ego(10.0, 0.0, 1), &l, &veh, 0.0));
    assert_eq!(plan.status, SolveStatus::TimeLimit);
    assert_eq!(plan.stats.extra["fallback"], 1.0);
    assert_eq!(plan.accel_m_s2.len(), 50);
}

#[test]
fn single_speed_vehicle_plans() {
    let veh = vehicle("single-speed.toml");
    let l = lead(3.0, 130.0, 10.0, 100);
    let s = MpcSettings::builder().horizon_s(2.0).build().unwrap();
    let mut m = Miqp::new(s);
    let plan = m.plan(&input(ego(10.0, 0.0, 0), &l, &veh, 30.0));
    assert!(plan.status.is_success(), "{:?}", plan.status);
    assert!(plan.gear.iter().all(|&g| g == 0));
}

/// Polishing picks, step by step, the admissible gear with the lowest P_drv fit
/// at the incumbent's wheel speed and force, keeps the gear on ties, and says
/// `None` exactly when no step has a cheaper gear.
#[test]
fn polish_picks_the_cheapest_admissible_gear_per_step() {
    use ecoshift_strategies::mpc::seeds::polish;
    let veh = vehicle("three-speed.toml");
    let pf = veh.power_fit;
    for (v, a, start) in [(9.0, -0.2, 0), (12.0, 0.5, 2), (6.0, 1.0, 0)] {
        let l = lead(3.0, 130.0, v, 100);
        let s = MpcSettings::builder().horizon_s(2.0).build().unwrap();
        let inp = input(ego(v, a, start), &l, &veh, 30.0);
        let mp = build(&inp, s.as_ref()).unwrap();
        let lay = &mp.layout;
        let x = solve_cycle(
            &mp,
            &veh,
            s.as_ref(),
            30.0,
            &[lay.gear_restriction(&vec![start; lay.n])],
        )
        .outcome
        .x
        .expect("an incumbent");
        let gears = lay.gears(&x);
        let expected: Vec<usize> = (0..lay.n)
            .map(|k| {
                let g = gears[k];
                let cost = |to: usize| {
                    let r = veh.ratio(to) / veh.ratio(g);
                    pf.eval(x[lay.w[k]] * r, x[lay.t[k]] / r)
                };
                let mut best = g;
                for alt in (0..lay.n_gears).filter(|&h| lay.admissible[k][h]) {
                    if cost(alt) < cost(best) - 1e-9 {
                        best = alt;
                    }
                }
                best
            })
            .collect();
        let got = polish(&mp, &veh, &x);
        if expected == gears {
            assert_eq!(got, None, "v {v}: nothing cheaper, nothing proposed");
        } else {
            assert_eq!(got, Some(expected), "v {v}: the cheapest admissible gears");
        }
    }
}

/// The MIQP's plan is never worse on its own objective than the plan the
/// `dp-mpc` paper-fit seed alone leads to, even when the search may do no more
/// than its seeds (no tree nodes).
#[test]
fn miqp_plan_is_never_worse_than_its_dp_seed() {
    use ecoshift_strategies::bnb;
    use ecoshift_strategies::mpc::seeds::ScheduleSeed;
    let veh = vehicle("three-speed.toml");
    let l = lead(3.0, 135.0, 9.0, 100);
    let mut s = MpcSettings::default();
    s.bnb.max_nodes = 0;
    let inp = input(ego(9.0, 0.2, 0), &l, &veh, 60.0);
    let mp = build(&inp, s.clone().on_paper_loop().unwrap().as_ref()).unwrap();
    let mut seed = ScheduleSeed::dp_mpc(s.clone().on_paper_loop().unwrap().as_ref()).unwrap();
    seed.prepare(&inp);
    let schedule = seed.schedule(&inp, mp.layout.n).expect("a DP schedule");
    let mut be = ClarabelBackend::new(&mp.problem, s.clarabel).unwrap();
    let mut alone = s.bnb.clone();
    alone.time_limit_s = 60.0;
    let dp_only = bnb::solve(
        &mp.problem,
        &mut be,
        &alone,
        &[mp.layout.gear_restriction(&schedule)],
    );
    let f_dp = dp_only.objective.expect("the DP schedule dives to a plan");
    let mut m = Miqp::new(s.on_paper_loop().unwrap());
    m.prepare(&inp);
    let plan = m.plan(&inp);
    let f = plan.stats.objective.expect("a plan with an objective");
    assert!(
        f <= f_dp + 1e-6 * f_dp.abs().max(1.0),
        "miqp {f} worse than its dp seed {f_dp}"
    );
    assert!(
        plan.stats.extra.contains_key("seed_start_dp-mpc"),
        "the seed was used"
    );
    let gap = plan.stats.mip_gap.expect("a certified gap");
    assert!(gap.is_finite() && gap >= 0.0);
}
