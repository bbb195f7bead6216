//! The ecoshift harness: runs of the closed loop, experiment runner, results tables,
//! reports and the command line.
//!
//! * [`sim`]: the experiment's `[loop]` settings and the harness's observer of the
//!   one closed loop, which lives in [`ecoshift_models::closed_loop`] (plan check
//!   and IDM fallback, safety filter, recorded steps and cycles).
//! * [`metrics`]: per-run energy, safety, comfort and solve-time statistics.
//! * [`registry`]: strategy and predictor names to implementations.
//! * [`results`]: the results folder's files, run keys and the per-run row.
//! * [`experiment`], [`runner`]: experiments as data, resumable parallel runs;
//!   [`resume`] (which runs' files can be trusted), [`lock`] (one bench per experiment).
//! * [`shard`], [`slurm`]: sharded benches and Slurm job-array scripts.
//! * [`table`]: polars tables and atomic writers. [`report`]: Markdown + figures,
//!   from the results folder only ([`figure_inputs`]: what the bench records for them).
//! * [`fuzz`]: damaged real input files against every parser (`ecoshift fuzz`).
//! * [`instances`], [`gate`]: the recorded instance set and the performance gates.

pub mod cli;
#[cfg(test)]
mod cv_share_tests;
#[cfg(test)]
mod emergency_tests;
pub mod experiment;
pub mod export;
pub mod figure_inputs;
pub mod fuzz;
pub mod gate;
pub mod instances;
pub mod lock;
pub mod metrics;
pub mod perf_cli;
pub mod prediction_eval;
pub mod prediction_value;
pub mod provenance;
pub mod registry;
pub mod report;
pub mod results;
pub mod resume;
pub mod runner;
pub mod safety;
pub mod shard;
pub mod sim;
pub mod slurm;
pub mod sweep;
pub mod table;
