//! Shift-aware `miqp` and `enum` (`mpc.gear_change`) on the recorded control
//! cycles of `benches/instances/` with the three-speed vehicle:
//! * the shift indicators price exactly the changes of a schedule (gear-fixed
//!   relaxations, one convex QP each: penalty 0 leaves the optimum unchanged,
//!   penalty P adds w1·P per change);
//! * a large penalty keeps the engaged gear on every instance, where the free
//!   MIQP shifts away from it on some;
//! * a dwell of D steps makes schedules with closer changes infeasible (also
//!   against a change made before the cycle) and keeps D-apart ones feasible,
//!   and no `miqp` plan under it has closer changes;
//! * explicit zeros are today's `miqp`, plan for plan.
//!
//! Solves stop on node limits with an unlimited clock (like `gate work`), so the
//! outcome does not depend on the machine's load.

use ecoshift_models::recorded::{read_dir, RecordedCycle};
use ecoshift_models::strategy::{Plan, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::bnb;
use ecoshift_strategies::enumerate::{Enum, EnumSettings};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::shifting::{add_shift_rows, count_shifts};
use ecoshift_strategies::mpc::solve::relaxation_backend;
use ecoshift_strategies::mpc::{build, MpcSettings, ShiftContext, ShiftSettings};
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::{repo, vehicle};

fn three_speed() -> Vehicle {
    vehicle("three-speed")
}

/// The ten paper-sumo run-01 cycles, alternately engaged in gear 1 and gear 3
/// (0-based 0 and 2; the recordings are single-speed, gear 0): the cheapest
/// constant gear is often another one, so the free MIQP shifts away.
fn instances() -> Vec<RecordedCycle> {
    let mut v: Vec<RecordedCycle> = read_dir(&repo().join("benches/instances"))
        .unwrap()
        .into_iter()
        .filter(|r| r.id.starts_with("paper-sumo-run-01"))
        .collect();
    assert_eq!(v.len(), 10, "the recorded set changed");
    for (i, r) in v.iter_mut().enumerate() {
        r.ego.gear = 2 * (i % 2);
        r.time_limit_s = 1e9;
    }
    v
}

fn settings(max_nodes: u64, gc: ShiftSettings) -> MpcSettings {
    let mut s = MpcSettings::default();
    s.bnb.max_nodes = max_nodes;
    s.gear_change = gc;
    s
}

fn plan(st: &mut dyn Strategy, rec: &RecordedCycle, veh: &Vehicle) -> Plan {
    let input = rec.plan_input(veh);
    st.prepare(&input);
    let p = st.plan(&input);
    assert!(p.status.is_success(), "{}: {:?}", rec.id, p.status);
    p
}

/// Smallest distance in steps between two gear changes (step −1 = `from`).
fn closest_changes(from: usize, gears: &[usize]) -> Option<usize> {
    let mut g = from;
    let mut at = vec![];
    for (k, &x) in gears.iter().enumerate() {
        if x != g {
            at.push(k);
            g = x;
        }
    }
    at.windows(2).map(|w| w[1] - w[0]).min()
}

/// The root relaxation of `mp` with the gears fixed to `sched` (from step 0).
fn fixed_relaxation(
    mp: &ecoshift_strategies::mpc::MpcProblem,
    sched: &[usize],
    s: &MpcSettings,
) -> bnb::RelaxResult {
    let mut p = mp.problem.clone();
    for (j, lb, ub) in mp.layout.gear_restriction(sched) {
        p.vars[j].lb = lb;
        p.vars[j].ub = ub;
    }
    let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
    let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
    relaxation_backend(&p, s).unwrap().solve(&lb, &ub, 1e9)
}

fn from_gear_0(since: Option<f64>) -> ShiftContext {
    ShiftContext {
        from_gear: 0,
        since_change_s: since,
    }
}

#[test]
fn indicators_price_exactly_the_changes_of_a_fixed_schedule() {
    let veh = three_speed();
    let s = MpcSettings::default().on_paper_loop().unwrap();
    // Two changes from engaged gear 1: to 2 at step 10, to 3 at step 30.
    let sched: Vec<usize> = (0..s.grid().steps())
        .map(|k| usize::from(k >= 10) + usize::from(k >= 30))
        .collect();
    assert_eq!(count_shifts(0, &sched), 2);
    let mut checked = 0;
    for rec in instances().iter().filter(|r| r.ego.gear == 0) {
        let base = build(&rec.plan_input(&veh), s.as_ref()).unwrap();
        let r0 = fixed_relaxation(&base, &sched, &s);
        assert_eq!(r0.status, bnb::RelaxStatus::Solved, "{}", rec.id);
        // Indicators without cost (a dwell of one step restricts nothing).
        let mut free = base.clone();
        let no_cost = ShiftSettings {
            penalty_j: 0.0,
            min_dwell_s: s.grid().dt_s(),
        };
        let ind = add_shift_rows(
            &mut free,
            &no_cost,
            s.w1,
            s.grid().dt_s(),
            from_gear_0(None),
        );
        assert_eq!(ind.len(), s.grid().steps());
        let r1 = fixed_relaxation(&free, &sched, &s);
        // 5 kJ per change.
        let mut priced = base.clone();
        let gc = ShiftSettings {
            penalty_j: 5000.0,
            min_dwell_s: 0.0,
        };
        let ind = add_shift_rows(&mut priced, &gc, s.w1, s.grid().dt_s(), from_gear_0(None));
        let r2 = fixed_relaxation(&priced, &sched, &s);
        let tol = 1e-5 * r0.objective.abs().max(1.0);
        assert!(
            (r1.objective - r0.objective).abs() <= tol,
            "{}: {} vs {}",
            rec.id,
            r1.objective,
            r0.objective
        );
        let want = r0.objective + s.w1 * 5000.0 * 2.0;
        assert!(
            (r2.objective - want).abs() <= tol,
            "{}: {} vs {want}",
            rec.id,
            r2.objective
        );
        // The indicators are 1 exactly at the two changes.
        for (k, &v) in ind.iter().enumerate() {
            let want = if k == 10 || k == 30 { 1.0 } else { 0.0 };
            assert!(
                (r2.x[v] - want).abs() < 1e-4,
                "{}: s_{k} = {}",
                rec.id,
                r2.x[v]
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 5);
}

#[test]
fn a_large_penalty_keeps_the_engaged_gear() {
    let veh = three_speed();
    // 20 kJ: far above what any gear choice saves over a 10 s horizon (tenths of
    // a kJ-equivalent on these instances), still well scaled for the relaxations.
    let big = ShiftSettings {
        penalty_j: 20_000.0,
        min_dwell_s: 0.0,
    };
    let mut free_shifted = 0;
    for rec in instances() {
        let g = rec.ego.gear;
        let free = plan(
            &mut Miqp::new(
                (settings(3, ShiftSettings::default()))
                    .on_paper_loop()
                    .unwrap(),
            ),
            &rec,
            &veh,
        );
        free_shifted += usize::from(count_shifts(g, &free.gear) > 0);
        let p = plan(
            &mut Miqp::new(settings(3, big).on_paper_loop().unwrap()),
            &rec,
            &veh,
        );
        assert!(
            p.gear.iter().all(|&x| x == g),
            "{}: miqp {:?}",
            rec.id,
            p.gear
        );
        let mut es = EnumSettings::default();
        es.mpc = settings(3, big);
        let p = plan(&mut Enum::new(es.on_paper_loop().unwrap()), &rec, &veh);
        assert!(
            p.gear.iter().all(|&x| x == g),
            "{}: enum {:?}",
            rec.id,
            p.gear
        );
    }
    assert!(
        free_shifted > 0,
        "the free MIQP never shifted: the test shows nothing"
    );
}

#[test]
fn a_dwell_forbids_closer_changes() {
    let veh = three_speed();
    let s = MpcSettings::default().on_paper_loop().unwrap();
    let dwell = ShiftSettings {
        penalty_j: 0.0,
        min_dwell_s: 1.0,
    };
    let d = dwell.dwell_steps(s.grid().dt_s());
    assert_eq!(d, 5);
    let n = s.grid().steps();
    // From gear 1: to gear 2 at step `a`, back to gear 1 at step `b`.
    let two = |a: usize, b: usize| -> Vec<usize> {
        (0..n).map(|k| usize::from(k >= a && k < b)).collect()
    };
    let feasible = |mp: &ecoshift_strategies::mpc::MpcProblem, sched: &[usize]| {
        let r = fixed_relaxation(mp, sched, &s);
        assert!(
            matches!(
                r.status,
                bnb::RelaxStatus::Solved | bnb::RelaxStatus::Infeasible
            ),
            "{:?}",
            r.status
        );
        r.status == bnb::RelaxStatus::Solved
    };
    for rec in instances().iter().filter(|r| r.ego.gear == 0).take(3) {
        let base = build(&rec.plan_input(&veh), s.as_ref()).unwrap();
        assert!(feasible(&base, &two(10, 12)), "{}: no dwell", rec.id);
        let mut mp = base.clone();
        add_shift_rows(&mut mp, &dwell, s.w1, s.grid().dt_s(), from_gear_0(None));
        assert!(!feasible(&mp, &two(10, 12)), "{}: 2 steps apart", rec.id);
        assert!(!feasible(&mp, &two(10, 14)), "{}: 4 steps apart", rec.id);
        assert!(feasible(&mp, &two(10, 15)), "{}: 5 steps apart", rec.id);
        // A change 0.4 s before the cycle: none before step 3 (0.6 s in).
        let mut mp = base.clone();
        add_shift_rows(
            &mut mp,
            &dwell,
            s.w1,
            s.grid().dt_s(),
            from_gear_0(Some(0.4)),
        );
        assert!(!feasible(&mp, &two(2, n)), "{}: 0.8 s after", rec.id);
        assert!(feasible(&mp, &two(3, n)), "{}: 1.0 s after", rec.id);
    }
    // And no miqp plan under the dwell has closer changes.
    for rec in instances() {
        let p = plan(
            &mut Miqp::new(settings(3, dwell).on_paper_loop().unwrap()),
            &rec,
            &veh,
        );
        if let Some(c) = closest_changes(rec.ego.gear, &p.gear) {
            assert!(c >= d, "{}: changes {c} steps apart: {:?}", rec.id, p.gear);
        }
    }
}

#[test]
fn explicit_zeros_are_todays_miqp() {
    let veh = three_speed();
    let zero = ShiftSettings {
        penalty_j: 0.0,
        min_dwell_s: 0.0,
    };
    for rec in instances().iter().take(3) {
        let a = plan(
            &mut Miqp::new(
                (settings(3, ShiftSettings::default()))
                    .on_paper_loop()
                    .unwrap(),
            ),
            rec,
            &veh,
        );
        let b = plan(
            &mut Miqp::new(settings(3, zero).on_paper_loop().unwrap()),
            rec,
            &veh,
        );
        assert_eq!(a.gear, b.gear, "{}", rec.id);
        assert_eq!(a.accel_m_s2, b.accel_m_s2, "{}", rec.id);
        assert_eq!(a.stats.objective, b.stats.objective, "{}", rec.id);
    }
}

#[test]
fn bad_shift_settings_name_the_field() {
    for (gc, field) in [
        (
            ShiftSettings {
                penalty_j: -1.0,
                min_dwell_s: 0.0,
            },
            "gear_change.penalty_j",
        ),
        (
            ShiftSettings {
                penalty_j: 0.0,
                min_dwell_s: f64::NAN,
            },
            "gear_change.min_dwell_s",
        ),
    ] {
        let e = MpcSettings::builder().gear_change(gc).build().unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
    let mut n = ecoshift_strategies::nmpc::NmpcSettings::default();
    n.mpc.gear_change.penalty_j = 100.0;
    let e = n.validate().unwrap_err().to_string();
    assert!(e.contains("mpc.gear_change"), "{e}");
    let mut r = ecoshift_strategies::nmpc::RelaxedNmpcSettings::default();
    r.shift_penalty_j = -5.0;
    let e = r.validate().unwrap_err().to_string();
    assert!(e.contains("shift_penalty_j"), "{e}");
}
