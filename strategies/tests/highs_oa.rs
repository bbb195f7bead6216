//! The HiGHS comparator (feature `highs`) against our branch-and-bound: on tiny
//! MIQPs whose optimum is known by enumeration, and on real exported MPC
//! instances. The accuracy statement checked: HiGHS's lower bound L and the true
//! objective U at its point bracket the MIQP optimum, `U − L ≤ 1e-6·max(|U|, 1)`
//! plus HiGHS's reported MIP gap, and our optimum lies in `[L, U]` up to our own gap
//! and 1e-6 relative for our B&B's integrality tolerances (see `agrees`).

use ecoshift_strategies::bnb::{self, BnbSettings, BnbStatus, ClarabelBackend, ClarabelOptions};
use ecoshift_strategies::export::{export_files, read_instance, Instance};
use ecoshift_strategies::highs_oa::{self, OaOutcome, OaSettings, OaStatus};
use ecoshift_strategies::milp::{Problem, VarKind};
use ecoshift_strategies::mpc::solve::solve_once;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_testkit::{concave_pull, scenario, vehicle, Situation};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// HiGHS runs one solve at a time here (its task scheduler is process-global).
static HIGHS: Mutex<()> = Mutex::new(());

fn oa(p: &Problem) -> OaOutcome {
    let _g = HIGHS.lock().unwrap_or_else(|e| e.into_inner());
    highs_oa::solve(p, &OaSettings::default()).unwrap()
}

/// Check the bracket and return (L, U).
fn bracket(p: &Problem, o: &OaOutcome) -> (f64, f64) {
    assert_eq!(o.status, OaStatus::Converged, "{o:?}");
    let (l, u) = (o.lower_bound.unwrap(), o.true_objective.unwrap());
    let scale = u.abs().max(1.0);
    assert!(l <= o.oa_objective.unwrap() + 1e-9 * scale, "{o:?}");
    // OA tolerance 1e-6 plus HiGHS's own reported gap
    let g = o.mip_gap.unwrap();
    assert!(g <= 1e-6, "HiGHS gap {g}");
    assert!(
        u - l <= (1e-6 + g) * scale * (1.0 + 1e-9) + 1e-12,
        "bracket too wide: L {l} U {u}: {o:?}"
    );
    assert!(o.max_violation.unwrap() <= 1e-6, "{o:?}");
    assert!(
        p.is_integral(o.x.as_ref().unwrap(), 1e-6, 1e-6),
        "HiGHS point violates integrality or a set"
    );
    (l, u)
}

/// Our optimum `f` (with our relative gap `gap`) lies in [L, U] up to 1e-6
/// relative: our B&B accepts an incumbent whose integer variables and SOS sets
/// are off by up to its `int_tol`/`sos_tol`, and that buys objective. With the
/// former 1e-5 tolerances ours was below HiGHS's lower bound by up to 4.6e-6
/// relative on the 96 cross-check instances; with 1e-6 (issue 13) the two
/// exported instances here are below it by 1.8e-8 and 5.6e-8.
fn agrees(f: f64, gap: f64, l: f64, u: f64) {
    let scale = u.abs().max(1.0);
    assert!(
        f >= l - 1e-6 * scale,
        "ours {f} below HiGHS's lower bound {l}"
    );
    assert!(
        f <= u + (gap + 1e-6) * scale,
        "ours {f} above HiGHS's feasible {u}"
    );
}

fn ours(p: &Problem) -> f64 {
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let s = BnbSettings {
        rel_gap: 1e-7,
        ..Default::default()
    };
    let out = bnb::solve(p, &mut be, &s, &[]);
    assert!(
        matches!(out.status, BnbStatus::Optimal | BnbStatus::GapReached),
        "{:?}",
        out.status
    );
    out.objective.unwrap()
}

/// Two gear-like SOS1 binary sets choosing the cap on x_k, a coupled convex
/// cost (x0 + x1)² + x0² and a slack with an unbounded quadratic penalty.
/// Optimum by enumeration of the 9 gear pairs (each a convex QP, by Clarabel).
fn gears_and_slack() -> Problem {
    let mut p = Problem::new("gears");
    let caps = [[-1.0, 0.3, 1.2], [0.5, -0.7, 2.0]];
    let mut xs = vec![];
    for (k, cap) in caps.iter().enumerate() {
        let (x, g) = ecoshift_testkit::add_gear_choice(&mut p, k);
        let mut r = vec![(x, 1.0)];
        r.extend(g.iter().zip(cap).map(|(&gi, &c)| (gi, -c)));
        p.add_row(format!("cap{k}"), r, f64::NEG_INFINITY, 0.0);
        for (i, &gi) in g.iter().enumerate() {
            p.c[gi] = 0.1 * i as f64;
        }
        xs.push(x);
    }
    // want x0 + x1 near 3: slack s >= 3 - x0 - x1 with cost 5 s² (s unbounded above)
    let s = p.add_var("s".into(), 0.0, f64::INFINITY, VarKind::Continuous);
    p.add_row(
        "target".into(),
        vec![(xs[0], 1.0), (xs[1], 1.0), (s, 1.0)],
        3.0,
        f64::INFINITY,
    );
    p.add_quad(s, s, 5.0);
    p.add_quad(xs[0], xs[0], 1.2);
    p.add_quad(xs[0], xs[1], 0.8);
    p.add_quad(xs[1], xs[1], 0.4);
    p.c[xs[1]] = -0.3;
    p
}

fn enumerate_gears(p: &Problem) -> f64 {
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let mut best = f64::INFINITY;
    for a in 0..3 {
        for b in 0..3 {
            let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
            let mut ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
            for i in 0..3 {
                ub[p.var_index(&format!("g0_{i}")).unwrap()] = if i == a { 1.0 } else { 0.0 };
                ub[p.var_index(&format!("g1_{i}")).unwrap()] = if i == b { 1.0 } else { 0.0 };
            }
            use ecoshift_strategies::bnb::RelaxationBackend;
            let r = be.solve(&lb, &ub, 10.0);
            if r.status == ecoshift_strategies::bnb::RelaxStatus::Solved {
                best = best.min(r.objective);
            }
        }
    }
    best
}

#[test]
fn tiny_instances_agree_with_bnb_and_enumeration() {
    let p = concave_pull();
    let o = oa(&p);
    let (l, u) = bracket(&p, &o);
    let known = -2.5 + 0.1 * 2.25;
    agrees(known, 0.0, l, u);
    agrees(ours(&p), 1e-7, l, u);
    assert_eq!(p.sets[0].support(o.x.as_ref().unwrap(), 1e-6), vec![1, 2]);

    let p = gears_and_slack();
    let o = oa(&p);
    let (l, u) = bracket(&p, &o);
    agrees(enumerate_gears(&p), 1e-7, l, u);
    agrees(ours(&p), 1e-7, l, u);
    assert!(
        o.added_cuts > 0,
        "the unbounded slack and the coupled block need cut rounds"
    );
}

#[test]
fn infeasible_instance_is_a_status() {
    let mut p = concave_pull();
    p.vars[0].lb = 3.5; // v beyond the last breakpoint
    p.vars[0].ub = 3.5;
    assert_eq!(oa(&p).status, OaStatus::Infeasible);
}

/// An MPC instance exported the way `miqp_export.rs` exports them (1 s horizon,
/// our B&B at 1e-6 relative gap), read back from its JSON file.
fn exported(scen: &str, vname: &str, t: f64, gap_m: f64) -> Instance {
    let veh = vehicle(vname);
    let sc = scenario(scen);
    let situation = Situation::behind_lead(&sc, t, gap_m, 1);
    let input = situation.input(&veh, 60.0);
    let mut bnb = MpcSettings::default().bnb;
    bnb.rel_gap = 1e-6;
    let s = MpcSettings::builder()
        .horizon_s(1.0)
        .bnb(bnb)
        .build()
        .unwrap();
    let (mp, sol) = solve_once(&input, s.as_ref(), 60.0).unwrap();
    let inst = Instance::solved(
        BTreeMap::from([("scenario".into(), scen.into())]),
        mp.problem,
        &sol.outcome,
    );
    let tmp = tempfile::Builder::new()
        .prefix("ecoshift-highs-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().join("export");
    let stem = format!("{}-{vname}-{t}", scen.replace('/', "-"));
    let files = export_files(&dir, &stem, &inst).unwrap();
    let back = read_instance(
        files
            .iter()
            .find(|f| f.extension().is_some_and(|e| e == "json"))
            .unwrap(),
    )
    .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    back
}

#[test]
fn exported_instances_agree_with_our_optimum() {
    for (scen, vname, t, gap) in [
        ("cycles/udds", "three-speed", 30.0, 25.0),
        ("paper-sumo/run-01", "three-speed", 40.0, 30.0),
    ] {
        let inst = exported(scen, vname, t, gap);
        let ours = inst.ours.as_ref().unwrap();
        assert!(
            matches!(ours.status.as_str(), "optimal" | "gap-reached"),
            "{scen}: {ours:?}"
        );
        let o = oa(&inst.problem);
        let (l, u) = bracket(&inst.problem, &o);
        agrees(ours.objective.unwrap(), 1e-6, l, u);
        eprintln!(
            "{scen} t={t}: ours {:.9} HiGHS [{l:.9}, {u:.9}] rounds {} cuts {}+{}",
            ours.objective.unwrap(),
            o.rounds,
            o.initial_cuts,
            o.added_cuts
        );
    }
}
