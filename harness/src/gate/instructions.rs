//! `gate instructions`: instruction counts (callgrind's `Ir`) of one solve per
//! configuration on a few recorded instances, against
//! `benches/baseline/instructions.csv`.
//!
//! Each measurement runs this binary under `valgrind --tool=callgrind` as
//! `gate solve-one --instructions`, with collection switched on only inside
//! [`measured_solve`] (`--collect-atstart=no --toggle-collect=...`), so loading
//! the vehicle and the instance is not counted. Counts are repeatable on a
//! loaded machine but depend on the compiled binary, so the baseline records
//! the rustc that built it; under another rustc the gate warns and skips (it
//! cannot tell a regression from a compiler change) and says how to refresh the
//! baseline. The work-count gate still runs in that case.

use super::{replay, GateFile};
use crate::results::Paths;
use anyhow::{anyhow, bail, Context, Result};
use ecoshift_models::recorded::RecordedCycle;
use ecoshift_models::strategy::{Plan, Strategy};
use ecoshift_models::Vehicle;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The compiler that built this binary (`rustc --version`, from build.rs).
pub const RUSTC: &str = env!("ECOSHIFT_RUSTC");

/// The only code callgrind counts. Not inlined, so its symbol exists.
#[inline(never)]
pub fn measured_solve(
    strategy: &mut dyn Strategy,
    rec: &RecordedCycle,
    vehicle: &Vehicle,
    time_limit_s: f64,
) -> Plan {
    std::hint::black_box(replay(strategy, rec, vehicle, time_limit_s))
}
const TOGGLE: &str = "*gate::instructions::measured_solve*";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstrRow {
    pub config: String,
    pub instance: String,
    pub instructions: u64,
}

/// Measures every (config with an `instructions` table, instance) pair.
pub fn run(paths: &Paths, gates: &GateFile) -> Result<Vec<InstrRow>> {
    let exe = std::env::current_exe()?;
    let tmp = std::env::temp_dir().join(format!("ecoshift-callgrind-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let jobs: Vec<(String, String)> = gates
        .configs
        .iter()
        .filter(|c| c.instructions.is_some())
        .flat_map(|c| {
            gates
                .instructions
                .instances
                .iter()
                .map(|i| (c.name.clone(), i.clone()))
        })
        .collect();
    let rows = jobs
        .par_iter()
        .map(|(cfg, inst)| {
            let out = tmp.join(format!("{cfg}__{inst}.out"));
            let res = std::process::Command::new("valgrind")
                .arg("--tool=callgrind")
                .arg(format!("--callgrind-out-file={}", out.display()))
                .arg("--collect-atstart=no")
                .arg(format!("--toggle-collect={TOGGLE}"))
                .arg(&exe)
                .arg("--root")
                .arg(&paths.root)
                .args([
                    "gate",
                    "solve-one",
                    "--instructions",
                    "--config",
                    cfg,
                    "--instance",
                    inst,
                ])
                .output()
                .map_err(|e| anyhow!("cannot start valgrind: {e} (apt-get install -y valgrind)"))?;
            if !res.status.success() {
                bail!(
                    "callgrind run of {cfg} on {inst} failed ({}):\n{}",
                    res.status,
                    String::from_utf8_lossy(&res.stderr)
                );
            }
            let instructions = read_total(&out)?;
            if instructions == 0 {
                bail!(
                    "{}: no instructions counted (was `{TOGGLE}` found?)",
                    out.display()
                );
            }
            Ok(InstrRow {
                config: cfg.clone(),
                instance: inst.clone(),
                instructions,
            })
        })
        .collect::<Result<Vec<_>>>();
    let _ = std::fs::remove_dir_all(&tmp);
    rows
}

/// The `totals:` (or `summary:`) line of a callgrind output file: total Ir.
fn read_total(path: &Path) -> Result<u64> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    text.lines()
        .find_map(|l| {
            l.strip_prefix("totals:")
                .or_else(|| l.strip_prefix("summary:"))
        })
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .ok_or_else(|| anyhow!("{}: no `totals:` line", path.display()))
}

fn valgrind_version() -> String {
    std::process::Command::new("valgrind")
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_else(|_| "unknown".into())
}

pub fn write_csv(path: &Path, rows: &[InstrRow]) -> Result<()> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.serialize(r)?;
    }
    let body = w.into_inner().map_err(|e| anyhow!("{e}"))?;
    let text = format!(
        "# Instruction counts (callgrind Ir) of `ecoshift gate instructions`; regenerate with `cargo run --release -- gate instructions --update`.\n# rustc: {RUSTC}\n# valgrind: {}\n{}",
        valgrind_version(),
        String::from_utf8_lossy(&body)
    );
    crate::table::write_atomic(path, text.as_bytes())
}

/// The baseline's rows and the rustc it was measured with.
pub fn read_csv(path: &Path) -> Result<(Vec<InstrRow>, String)> {
    let text = std::fs::read_to_string(path).with_context(|| {
        format!(
            "reading {} (create it with `gate instructions --update`)",
            path.display()
        )
    })?;
    let rustc = text
        .lines()
        .find_map(|l| l.strip_prefix("# rustc: "))
        .ok_or_else(|| anyhow!("{}: no `# rustc: ` line", path.display()))?
        .trim()
        .to_owned();
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let rows = r
        .deserialize()
        .enumerate()
        .map(|(i, row)| row.with_context(|| format!("{}: data row {}", path.display(), i + 1)))
        .collect::<Result<_>>()?;
    Ok((rows, rustc))
}

/// Printable comparison and whether it passes.
pub fn compare(max_growth: f64, base: &[InstrRow], now: &[InstrRow]) -> (String, bool) {
    let b: BTreeMap<_, _> = base
        .iter()
        .map(|r| ((r.config.as_str(), r.instance.as_str()), r.instructions))
        .collect();
    let mut text = format!(
        "{:<24} {:<28} {:>15} {:>15} {:>8}\n",
        "config", "instance", "baseline Ir", "now Ir", "change"
    );
    let mut fails = vec![];
    for r in now {
        let Some(&old) = b.get(&(r.config.as_str(), r.instance.as_str())) else {
            fails.push(format!("{} on {}: no baseline", r.config, r.instance));
            continue;
        };
        let ch = (r.instructions as f64 - old as f64) / old as f64;
        if ch > max_growth {
            fails.push(format!(
                "{} on {}: {old} -> {} Ir ({:+.2}%), over the +{:.0}% threshold",
                r.config,
                r.instance,
                r.instructions,
                100.0 * ch,
                100.0 * max_growth
            ));
        }
        text += &format!(
            "{:<24} {:<28} {:>15} {:>15} {:>+7.2}%\n",
            r.config,
            r.instance,
            old,
            r.instructions,
            100.0 * ch
        );
    }
    let pass = fails.is_empty();
    if pass {
        text += &format!(
            "\nPASS: every instruction count within +{:.0}%\n",
            100.0 * max_growth
        );
    } else {
        text += &format!("\nFAIL: {} problem(s)\n", fails.len());
        for f in &fails {
            text += &format!("  {f}\n");
        }
        text += "If the change is intended: cargo run --release -- gate instructions --update\n";
    }
    (text, pass)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threshold_and_callgrind_totals() {
        let r = |n| InstrRow {
            config: "c".into(),
            instance: "i".into(),
            instructions: n,
        };
        assert!(compare(0.05, &[r(1000)], &[r(1050)]).1);
        let (text, pass) = compare(0.05, &[r(1000)], &[r(1051)]);
        assert!(!pass && text.contains("+5.10%"), "{text}");
        let p = std::env::temp_dir().join(format!("ecoshift-cg-{}.out", std::process::id()));
        std::fs::write(&p, "events: Ir\nfn=x\n1 5\nsummary: 1234\ntotals: 1234\n").unwrap();
        assert_eq!(read_total(&p).unwrap(), 1234);
        std::fs::remove_file(&p).unwrap();
    }
}
