//! `ecoshift`: the command line. See `ecoshift --help` and each command's `--help`.

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};
use ecoshift::cli;

#[derive(Parser)]
#[command(
    name = "ecoshift",
    version,
    about = "Eco-driving control of EVs with multi-speed transmissions: strategies x scenarios on one plant, with measured energy, safety and solve time"
)]
struct Args {
    /// Repository root holding vehicles/, scenarios/, experiments/ (default: found by walking up from the current directory).
    #[arg(long, global = true, env = "ECOSHIFT_ROOT")]
    root: Option<std::path::PathBuf>,
    /// Where results/ and reports/ go (default: the repository root).
    #[arg(long, global = true, env = "ECOSHIFT_OUT")]
    out: Option<std::path::PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run an experiment's whole matrix (strategies x scenarios x vehicles) into results/<name>/ and write its report into reports/<name>/. `all` runs `paper`. `--shard K/N` runs one shard only, `--gather` gathers the shards.
    Bench(cli::BenchArgs),
    /// Write (and with --submit, submit) a Slurm job array running an experiment's shards (`bench <exp> --shard K/N`) plus a dependent gather job.
    Slurm(cli::SlurmArgs),
    /// Run one strategy on one scenario with one vehicle and print its metrics.
    Run(cli::RunArgs),
    /// List, show, validate or generate scenarios.
    Scenarios {
        #[command(subcommand)]
        command: cli::ScenarioCommand,
    },
    /// Fit the paper's P_drv = p00 + p10 w + p01 T + p11 w T to a vehicle's motor map and compare with the paper.
    FitPower(cli::FitPowerArgs),
    /// Rebuild reports/<experiment>/ from results/<experiment>/ only (outside the repository: the results/ under --out, else under the current directory).
    Report(cli::ReportArgs),
    /// Evaluate lead predictors on a suite: RMSE at horizons 1-10 s per connected-vehicle share.
    Prediction {
        #[command(subcommand)]
        command: cli::PredictionCommand,
    },
    /// Write the exact MIQP instance `miqp` solved at one control cycle (MPS, LP or JSON).
    Export(cli::ExportArgs),
    /// Record, list or export the recorded control cycles in benches/instances/.
    Instances {
        #[command(subcommand)]
        command: ecoshift::perf_cli::InstancesCommand,
    },
    /// Performance gates on the recorded instances: solver work counts and callgrind instruction counts against committed baselines.
    Gate {
        #[command(subcommand)]
        command: ecoshift::perf_cli::GateCommand,
    },
    /// Damage the repository's real input files (seeded) and feed them to every parser: prints cases, errors by kind and panics per parser; fails on any panic, error naming no file, or silently wrong success.
    Fuzz(ecoshift::fuzz::cli::FuzzArgs),
}

fn main() {
    reset_sigpipe();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    if let Err(e) = real_main() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// Rust ignores SIGPIPE, so a write to a closed pipe (`ecoshift scenarios list |
/// head -1`) fails and `println!` panics. Restoring the default action makes the
/// process end quietly on it (status 141, as `ls | head` does), for every command.
fn reset_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any other thread exists;
    // SIG_DFL is a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn real_main() -> Result<()> {
    let args = Args::parse();
    let root = match (args.root, find_root()) {
        (Some(r), _) => r,
        (None, Ok(r)) => r,
        // `report` reads only results/, so it runs on a results folder copied
        // anywhere: results/ and reports/ then live under --out or here.
        (None, Err(_)) if matches!(args.command, Command::Report(_)) => match &args.out {
            Some(o) => o.clone(),
            None => std::env::current_dir()?,
        },
        (None, Err(e)) => return Err(e),
    };
    let mut paths = ecoshift::results::Paths::new(root);
    if let Some(out) = args.out {
        std::fs::create_dir_all(&out)?;
        paths.out = out;
    }
    match args.command {
        Command::Bench(a) => cli::bench(&paths, a),
        Command::Slurm(a) => cli::slurm(&paths, a),
        Command::Run(a) => cli::run(&paths, a),
        Command::Scenarios { command } => cli::scenarios(&paths, command),
        Command::FitPower(a) => cli::fit_power(&paths, a),
        Command::Report(a) => cli::report(&paths, a),
        Command::Export(a) => cli::export(&paths, a),
        Command::Prediction { command } => cli::prediction(&paths, command),
        Command::Instances { command } => ecoshift::perf_cli::instances_cmd(&paths, command),
        Command::Gate { command } => ecoshift::perf_cli::gate_cmd(&paths, command),
        Command::Fuzz(a) => ecoshift::fuzz::cli::fuzz(&paths, a),
    }
}

fn find_root() -> Result<std::path::PathBuf> {
    let mut dir = std::env::current_dir()?;
    loop {
        if dir.join("vehicles").is_dir() && dir.join("scenarios").is_dir() {
            return Ok(dir);
        }
        if !dir.pop() {
            bail!("cannot find the ecoshift repository (a directory with vehicles/ and scenarios/); run from inside it or pass --root");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Args;
    use clap::CommandFactory;

    /// Every argument of every command says what it is: `--help` is the manual.
    #[test]
    fn every_argument_has_help() {
        fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for a in cmd.get_arguments() {
                let id = a.get_id().as_str();
                if matches!(id, "help" | "version") {
                    continue;
                }
                if a.get_help().is_none() && a.get_long_help().is_none() {
                    missing.push(format!("{path} {id}"));
                }
            }
            for sub in cmd.get_subcommands() {
                if sub.get_name() == "help" {
                    continue;
                }
                if sub.get_about().is_none() {
                    missing.push(format!("{path} {} (the command)", sub.get_name()));
                }
                walk(sub, &format!("{path} {}", sub.get_name()), missing);
            }
        }
        let mut missing = Vec::new();
        let mut cmd = Args::command();
        cmd.build();
        walk(&cmd, "ecoshift", &mut missing);
        assert!(
            missing.is_empty(),
            "arguments without help:\n{}",
            missing.join("\n")
        );
    }
}
