//! One typed path from a strategy's settings to the values it plans with.
//!
//! A strategy's settings hold only *optional overrides* of the closed loop's
//! grid and spacing ([`LoopGrid`], owned by the experiment's `[loop]`): `None`
//! means the loop's value, so no settings type keeps a copy of the loop's
//! numbers that could drift from it. [`resolve`] is the one place where the
//! overrides meet the loop: it checks each explicit one against it (only ever
//! shorter, coarser or more cautious; the rules and their reasons are in
//! [`ecoshift_models::grid`]), validates every other value, and returns a
//! [`Resolved`] that carries the settings together with the [`PlanGrid`] they
//! resolved to. Constructors take a `Resolved`, so a strategy never sees
//! settings that were not checked, and nothing checks them again per cycle.

use crate::error::Error;
use ecoshift_models::grid::{Grid, LoopGrid, SpacingLimits};
use std::ops::Deref;

/// What a strategy's settings resolved to on one loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanGrid {
    /// The strategy's plan: its horizon and the step of the plan it returns.
    pub plan: Grid,
    /// The spacing it plans to keep (at least the loop's).
    pub spacing: SpacingLimits,
    /// The loop it runs on: control period, plant step, prediction grid.
    pub on: LoopGrid,
}

impl PlanGrid {
    /// Steps of the plan.
    pub fn steps(&self) -> usize {
        self.plan.steps()
    }
    /// The plan's step [s].
    pub fn dt_s(&self) -> f64 {
        self.plan.dt_s
    }
    /// How much of each plan the loop runs [s].
    pub fn period_s(&self) -> f64 {
        self.on.control_period_s
    }
}

/// A settings type a strategy is built from.
pub trait StrategySettings {
    /// The plan grid on loop `g`: the overrides where set, else the loop's,
    /// each explicit one checked against the loop.
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error>;
    /// Every other value, on the resolved grid.
    fn validate_on(&self, grid: &PlanGrid) -> Result<(), Error>;
    /// [`resolve`] on the paper's loop ([`LoopGrid::PAPER`]): what tests,
    /// examples and the strategies' `Default` run on.
    fn on_paper_loop(self) -> Result<Resolved<Self>, Error>
    where
        Self: Sized,
    {
        resolve(self, &LoopGrid::PAPER)
    }
}

/// Settings checked against a loop, with the grid they resolved to. Only
/// [`resolve`] makes one, so holding it is proof of the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolved<S> {
    settings: S,
    grid: PlanGrid,
}

/// The settings on loop `g`, or the first field that does not fit.
pub fn resolve<S: StrategySettings>(settings: S, g: &LoopGrid) -> Result<Resolved<S>, Error> {
    let grid = settings.plan_grid(g)?;
    settings.validate_on(&grid)?;
    Ok(Resolved { settings, grid })
}

/// The default settings on the paper's loop (what a strategy's `Default` and
/// the tests run); that they resolve is checked by this module's tests.
pub fn paper_defaults<S: StrategySettings + Default>() -> Resolved<S> {
    S::default()
        .on_paper_loop()
        .unwrap_or_else(|e| panic!("the default settings do not resolve on the paper's loop: {e}"))
}

impl<S> Resolved<S> {
    pub fn grid(&self) -> &PlanGrid {
        &self.grid
    }
    pub fn settings(&self) -> &S {
        &self.settings
    }
    pub fn into_settings(self) -> S {
        self.settings
    }
    /// A part of these settings (e.g. the `mpc` table inside `nmpc`'s), on the
    /// same grid: the part was checked with the whole.
    pub fn part<T>(&self, f: impl FnOnce(&S) -> &T) -> Resolved<&T> {
        Resolved {
            settings: f(&self.settings),
            grid: self.grid,
        }
    }
    pub fn as_ref(&self) -> Resolved<&S> {
        self.part(|s| s)
    }
}

impl<S> Deref for Resolved<S> {
    type Target = S;
    fn deref(&self) -> &S {
        &self.settings
    }
}

/// An override or the loop's value.
pub(crate) fn or_loop(v: Option<f64>, loop_value: f64) -> f64 {
    v.unwrap_or(loop_value)
}

/// The planning grid (`horizon`, `step` overrides in table `prefix`) and the
/// spacing (`d_min_m`, `h_min_s` overrides) on loop `g`, checked: as long at
/// most and as fine at least as the prediction, at least the loop's spacing.
pub(crate) fn planning_grid(
    g: &LoopGrid,
    prefix: &str,
    [horizon, step]: [(&str, Option<f64>); 2],
    [d_min, h_min]: [Option<f64>; 2],
) -> Result<PlanGrid, Error> {
    use ecoshift_models::grid::field_in;
    let plan = Grid {
        horizon_s: or_loop(horizon.1, g.prediction.horizon_s),
        dt_s: or_loop(step.1, g.prediction.dt_s),
    };
    g.check_planning_grid(
        [&field_in(prefix, horizon.0), &field_in(prefix, step.0)],
        plan,
    )?;
    let spacing = spacing_on(g, prefix, [d_min, h_min])?;
    Ok(PlanGrid {
        plan,
        spacing,
        on: *g,
    })
}

/// The spacing overrides on loop `g`, checked to be at least the loop's.
pub(crate) fn spacing_on(
    g: &LoopGrid,
    prefix: &str,
    [d_min, h_min]: [Option<f64>; 2],
) -> Result<SpacingLimits, Error> {
    let spacing = SpacingLimits {
        d_min_m: or_loop(d_min, g.spacing.d_min_m),
        h_min_s: or_loop(h_min, g.spacing.h_min_s),
    };
    g.check_spacing(prefix, spacing)?;
    Ok(spacing)
}

/// `Err(Setting)` naming `field` unless `v` is finite and positive.
pub(crate) fn positive(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::setting(
            field,
            format!("expected a positive number, found {v}"),
        ))
    }
}

/// `Err(Setting)` naming `field` unless `v` is finite and ≥ 0.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::setting(
            field,
            format!("expected a number >= 0, found {v}"),
        ))
    }
}

/// Whether `x` is a whole number ≥ 1 (to 1e-6).
pub(crate) fn whole(x: f64) -> bool {
    (x - x.round()).abs() < 1e-6 && x.round() >= 1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dp::DpSettings;
    use crate::dp_mpc::DpMpcSettings;
    use crate::enumerate::EnumSettings;
    use crate::follower::FollowerSettings;
    use crate::mpc::MpcSettings;
    use crate::nmpc::{NmpcSettings, RelaxedNmpcSettings};

    /// A loop unlike the paper's in every number a strategy takes from it.
    const OTHER: LoopGrid = LoopGrid {
        control_period_s: 2.0,
        plant_dt_s: 0.05,
        prediction: Grid {
            horizon_s: 8.0,
            dt_s: 0.5,
        },
        spacing: SpacingLimits {
            d_min_m: 6.0,
            h_min_s: 1.8,
        },
    };

    fn grids<S: StrategySettings + Default>(g: &LoopGrid) -> PlanGrid {
        *resolve(S::default(), g).unwrap().grid()
    }

    #[test]
    fn defaults_take_every_number_from_the_loop_they_run_on() {
        for g in [LoopGrid::PAPER, OTHER] {
            let planning = PlanGrid {
                plan: g.prediction,
                spacing: g.spacing,
                on: g,
            };
            assert_eq!(grids::<MpcSettings>(&g), planning);
            assert_eq!(grids::<EnumSettings>(&g), planning);
            assert_eq!(grids::<NmpcSettings>(&g), planning);
            assert_eq!(grids::<RelaxedNmpcSettings>(&g), planning);
            assert_eq!(grids::<DpMpcSettings>(&g), planning);
            let dp = grids::<DpSettings>(&g);
            assert_eq!(
                (dp.plan.horizon_s, dp.spacing, dp.on),
                (g.prediction.horizon_s, g.spacing, g)
            );
            let idm = grids::<FollowerSettings>(&g);
            assert_eq!(idm.plan.dt_s, g.prediction.dt_s);
            assert_eq!(
                idm.plan.horizon_s,
                FollowerSettings::DEFAULT_HORIZON_S.min(g.prediction.horizon_s)
            );
        }
    }

    #[test]
    fn an_override_is_kept_when_shorter_coarser_or_more_cautious_and_named_otherwise() {
        let s = MpcSettings {
            horizon_s: Some(4.0),
            dt_s: Some(1.0),
            d_min_m: Some(7.0),
            ..Default::default()
        };
        let r = resolve(s.clone(), &OTHER).unwrap();
        assert_eq!((r.grid().plan.horizon_s, r.grid().plan.dt_s), (4.0, 1.0));
        assert_eq!(r.grid().spacing.d_min_m, 7.0);
        assert_eq!(r.grid().steps(), 4);
        let longer = MpcSettings {
            horizon_s: Some(9.0),
            ..Default::default()
        };
        let e = resolve(longer, &OTHER).unwrap_err().to_string();
        assert!(
            e.contains("`horizon_s` = 9") && e.contains("`loop.horizon_s` = 8"),
            "{e}"
        );
        let closer = NmpcSettings {
            mpc: MpcSettings {
                d_min_m: Some(5.0),
                ..Default::default()
            },
            ..Default::default()
        };
        let e = resolve(closer, &OTHER).unwrap_err().to_string();
        assert!(e.contains("`mpc.d_min_m` = 5"), "{e}");
        // A DP stage must be whole plant steps and divide the control period.
        let stage = DpSettings {
            stage_s: 0.3,
            ..DpSettings::coarse()
        };
        let e = resolve(stage, &LoopGrid::PAPER).unwrap_err().to_string();
        assert!(e.contains("`stage_s` = 0.3"), "{e}");
    }

    #[test]
    fn a_part_keeps_the_grid_of_the_whole() {
        let r = resolve(RelaxedNmpcSettings::default(), &OTHER).unwrap();
        let mpc = r.part(|s| &s.nmpc.mpc);
        assert_eq!(mpc.grid(), r.grid());
        assert_eq!(mpc.grid().period_s(), 2.0);
    }
}
