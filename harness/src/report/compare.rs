//! The report's one sign convention for energy comparisons (issue 26 item 2):
//! every table that compares two energies prints (x − reference) / reference, so
//! the same comparison reads the same (sign included) wherever it appears. The
//! paper's own savings are converted to it, never the other way round.

/// Said once, at the top of every report.
pub const SIGN_CONVENTION: &str = "**Sign convention.** Every energy comparison in this report, in every table, is (Wh/km of the row − Wh/km of its reference) / Wh/km of the reference, over the same runs: negative = less energy than the reference (a saving), positive = more. The paper's savings are written the same way (its 12.01 % saving is -12.01 %).";

/// Relative change of `x` against `reference` [%]: negative = less energy.
pub fn change_pct(x: f64, reference: f64) -> f64 {
    100.0 * (x - reference) / reference
}

/// [`change_pct`] as every table prints it: `+1.23 %`, `-4.56 %`.
pub fn change(x: f64, reference: f64) -> String {
    signed_pct(change_pct(x, reference))
}

/// A relative change already in % (e.g. a sweep point), printed as [`change`] does.
pub fn signed_pct(p: f64) -> String {
    format!("{p:+.2} %")
}

/// A saving the paper reports (positive = less energy), in this report's convention.
pub fn paper_saving(saving_pct: f64) -> String {
    format!("{} (a {saving_pct:.2} % saving)", signed_pct(-saving_pct))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn less_energy_is_negative_everywhere() {
        assert_eq!(change(180.0, 200.0), "-10.00 %");
        assert_eq!(change(220.0, 200.0), "+10.00 %");
        assert_eq!(paper_saving(12.01), "-12.01 % (a 12.01 % saving)");
    }
}
