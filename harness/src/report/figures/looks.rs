//! One look per series of a figure, keyed (label, variant): the colour is the
//! label's fixed one ([`super::palette`]), the style slot the variant's (the
//! vehicle, or a motor map). The paper's vehicles keep their slots in every
//! figure (single-speed solid, three-speed dashed, three-speed@eta=0.93 dotted);
//! other variants take the lowest free slots in name order. Only when two
//! series would still look alike (an unknown preset hashed onto a known one's
//! shade, or more variants than slots) does the later one take the next free
//! shade of its family, then of any family.

use super::palette::{colour, family, split_label};
use super::style::{Look, Style, STYLES};
use crate::registry::StrategyKind;
use std::collections::{BTreeMap, BTreeSet};

/// The paper's vehicles in their fixed slots.
const FIXED_SLOTS: [&str; 3] = ["single-speed", "three-speed", "three-speed@eta=0.93"];

/// The style slot of each variant among `variants`.
pub fn slots<'a>(variants: impl IntoIterator<Item = &'a str>) -> BTreeMap<String, Style> {
    let names: BTreeSet<&str> = variants.into_iter().collect();
    let mut out = BTreeMap::new();
    let mut taken = BTreeSet::new();
    for (i, v) in FIXED_SLOTS.iter().enumerate() {
        if names.contains(v) {
            out.insert((*v).to_owned(), Style(i));
            taken.insert(i);
        }
    }
    let mut free = (0..).filter(|i| !taken.contains(i));
    for v in names.iter().filter(|v| !FIXED_SLOTS.contains(v)) {
        out.insert((*v).to_owned(), Style(free.next().unwrap_or(0)));
    }
    out
}

/// Every colour a substitute may take: the label's family first, then all others.
fn candidates(label: &str) -> Vec<plotters::style::RGBColor> {
    let (kind, _) = split_label(label);
    let own = family(kind);
    let start = own.iter().position(|c| *c == colour(label)).unwrap_or(0);
    let mut out: Vec<_> = (0..own.len())
        .map(|i| own[(start + i) % own.len()])
        .collect();
    let others = StrategyKind::all().iter().map(|k| Some(*k)).chain([None]);
    out.extend(others.flat_map(family).filter(|c| !own.contains(c)));
    out
}

/// One look per key, pairwise distinct whenever the palette and slots allow.
pub fn looks(keys: &[(String, String)]) -> Vec<Look> {
    let slot = slots(keys.iter().map(|k| k.1.as_str()));
    let mut used: BTreeSet<((u8, u8, u8), usize)> = BTreeSet::new();
    keys.iter()
        .map(|(label, variant)| {
            let style = slot[variant.as_str()];
            let s = style.0 % STYLES;
            let pick = candidates(label)
                .into_iter()
                .find(|c| !used.contains(&((c.0, c.1, c.2), s)))
                .unwrap_or_else(|| colour(label));
            used.insert(((pick.0, pick.1, pick.2), s));
            Look {
                colour: pick,
                style,
            }
        })
        .collect()
}

/// The series that share a look with an earlier one (empty when all differ).
#[cfg(test)]
pub fn clashes(keys: &[(String, String)], looks: &[Look]) -> Vec<String> {
    let mut seen: Vec<((u8, u8, u8), usize)> = Vec::new();
    let mut out = Vec::new();
    for (k, l) in keys.iter().zip(looks) {
        let id = ((l.colour.0, l.colour.1, l.colour.2), l.style.0 % STYLES);
        if seen.contains(&id) {
            out.push(format!("{}/{}", k.0, k.1));
        }
        seen.push(id);
    }
    out
}

#[cfg(test)]
#[path = "looks_tests.rs"]
mod tests;
