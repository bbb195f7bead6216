//! The results folder as `report` reads it: a small real experiment (the follower
//! on the drive cycles, both vehicles) is benched once into the work dir; each
//! case damages one of its files and rebuilds the report. The oracle is the
//! report of the undamaged folder: a report that differs without an error is a
//! silent success with wrong numbers.

use super::targets::Outcome;
use crate::results::Paths;
use std::path::{Path, PathBuf};

const EXP: &str = "fuzz-results";

fn paths(work: &Path) -> Paths {
    Paths {
        root: work.to_owned(),
        out: work.join("out"),
    }
}

/// Benches the experiment and keeps its report as the oracle.
pub fn setup(work: &Path) -> anyhow::Result<()> {
    let p = paths(work);
    let mut exp = crate::experiment::Experiment::load(&work.join("experiments/quick.toml"))?;
    exp.name = EXP.into();
    exp.suites = vec!["cycles".into()];
    exp.strategies
        .retain(|s| s.kind == crate::registry::StrategyKind::Follower);
    let opts = crate::runner::BenchOptions {
        rerun: true,
        jobs: 1,
        progress: false,
        shard: None,
    };
    crate::runner::run_experiment(&exp, &p, &opts)?;
    crate::report::write_report(&p, EXP, false)?;
    std::fs::copy(report_md(work), work.join("oracle-report.md"))?;
    Ok(())
}

fn report_md(work: &Path) -> PathBuf {
    paths(work).reports(EXP).join("report.md")
}

/// The files a case may damage (relative to the work dir).
pub fn files(work: &Path) -> Vec<PathBuf> {
    let res = Path::new("out/results").join(EXP);
    let mut out: Vec<PathBuf> = [
        "cycles.parquet",
        "provenance.json",
        "tables.json",
        crate::results::file::FIGURE_INPUTS,
    ]
    .iter()
    .map(|f| res.join(f))
    .collect();
    for e in std::fs::read_dir(work.join(&res).join("runs"))
        .into_iter()
        .flatten()
        .flatten()
    {
        for f in ["summary.json", "steps.parquet", "cycles.parquet"] {
            out.push(res.join("runs").join(e.file_name()).join(f));
        }
    }
    out.sort();
    out.retain(|f| work.join(f).is_file());
    out
}

pub fn check(work: &Path) -> Outcome {
    match crate::report::write_report(&paths(work), EXP, false) {
        Err(e) => Outcome::Rejected(format!("{e:#}")),
        Ok(_) => {
            let got = std::fs::read_to_string(report_md(work)).unwrap_or_default();
            let want = std::fs::read_to_string(work.join("oracle-report.md")).unwrap_or_default();
            if got == want {
                Outcome::Accepted
            } else {
                let line = got
                    .lines()
                    .zip(want.lines())
                    .find(|(a, b)| a != b)
                    .map_or(String::new(), |(a, b)| format!(": `{a}` instead of `{b}`"));
                Outcome::Wrong(format!("report.md differs from the undamaged one{line}"))
            }
        }
    }
}
