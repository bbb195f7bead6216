//! "Could any controller have kept the gap?": per stress scenario and vehicle,
//! the largest minimum spacing any ego could keep against the true lead
//! ([`crate::safety::unavoidable`]), at the planners' service braking limit and
//! at full friction braking, beside the lowest minimum gap the runs without the
//! safety filter kept. A run below d_min / 2 where even the bound is below it lost
//! the gap to the scenario, not to its controller; the bound from the spacing
//! limit says which losses only a spacing beyond the paper's rule avoids.

use super::ReportData;
use crate::results::{label, Paths};
use crate::safety::unavoidable::bounds;
use anyhow::{Context, Result};
use ecoshift_models::scenario::manifest;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The bound's sampling step [s]: a sampled minimum is never below the true one,
/// so a sampled bound below d_min / 2 still proves the loss unavoidable.
const STEP_S: f64 = 0.05;

pub fn section(paths: &Paths, data: &ReportData) -> Result<Option<String>> {
    // (scenario, vehicle) -> the unfiltered runs' lowest minimum gap and its label.
    let mut lowest: BTreeMap<(&str, &str), Option<(f64, String)>> = BTreeMap::new();
    for r in data.rows.iter().filter(|r| r.suite == "stress" && r.ok) {
        // Sweep variants would need their overrides applied; the stress suite has none.
        if r.overrides != "{}" && !r.overrides.is_empty() {
            continue;
        }
        let e = lowest.entry((&r.scenario, &r.vehicle_base)).or_default();
        if !r.safety_filter && !r.oracle {
            let g = r.metrics.min_gap_m;
            if e.as_ref().is_none_or(|(best, _)| g < *best) {
                *e = Some((g, label(r)));
            }
        }
    }
    if lowest.is_empty() {
        return Ok(None);
    }
    let half = 0.5 * data.spacing().d_min_m;
    let mut md = format!(
        "## Could any controller have kept the gap?\n\n\
         The largest minimum spacing any ego could keep against each scenario's true lead: the \
         ego that brakes at its hardest from the start and then stands is behind every other ego \
         held to the same braking limit at every time, so its smallest spacing bounds what any \
         controller can keep (harness/src/safety/unavoidable.rs). *Service*: the planners' limit \
         `limits.accel_min_m_s2` (every MPC and the follower plan within it); *full*: the friction \
         brakes alone, what the safety filter counts on. Below d_min / 2 = {half:.1} m the bound \
         proves a loss unavoidable for that limit. *Lowest unfiltered*: the smallest minimum gap of \
         the runs without the safety filter (the oracle dp left out).\n\n\
         That bound is loose by design (an ego may always stop early and stand), so it mostly \
         repeats the starting gap. *From the spacing limit* asks what the paper's spacing rule \
         allows: the ego at d_min + h_min v behind the true lead, at its speed, at the worst moment \
         of the run (t0), braking at that limit at once. Below d_min / 2 no controller that lets \
         itself reach the rule's limit at t0 can recover within that braking limit: only a larger \
         spacing beforehand avoids the loss.\n\n\
         | scenario | vehicle | bound, service (m) | bound, full braking (m) | from the spacing limit, service (m, t0) | from the spacing limit, full (m) | lowest unfiltered (m) | below d_min / 2 unfiltered is |\n\
         |---|---|---:|---:|---:|---:|---:|---|\n"
    );
    for ((scenario, vehicle), low) in &lowest {
        let path = manifest::resolve(&paths.scenarios(), scenario)?
            .into_iter()
            .next()
            .with_context(|| {
                format!("scenario `{scenario}` of the results is not in the repository")
            })?
            .1;
        let sc = manifest::load_scenario(&path)?;
        let v = ecoshift_models::Vehicle::load(&paths.vehicle(vehicle))?;
        let b = bounds(&sc, &v, data.spacing(), STEP_S);
        let verdict = if b.full_gap_m < half {
            "unavoidable (even at full braking)"
        } else if b.service_gap_m < half {
            "unavoidable within the service limit (avoidable only by braking harder)"
        } else if b.full_from_limit.0 < half {
            "avoidable only by keeping more than the spacing rule (even full braking from its limit loses it)"
        } else if b.service_from_limit.0 < half {
            "avoidable only by keeping more than the spacing rule or braking beyond the service limit"
        } else {
            "avoidable (even from the spacing limit within the service limit)"
        };
        let low = low
            .as_ref()
            .map_or("-".to_owned(), |(g, who)| format!("{g:.2} ({who})"));
        writeln!(
            md,
            "| {} | {vehicle} | {:.2} (at {:.1} m/s²) | {:.2} (at {:.1} m/s²) | {:.2} (t0 {:.1} s) | {:.2} | {low} | {verdict} |",
            scenario.trim_start_matches("stress/"),
            b.service_gap_m,
            b.service_decel_m_s2,
            b.full_gap_m,
            b.full_decel_m_s2,
            b.service_from_limit.0,
            b.service_from_limit.1,
            b.full_from_limit.0,
        )?;
    }
    md.push('\n');
    Ok(Some(md))
}
