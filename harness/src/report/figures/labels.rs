//! Where labels go on a plot so none overlaps another: stacked in levels above
//! the points they name (the sensitivity figure's break-even labels).

/// The level (0 = lowest) of each label spanning `spans` (x from, x to) so that
/// no two labels on one level overlap: each takes the lowest level with room,
/// in order of their left ends.
pub fn label_levels(spans: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..spans.len()).collect();
    order.sort_by(|a, b| spans[*a].0.total_cmp(&spans[*b].0));
    let mut right_end: Vec<f64> = Vec::new();
    let mut out = vec![0; spans.len()];
    for i in order {
        let (a, b) = spans[i];
        let level = right_end
            .iter()
            .position(|r| a >= *r)
            .unwrap_or(right_end.len());
        if level == right_end.len() {
            right_end.push(b);
        } else {
            right_end[level] = b;
        }
        out[i] = level;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed report's 0.924 and 0.927 labels sat on each other.
    #[test]
    fn close_break_even_labels_go_to_different_levels() {
        let span = |x: f64| (x - 0.01, x + 0.01);
        let levels = label_levels(&[0.927, 0.902, 0.924, 0.95].map(span));
        assert_eq!(levels, [1, 0, 0, 0]);
        assert_eq!(label_levels(&[0.9, 0.9, 0.9].map(span)), [0, 1, 2]);
        // Labels on one level never overlap.
        let spans = [0.90, 0.905, 0.91, 0.93, 0.931].map(span);
        let lv = label_levels(&spans);
        for i in 0..spans.len() {
            for j in i + 1..spans.len() {
                let apart = spans[i].1 <= spans[j].0 || spans[j].1 <= spans[i].0;
                assert!(
                    lv[i] != lv[j] || apart,
                    "{i} and {j} overlap on level {}",
                    lv[i]
                );
            }
        }
    }
}
