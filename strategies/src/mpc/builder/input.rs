//! The plan input's own checks: every number the builder reads is finite and
//! the lead prediction is consistent, so a bad input becomes a [`Error`]
//! naming the field instead of a problem with NaN rows.

use crate::error::Error;
use ecoshift_models::strategy::PlanInput;

pub(super) fn check(input: &PlanInput<'_>) -> Result<(), Error> {
    let e = &input.ego;
    let bad = |m: String| Err(Error::BadInput(m));
    for (name, v) in [
        ("ego.time_s", e.time_s),
        ("ego.pos_m", e.pos_m),
        ("ego.speed_m_s", e.speed_m_s),
        ("ego.accel_m_s2", e.accel_m_s2),
        ("ego.soc", e.soc),
    ] {
        if !v.is_finite() {
            return bad(format!("{name} is {v}"));
        }
    }
    if e.speed_m_s < 0.0 {
        return bad(format!("ego.speed_m_s is negative ({})", e.speed_m_s));
    }
    let l = input.lead;
    if l.is_empty() || l.speed_m_s.len() != l.len() || l.sigma_pos_m.len() != l.len() {
        return bad(format!(
            "lead prediction from `{}`: {} positions, {} speeds, {} sigmas",
            l.source,
            l.len(),
            l.speed_m_s.len(),
            l.sigma_pos_m.len()
        ));
    }
    if !(l.dt_s.is_finite() && l.dt_s > 0.0 && l.t0_s.is_finite()) {
        return bad(format!(
            "lead prediction `{}`: t0 {} dt {}",
            l.source, l.t0_s, l.dt_s
        ));
    }
    if !l.is_finite() {
        let k = (0..l.len())
            .find(|&k| {
                !(l.pos_m[k].is_finite()
                    && l.speed_m_s[k].is_finite()
                    && l.sigma_pos_m[k].is_finite())
            })
            .unwrap_or(0);
        return bad(format!(
            "lead prediction `{}` has a non-finite value at index {k}",
            l.source
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoshift_models::plant::EgoState;
    use ecoshift_models::prediction::LeadPrediction;
    use ecoshift_models::Vehicle;
    use std::path::Path;

    #[test]
    fn a_negative_speed_and_a_short_sigma_vector_are_named() {
        // Not ecoshift-testkit: it links a second copy of this crate, whose
        // osqp C symbols collide with this test binary's.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let veh = Vehicle::load(&root.join("vehicles/three-speed.toml")).unwrap();
        let lead = LeadPrediction::held(0.0, 0.2, 3, 30.0, 10.0, "test");
        let ego = EgoState {
            time_s: 0.0,
            pos_m: 0.0,
            speed_m_s: 10.0,
            accel_m_s2: 0.0,
            soc: 0.6,
            gear: 0,
        };
        let check_with = |ego: EgoState, lead: &LeadPrediction| {
            check(&PlanInput {
                ego,
                lead,
                vehicle: &veh,
                signals: &[],
                time_limit_s: 1.0,
                oracle: None,
            })
        };
        assert!(check_with(ego, &lead).is_ok());
        let back = EgoState {
            speed_m_s: -1.0,
            ..ego
        };
        let e = check_with(back, &lead).unwrap_err();
        assert!(e.to_string().contains("ego.speed_m_s is negative"), "{e}");
        let short = LeadPrediction {
            sigma_pos_m: vec![0.0; 2],
            ..lead.clone()
        };
        let e = check_with(ego, &short).unwrap_err();
        assert!(e.to_string().contains("2 sigmas"), "{e}");
    }
}
