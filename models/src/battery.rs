//! Battery pack: the internal-resistance model of the paper (eq. ev-eco-battery-model)
//!
//!   P_b = n_s V_oc(SOC) I - I^2 (n_s / n_p) R(SOC)
//!
//! with cell OCV(SOC) and R(SOC) tables, SOC dynamics dSOC/dt = -I / Q, and
//! charge/discharge current limits. Positive current and power discharge the pack.

use crate::table::Table1;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize)]
pub struct Battery {
    pub cells_series: f64,
    pub cells_parallel: f64,
    /// Cell capacity [Ah].
    pub cell_capacity_ah: f64,
    /// Cell open-circuit voltage vs SOC (fraction).
    pub ocv_cell: Table1,
    /// Cell internal resistance [ohm] vs SOC.
    pub r_cell: Table1,
    /// Pack discharge current limit [A] (> 0).
    pub max_discharge_a: f64,
    /// Pack charge current limit [A] (> 0; current may go down to -this).
    pub max_charge_a: f64,
    pub soc_min: f64,
    pub soc_max: f64,
}

/// The pack's electrical state for a given power request.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BatteryOperatingPoint {
    /// Terminal power actually delivered [W] (after limits).
    pub power_w: f64,
    /// Pack current [A].
    pub current_a: f64,
    /// Open-circuit voltage of the pack [V].
    pub ocv_v: f64,
    /// True if the request was cut by a current or power limit.
    pub limited: bool,
}

impl Battery {
    pub fn pack_ocv(&self, soc: f64) -> f64 {
        self.cells_series * self.ocv_cell.eval(soc)
    }
    pub fn pack_resistance(&self, soc: f64) -> f64 {
        self.cells_series / self.cells_parallel * self.r_cell.eval(soc)
    }
    /// Pack charge [C].
    pub fn capacity_coulomb(&self) -> f64 {
        self.cells_parallel * self.cell_capacity_ah * 3600.0
    }

    /// Current for a terminal power: the smaller root of R I^2 - V I + P = 0,
    /// i.e. I = (V - sqrt(V^2 - 4 R P)) / (2 R). `None` if P exceeds V^2/(4R).
    pub fn current_for_power(&self, soc: f64, power_w: f64) -> Option<f64> {
        let v = self.pack_ocv(soc);
        let r = self.pack_resistance(soc);
        let disc = v * v - 4.0 * r * power_w;
        if disc < 0.0 {
            return None;
        }
        // Numerically stable form of the smaller root (no cancellation near P = 0).
        Some(2.0 * power_w / (v + disc.sqrt()))
    }

    pub fn power_for_current(&self, soc: f64, current_a: f64) -> f64 {
        self.pack_ocv(soc) * current_a - current_a * current_a * self.pack_resistance(soc)
    }

    /// Terminal power bounds [W] implied by the current limits at this SOC.
    pub fn power_limits(&self, soc: f64) -> (f64, f64) {
        (
            self.power_for_current(soc, -self.max_charge_a),
            self.power_for_current(soc, self.max_discharge_a),
        )
    }

    /// Serve a power request within the current limits.
    pub fn operate(&self, soc: f64, power_w: f64) -> BatteryOperatingPoint {
        let (pmin, pmax) = self.power_limits(soc);
        let p = power_w.clamp(pmin, pmax);
        let current = self
            .current_for_power(soc, p)
            .unwrap_or(self.max_discharge_a);
        BatteryOperatingPoint {
            power_w: p,
            current_a: current,
            ocv_v: self.pack_ocv(soc),
            limited: p != power_w,
        }
    }

    /// SOC after drawing `current_a` for `dt` seconds.
    pub fn next_soc(&self, soc: f64, current_a: f64, dt: f64) -> f64 {
        soc - current_a * dt / self.capacity_coulomb()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pack() -> Battery {
        Battery {
            cells_series: 108.0,
            cells_parallel: 2.0,
            cell_capacity_ah: 80.44,
            ocv_cell: Table1::new(vec![0.0, 1.0], vec![3.2, 4.2]).unwrap(),
            r_cell: Table1::new(vec![0.0, 1.0], vec![0.002, 0.0015]).unwrap(),
            max_discharge_a: 500.0,
            max_charge_a: 160.0,
            soc_min: 0.05,
            soc_max: 0.95,
        }
    }

    #[test]
    fn current_matches_closed_form_root_and_round_trips() {
        let b = pack();
        for &soc in &[0.2, 0.5, 0.9] {
            for &p in &[-60e3, -1e3, 0.0, 5e3, 80e3, 150e3] {
                let i = b.current_for_power(soc, p).unwrap();
                let (v, r) = (b.pack_ocv(soc), b.pack_resistance(soc));
                let textbook = (v - (v * v - 4.0 * r * p).sqrt()) / (2.0 * r);
                assert!(
                    (i - textbook).abs() < 1e-6 * (1.0 + textbook.abs()),
                    "{i} vs {textbook}"
                );
                assert!((b.power_for_current(soc, i) - p).abs() < 1e-6 * (1.0 + p.abs()));
            }
        }
        assert!(b.current_for_power(0.5, 1e9).is_none());
    }

    #[test]
    fn limits_cut_the_request() {
        let b = pack();
        let op = b.operate(0.5, -500e3);
        assert!(op.limited);
        assert!((op.current_a + 160.0).abs() < 1e-6);
        let op = b.operate(0.5, 10e3);
        assert!(!op.limited);
        // Discharging lowers SOC, charging raises it.
        assert!(b.next_soc(0.5, 100.0, 1.0) < 0.5);
        assert!(b.next_soc(0.5, -100.0, 1.0) > 0.5);
    }
}
