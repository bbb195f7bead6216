//! Diagnostics: the root relaxation of a closed-loop instance is feasible, and
//! with each row family removed in turn (to localize infeasibility if not).

use ecoshift_strategies::bnb::{ClarabelBackend, ClarabelOptions, RelaxStatus, RelaxationBackend};
use ecoshift_strategies::mpc::{build, MpcSettings};
use ecoshift_strategies::settings::{paper_defaults, StrategySettings};
use ecoshift_testkit::{scenario, vehicle, Situation};

#[test]
fn root_relaxation_is_feasible_at_cruise() {
    let veh = vehicle("three-speed");
    let sc = scenario("paper-sumo/run-01");
    let t = 20.0;
    let situation = Situation::behind_lead(&sc, t, 30.0, 1);
    let input = situation.input(&veh, 1.0);
    let mp = build(&input, paper_defaults::<MpcSettings>().as_ref()).unwrap();
    let p = &mp.problem;
    let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
    let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let r = be.solve(&lb, &ub, 10.0);
    if r.status != RelaxStatus::Solved {
        let fams = [
            "dyn_", "jerk_", "lam_", "tau_", "gear_w", "gear_f", "env_max", "env_min", "reg_max",
            "cutoff", "mc_", "pb_", "pdrv", "gap_",
        ];
        for f in fams {
            let mut q = p.clone();
            q.rows.retain(|r| !r.name.starts_with(f));
            let mut be = ClarabelBackend::new(&q, ClarabelOptions::default()).unwrap();
            let r = be.solve(&lb, &ub, 10.0);
            eprintln!("without {f}: {:?}", r.status);
        }
    }
    assert_eq!(r.status, RelaxStatus::Solved);
    eprintln!(
        "root obj {} vars {} rows {} sets {} iters {}",
        r.objective,
        p.n_vars(),
        p.rows.len(),
        p.sets.len(),
        r.iterations
    );
}

/// Deterministic work counters (relaxations, IPM iterations, nodes) of one
/// cruise instance under a node limit, for several backend and formulation
/// options. A diagnostic: `--ignored --nocapture`.
#[test]
#[ignore]
fn work_counters_by_option() {
    use ecoshift_strategies::mpc::solve::{solve_cycle, warm_starts};
    use ecoshift_strategies::mpc::{CutoffForm, GearForm, McCormickForm};
    let veh = vehicle("three-speed");
    let sc = scenario("paper-sumo/run-01");
    let t = 20.0;
    let situation = Situation::behind_lead(&sc, t, 38.0, 1);
    let input = situation.input(&veh, 1.0);
    for (cut, gear) in [
        (CutoffForm::Sos2, GearForm::BigM),
        (CutoffForm::Sos2, GearForm::Hull),
        (CutoffForm::SharedSos2, GearForm::Hull),
    ] {
        for mc in [
            McCormickForm::MotorBox,
            McCormickForm::SpeedForce,
            McCormickForm::Piecewise,
        ] {
            for widen in [1e-7] {
                let mut s = MpcSettings::default();
                s.formulation.cutoff = cut;
                s.formulation.gear = gear;
                s.formulation.mccormick = mc;
                s.clarabel.fix_widen = widen;
                s.bnb.max_nodes = 20;
                let mp = build(&input, s.clone().on_paper_loop().unwrap().as_ref()).unwrap();
                let sol = solve_cycle(
                    &mp,
                    &veh,
                    s.clone().on_paper_loop().unwrap().as_ref(),
                    f64::INFINITY,
                    &warm_starts(&mp, s.clone().on_paper_loop().unwrap().as_ref(), None),
                );
                let o = &sol.outcome;
                eprintln!(
                    "{} widen {widen:e}: {:?} nodes {} relax {} iters {} ({:.1}/relax) failed {} obj {:?} gap {:?} mc_max {:?}",
                    s.formulation.label(), o.status, o.nodes, o.relaxations, o.iterations,
                    o.iterations as f64 / o.relaxations.max(1) as f64, o.failed_relaxations, o.objective, o.gap,
                    sol.plan.as_ref().and_then(|p| p.stats.mccormick_gap_max_w)
                );
            }
        }
    }
}
