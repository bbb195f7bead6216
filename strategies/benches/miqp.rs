//! Criterion benchmark of one `miqp` control cycle (build and solve) on
//! instances recorded from a synthetic closed loop: the three-speed vehicle
//! behind the `paper-sumo/run-01` lead with a constant-speed prediction.
//!
//! `cargo bench -p ecoshift-strategies --bench miqp` (set `MIQP_BENCH_FORM` to
//! `shared`, `hull` or `hull-shared` to bench those formulations instead of the
//! paper's). Solves are capped by the 1 s cycle budget, as in the closed loop.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::strategy::PlanInput;
use ecoshift_models::Vehicle;
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::solve::{solve_cycle, warm_starts, PreviousPlan};
use ecoshift_strategies::mpc::testbed::{closed_loop, CycleRecord};
use ecoshift_strategies::mpc::{build, CutoffForm, GearForm, MpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::Path;

fn settings() -> MpcSettings {
    let mut s = MpcSettings::default();
    match std::env::var("MIQP_BENCH_FORM").as_deref() {
        Ok("shared") => s.formulation.cutoff = CutoffForm::SharedSos2,
        Ok("hull") => s.formulation.gear = GearForm::Hull,
        Ok("hull-shared") => {
            s.formulation.gear = GearForm::Hull;
            s.formulation.cutoff = CutoffForm::SharedSos2;
        }
        _ => {}
    }
    s
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let veh = Vehicle::load(&root.join("vehicles/three-speed.toml")).unwrap();
    let sc = load_scenario(&root.join("scenarios/paper-sumo/run-01/manifest.toml")).unwrap();
    let s = settings();
    let mut m = Miqp::new(s.clone().on_paper_loop().unwrap());
    let run = closed_loop(&veh, &sc, &mut m, 60.0, 1.0);
    // A handful of cycles spread over the run (launch, cruise, approach, stop).
    let picks: Vec<usize> = [2usize, 12, 24, 36, 48, 58]
        .into_iter()
        .filter(|&i| i < run.cycles.len())
        .collect();
    let time_limit = 1.0;
    let mut g = c.benchmark_group("miqp");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(8));
    for &i in &picks {
        let rec: &CycleRecord = &run.cycles[i];
        let prev = (i > 0).then(|| PreviousPlan {
            t0_s: run.cycles[i - 1].ego.time_s,
            dt_s: m.settings().grid().dt_s(),
            gear: run.cycles[i - 1].plan.gear.clone(),
        });
        let input = PlanInput {
            ego: rec.ego,
            lead: &rec.lead,
            vehicle: &veh,
            signals: &[],
            time_limit_s: time_limit,
            oracle: None,
        };
        let mp = build(&input, s.clone().on_paper_loop().unwrap().as_ref()).unwrap();
        let starts = warm_starts(
            &mp,
            s.clone().on_paper_loop().unwrap().as_ref(),
            prev.as_ref(),
        );
        let sol = solve_cycle(
            &mp,
            &veh,
            s.clone().on_paper_loop().unwrap().as_ref(),
            time_limit,
            &starts,
        );
        let o = &sol.outcome;
        eprintln!(
            "cycle {i} t={:.1} v={:.2}: {:?} nodes {} relaxations {} iterations {} gap {:?} vars {} rows {}",
            rec.ego.time_s, rec.ego.speed_m_s, o.status, o.nodes, o.relaxations, o.iterations,
            o.gap, mp.problem.n_vars(), mp.problem.rows.len()
        );
        g.bench_with_input(BenchmarkId::new("build", i), &i, |b, _| {
            b.iter(|| build(&input, s.clone().on_paper_loop().unwrap().as_ref()).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("solve", i), &i, |b, _| {
            b.iter(|| {
                solve_cycle(
                    &mp,
                    &veh,
                    s.clone().on_paper_loop().unwrap().as_ref(),
                    time_limit,
                    &starts,
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
