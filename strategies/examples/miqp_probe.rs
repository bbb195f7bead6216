//! Measurement, not a check: where a `miqp` cycle's time goes on recorded
//! instances — problem size, root relaxation time and iterations, root bound
//! against the final incumbent, nodes and relaxations to the end.
//!
//! `cargo run --release -p ecoshift-strategies --example miqp_probe -- [VEHICLE] [TIME_LIMIT_S] [ID_FILTER] [FORMULATION_JSON]`
//! (defaults: three-speed, 5 s, every instance of `benches/instances`, the default
//! formulation). `PROBE_CSV=path` also writes one CSV row per instance
//! (`instance,status,objective,bound,relaxations,time_s,nodes,iterations`), the "ours" side of
//! `benches/verification/`; `PROBE_SPLIT=1` prints the bound with the incumbent's
//! gears fixed and with its SOS2 segments fixed (which integrality the gap is in).
//! ID_FILTER is a substring of the ids or a comma-separated list of ids.
//! FORMULATION_JSON is `paper`, `paper-literal` or a `Formulation`, e.g.
//! `'{"gear": "hull", "big_m": "tight", "cutoff": "sos2", "eta": "split", "mccormick": "motor-box"}'`.

use ecoshift_models::recorded::read_dir;
use ecoshift_models::Vehicle;
use ecoshift_strategies::bnb::{self, ClarabelBackend, RelaxationBackend};
use ecoshift_strategies::mpc::solve::{relaxation_backend, warm_starts};
use ecoshift_strategies::mpc::{build, MpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::Path;
use std::time::Instant;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut args = std::env::args().skip(1);
    let vehicle = args.next().unwrap_or_else(|| "three-speed".into());
    let limit: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let filter = args.next().unwrap_or_default();
    let mut settings = MpcSettings::default();
    if let Some(t) = args.next() {
        settings.formulation = match t.as_str() {
            "paper" => ecoshift_strategies::mpc::settings::Formulation::paper(),
            "paper-literal" => ecoshift_strategies::mpc::settings::Formulation::paper_literal(),
            json => serde_json::from_str(json).expect("a formulation as JSON"),
        };
    }
    // Diagnostics knobs: PROBE_NODES (node limit), PROBE_DIVE_ROUNDS, PROBE_REFINE
    // (max refinement steps).
    if let Some(n) = std::env::var("PROBE_NODES")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        settings.bnb.max_nodes = n;
    }
    if let Some(n) = std::env::var("PROBE_DIVE_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        settings.bnb.dive_rounds = n;
    }
    if let Some(n) = std::env::var("PROBE_REFINE")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        settings.clarabel.refine_max_iter = n;
    }
    // PROBE_BACKEND: the relaxation backend (clarabel, pdas, osqp); default clarabel.
    if let Ok(b) = std::env::var("PROBE_BACKEND") {
        settings.relaxation_backend =
            serde_json::from_str(&format!("\"{b}\"")).expect("a backend name");
    }
    let on = settings
        .clone()
        .on_paper_loop()
        .expect("the probe's settings resolve");
    let veh = Vehicle::load(&root.join(format!("vehicles/{vehicle}.toml"))).expect("vehicle");
    let cycles = read_dir(&root.join("benches/instances")).expect("instances");
    // PROBE_CSV=path: also one CSV row per instance (for benches/verification).
    let mut csv = std::env::var("PROBE_CSV").ok().map(|p| {
        use std::io::Write;
        let mut f = std::fs::File::create(&p).expect("csv file");
        writeln!(
            f,
            "instance,status,objective,bound,relaxations,time_s,nodes,iterations"
        )
        .expect("write csv");
        f
    });
    println!("| id | situation | vars | rows | root ms | root it | root lb | best | gap% | status | nodes | relax | total ms | ms/relax |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|");
    // ID_FILTER: a substring of the id, or a comma-separated list of whole ids.
    let ids: Vec<&str> = filter.split(',').collect();
    let wanted = |id: &str| {
        if ids.len() > 1 {
            ids.contains(&id)
        } else {
            id.contains(&filter)
        }
    };
    for rec in cycles.iter().filter(|r| wanted(&r.id)) {
        let input = rec.plan_input(&veh);
        let mp = build(&input, on.as_ref()).expect("build");
        let p = &mp.problem;
        let t0 = Instant::now();
        let mut be = ClarabelBackend::new(p, settings.clarabel).expect("backend");
        let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
        let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
        let r = be.solve(&lb, &ub, 1e9);
        let root_ms = t0.elapsed().as_secs_f64() * 1e3;
        let mut bs = settings.bnb.clone();
        bs.time_limit_s = limit;
        let starts = warm_starts(&mp, on.as_ref(), None);
        let t1 = Instant::now();
        let mut be2 = relaxation_backend(p, &settings).expect("backend");
        let out = bnb::solve(p, be2.as_mut(), &bs, &starts);
        let ms = t1.elapsed().as_secs_f64() * 1e3;
        // Diagnostics: which integrality is the relaxation's weak part? Bound with
        // the incumbent's gears fixed (SOS2 free), and with its SOS2 segments fixed
        // (gears free).
        if let (Some(x), true) = (&out.x, std::env::var_os("PROBE_SPLIT").is_some()) {
            let l = &mp.layout;
            let gears = l.gears(x);
            let mut gl = lb.clone();
            let mut gu = ub.clone();
            for (j, lo, hi) in l.gear_restriction(&gears) {
                gl[j] = lo;
                gu[j] = hi;
            }
            let rg = be.solve(&gl, &gu, 1e9);
            let mut sl = lb.clone();
            let mut su = ub.clone();
            for set in p
                .sets
                .iter()
                .filter(|s| s.kind == ecoshift_strategies::milp::SosKind::Sos2)
            {
                for &j in &set.vars {
                    if x[j].abs() <= 1e-6 {
                        sl[j] = 0.0;
                        su[j] = 0.0;
                    }
                }
            }
            let rs = be.solve(&sl, &su, 1e9);
            let parts = |x: &[f64]| {
                let e: f64 = l.pb.iter().map(|&j| p.c[j] * x[j]).sum();
                let sl: f64 = l
                    .smax
                    .iter()
                    .map(|&j| settings.w_max * x[j] * x[j])
                    .sum::<f64>()
                    + l.smin
                        .iter()
                        .map(|&j| settings.w_min * x[j] * x[j])
                        .sum::<f64>();
                let cf: f64 =
                    l.a.iter()
                        .map(|&j| settings.w2 * on.grid().dt_s() * x[j] * x[j])
                        .sum();
                let fr: Vec<String> =
                    l.g.iter()
                        .take(50)
                        .map(|g| {
                            let top = g.iter().map(|&j| x[j]).fold(0.0, f64::max);
                            if top > 1.0 - 1e-6 {
                                ".".to_string()
                            } else {
                                format!("{:.0}", 9.0 * top)
                            }
                        })
                        .collect();
                format!(
                    "energy {e:.3} slack {sl:.3} comfort {cf:.3} total {:.3} gears {}",
                    p.objective(x),
                    fr.join("")
                )
            };
            if r.x.len() == x.len() {
                eprintln!("  root      {}", parts(&r.x));
            }
            eprintln!("  incumbent {}", parts(x));
            eprintln!(
                "{}: root {:.3}, gears fixed {:.3}, sos2 fixed {:.3}, incumbent {:.3}",
                rec.id,
                r.lower_bound,
                rg.lower_bound,
                rs.lower_bound,
                out.objective.unwrap_or(f64::NAN)
            );
        }
        if let Some(f) = csv.as_mut() {
            use std::io::Write;
            writeln!(
                f,
                "{}__{},{},{},{},{},{:.3},{},{}",
                rec.id,
                veh.name(),
                status_word(out.status),
                out.objective.map_or(String::new(), |v| format!("{v:.9e}")),
                format!("{:.9e}", out.bound),
                out.relaxations,
                ms / 1e3,
                out.nodes,
                out.iterations
            )
            .expect("write csv");
        }
        println!(
            "| {} | {} | {} | {} | {:.1} | {} | {:.4} | {} | {} | {:?} | {} | {} | {:.0} | {:.1} |",
            rec.id,
            rec.situation,
            p.n_vars(),
            p.rows.len(),
            root_ms,
            r.iterations,
            r.lower_bound,
            out.objective.map_or("-".into(), |f| format!("{f:.4}")),
            out.gap.map_or("-".into(), |g| format!("{:.3}", 100.0 * g)),
            out.status,
            out.nodes,
            out.relaxations,
            ms,
            ms / out.relaxations.max(1) as f64
        );
    }
}

fn status_word(s: bnb::BnbStatus) -> &'static str {
    match s {
        bnb::BnbStatus::Optimal => "optimal",
        bnb::BnbStatus::GapReached => "gap-reached",
        bnb::BnbStatus::TimeLimit => "time-limit",
        bnb::BnbStatus::NodeLimit => "node-limit",
        bnb::BnbStatus::Infeasible => "infeasible",
        bnb::BnbStatus::NumericalFailure => "numerical-failure",
    }
}
