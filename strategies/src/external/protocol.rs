//! The wire messages of the external-controller protocol, version
//! [`PROTOCOL_VERSION`] (`docs/protocol.md`, schema `docs/protocol.schema.json`):
//! one JSON object per line, tagged by `type`.
//!
//! Messages to the controller borrow the harness's own types, so the wire format
//! is the serde form of `EgoState`, `LeadPrediction`, … and cannot drift from the
//! recorded instances. Replies are parsed strictly (`deny_unknown_fields`): a
//! misspelt optional field (`gears` for `gear`) is an error, not a silent default.

use ecoshift_models::battery::Battery;
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::motor::TorqueEnvelope;
use ecoshift_models::plant::EgoState;
use ecoshift_models::power_fit::PowerFit;
use ecoshift_models::prediction::{LeadPrediction, SignalObs};
use ecoshift_models::strategy::{Plan, SolveStats, SolveStatus};
use ecoshift_models::vehicle::VehicleConfig;
use ecoshift_models::Vehicle;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const PROTOCOL_VERSION: u32 = 1;

/// Harness → controller.
#[derive(Debug, Serialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum ToController<'a> {
    Hello {
        protocol: u32,
        vehicle: VehicleInfo<'a>,
        grid: &'a LoopGrid,
        budget_s: f64,
        settings: &'a serde_json::Value,
    },
    Cycle {
        cycle: usize,
        ego: &'a EgoState,
        lead: &'a LeadPrediction,
        signals: &'a [SignalObs],
        time_limit_s: f64,
    },
    End,
}

/// What a controller is told about the vehicle (the measured motor map is not
/// sent: its files are named in `config.motor`).
#[derive(Debug, Serialize)]
pub struct VehicleInfo<'a> {
    pub config: &'a VehicleConfig,
    pub power_fit: &'a PowerFit,
    pub envelope: &'a TorqueEnvelope,
    pub battery: &'a Battery,
}

impl<'a> VehicleInfo<'a> {
    pub fn of(v: &'a Vehicle) -> Self {
        VehicleInfo {
            config: &v.config,
            power_fit: &v.power_fit,
            envelope: &v.envelope,
            battery: &v.battery,
        }
    }
}

/// Controller → harness.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FromController {
    Ready {
        protocol: u32,
        name: String,
        #[serde(default)]
        version: String,
    },
    Plan(WirePlan),
    Error {
        message: String,
    },
}

/// A `plan` reply.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WirePlan {
    pub cycle: usize,
    pub dt_s: f64,
    pub accel_m_s2: Vec<f64>,
    #[serde(default)]
    pub gear: Option<Vec<usize>>,
    #[serde(default)]
    pub friction_brake_n: Option<Vec<f64>>,
    pub status: SolveStatus,
    #[serde(default)]
    pub stats: WireStats,
}

/// The solver counters a controller may report (all optional).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WireStats {
    pub objective: Option<f64>,
    pub iterations: Option<u64>,
    pub nodes: Option<u64>,
    pub relaxations: Option<u64>,
    pub mip_gap: Option<f64>,
    #[serde(default)]
    pub extra: BTreeMap<String, f64>,
}

impl WirePlan {
    /// The harness's [`Plan`]: omitted gears hold `engaged_gear`, omitted brake
    /// forces are zero. Whether the result is usable (lengths, finiteness, gear
    /// range) is the harness's plan check, as for every strategy.
    pub fn into_plan(self, engaged_gear: usize) -> Plan {
        let n = self.accel_m_s2.len();
        let stats = self.stats;
        Plan {
            dt_s: self.dt_s,
            gear: self.gear.unwrap_or_else(|| vec![engaged_gear; n]),
            friction_brake_n: self.friction_brake_n.unwrap_or_else(|| vec![0.0; n]),
            accel_m_s2: self.accel_m_s2,
            status: self.status,
            stats: SolveStats {
                objective: stats.objective,
                nodes: stats.nodes.unwrap_or(0),
                relaxations: stats.relaxations.unwrap_or(0),
                iterations: stats.iterations.unwrap_or(0),
                mip_gap: stats.mip_gap,
                extra: stats.extra,
                ..SolveStats::default()
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_minimal_plan_parses_and_fills_gears_and_brakes() {
        let line = r#"{"type":"plan","cycle":3,"dt_s":0.5,"accel_m_s2":[0.1,0.2],"status":"rule"}"#;
        let FromController::Plan(wire) = serde_json::from_str(line).unwrap() else {
            panic!("not a plan")
        };
        assert_eq!(wire.cycle, 3);
        let p = wire.into_plan(2);
        assert_eq!(p.gear, vec![2, 2]);
        assert_eq!(p.friction_brake_n, vec![0.0, 0.0]);
        assert_eq!(p.status, SolveStatus::Rule);
    }

    #[test]
    fn a_misspelt_field_or_unknown_type_is_an_error() {
        for bad in [
            r#"{"type":"plan","cycle":0,"dt_s":0.5,"accel_m_s2":[0.1],"gears":[0],"status":"rule"}"#,
            r#"{"type":"plan","cycle":0,"dt_s":0.5,"accel_m_s2":[0.1]}"#,
            r#"{"type":"plan","cycle":0,"dt_s":0.5,"accel_m_s2":[0.1],"status":"great"}"#,
            r#"{"type":"hello-back","protocol":1}"#,
            r#"not json"#,
        ] {
            assert!(
                serde_json::from_str::<FromController>(bad).is_err(),
                "{bad}"
            );
        }
    }

    #[test]
    fn the_end_message_is_its_tag_alone() {
        assert_eq!(
            serde_json::to_string(&ToController::End).unwrap(),
            r#"{"type":"end"}"#
        );
    }
}
