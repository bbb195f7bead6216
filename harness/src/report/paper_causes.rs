//! The measured causes the paper table's "why they differ" column gives (issue
//! 26 item 2), each computed from this experiment's rows or said to be absent:
//! the oracle `dp` three-speed vs single-speed at the three-speed's own gearbox
//! efficiency and at the single-speed's, the break-even efficiency (from a
//! gearbox-efficiency sweep, when the experiment ran one) and the eco MPCs'
//! cycles that stopped at the time limit without a certificate.

use super::breakeven::{break_even, BreakEven};
use super::compare::{change_pct, signed_pct};
use super::tables::intensity_on;
use super::ReportData;
use super::{SINGLE_SPEED, THREE_SPEED};
use crate::results::label;
use crate::results::RunRow;
use std::collections::BTreeMap;

/// The three-speed with the single-speed's gearbox efficiency: the paper
/// experiment's sweep point `eta = 0.93` on `vehicles/three-speed.toml`.
pub const THREE_SPEED_EQUAL_ETA: &str = "three-speed@eta=0.93";

/// `dp` on `vehicle` against `dp` on the single-speed in `suite`, over the
/// scenarios dp ran on `vehicle` [%] (None unless dp ran both on all of them),
/// and those scenarios' count: the same numbers as the energy table's `dp` rows.
pub fn dp_vs_single(data: &ReportData, suite: &str, vehicle: &str) -> Option<(f64, usize)> {
    let rs: Vec<&RunRow> = data
        .rows
        .iter()
        .filter(|r| r.ok && r.suite == suite && label(r) == "dp" && r.vehicle == vehicle)
        .collect();
    let scen: Vec<&str> = rs.iter().map(|r| r.scenario.as_str()).collect();
    let single = intensity_on(data, &scen, "dp", SINGLE_SPEED)?;
    Some((change_pct(super::tables::wh_per_km(&rs), single), rs.len()))
}

/// The break-even gearbox efficiency of `dp` in `suite` on the ID.3 map (the
/// vehicle files' map: `id3` in a motor sweep, `as-file` without one), if the
/// experiment swept the three-speed's efficiency there: (efficiency, bracket).
pub fn dp_break_even(data: &ReportData, suite: &str) -> Option<(String, String)> {
    let curves = super::sensitivity::curves(data);
    ["id3", "as-file"].iter().find_map(|map| {
        let pts = curves.get(&(suite.to_owned(), (*map).to_owned(), "dp".to_owned()))?;
        let xy: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
        break_even(&xy).map(|b: BreakEven| b.cells())
    })
}

/// Where the break-even is when this experiment does not have it.
pub const BREAK_EVEN_ELSEWHERE: &str = "not in this experiment's results (it sweeps no gearbox efficiency): see `reports/sensitivity/report.md`";

/// Cycles per solve status over runs, from their recorded `statuses`
/// (`optimal=12;time-limit=1`).
pub fn statuses<'a>(rs: impl IntoIterator<Item = &'a RunRow>) -> BTreeMap<String, u64> {
    let mut out = BTreeMap::new();
    for r in rs {
        for part in r.metrics.statuses.split(';').filter(|p| !p.is_empty()) {
            if let Some((k, n)) = part.split_once('=') {
                *out.entry(k.to_owned()).or_default() += n.parse::<u64>().unwrap_or(0);
            }
        }
    }
    out
}

/// "`miqp`: 269 of 269 cycles ..." for `strategy`'s three-speed runs in `suite`
/// (None when none of its cycles stopped at the time limit).
pub fn time_limited(
    data: &ReportData,
    suite: &str,
    strategy: &str,
    budget: &str,
) -> Option<String> {
    let st = statuses(data.rows.iter().filter(|r| {
        r.ok && r.suite == suite && label(r) == strategy && r.vehicle == THREE_SPEED && !r.oracle
    }));
    let tl = st.get("time-limit").copied().unwrap_or(0);
    let all: u64 = st.values().sum();
    (tl > 0).then(|| {
        format!(
            "`{strategy}`: {tl} of {all} cycles ended at the {budget} time limit without a certificate (status `time-limit`: the best plan found, no proven optimum)"
        )
    })
}

/// The measured causes for a suite's saving row, in words.
pub fn causes(data: &ReportData, suite: &str) -> String {
    let mut parts = Vec::new();
    match (
        dp_vs_single(data, suite, THREE_SPEED),
        dp_vs_single(data, suite, THREE_SPEED_EQUAL_ETA),
    ) {
        (Some((own, n)), equal) => {
            let eq = equal.map_or(String::new(), |(e, m)| {
                format!(
                    " and {} on `{THREE_SPEED_EQUAL_ETA}` (the single-speed's efficiency 0.93, {m} runs)",
                    signed_pct(e)
                )
            });
            parts.push(format!(
                "the oracle `dp` (the optimum of each vehicle on the true lead) itself uses {} on `{THREE_SPEED}` (gearbox efficiency 0.83, {n} runs){eq} against the single-speed `dp`",
                signed_pct(own)
            ));
        }
        (None, _) => parts.push("the oracle `dp` did not run on both vehicles here, so nothing here separates the gearbox from the controller".into()),
    }
    parts.push(match dp_break_even(data, suite) {
        Some((x, br)) => {
            format!("break-even gearbox efficiency (`dp`, ID.3 map) {x}, between {br}")
        }
        None => format!("break-even gearbox efficiency: {BREAK_EVEN_ELSEWHERE}"),
    });
    parts.join("; ")
}

/// Why text for the oracle rows, following the sign of the numbers.
pub fn dp_own_why(pct: f64) -> String {
    if pct > 0.0 {
        "dp is the least energy each vehicle can use under dp's constraints; the three-speed's optimum is above the single-speed's, so no controller on the three-speed can beat a single-speed driven as well: eco-driving cannot make up for the gearbox on this plant".into()
    } else {
        "dp is the least energy each vehicle can use under dp's constraints; the three-speed's optimum is at or below the single-speed's, so with ideal eco-driving the three-speed does pay here".into()
    }
}

pub fn dp_equal_eta_why(pct: f64) -> String {
    if pct < 0.0 {
        format!("the same three-speed (+100 kg kept) with the single-speed's gearbox efficiency 0.93: its gears alone save {:.2} %, so the three-speed's lower gearbox efficiency (0.83) is what loses", -pct)
    } else {
        "the same three-speed (+100 kg kept) with the single-speed's gearbox efficiency 0.93: even at equal efficiency its gears do not pay here".into()
    }
}

/// The `follower` row's why, from the oracle's difference when it ran.
pub fn follower_why(dp_own: Option<f64>) -> String {
    match dp_own {
        Some(d) if d > 0.0 => format!("without eco-driving. Eco-driving does not make up for the gearbox: the optima of the two vehicles (oracle `dp`) still differ by {}", signed_pct(d)),
        Some(d) => format!("without eco-driving; with ideal eco-driving (oracle `dp`) the three-speed's difference is {}: here the controller decides", signed_pct(d)),
        None => "without eco-driving; whether eco-driving makes up for the gearbox needs the oracle `dp` on both vehicles, not run here".into(),
    }
}
