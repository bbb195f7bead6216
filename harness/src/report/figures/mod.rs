//! The report's figures (PNG + SVG): the paper's figures with our data, energy
//! bars, solve-time distributions and Dolan–Moré performance profiles, one file
//! per figure. Each draws from the results folder only: the run tables, the
//! steps of the runs it shows, and `figure_inputs.json` for what runs do not
//! hold (motor maps, signal plans, gear counts; [`crate::figure_inputs`]).
//!
//! Every series of every figure takes its strategy's fixed colour
//! ([`palette`]) and its vehicle's line style, marker or fill ([`looks`]);
//! legends and colour bars sit beside the data, never on it.

mod bars;
mod cdf_series;
pub(super) mod decomposition_fig;
mod energy_bars;
mod labels;
mod lead_signals;
pub(super) mod legend;
pub(super) mod looks;
mod maps;
mod operating_points;
mod palette;
pub(super) mod prediction_value_fig;
mod problems;
mod profiles;
mod ratio;
mod residual;
mod select;
pub(super) mod sensitivity_fig;
mod solve_cdf;
mod states;
pub(super) mod style;

use super::ReportData;
use crate::results::Paths;
use anyhow::Result;
use std::path::Path;

/// What a figure returns: its Markdown (image links and caption), `Ok(None)`
/// when the experiment has no runs it applies to, or an error saying what is missing.
pub type Figure = Result<Option<String>>;

pub fn write_all(paths: &Paths, data: &ReportData, dir: &Path) -> Result<String> {
    let mut md = String::from("## Figures\n\n");
    let sections: [(&str, Figure); 7] = [
        (
            "Energy per suite, strategy and vehicle",
            energy_bars::draw(data, dir),
        ),
        (
            "Solve time per cycle (empirical CDF)",
            solve_cdf::draw(data, dir),
        ),
        (
            "Performance profiles of the optimizing strategies",
            profiles::draw(data, dir),
        ),
        (
            "States: multi-speed vs single-speed (fig. ev-eco-optimization-compare)",
            states::draw(paths, data, dir),
        ),
        (
            "Motor operating points over the efficiency map (fig. ev-eco-operating-point)",
            operating_points::draw(paths, data, dir),
        ),
        (
            "Residual of the fitted P_drv polynomial (fig. motor-power-residual-map)",
            residual::draw(data, dir),
        ),
        (
            "Lead trajectory with signal states (fig. ev-eco-th55-traj)",
            lead_signals::draw(data, dir),
        ),
    ];
    for (title, res) in sections {
        match res {
            Ok(Some(s)) => md.push_str(&format!("### {title}\n\n{s}")),
            Ok(None) => md.push_str(&format!(
                "### {title}\n\nNot drawn: the results hold no runs for it yet.\n\n"
            )),
            Err(e) => md.push_str(&format!("### {title}\n\nNot drawn: {e:#}\n\n")),
        }
    }
    Ok(md)
}
