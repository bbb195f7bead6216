//! The `instances` and `gate` commands (recorded instance set, work-count and
//! instruction gates); parsed in `main.rs` next to the other commands in `cli`.

use crate::gate::{self, instructions, work, GateFile};
use crate::instances::{self, record};
use crate::results::Paths;
use anyhow::{bail, Context, Result};
use clap::{Subcommand, ValueEnum};
use ecoshift_models::Vehicle;
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum InstancesCommand {
    /// Run the closed loop (nmpc, single-speed, ukf-pw) on the source scenarios and
    /// keep a deterministic selection covering every situation. Refuses to replace
    /// an existing set unless --force.
    Record {
        /// Write the recorded set into this directory (default: benches/instances).
        #[arg(long, value_name = "DIR")]
        into: Option<PathBuf>,
        /// Number of instances (split evenly over the six situations).
        #[arg(long, default_value_t = 42)]
        count: usize,
        /// Source scenarios (repeatable; default: paper-sumo run-01/04/07, th55-like run-01, udds, hwfet).
        #[arg(long)]
        scenario: Vec<String>,
        /// Replace an existing set (then update the gate baselines).
        #[arg(long)]
        force: bool,
    },
    /// One line per recorded instance: situation, time, ego speed, spacing.
    List {
        /// The recorded set to read (default: benches/instances).
        #[arg(long, value_name = "DIR")]
        set: Option<PathBuf>,
    },
    /// Write the `miqp` problem of one recorded instance as MPS or LP.
    Export {
        /// Instance id, as `instances list` prints it.
        #[arg(long)]
        id: String,
        /// File format of the written problem.
        #[arg(long, value_enum, default_value = "mps")]
        format: TextFormat,
        /// Vehicle name in vehicles/ whose MIQP to build at the instance's state.
        #[arg(long, default_value = "three-speed")]
        vehicle: String,
        /// `miqp` settings as a TOML file (default: `miqp`'s defaults).
        #[arg(long)]
        settings: Option<PathBuf>,
        /// Write the file into this directory (default: instances/ under the global `--out`).
        #[arg(long, value_name = "DIR")]
        into: Option<PathBuf>,
        /// The recorded set to read (default: benches/instances).
        #[arg(long, value_name = "DIR")]
        set: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TextFormat {
    Mps,
    Lp,
}

#[derive(Subcommand)]
pub enum GateCommand {
    /// Replay every recorded instance with every configuration of benches/gates.toml
    /// and compare solver work counts and objectives with the baseline.
    Work {
        /// Rewrite benches/baseline/work_counts.csv with this run's counts.
        #[arg(long)]
        update: bool,
        /// Also write this run's rows to a CSV file (e.g. to check determinism).
        #[arg(long)]
        save: Option<PathBuf>,
        /// Only these configurations (repeatable; the comparison then covers only them).
        #[arg(long)]
        config: Vec<String>,
    },
    /// Instruction counts (callgrind) of one solve per configuration on the
    /// representative instances, against benches/baseline/instructions.csv.
    Instructions {
        /// Rewrite benches/baseline/instructions.csv with this run's counts.
        #[arg(long)]
        update: bool,
    },
    /// One replayed solve (what `gate instructions` runs under callgrind).
    SolveOne {
        /// Configuration name in benches/gates.toml.
        #[arg(long)]
        config: String,
        /// Recorded instance id (`instances list`).
        #[arg(long)]
        instance: String,
        /// Use the configuration's instruction-gate settings.
        #[arg(long)]
        instructions: bool,
    },
}

fn gate_file(paths: &Paths) -> Result<GateFile> {
    GateFile::load(&paths.root.join("benches/gates.toml"))
}

pub fn instances_cmd(paths: &Paths, c: InstancesCommand) -> Result<()> {
    match c {
        InstancesCommand::Record {
            into,
            count,
            scenario,
            force,
        } => {
            let out = into.unwrap_or_else(|| instances::default_dir(paths));
            let scenarios = if scenario.is_empty() {
                record::DEFAULT_SCENARIOS
                    .iter()
                    .map(|s| s.to_string())
                    .collect()
            } else {
                scenario
            };
            let t0 = std::time::Instant::now();
            let set = record::record(
                paths,
                &record::RecordOptions {
                    out: &out,
                    count,
                    scenarios,
                    force,
                },
            )?;
            print!("{}", instances::list_table(&set));
            println!(
                "recorded {} instances in {:.1} s -> {}",
                set.len(),
                t0.elapsed().as_secs_f64(),
                out.display()
            );
            Ok(())
        }
        InstancesCommand::List { set } => {
            let dir = set.unwrap_or_else(|| instances::default_dir(paths));
            print!("{}", instances::list_table(&instances::load(&dir)?));
            Ok(())
        }
        InstancesCommand::Export {
            id,
            format,
            vehicle,
            settings,
            into,
            set,
        } => {
            let dir = set.unwrap_or_else(|| instances::default_dir(paths));
            let out = into.unwrap_or_else(|| paths.out.join("instances"));
            let set = instances::load(&dir)?;
            let rec = instances::find(&set, &id)?;
            let veh = Vehicle::load(&crate::cli::vehicle_path(paths, &vehicle)?)?;
            let table: toml::Table = match &settings {
                Some(p) => {
                    let text = std::fs::read_to_string(p)
                        .with_context(|| format!("reading settings {}", p.display()))?;
                    toml::from_str(&text).with_context(|| format!("{}", p.display()))?
                }
                None => toml::Table::new(),
            };
            let lp = matches!(format, TextFormat::Lp);
            let text = instances::export_text(rec, &veh, &table, lp)?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            let p = out.join(format!(
                "{id}__{}.{}",
                veh.name(),
                if lp { "lp" } else { "mps" }
            ));
            crate::table::write_atomic(&p, text.as_bytes())?;
            println!("wrote {}", p.display());
            Ok(())
        }
    }
}

pub fn gate_cmd(paths: &Paths, c: GateCommand) -> Result<()> {
    let mut gates = gate_file(paths)?;
    match c {
        GateCommand::Work {
            update,
            save,
            config,
        } => {
            if !config.is_empty() {
                for name in &config {
                    gates.config(name)?;
                }
                gates.configs.retain(|c| config.contains(&c.name));
            }
            let set = instances::load(&paths.root.join(&gates.work.instances))?;
            let t0 = std::time::Instant::now();
            let (rows, secs) = work::run(paths, &gates, &set)?;
            let wall = t0.elapsed().as_secs_f64();
            let timing: Vec<String> = gates
                .configs
                .iter()
                .zip(&secs)
                .map(|(c, s)| format!("{} {s:.1}", c.name))
                .collect();
            println!(
                "replayed {} instances x {} configs in {wall:.1} s wall (solve seconds per config: {})",
                set.len(),
                gates.configs.len(),
                timing.join(", ")
            );
            if let Some(p) = save {
                work::write_csv(&p, &rows)?;
            }
            let path = paths.root.join(&gates.work.baseline);
            if update {
                if !config.is_empty() {
                    bail!("--update rewrites the whole baseline: run it without --config");
                }
                work::write_csv(&path, &rows)?;
                println!("baseline -> {}", path.display());
                return Ok(());
            }
            let mut base = work::read_csv(&path)?;
            if !config.is_empty() {
                base.retain(|r| config.contains(&r.config));
            }
            let v = work::compare(&gates, &base, &rows);
            print!("{}", v.text);
            if !v.pass {
                bail!("work-count gate failed");
            }
            Ok(())
        }
        GateCommand::Instructions { update } => {
            let path = paths.root.join(&gates.instructions.baseline);
            let baseline = if update {
                None
            } else {
                Some(instructions::read_csv(&path)?)
            };
            if let Some((_, rustc)) = &baseline {
                if rustc != instructions::RUSTC {
                    println!(
                        "WARNING: instruction baseline was measured with `{rustc}`, this binary was built with `{}`; counts are not comparable, gate skipped. Refresh it: cargo run --release -- gate instructions --update",
                        instructions::RUSTC
                    );
                    return Ok(());
                }
            }
            let t0 = std::time::Instant::now();
            let rows = instructions::run(paths, &gates)?;
            println!(
                "{} callgrind solves in {:.1} s",
                rows.len(),
                t0.elapsed().as_secs_f64()
            );
            match baseline {
                None => {
                    instructions::write_csv(&path, &rows)?;
                    for r in &rows {
                        println!("{:<24} {:<28} {:>15}", r.config, r.instance, r.instructions);
                    }
                    println!("baseline -> {}", path.display());
                    Ok(())
                }
                Some((base, _)) => {
                    let (text, pass) =
                        instructions::compare(gates.instructions.max_growth, &base, &rows);
                    print!("{text}");
                    if !pass {
                        bail!("instruction-count gate failed");
                    }
                    Ok(())
                }
            }
        }
        GateCommand::SolveOne {
            config,
            instance,
            instructions: instr,
        } => {
            let c = gates.config(&config)?;
            let set = instances::load(&paths.root.join(&gates.work.instances))?;
            let rec = instances::find(&set, &instance)?;
            let veh = Vehicle::load(&paths.vehicle(&c.vehicle))?;
            let mut st = c.build(instr).map_err(anyhow::Error::msg)?;
            let t0 = std::time::Instant::now();
            let plan =
                instructions::measured_solve(st.as_mut(), rec, &veh, gates.work.time_limit_s);
            let s = &plan.stats;
            println!(
                "{config} on {instance}: {} nodes {} relaxations {} iterations {} objective {:?} in {:.1} ms",
                plan.status.as_str(),
                s.nodes,
                s.relaxations,
                s.iterations,
                s.objective,
                1e3 * t0.elapsed().as_secs_f64()
            );
            let _ = gate::replay;
            Ok(())
        }
    }
}
