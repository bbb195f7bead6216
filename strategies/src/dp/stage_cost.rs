//! Stage costs: battery energy of every (speed node, next speed node, gear)
//! transition, integrated by the plant itself.
//!
//! On a flat road with SOC frozen over the trip (it only moves the battery's power
//! limits: the plant measures terminal energy, which does not depend on SOC) a
//! stage's energy depends only on the start speed, the constant commanded
//! acceleration and the gear, never on time or spacing. So the table is built once
//! per trip by running [`ecoshift_models::plant::Plant`] for one stage (e.g. 10
//! steps of 0.1 s) from each speed node: the same regen limits, low-speed cutoff,
//! brake blending, torque envelope and battery limits the harness measures with.
//! A transition is infeasible when the plant would not realise it: the motor would
//! over-rev (the plant would override the gear) or the torque or battery limit
//! cuts the acceleration. The per-step kinematics are kept for the spacing check
//! inside the stage.
//!
//! [`StageCost::PaperFit`] keeps the plant's realisation (the same operating
//! points, limits and brake blending) but prices each step with the paper's P_drv
//! polynomial (`Vehicle::power_fit`) the MPCs use, P_b = P_aux + max(P_drv / η,
//! η P_drv): it separates "better model" from "better solver" (used by `dp-mpc`).

use super::grid::StateGrid;
use ecoshift_models::efficiency::{battery_side_power_w, EtaPlacement};
use ecoshift_models::plant::{Command, EgoState, Plant, StepRecord};
use ecoshift_models::Vehicle;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What a stage's energy is measured with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageCost {
    /// The plant's battery terminal energy (motor map, battery, brake blending).
    #[default]
    Plant,
    /// The paper's drive-power fit at the plant's operating point, with the MPCs'
    /// η on the correct side of each flow and the auxiliary load.
    PaperFit,
}

impl StageCost {
    /// Energy of one plant step [J] under this cost model.
    pub fn step_energy(self, vehicle: &Vehicle, r: &StepRecord, dt: f64) -> f64 {
        match self {
            StageCost::Plant => r.energy_j,
            StageCost::PaperFit => {
                let cfg = &vehicle.config;
                let p_drv = vehicle
                    .power_fit
                    .eval(r.motor_speed_rad_s, r.motor_torque_nm);
                let p_b = battery_side_power_w(p_drv, vehicle.efficiency(), EtaPlacement::Split);
                (cfg.auxiliary.power_w + p_b) * dt
            }
        }
    }
}

/// "Infeasible" in f32 value and cost tables (finite, so interpolation stays NaN-free).
pub const BIG: f32 = 1e30;
/// Anything above this came from an infeasible node.
pub const BIG_THRESHOLD: f32 = 1e20;

pub struct Transitions {
    /// Energy [J] at `[(i * n_gears + g) * n_off + o]`, BIG if infeasible.
    pub energy: Vec<f32>,
    /// Ego displacement [m] and speed [m/s] after plant step n = 1..=substeps, at
    /// `[(i * n_off + o) * substeps + n - 1]` (gear-independent when feasible).
    pub dpos: Vec<f64>,
    pub vsub: Vec<f64>,
    /// Whether some gear realises (i, o).
    pub any: Vec<bool>,
}

/// Simulate one stage on the plant from `start` at constant `accel` in `gear`.
/// Returns the energy [J] and the state after each plant step, or `None` if the
/// plant would not realise the command exactly.
#[allow(clippy::too_many_arguments)]
pub fn simulate_stage(
    vehicle: &Vehicle,
    cost: StageCost,
    start: EgoState,
    accel: f64,
    gear: usize,
    substeps: usize,
    sub_dt: f64,
    out: &mut Vec<EgoState>,
) -> Option<f64> {
    let wmax = vehicle.config.motor.max_speed_rad_s;
    let v_end = (start.speed_m_s + accel * sub_dt * substeps as f64).max(0.0);
    if vehicle.ratio(gear) * start.speed_m_s.max(v_end) > wmax {
        return None;
    }
    out.clear();
    let mut plant = Plant::new(vehicle, EgoState { gear, ..start });
    let mut energy = 0.0;
    let cmd = Command {
        accel_m_s2: accel,
        gear,
        friction_brake_n: 0.0,
    };
    for _ in 0..substeps {
        let r = plant.step(cmd, sub_dt);
        if r.gear_overridden || r.traction_limited {
            return None;
        }
        energy += cost.step_energy(vehicle, &r, sub_dt);
        out.push(plant.state());
    }
    let end = plant.state().speed_m_s;
    if (end - v_end).abs() > 1e-6 {
        return None;
    }
    Some(energy)
}

impl Transitions {
    pub fn build(grid: &StateGrid, vehicle: &Vehicle, soc: f64) -> Transitions {
        Self::build_with(grid, vehicle, soc, StageCost::Plant)
    }

    /// The table under a given cost model (the offline `dp` uses the plant's).
    pub fn build_with(
        grid: &StateGrid,
        vehicle: &Vehicle,
        soc: f64,
        cost: StageCost,
    ) -> Transitions {
        let (ng, no, m) = (grid.n_gears, grid.n_off, grid.substeps);
        type Row = (Vec<f32>, Vec<f64>, Vec<f64>, Vec<bool>);
        let rows: Vec<Row> = (0..grid.nv)
            .into_par_iter()
            .map(|i| {
                let mut energy = vec![BIG; ng * no];
                let mut dpos = vec![0.0; no * m];
                let mut vsub = vec![0.0; no * m];
                let mut any = vec![false; no];
                let mut states = Vec::with_capacity(m);
                let v = grid.v(i);
                for o in 0..no {
                    let j = i as i64 + grid.off_min + o as i64;
                    if j < 0 || j >= grid.nv as i64 {
                        continue;
                    }
                    let accel = (grid.v(j as usize) - v) / grid.stage_s();
                    let start = EgoState {
                        time_s: 0.0,
                        pos_m: 0.0,
                        speed_m_s: v,
                        accel_m_s2: 0.0,
                        soc,
                        gear: 0,
                    };
                    for g in 0..ng {
                        let Some(e) = simulate_stage(
                            vehicle,
                            cost,
                            start,
                            accel,
                            g,
                            m,
                            grid.sub_dt,
                            &mut states,
                        ) else {
                            continue;
                        };
                        energy[g * no + o] = e as f32;
                        if !any[o] {
                            any[o] = true;
                            for (n, st) in states.iter().enumerate() {
                                dpos[o * m + n] = st.pos_m;
                                vsub[o * m + n] = st.speed_m_s;
                            }
                        }
                    }
                }
                (energy, dpos, vsub, any)
            })
            .collect();
        let mut t = Transitions {
            energy: Vec::with_capacity(grid.nv * ng * no),
            dpos: Vec::with_capacity(grid.nv * no * m),
            vsub: Vec::with_capacity(grid.nv * no * m),
            any: Vec::with_capacity(grid.nv * no),
        };
        for (e, p, v, a) in rows {
            t.energy.extend(e);
            t.dpos.extend(p);
            t.vsub.extend(v);
            t.any.extend(a);
        }
        t
    }

    /// The same table with a comfort price w a^2 stage added to every feasible
    /// transition's cost (for the backward recursion; energies stay in `self`).
    pub fn with_accel_price(&self, grid: &StateGrid, weight: f64) -> Transitions {
        let mut t = Transitions {
            energy: self.energy.clone(),
            dpos: self.dpos.clone(),
            vsub: self.vsub.clone(),
            any: self.any.clone(),
        };
        for i in 0..grid.nv {
            for g in 0..grid.n_gears {
                for o in 0..grid.n_off {
                    let at = (i * grid.n_gears + g) * grid.n_off + o;
                    if t.energy[at] < BIG_THRESHOLD {
                        let a = (grid.off_min + o as i64) as f64 * grid.dv / grid.stage_s();
                        t.energy[at] += (weight * a * a * grid.stage_s()) as f32;
                    }
                }
            }
        }
        t
    }

    pub fn energy(&self, grid: &StateGrid, i: usize, g: usize, o: usize) -> f32 {
        self.energy[(i * grid.n_gears + g) * grid.n_off + o]
    }
    /// Displacement and speed after plant step n (1-based) of transition (i, o).
    pub fn kin(&self, grid: &StateGrid, i: usize, o: usize, n: usize) -> (f64, f64) {
        let at = (i * grid.n_off + o) * grid.substeps + n - 1;
        (self.dpos[at], self.vsub[at])
    }
}
