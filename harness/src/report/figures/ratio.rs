//! The lumped ratio ω_m / v of the engaged gear, as the state figure's gear
//! panel draws it: the single-speed's one ratio (the three-speed's second) and
//! the multi-speed's gears on one axis.

use super::select::Series;

/// Below this speed ω_m / v says nothing about the ratio (m/s).
const RATIO_MIN_SPEED: f64 = 1.0;

/// The lumped ratio ω_m / v of each step's engaged gear: per gear, the median
/// of ω_m / v over that gear's steps above [`RATIO_MIN_SPEED`] (a constant per
/// gear), so steps at standstill show the ratio of the gear engaged there. NaN
/// for a gear never driven above that speed.
pub fn engaged_ratio(s: &Series) -> Vec<f64> {
    let (gear, w, v) = (
        &s.cols["gear"],
        &s.cols["motor_speed_rad_s"],
        &s.cols["speed_m_s"],
    );
    let mut per_gear: std::collections::BTreeMap<i64, Vec<f64>> = Default::default();
    for ((g, w), v) in gear.iter().zip(w).zip(v) {
        if *v > RATIO_MIN_SPEED {
            per_gear.entry(g.round() as i64).or_default().push(w / v);
        }
    }
    let ratio: std::collections::BTreeMap<i64, f64> = per_gear
        .into_iter()
        .map(|(g, mut r)| {
            r.sort_by(f64::total_cmp);
            (g, r[r.len() / 2])
        })
        .collect();
    gear.iter()
        .map(|g| ratio.get(&(g.round() as i64)).copied().unwrap_or(f64::NAN))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_engaged_ratio_is_per_gear_and_holds_at_standstill() {
        // Gear 0 at 10 rad/m, gear 1 at 5 rad/m; a stop in gear 0; gear 2 only at rest.
        let gear = vec![0.0, 0.0, 1.0, 1.0, 0.0, 2.0];
        let v = vec![10.0, 12.0, 10.0, 20.0, 0.0, 0.0];
        let w = vec![100.0, 120.0, 50.0, 100.0, 0.0, 0.0];
        let s = Series {
            t: (0..6).map(f64::from).collect(),
            cols: [("gear", gear), ("speed_m_s", v), ("motor_speed_rad_s", w)]
                .into_iter()
                .collect(),
        };
        let r = engaged_ratio(&s);
        assert_eq!(&r[..5], &[10.0, 10.0, 5.0, 5.0, 10.0]);
        assert!(r[5].is_nan());
    }
}
