//! The fixed colour of every strategy and preset, the same in every figure of
//! every report: each strategy kind owns a hue family (dp-mpc blues, nmpc
//! oranges, miqp reds, ...), its `default` preset the family's first shade and
//! each known preset a fixed other shade, so `miqp-paper-structure` is the same
//! light red wherever it appears and reads as a miqp variant. Colours never depend
//! on which other series a figure holds; [`super::looks`] only substitutes one
//! when an unknown preset would share a known one's shade in the same figure.

use crate::registry::StrategyKind;
use plotters::style::RGBColor;

const DP_MPC: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(8, 48, 107),
    RGBColor(107, 174, 214),
    RGBColor(23, 190, 207),
    RGBColor(90, 80, 200),
    RGBColor(0, 110, 110),
];
const NMPC: [RGBColor; 6] = [
    RGBColor(255, 127, 14),
    RGBColor(166, 54, 3),
    RGBColor(253, 190, 110),
    RGBColor(200, 150, 0),
    RGBColor(230, 60, 0),
    RGBColor(120, 80, 0),
];
const RELAXED_NMPC: [RGBColor; 5] = [
    RGBColor(44, 160, 44),
    RGBColor(0, 90, 50),
    RGBColor(150, 220, 130),
    RGBColor(120, 150, 0),
    RGBColor(0, 160, 120),
];
const MIQP: [RGBColor; 6] = [
    RGBColor(214, 39, 40),
    RGBColor(120, 0, 20),
    RGBColor(250, 150, 150),
    RGBColor(230, 80, 170),
    RGBColor(150, 80, 60),
    RGBColor(110, 40, 100),
];
const ENUM: [RGBColor; 5] = [
    RGBColor(148, 103, 189),
    RGBColor(75, 30, 120),
    RGBColor(200, 170, 230),
    RGBColor(180, 60, 230),
    RGBColor(60, 0, 200),
];
const DP: [RGBColor; 3] = [
    RGBColor(0, 0, 0),
    RGBColor(140, 86, 75),
    RGBColor(90, 90, 90),
];
const FOLLOWER: [RGBColor; 2] = [RGBColor(127, 127, 127), RGBColor(180, 180, 180)];
const EXTERNAL: [RGBColor; 3] = [
    RGBColor(188, 189, 34),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];
/// Labels that name no strategy kind (hand-made rows).
const OTHER: [RGBColor; 3] = [
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(227, 119, 194),
];

/// A kind's shades, first = its `default` preset.
pub fn family(kind: Option<StrategyKind>) -> &'static [RGBColor] {
    use StrategyKind as K;
    match kind {
        Some(K::DpMpc) => &DP_MPC,
        Some(K::Nmpc) => &NMPC,
        Some(K::RelaxedNmpc) => &RELAXED_NMPC,
        Some(K::Miqp) => &MIQP,
        Some(K::Enum) => &ENUM,
        Some(K::Dp) => &DP,
        Some(K::Follower) => &FOLLOWER,
        Some(K::External) => &EXTERNAL,
        None => &OTHER,
    }
}

/// The shade of each preset the experiments name (`experiments/*.toml`):
/// chosen so that the presets run side by side in one experiment differ most
/// (the palette tests check every experiment file).
fn known_shade(kind: StrategyKind, preset: &str) -> Option<usize> {
    use StrategyKind as K;
    let i = match (kind, preset) {
        (_, "default") => 0,
        // A predictor preset named for the default predictor is the default look.
        (K::DpMpc | K::Nmpc, "ukf-pw") => 0,
        (K::DpMpc | K::Nmpc, "oracle") => 1,
        (K::DpMpc, "constant-speed") => 5,
        (K::Nmpc, "constant-speed") => 2,
        (K::DpMpc | K::Nmpc, "cf-rollout") => 3,
        // The connected-vehicle shares (cv-share.toml): beside their predictor's own.
        (K::DpMpc | K::Nmpc, "ukf-pw-cv0") => 2,
        (K::DpMpc | K::Nmpc, "ukf-pw-cv100") => 1,
        (K::DpMpc | K::Nmpc, "cf-rollout-cv0") => 4,
        (K::DpMpc | K::Nmpc, "cf-rollout-cv100") => 5,
        (K::RelaxedNmpc, "ukf-pw") => 0,
        (K::RelaxedNmpc, "cf-rollout") => 3,
        (K::RelaxedNmpc, "cf-rollout-cv0") => 4,
        (K::RelaxedNmpc, "oracle") => 1,
        (K::RelaxedNmpc, "constant-speed") => 2,
        (K::DpMpc, "coarse") => 1,
        (K::DpMpc, "paper-fit") => 2,
        (K::DpMpc, "fine") => 3,
        (K::DpMpc, "stage-0.5") => 4,
        (K::Miqp, "mc-piecewise" | "gap1pct" | "shift-aware") => 1,
        (K::Miqp, "paper-structure" | "no-seeds") => 2,
        (K::Miqp, "paper-literal") => 3,
        (K::Miqp, "cutoff-binary") => 4,
        (K::Miqp, "hull") => 5,
        (K::RelaxedNmpc | K::Enum, "shift-aware") => 1,
        (K::Dp, "shift-penalty") => 1,
        // The stress suite's counterfactual without the safety filter.
        (_, "unfiltered") => 1,
        // The prediction under the guard (lead-guard.toml).
        (_, "guard") => 2,
        // The braking-safe spacing rows (lead-guard.toml).
        (_, "brake-safe") => 3,
        // The same allowed to brake beyond the service limit (lead-guard.toml).
        (K::Follower, "eb") => 1,
        (K::DpMpc, "eb") => 3,
        (K::Enum, "brake-safe-eb") => 1,
        (_, "brake-safe-eb") => 4,
        // Rows for a friction-brake stop, with emergency braking (lead-guard.toml).
        (K::Nmpc, "friction-eb") => 5,
        (K::Enum, "friction-eb") => 4,
        (K::RelaxedNmpc | K::Miqp, "friction-eb") => 1,
        (K::External, "casadi-nmpc") => 1,
        (K::External, "hello-time-gap") => 2,
        _ => return None,
    };
    Some(i)
}

/// A series label's (kind, preset): `strategy` for the default preset, else
/// `strategy-preset` ([`crate::report::tables`]' labels). The longest kind name
/// that is a whole `-`-separated prefix wins (`dp-mpc-fine` is dp-mpc's `fine`).
pub fn split_label(label: &str) -> (Option<StrategyKind>, &str) {
    let kind = StrategyKind::all()
        .iter()
        .copied()
        .filter(|k| {
            let n = k.name();
            label == n || label.strip_prefix(n).is_some_and(|r| r.starts_with('-'))
        })
        .max_by_key(|k| k.name().len());
    match kind {
        Some(k) if label.len() > k.name().len() => (Some(k), &label[k.name().len() + 1..]),
        Some(k) => (Some(k), "default"),
        None => (None, label),
    }
}

/// The fixed shade index of a label within its family: a known preset's own,
/// an unknown one's from a stable hash of its name (never the default's shade).
pub fn shade(label: &str) -> usize {
    let (kind, preset) = split_label(label);
    let n = family(kind).len();
    if let Some(i) = kind.and_then(|k| known_shade(k, preset)) {
        return i % n;
    }
    // FNV-1a: the same on every machine and run, unlike std's hasher.
    let h = preset.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    if n < 2 {
        return 0;
    }
    1 + (h % (n as u64 - 1)) as usize
}

/// The fixed colour of a series label (`miqp`, `dp-mpc-paper-fit`, ...).
pub fn colour(label: &str) -> RGBColor {
    let (kind, _) = split_label(label);
    family(kind)[shade(label)]
}

#[cfg(test)]
#[path = "palette_tests.rs"]
mod tests;
