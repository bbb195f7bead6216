//! `prediction eval <suite>`: RMSE of the predicted lead position and speed at
//! horizons 1–10 s per predictor and connected-vehicle share, coverage of ±βσ,
//! written as tables and an RMSE-vs-horizon figure.

use crate::results::Paths;
use crate::table::{rows_to_df, write_csv, write_parquet};
use anyhow::Result;
use ecoshift_models::scenario::manifest;
use ecoshift_prediction::eval::{default_predictors, evaluate, EvalTable};
use ecoshift_prediction::PwConfig;

pub fn run(paths: &Paths, suite: &str, seed: u64) -> Result<EvalTable> {
    let list = manifest::resolve(&paths.scenarios(), suite)?;
    let scenarios = list
        .iter()
        .map(|(_, p)| manifest::load_scenario(p))
        .collect::<Result<Vec<_>, _>>()?;
    let cfg = PwConfig::load(&paths.root.join("prediction/config/pw.toml"))?;
    let table = evaluate(
        &scenarios,
        &default_predictors(&cfg),
        &[0.0, 0.25, 0.5, 1.0],
        seed,
    );
    let dir = paths.results("prediction").join(suite.replace('/', "+"));
    let mut df = rows_to_df(&table.rows)?;
    write_parquet(&dir.join("rmse.parquet"), &mut df)?;
    write_csv(&dir.join("rmse.csv"), &mut df)?;
    let mut c = rows_to_df(&table.counters)?;
    write_csv(&dir.join("counters.csv"), &mut c)?;
    let md = table.to_markdown();
    let rep = paths.reports("prediction").join(suite.replace('/', "+"));
    // The figure's markdown link points into figures/, as in every report.
    let figures = rep.join("figures");
    std::fs::create_dir_all(&figures)?;
    let fig = crate::report::prediction_figure(&table, &figures, suite)?;
    let p = crate::provenance::Provenance::collect(paths);
    let stamp = format!(
        "Generated from commit `{}`{} on {} ({} cores) by `ecoshift prediction eval {suite} --seed {seed}`.",
        p.commit,
        if p.dirty { " (with uncommitted changes)" } else { "" },
        p.machine,
        p.cpus,
    );
    crate::table::write_atomic(
        &rep.join("report.md"),
        format!("# Prediction: `{suite}`\n\n{stamp}\n\n{md}\n{fig}").as_bytes(),
    )?;
    Ok(table)
}
