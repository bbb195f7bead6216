//! The commands behind `ecoshift` (parsed in `main.rs`).

use crate::experiment::Experiment;
use crate::registry::{PredictorKind, StrategyKind};
use crate::results::{Paths, ResultsDir, RunSpec};
use crate::runner::{execute, run_experiment, write_run, BenchOptions, Cache};
use crate::sim::LoopSettings;
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use ecoshift_models::power_fit::{PAPER_COEFFS, PAPER_MEDIAN_PCT, PAPER_R2};
use ecoshift_models::scenario::manifest;
use ecoshift_models::Vehicle;

#[derive(Args)]
pub struct BenchArgs {
    /// Experiment name (experiments/<name>.toml) or `all` (= paper).
    pub experiment: String,
    /// Re-run runs that already have results instead of resuming.
    #[arg(long)]
    pub rerun: bool,
    /// Parallel runs (default: number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Skip writing the report.
    #[arg(long)]
    pub no_report: bool,
    /// Run only shard K of N (1-based: K = 1..=N) of the runs; writes runs/<key>/
    /// only, never the gathered tables or the report (use --gather afterwards).
    #[arg(long, value_name = "K/N", value_parser = crate::shard::parse_shard, conflicts_with = "gather")]
    pub shard: Option<crate::shard::Shard>,
    /// Run nothing: gather the existing runs into runs.*/cycles.* and write the
    /// report. Fails, naming the missing runs, unless every run has results.
    #[arg(long)]
    pub gather: bool,
    /// With --gather: gather and report even when runs are missing (listed in the
    /// warning and at the top of the report).
    #[arg(long, requires = "gather")]
    pub allow_partial: bool,
}

/// The experiment a `bench` or `report` argument names: `all` is `paper`, the
/// experiment that holds every strategy x scenario.
fn experiment_named(arg: String) -> String {
    if arg == "all" {
        "paper".to_owned()
    } else {
        arg
    }
}

pub fn bench(paths: &Paths, a: BenchArgs) -> Result<()> {
    let name = experiment_named(a.experiment);
    let exp = Experiment::load(&paths.experiment(&name))?;
    // Held through the runs, the gather and the report (crate::lock).
    let _lock = crate::lock::BenchLock::acquire(
        &crate::lock::lock_path(&paths.results(&exp.name), a.shard),
        &format!(
            "bench {}{}",
            exp.name,
            a.shard.map_or(String::new(), |k| format!(" --shard {k}"))
        ),
    )?;
    if a.gather {
        let g = crate::runner::gather_experiment(&exp, paths, a.allow_partial)?;
        println!(
            "gather {}: {} of {} runs -> {}",
            exp.name,
            g.total - g.missing.len(),
            g.total,
            paths.results(&exp.name).display()
        );
    } else {
        let jobs = a.jobs.unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        });
        let s = run_experiment(
            &exp,
            paths,
            &BenchOptions {
                rerun: a.rerun,
                jobs,
                progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
                shard: a.shard,
            },
        )?;
        let which = a.shard.map_or(String::new(), |k| format!(" shard {k}"));
        println!(
            "bench {}{which}: {} runs ({} resumed, {} run, {} failed) in {:.1} s -> {}",
            exp.name,
            s.total,
            s.skipped,
            s.ran,
            s.failed,
            s.wall_s,
            paths.results(&exp.name).display()
        );
        if a.shard.is_some() {
            println!(
                "shard {}: not gathered; run `bench {} --gather` when every shard is done",
                a.shard.map(|k| k.to_string()).unwrap_or_default(),
                exp.name
            );
            return Ok(());
        }
    }
    if !a.no_report {
        let c = crate::report::write_report(paths, &exp.name, a.allow_partial)?;
        print_report_line(paths, &exp.name, &c);
    }
    Ok(())
}

/// `report -> reports/<name>/report.md`, saying how many runs a partial one lacks.
fn print_report_line(paths: &Paths, name: &str, c: &crate::report::Coverage) {
    let partial = if c.missing.is_empty() {
        String::new()
    } else {
        format!(
            " (partial: {} of {} runs missing, listed at its top)",
            c.missing.len(),
            c.expected
        )
    };
    println!(
        "report -> {}{partial}",
        paths.reports(name).join("report.md").display()
    );
}

#[derive(Args)]
pub struct RunArgs {
    /// Scenario id (`suite/run`) or unique run name, e.g. `udds`.
    #[arg(long)]
    pub scenario: String,
    /// Strategy to run.
    #[arg(long, value_enum)]
    pub strategy: StrategyKind,
    /// Vehicle name (vehicles/<name>.toml) or a path to a vehicle TOML file.
    #[arg(long)]
    pub vehicle: String,
    /// Lead predictor (default: the experiment's for this strategy with
    /// --experiment, else the paper's `ukf-pw`).
    #[arg(long, value_enum)]
    pub predictor: Option<PredictorKind>,
    /// Run as in experiments/<NAME>.toml (or a path to an experiment file): its `[loop]` (budget, safety filter,
    /// spacing...), its predictor, and the settings of its --strategy entry, so the
    /// result equals that run's row in `bench NAME`.
    #[arg(long, value_name = "NAME")]
    pub experiment: Option<String>,
    /// With --experiment: which of its entries of --strategy (its `preset`;
    /// default: the first entry of that kind covering --scenario and --vehicle).
    #[arg(long, requires = "experiment")]
    pub preset: Option<String>,
    /// Strategy settings as a TOML file (default: the experiment entry's, else the
    /// strategy's defaults).
    #[arg(long)]
    pub settings: Option<std::path::PathBuf>,
    /// Stop after N control cycles (default: the experiment's `max_cycles`, else
    /// the whole scenario).
    #[arg(long, value_name = "N")]
    pub max_cycles: Option<usize>,
    /// Seed of the run's random draws (default: the experiment's first seed, else 0).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Also write the run's tables under results/adhoc/.
    #[arg(long)]
    pub save: bool,
}

/// The strategy entry of `exp` that `run --experiment` uses: of kind `kind`, with
/// preset `preset` if given, preferring one whose vehicles and suites cover the run.
fn experiment_entry(
    exp: &Experiment,
    kind: StrategyKind,
    preset: Option<&str>,
    scenario: &str,
    vehicle: &str,
) -> Result<Option<crate::experiment::StrategySpec>> {
    let of_kind: Vec<&crate::experiment::StrategySpec> = exp
        .strategies
        .iter()
        .filter(|s| s.kind == kind && preset.map_or(true, |p| s.preset == p))
        .collect();
    if of_kind.is_empty() {
        if let Some(p) = preset {
            let presets: Vec<&str> = exp
                .strategies
                .iter()
                .filter(|s| s.kind == kind)
                .map(|s| s.preset.as_str())
                .collect();
            bail!(
                "experiment `{}` has no `{}` entry with preset `{p}` (its `{}` presets: {})",
                exp.name,
                kind.name(),
                kind.name(),
                if presets.is_empty() {
                    "none".to_owned()
                } else {
                    presets.join(", ")
                }
            );
        }
        return Ok(None);
    }
    let suite = scenario.split('/').next().unwrap_or("");
    let covers = |s: &&crate::experiment::StrategySpec| {
        s.vehicles
            .as_ref()
            .map_or(true, |v| v.iter().any(|x| x == vehicle))
            && s.suites
                .as_ref()
                .map_or(true, |v| v.iter().any(|x| x == scenario || x == suite))
    };
    Ok(Some(
        (*of_kind.iter().copied().find(covers).unwrap_or(of_kind[0])).clone(),
    ))
}

/// The file of vehicle `name` (a name in vehicles/ or a path); when it does not
/// exist, one error naming the path and listing the vehicles there are.
pub fn vehicle_path(paths: &Paths, name: &str) -> Result<std::path::PathBuf> {
    let p = paths.vehicle(name);
    if p.is_file() {
        return Ok(p);
    }
    let dir = paths.root.join("vehicles");
    let mut known: Vec<String> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect()
        })
        .unwrap_or_default();
    known.sort();
    bail!(
        "no vehicle `{name}`: {} does not exist; the vehicles in {} are: {} (or give a path to a vehicle TOML file)",
        p.display(),
        dir.display(),
        if known.is_empty() { "none".to_owned() } else { known.join(", ") }
    )
}

/// The one scenario `name` names (`suite/run`), as `[(id, manifest)]`.
fn one_scenario(paths: &Paths, name: &str) -> Result<Vec<(String, std::path::PathBuf)>> {
    let found = manifest::resolve(&paths.scenarios(), name)?;
    if found.len() != 1 {
        bail!(
            "`{name}` names {} scenarios; give one `suite/run`",
            found.len()
        );
    }
    Ok(found)
}

pub fn run(paths: &Paths, a: RunArgs) -> Result<()> {
    vehicle_path(paths, &a.vehicle)?;
    let found = one_scenario(paths, &a.scenario)?;
    let exp = match &a.experiment {
        // A name (experiments/<name>.toml), or a path to an experiment file.
        Some(name) if name.ends_with(".toml") => Some(Experiment::load(name.as_ref())?),
        Some(name) => Some(Experiment::load(&paths.experiment(name))?),
        None => None,
    };
    let experiment_loop = exp
        .as_ref()
        .map_or_else(LoopSettings::default, |e| e.loop_settings.clone());
    let entry = match &exp {
        Some(e) => experiment_entry(e, a.strategy, a.preset.as_deref(), &found[0].0, &a.vehicle)?,
        None => None,
    };
    if let (Some(e), None) = (&exp, &entry) {
        eprintln!(
            "note: experiment `{}` has no `{}` entry: its loop and predictor, the strategy's default settings",
            e.name,
            a.strategy.name()
        );
    }
    let mut strategy = entry.unwrap_or_else(|| {
        crate::experiment::StrategySpec::new(a.strategy, "cli", toml::Table::new())
    });
    let mut loop_settings = strategy.loop_settings(&experiment_loop);
    if let Some(n) = a.max_cycles {
        loop_settings.max_cycles = Some(n);
    }
    if let Some(p) = &a.settings {
        strategy.settings =
            crate::registry::read_settings_file(p, a.strategy, &loop_settings.grid())?;
        strategy.preset = "cli".into();
    }
    let predictor = a
        .predictor
        .or(strategy.predictor)
        .or(exp.as_ref().map(|e| e.predictor))
        .unwrap_or(PredictorKind::UkfPw);
    let seed = a
        .seed
        .or_else(|| exp.as_ref().and_then(|e| e.seeds.first().copied()))
        .unwrap_or(0);
    let spec = RunSpec {
        scenario: found[0].0.clone(),
        scenario_path: found[0].1.clone(),
        vehicle: a.vehicle.clone(),
        strategy,
        predictor,
        seed,
        loop_settings,
        variant: None,
    };
    let out = execute(&spec, "adhoc", paths, &Cache::default());
    if a.save {
        write_run(
            ResultsDir::new(paths, "adhoc").run(&out.row.key).path(),
            &out,
        )?;
    }
    let r = &out.row;
    if !r.ok {
        bail!("run failed: {}", r.error);
    }
    let m = &r.metrics;
    println!(
        "scenario   {}  strategy {}  vehicle {}  predictor {}",
        r.scenario, r.strategy, r.vehicle, r.predictor
    );
    println!(
        "energy     {:.1} Wh over {:.2} km = {:.1} Wh/km, dSOC {:.3} %",
        m.energy_wh,
        m.distance_m / 1e3,
        m.wh_per_km,
        100.0 * m.delta_soc
    );
    println!(
        "friction   {:.1} Wh dissipated by friction brakes",
        m.friction_energy_wh
    );
    println!("safety     min gap {:.2} m, min headway {:.2} s, {:.1} s below d_min + h_min v, {} collisions", m.min_gap_m, m.min_headway_s, m.violation_s, m.collisions);
    println!(
        "comfort    RMS accel {:.3} m/s2, RMS jerk {:.3} m/s3, {} gear shifts",
        m.rms_accel_m_s2, m.rms_jerk_m_s3, m.gear_shifts
    );
    println!("solve      {} cycles, mean {:.2} ms, p50 {:.2}, p95 {:.2}, p99 {:.2}, max {:.2} ms, {} over budget, statuses {}", m.n_cycles, m.solve_mean_ms, m.solve_p50_ms, m.solve_p95_ms, m.solve_p99_ms, m.solve_max_ms, m.over_budget, m.statuses);
    if let Some(g) = crate::metrics::GapStats::of_cycles(&out.cycles) {
        println!("certified  {g}");
    }
    println!(
        "fallbacks  {} of {} cycles (status not a solution, or the harness replaced the plan)",
        m.fallbacks, m.n_cycles
    );
    if m.n_cycles > 0 && m.fallbacks as usize >= m.n_cycles as usize {
        bail!(
            "every one of the {} cycles fell back (statuses {}): {} produced no usable plan, so these numbers measure the fallback controller, not the strategy",
            m.n_cycles,
            m.statuses,
            r.strategy
        );
    }
    Ok(())
}

#[derive(Subcommand)]
pub enum ScenarioCommand {
    /// One line per scenario: duration, distance, lead stops, signals, connected share, speeds.
    List,
    /// Details of one scenario (`suite/run`) or of every run of a suite.
    Show {
        /// A suite (`paper-sumo`) or a scenario (`paper-sumo/run-01`).
        name: String,
    },
    /// Check every committed trace. Errors (unusable: time backwards, speed < 0,
    /// positions inconsistent with speeds, ego not behind the lead, a recording cut
    /// before the road's end, a scenario that cannot be loaded) fail; warnings
    /// (unusual but valid: a green wave, a red-light runner) are printed only.
    Validate {
        /// A suite or scenario (default: all).
        name: Option<String>,
    },
    /// Regenerate a SUMO suite with the pinned SUMO (`pip install -r scenarios/requirements.txt`).
    Generate {
        /// `paper-sumo` or `th55-like`.
        suite: String,
        /// Only this run (e.g. `run-01`).
        #[arg(long)]
        run: Option<String>,
        /// Write the regenerated traces into this directory instead of
        /// scenarios/<suite>/ (the global `--out` is where results/ and reports/ go).
        #[arg(long, value_name = "DIR")]
        into: Option<std::path::PathBuf>,
    },
}

pub fn scenarios(paths: &Paths, c: ScenarioCommand) -> Result<()> {
    let list = match &c {
        ScenarioCommand::List => manifest::discover(&paths.scenarios())?,
        ScenarioCommand::Show { name } => manifest::resolve(&paths.scenarios(), name)?,
        ScenarioCommand::Validate { name } => return validate(paths, name.as_deref()),
        ScenarioCommand::Generate { suite, run, into } => {
            return generate(paths, suite, run.as_deref(), into.as_deref())
        }
    };
    println!(
        "{:<24} {:>8} {:>9} {:>6} {:>8} {:>6} {:>13}",
        "scenario", "dur [s]", "dist [m]", "stops", "signals", "CV %", "lead v [m/s]"
    );
    let mut broken = Vec::new();
    for (id, path) in &list {
        // One broken scenario must not hide the others: print it with its error
        // and fail at the end.
        let sc = match manifest::load_scenario(path) {
            Ok(sc) => sc,
            Err(e) => {
                println!("{id:<24} error: {e}");
                broken.push(id.clone());
                continue;
            }
        };
        let vmax = sc.lead.speed.iter().copied().fold(0.0, f64::max);
        let vmin = sc.lead.speed.iter().copied().fold(f64::INFINITY, f64::min);
        let n_veh = sc.vehicles.len().max(1);
        println!(
            "{:<24} {:>8.1} {:>9.0} {:>6} {:>8} {:>6.0} {:>6.1}-{:<6.1}",
            id,
            sc.duration_s(),
            sc.lead_distance_m(),
            sc.lead_stops(),
            sc.signals.len(),
            100.0 * sc.connected.len() as f64 / n_veh as f64,
            vmin,
            vmax
        );
        if let ScenarioCommand::Show { .. } = c {
            for s in &sc.signals {
                println!(
                    "    signal {:<10} at {:>8.1} m, {} phase changes",
                    s.id,
                    s.pos_m,
                    s.changes.len()
                );
            }
            for (k, v) in &sc.provenance {
                println!("    {k}: {v}");
            }
        }
    }
    if !broken.is_empty() {
        bail!(
            "{} of {} scenarios cannot be loaded: {} (errors listed above)",
            broken.len(),
            list.len(),
            broken.join(", ")
        );
    }
    Ok(())
}

fn validate(paths: &Paths, name: Option<&str>) -> Result<()> {
    use ecoshift_models::scenario::validate::validate_path;
    let list = match name {
        Some(n) => manifest::resolve(&paths.scenarios(), n)?,
        None => manifest::discover(&paths.scenarios())?,
    };
    let (mut bad, mut warned) = (0, 0);
    for (id, path) in &list {
        // A scenario that cannot be loaded is one more failure: report it and go on.
        let findings = match validate_path(path) {
            Ok((_, f)) => f,
            Err(e) => {
                println!("FAIL  {id}");
                println!("      {e}");
                bad += 1;
                continue;
            }
        };
        let errors = findings.iter().filter(|f| f.is_error()).count();
        let status = match (errors, findings.len()) {
            (0, 0) => "ok   ",
            (0, _) => "warn ",
            _ => "FAIL ",
        };
        println!("{status} {id}");
        for f in &findings {
            println!("      {}", f.sentence(path));
        }
        bad += usize::from(errors > 0);
        warned += usize::from(errors == 0 && !findings.is_empty());
    }
    if bad > 0 {
        bail!(
            "{bad} of {} scenarios have errors (unusable data, listed above)",
            list.len()
        );
    }
    println!(
        "{} scenarios valid ({warned} with warnings only: unusual but usable)",
        list.len()
    );
    Ok(())
}

fn generate(
    paths: &Paths,
    suite: &str,
    run: Option<&str>,
    out: Option<&std::path::Path>,
) -> Result<()> {
    let script = paths.scenarios().join("generate/generate.py");
    let mut cmd = std::process::Command::new("python3");
    cmd.arg(&script).arg(suite);
    if let Some(r) = run {
        cmd.arg("--run").arg(r);
    }
    if let Some(o) = out {
        cmd.arg("--out").arg(o);
    }
    let t0 = std::time::Instant::now();
    let status = cmd.status().map_err(|e| anyhow::anyhow!("cannot start python3 for {}: {e} (install Python 3 and `pip install -r scenarios/requirements.txt`)", script.display()))?;
    if !status.success() {
        bail!("scenario generation failed ({status}); see the message above");
    }
    println!("generated {suite} in {:.1} s", t0.elapsed().as_secs_f64());
    Ok(())
}

#[derive(Args)]
pub struct FitPowerArgs {
    /// Vehicle name (vehicles/<name>.toml) or path.
    #[arg(long)]
    pub vehicle: String,
}

pub fn fit_power(paths: &Paths, a: FitPowerArgs) -> Result<()> {
    let v = Vehicle::load(&vehicle_path(paths, &a.vehicle)?)?;
    let f = v.power_fit;
    println!("P_drv ~ p00 + p10 w + p01 T + p11 w T  (W; w in rad/s, T in Nm)");
    println!(
        "vehicle {}: {} grid points, motoring region 0 <= T <= T_max(w), 0 <= w <= {:.0} rad/s",
        v.name(),
        f.n_points,
        f.max_speed_rad_s
    );
    println!("{:<10} {:>12} {:>12}", "", "ecoshift", "paper");
    for (name, ours, paper) in [
        ("p00", f.p00, PAPER_COEFFS[0]),
        ("p10", f.p10, PAPER_COEFFS[1]),
        ("p01", f.p01, PAPER_COEFFS[2]),
        ("p11", f.p11, PAPER_COEFFS[3]),
    ] {
        println!("{name:<10} {ours:>12.4} {paper:>12.4}");
    }
    println!("{:<10} {:>12.4} {:>12.4}", "R^2", f.r2, PAPER_R2);
    println!(
        "{:<10} {:>11.2}% {:>11.2}%",
        "median err", f.median_pct_error, PAPER_MEDIAN_PCT
    );
    let both = ecoshift_models::power_fit::fit_power_model(
        &v.motor,
        &v.envelope,
        &v.config,
        ecoshift_models::power_fit::FitRegion::Both,
    );
    println!(
        "(fitted over motoring and generating instead: p00 {:.1}, p10 {:.3}, p01 {:.3}, p11 {:.4}, R^2 {:.4}, median {:.2} %: losses even in T leave p01 = 0)",
        both.p00, both.p10, both.p01, both.p11, both.r2, both.median_pct_error
    );
    Ok(())
}

#[derive(Args)]
pub struct ReportArgs {
    /// Experiment name (experiments/<name>.toml, results in results/<name>/) or `all` (= paper).
    pub experiment: String,
    /// Report even when some of the experiment's runs have no results; the report
    /// then lists the missing runs at its top (without it, `report` fails naming them).
    #[arg(long)]
    pub allow_partial: bool,
}

pub fn report(paths: &Paths, a: ReportArgs) -> Result<()> {
    let name = experiment_named(a.experiment);
    let c = crate::report::write_report(paths, &name, a.allow_partial)?;
    print_report_line(paths, &name, &c);
    Ok(())
}

#[derive(Args)]
pub struct ExportArgs {
    /// Scenario id (`suite/run`) or unique run name.
    #[arg(long)]
    pub scenario: String,
    /// Control cycle (0-based) whose instance to write.
    #[arg(long)]
    pub cycle: usize,
    /// Vehicle name in vehicles/ or a vehicle TOML file.
    #[arg(long, default_value = "three-speed")]
    pub vehicle: String,
    /// File format of the instance.
    #[arg(long, value_enum, default_value = "mps")]
    pub format: ExportFormat,
    /// The lead predictor the closed loop runs with up to the cycle.
    #[arg(long, value_enum, default_value = "ukf-pw")]
    pub predictor: PredictorKind,
    /// `miqp` settings as a TOML file (default: `miqp`'s defaults, the `default`
    /// formulation: McCormick over (v, F_r), the cutoff on the v^2 SOS2 set).
    #[arg(long)]
    pub settings: Option<std::path::PathBuf>,
    /// Write the files into this directory (default: instances/ under the global
    /// `--out`, i.e. under the repository root when it is not given).
    #[arg(long, value_name = "DIR")]
    pub into: Option<std::path::PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ExportFormat {
    /// Free MPS with SOS and QUADOBJ sections.
    Mps,
    /// CPLEX LP.
    Lp,
    /// Our JSON instance (problem + our solver's result).
    Json,
    /// All three.
    All,
}

pub fn export(paths: &Paths, a: ExportArgs) -> Result<()> {
    let found = one_scenario(paths, &a.scenario)?;
    let sc = manifest::load_scenario(&found[0].1)?;
    let veh = Vehicle::load(&vehicle_path(paths, &a.vehicle)?)?;
    // capture_instance runs the default loop.
    let grid = LoopSettings::default().grid();
    let table: toml::Table = match &a.settings {
        Some(p) => crate::registry::read_settings_file(p, StrategyKind::Miqp, &grid)?,
        None => toml::Table::new(),
    };
    let settings = crate::registry::miqp_settings(&table, &grid).map_err(anyhow::Error::msg)?;
    // The state at the cycle is where miqp's own plans took the car, so the loop
    // runs miqp on every cycle before it: say so, as each may take the budget.
    eprintln!(
        "running miqp in closed loop over cycles 0..={} of {} (each up to the {:.1} s budget) to reach the state of cycle {}",
        a.cycle,
        sc.id,
        LoopSettings::default().budget_s,
        a.cycle
    );
    let inst = crate::export::capture_instance(&sc, &veh, settings, a.predictor, a.cycle)?;
    let stem = format!(
        "{}__c{:03}__{}",
        sc.id.replace('/', "+"),
        a.cycle,
        veh.name()
    );
    let into = a.into.unwrap_or_else(|| paths.out.join("instances"));
    std::fs::create_dir_all(&into).with_context(|| format!("creating {}", into.display()))?;
    let mut written = Vec::new();
    let mut put = |ext: &str, text: String| -> Result<()> {
        let p = into.join(format!("{stem}.{ext}"));
        crate::table::write_atomic(&p, text.as_bytes())?;
        written.push(p);
        Ok(())
    };
    use ecoshift_strategies::export::{write_lp, write_mps};
    match a.format {
        ExportFormat::Mps => put("mps", write_mps(&inst.problem))?,
        ExportFormat::Lp => put("lp", write_lp(&inst.problem))?,
        ExportFormat::Json => put("json", serde_json::to_string(&inst)?)?,
        ExportFormat::All => {
            put("mps", write_mps(&inst.problem))?;
            put("lp", write_lp(&inst.problem))?;
            put("json", serde_json::to_string(&inst)?)?;
        }
    }
    let ours = inst.ours.as_ref();
    println!(
        "{} cycle {} ({} s): {} variables, our status {}, objective {}",
        sc.id,
        a.cycle,
        inst.meta
            .get("time_s")
            .and_then(serde_json::Value::as_f64)
            .map_or("?".into(), |t| format!("{t:.1}")),
        inst.problem.n_vars(),
        ours.map_or("-", |o| o.status.as_str()),
        ours.and_then(|o| o.objective)
            .map_or("-".into(), |v| format!("{v:.6}"))
    );
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}

#[derive(Subcommand)]
pub enum PredictionCommand {
    /// RMSE of ukf-pw, constant-speed, constant-acceleration and cf-rollout at horizons 1-10 s,
    /// for connected shares 0/25/50/100 %, plus coverage of +-beta sigma.
    Eval {
        /// Suite or scenario id.
        suite: String,
        /// Seed for choosing the connected vehicles.
        #[arg(long, default_value_t = 2026)]
        seed: u64,
    },
}

pub fn prediction(paths: &Paths, c: PredictionCommand) -> Result<()> {
    match c {
        PredictionCommand::Eval { suite, seed } => {
            let t = crate::prediction_eval::run(paths, &suite, seed)?;
            println!("{}", t.to_markdown());
            println!("tables -> {}", paths.results("prediction").display());
            println!(
                "report -> {}",
                paths
                    .reports("prediction")
                    .join(suite.replace('/', "+"))
                    .join("report.md")
                    .display()
            );
            Ok(())
        }
    }
}

#[derive(Args)]
pub struct SlurmArgs {
    /// Experiment name (experiments/<name>.toml).
    pub experiment: String,
    /// Array tasks = shards (default: min(8, number of runs); capped at the number of runs).
    #[arg(long)]
    pub array: Option<usize>,
    /// Slurm partition (default: the cluster's default partition).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per array task, HH:MM:SS or D-HH:MM:SS (default: 3x the slowest
    /// shard's estimated wall time, plus 10 minutes: its cost over its CPUs, but at
    /// least its longest run's, since one run uses one core).
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs per array task (= the shard's --jobs).
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Memory per task (sbatch --mem), e.g. 4G.
    #[arg(long)]
    pub mem: Option<String>,
    /// The ecoshift binary the jobs run (default: this one; use the release build).
    #[arg(long)]
    pub binary: Option<std::path::PathBuf>,
    /// Print the scripts and the sbatch commands; write and submit nothing.
    #[arg(long, conflicts_with = "submit")]
    pub dry_run: bool,
    /// Submit with `sbatch --parsable`: the array (only shards with missing runs),
    /// then the gather job with --dependency=afterok:<array job id>.
    #[arg(long)]
    pub submit: bool,
    /// When the gather job may start: `ok` (afterok, every task succeeded) or
    /// `any` (afterany: it then fails itself, naming incomplete shards).
    #[arg(long, value_enum, default_value = "ok")]
    pub gather_after: GatherAfter,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum GatherAfter {
    Ok,
    Any,
}

pub fn slurm(paths: &Paths, a: SlurmArgs) -> Result<()> {
    use crate::slurm::{array_list, format_time, sbatch, validate_time, SlurmJob};
    let exp = Experiment::load(&paths.experiment(&a.experiment))?;
    let specs = crate::runner::expand(&exp, paths)?;
    if specs.is_empty() {
        bail!("experiment `{}` has no runs", exp.name);
    }
    let keys: Vec<String> = specs.iter().map(|s| s.key(paths)).collect();
    let (n, capped) = crate::slurm::shard_count(a.array, specs.len())?;
    if let Some(note) = capped {
        println!("{note}");
    }
    if a.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    let costs = crate::shard::estimated_costs(&specs);
    let items: Vec<(String, f64)> = keys.iter().cloned().zip(costs.iter().copied()).collect();
    let shard_of = crate::shard::partition(&items, n);
    let loads = crate::shard::loads(&items, &shard_of, n);
    let total: f64 = costs.iter().sum();
    let max_load = loads.iter().copied().fold(0.0, f64::max);
    let missing: Vec<bool> = keys
        .iter()
        .map(|k| !ResultsDir::new(paths, &exp.name).run(k).summary().is_file())
        .collect();
    let mut todo_shards: Vec<usize> = shard_of
        .iter()
        .zip(&missing)
        .filter(|(_, m)| **m)
        .map(|(s, _)| *s)
        .collect();
    todo_shards.sort_unstable();
    todo_shards.dedup();
    let time = match a.time {
        Some(t) => {
            validate_time(&t)?;
            t
        }
        None => format_time(crate::slurm::default_time_s(
            &items,
            &shard_of,
            n,
            a.cpus_per_task,
        )),
    };
    let binary = match a.binary {
        Some(b) => b,
        None => std::env::current_exe()?,
    };
    let binary = binary.canonicalize().unwrap_or(binary);
    let abs = |p: &std::path::Path| p.canonicalize().unwrap_or_else(|_| p.to_owned());
    let job = SlurmJob {
        experiment: exp.name.clone(),
        array: n,
        partition: a.partition,
        time,
        cpus_per_task: a.cpus_per_task,
        mem: a.mem,
        binary: binary.clone(),
        root: abs(&paths.root),
        out: abs(&paths.out),
        dir: abs(&paths.out)
            .join("results")
            .join(&exp.name)
            .join("slurm"),
    };
    println!(
        "{}: {} runs, {} without results, in {n} shards; estimated cost {:.0} s in all, largest shard {:.0} s, smallest {:.0} s (scenario duration x strategy weight)",
        exp.name,
        specs.len(),
        missing.iter().filter(|m| **m).count(),
        total,
        max_load,
        loads.iter().copied().fold(f64::INFINITY, f64::min)
    );
    if binary.components().any(|c| c.as_os_str() == "debug") {
        println!(
            "note: {} is a debug build; build with `cargo build --release` (or pass --binary)",
            binary.display()
        );
    }
    let array_arg = if todo_shards.len() == n {
        None
    } else {
        Some(format!("--array={}", array_list(&todo_shards)))
    };
    let dep = match a.gather_after {
        GatherAfter::Ok => "afterok",
        GatherAfter::Any => "afterany",
    };
    let show_cmds = |array_id: &str| {
        if todo_shards.is_empty() {
            println!("every run has results: only the gather job is needed");
            println!("  sbatch --parsable {}", job.gather_script_path().display());
        } else {
            println!(
                "  sbatch --parsable {}{}",
                array_arg
                    .as_ref()
                    .map_or(String::new(), |a| format!("{a} ")),
                job.array_script_path().display()
            );
            println!(
                "  sbatch --parsable --dependency={dep}:{array_id} --kill-on-invalid-dep=yes {}",
                job.gather_script_path().display()
            );
        }
    };
    if a.dry_run {
        println!(
            "\n# {} (not written: --dry-run)",
            job.array_script_path().display()
        );
        print!("{}", job.array_script());
        println!(
            "\n# {} (not written: --dry-run)",
            job.gather_script_path().display()
        );
        print!("{}", job.gather_script());
        println!("\nwould submit:");
        show_cmds("<array job id>");
        return Ok(());
    }
    job.write()?;
    println!(
        "wrote {} and {}",
        job.array_script_path().display(),
        job.gather_script_path().display()
    );
    if !a.submit {
        println!("submit with `--submit`, or by hand:");
        show_cmds("<array job id>");
        return Ok(());
    }
    let gather_id = if todo_shards.is_empty() {
        println!("every run has results: submitting only the gather job");
        sbatch(&[], &job.gather_script_path())?
    } else {
        let args: Vec<String> = array_arg.iter().cloned().collect();
        let array_id = sbatch(&args, &job.array_script_path())?;
        println!(
            "submitted array job {array_id} (shards {} of {n})",
            array_list(&todo_shards)
        );
        sbatch(
            &[
                format!("--dependency={dep}:{array_id}"),
                "--kill-on-invalid-dep=yes".into(),
            ],
            &job.gather_script_path(),
        )?
    };
    println!("submitted gather job {gather_id}");
    println!("logs -> {}", job.logs().display());
    Ok(())
}
