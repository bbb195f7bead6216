//! Measurement, not a check: OSQP on a tiny infeasible QP (does its own
//! infeasibility test fire? our certificate check does), and with `real`, Clarabel
//! vs OSQP at each tolerance preset on the MIQP root relaxation of a recorded
//! cycle. `cargo run --release -p ecoshift-strategies --example osqp_probe [real]`
//! (`ECOSHIFT_OSQP_VERBOSE=1` prints OSQP's iteration log).

use ecoshift_strategies::qp::{QpBackendKind, QpOptions};
fn main() {
    if std::env::args().nth(1).as_deref() == Some("real") {
        real::run();
    }
    // x0 + x1 + x2 = 5 with every x ≤ 1: infeasible.
    let d = ecoshift_testkit::small_qp(5.0);
    let mut o = QpOptions::default();
    o.max_iter_osqp = 200;
    let mut b = QpBackendKind::Osqp.setup(&d, &o).unwrap();
    let s = b.solve(f64::INFINITY);
    println!("{:?} {} {:?} {:?}", s.status, s.iterations, s.x, s.y);
}

pub mod real {
    use ecoshift_models::recorded::read;
    use ecoshift_models::Vehicle;
    use ecoshift_strategies::bnb::{ClarabelBackend, QpRelaxation, RelaxationBackend};
    use ecoshift_strategies::mpc::{build, MpcSettings};
    use ecoshift_strategies::qp::{QpBackendKind, QpOptions, TolerancePreset};
    use ecoshift_strategies::settings::paper_defaults;
    use std::time::Instant;
    /// The root relaxation of a recorded following cycle, three-speed vehicle.
    pub fn run() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let veh = Vehicle::load(&root.join("vehicles/three-speed.toml")).unwrap();
        let rec = read(&root.join("benches/instances/paper-sumo-run-01-c0056.json")).unwrap();
        let mp = build(
            &rec.plan_input(&veh),
            paper_defaults::<MpcSettings>().as_ref(),
        )
        .unwrap();
        let p = &mp.problem;
        println!("vars {} rows {}", p.n_vars(), p.rows.len());
        let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
        let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
        let t = Instant::now();
        let mut c = ClarabelBackend::new(p, Default::default()).unwrap();
        let r = c.solve(&lb, &ub, f64::INFINITY);
        println!(
            "clarabel {:?} obj {} lb {} it {} {:.1} ms",
            r.status,
            r.objective,
            r.lower_bound,
            r.iterations,
            t.elapsed().as_secs_f64() * 1e3
        );
        let t = Instant::now();
        let again = c.solve(&lb, &ub, f64::INFINITY);
        println!(
            "clarabel again {:.1} ms, {} iterations",
            t.elapsed().as_secs_f64() * 1e3,
            again.iterations
        );
        for preset in [
            TolerancePreset::Low,
            TolerancePreset::Default,
            TolerancePreset::High,
        ] {
            for polish in [false, true] {
                let o = QpOptions {
                    preset,
                    osqp_polish: polish,
                    max_iter_osqp: 40000,
                    ..QpOptions::default()
                };
                let t = Instant::now();
                let mut q = QpRelaxation::new(p, QpBackendKind::Osqp, &o).unwrap();
                let r = q.solve(&lb, &ub, f64::INFINITY);
                let t1 = t.elapsed().as_secs_f64() * 1e3;
                let t = Instant::now();
                let r2 = q.solve(&lb, &ub, f64::INFINITY);
                println!("osqp {preset:?} polish {polish}: {:?} obj {} lb {} it {} {:.1} ms | warm re-solve it {} {:.1} ms {}", r.status, r.objective, r.lower_bound, r.iterations, t1, r2.iterations, t.elapsed().as_secs_f64() * 1e3, r.detail);
            }
        }
    }
}
