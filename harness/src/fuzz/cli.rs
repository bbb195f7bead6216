//! `ecoshift fuzz [--cases N] [--seed S] [--parser NAME]`.

use crate::results::Paths;
use anyhow::{bail, Result};

#[derive(clap::Args)]
pub struct FuzzArgs {
    /// Cases per parser (the results folder gets a tenth: each rebuilds a report).
    #[arg(long, default_value_t = 1000)]
    pub cases: usize,
    /// Seed of every mutation (the same seed tries the same cases).
    #[arg(long, default_value_t = 18)]
    pub seed: u64,
    /// Only parsers whose name contains this, e.g. `FCD`.
    #[arg(long)]
    pub parser: Option<String>,
    /// Fewer cases for one parser: `--limit "SUMO FCD=3000"` (repeatable; the
    /// SUMO files are the slowest to load).
    #[arg(long, value_name = "PARSER=N")]
    pub limit: Vec<String>,
    /// Findings printed per parser and kind.
    #[arg(long, default_value_t = 5)]
    pub show: usize,
}

pub fn fuzz(paths: &Paths, a: FuzzArgs) -> Result<()> {
    let work = std::env::temp_dir().join(format!("ecoshift-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work)?;
    let t0 = std::time::Instant::now();
    let mut limits = std::collections::BTreeMap::new();
    for l in &a.limit {
        let Some((name, n)) = l.rsplit_once('=') else {
            bail!("--limit `{l}`: expected PARSER=N");
        };
        let n: usize = n
            .trim()
            .parse()
            .map_err(|e| anyhow::anyhow!("--limit `{l}`: {e}"))?;
        limits.insert(name.trim().to_owned(), n);
    }
    let result = super::setup(&paths.root, &work)
        .map(|()| super::run(&work, a.cases, a.seed, a.parser.as_deref(), &limits));
    let _ = std::fs::remove_dir_all(&work);
    let results = result?;
    super::print(&results, a.show);
    println!("seed {}, {:.1} s", a.seed, t0.elapsed().as_secs_f64());
    let failures: usize = results.iter().map(|(_, t)| t.failures()).sum();
    if failures > 0 {
        bail!("{failures} fuzz cases broke the property (listed above)");
    }
    Ok(())
}
