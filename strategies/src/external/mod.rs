//! `external`: any program as a strategy, over the line-delimited JSON protocol
//! of `docs/protocol.md` ([`protocol`]) on the child's stdin/stdout.
//!
//! The budget and the faults stay the harness's: each cycle is timed from the
//! `cycle` message to the `plan` reply (the round trip is part of the solve
//! time); a reply later than the cycle's budget plus the over-budget tolerance
//! (`models::strategy::OVER_BUDGET_TOLERANCE_S`) is not used, the harness's
//! fallback is (status `fallback`, stat `late_reply_s`); a child that crashes,
//! hangs past `reply_timeout_s`, breaks the protocol or replies `error` is a
//! [`Strategy::fault`] naming the command and the cycle, which ends the run as
//! failed. The child's stderr (and, with `transcript`, every message) is handed
//! to the harness by [`Strategy::finish`] for the run's folder.

pub mod child;
pub mod protocol;

use crate::error::Error;
use child::{ControllerProcess, Received};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::strategy::{over_budget, Artifact, Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;
use protocol::{FromController, ToController, VehicleInfo, PROTOCOL_VERSION};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Settings of `external` (the `[strategies.settings]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExternalSettings {
    /// The controller's argv (required): `["python3", "my_controller.py"]`.
    pub command: Vec<String>,
    /// Working directory of the child (default: the harness's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cwd: Option<PathBuf>,
    /// Extra environment variables of the child.
    pub env: BTreeMap<String, String>,
    /// A reply that takes longer is a hung controller: killed, run failed [s].
    pub reply_timeout_s: f64,
    /// How long the controller may take to answer `hello` [s].
    pub start_timeout_s: f64,
    /// Keep every message, both ways, in `protocol.jsonl` in the run's folder.
    pub transcript: bool,
    /// The controller's own parameters, sent verbatim in `hello.settings`.
    pub controller: serde_json::Map<String, serde_json::Value>,
}

impl Default for ExternalSettings {
    fn default() -> Self {
        ExternalSettings {
            command: Vec::new(),
            cwd: None,
            env: BTreeMap::new(),
            reply_timeout_s: 30.0,
            start_timeout_s: 60.0,
            transcript: false,
            controller: serde_json::Map::new(),
        }
    }
}

impl ExternalSettings {
    pub fn validate(&self) -> Result<(), Error> {
        if self.command.is_empty() || self.command[0].is_empty() {
            return Err(Error::setting(
                "command",
                "expected the controller's argv, e.g. [\"python3\", \"ctrl.py\"]",
            ));
        }
        for (field, v) in [
            ("reply_timeout_s", self.reply_timeout_s),
            ("start_timeout_s", self.start_timeout_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::setting(
                    field,
                    format!("expected a positive number of seconds, found {v}"),
                ));
            }
        }
        Ok(())
    }
}

pub struct External {
    settings: ExternalSettings,
    grid: LoopGrid,
    process: Option<ControllerProcess>,
    fault: Option<String>,
    cycle: usize,
    /// The `ready` reply, kept as `controller.json`.
    ready: Option<serde_json::Value>,
    transcript: Vec<u8>,
}

impl External {
    /// `settings` must have passed [`ExternalSettings::validate`]; the process
    /// starts in [`Strategy::begin`], so building (and validating an experiment)
    /// runs nothing.
    pub fn new(settings: ExternalSettings, grid: LoopGrid) -> Self {
        External {
            settings,
            grid,
            process: None,
            fault: None,
            cycle: 0,
            ready: None,
            transcript: Vec::new(),
        }
    }

    fn command(&self) -> String {
        self.settings.command.join(" ")
    }

    /// Record a fault (the first one wins), with the tail of the child's stderr.
    fn set_fault(&mut self, what: String) {
        if self.fault.is_some() {
            return;
        }
        let tail = self
            .process
            .as_ref()
            .map(|p| p.stderr_tail(5))
            .unwrap_or_default();
        let mut msg = format!("controller `{}`: {what}", self.command());
        if !tail.trim().is_empty() {
            msg.push_str(&format!("; its stderr ends: {}", tail.trim_end()));
        }
        if let Some(p) = self.process.as_mut() {
            p.stop(Duration::from_millis(200));
        }
        self.fault = Some(msg);
    }

    fn log(&mut self, dir: &str, line: &str) {
        if self.settings.transcript {
            // A reply that is not JSON is kept as a string, so the transcript stays JSONL.
            let msg: serde_json::Value = serde_json::from_str(line)
                .unwrap_or_else(|_| serde_json::Value::String(line.to_owned()));
            let rec = serde_json::json!({ "dir": dir, "msg": msg });
            self.transcript
                .extend_from_slice(rec.to_string().as_bytes());
            self.transcript.push(b'\n');
        }
    }

    /// Send one message and wait up to `timeout` for the reply line.
    fn exchange(
        &mut self,
        msg: &ToController<'_>,
        timeout: f64,
        at: &str,
    ) -> Result<FromController, Error> {
        let line = serde_json::to_string(msg)
            .map_err(|e| Error::External(format!("{at}: cannot encode: {e}")))?;
        self.log("to-controller", &line);
        let p = self
            .process
            .as_mut()
            .ok_or_else(|| Error::External("not running".into()))?;
        p.send(&line)
            .map_err(|e| Error::External(format!("{at}: {e}")))?;
        let reply = match p.recv(Duration::from_secs_f64(timeout)) {
            Received::Line(l) => l,
            Received::Timeout => {
                return Err(Error::External(format!(
                    "{at}: no reply within {timeout} s (hung?)"
                )))
            }
            Received::Closed(why) => {
                let status = p.exited_within(Duration::from_millis(500));
                let how = status.map_or("is still running".into(), |s| format!("exited ({s})"));
                return Err(Error::External(format!(
                    "{at}: {why} before replying; the process {how}"
                )));
            }
        };
        self.log("from-controller", &reply);
        let parsed: FromController = serde_json::from_str(&reply).map_err(|e| {
            let shown: String = reply.chars().take(200).collect();
            Error::External(format!(
                "{at}: the reply is not a message of protocol {PROTOCOL_VERSION} ({e}): {shown}"
            ))
        })?;
        if let FromController::Error { message } = &parsed {
            return Err(Error::External(format!(
                "{at}: the controller reported an error: {message}"
            )));
        }
        Ok(parsed)
    }

    fn start(&mut self, vehicle: &Vehicle, budget_s: f64) -> Result<(), Error> {
        let s = &self.settings;
        self.process = Some(ControllerProcess::spawn(
            &s.command,
            s.cwd.as_ref(),
            &s.env,
        )?);
        let settings = serde_json::Value::Object(self.settings.controller.clone());
        let grid = self.grid;
        let hello = ToController::Hello {
            protocol: PROTOCOL_VERSION,
            vehicle: VehicleInfo::of(vehicle),
            grid: &grid,
            budget_s,
            settings: &settings,
        };
        let timeout = self.settings.start_timeout_s;
        match self.exchange(&hello, timeout, "hello")? {
            FromController::Ready {
                protocol,
                name,
                version,
            } if protocol == PROTOCOL_VERSION => {
                self.ready = Some(serde_json::json!({
                    "name": name, "version": version, "protocol": protocol,
                    "command": self.settings.command,
                }));
                Ok(())
            }
            FromController::Ready { protocol, .. } => Err(Error::External(format!(
                "hello: the controller speaks protocol {protocol}, the harness {PROTOCOL_VERSION}"
            ))),
            other => Err(Error::External(format!(
                "hello: expected `ready`, got {other:?}"
            ))),
        }
    }
}

impl Strategy for External {
    fn begin(&mut self, vehicle: &Vehicle, time_limit_s: f64) {
        if let Err(e) = self.start(vehicle, time_limit_s) {
            self.set_fault(e.to_string());
        }
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let grid = self.grid;
        let fallback = || crate::follower::harness_fallback(input, &grid);
        if self.fault.is_some() {
            return fallback();
        }
        let cycle = self.cycle;
        self.cycle += 1;
        let msg = ToController::Cycle {
            cycle,
            ego: &input.ego,
            lead: input.lead,
            signals: input.signals,
            time_limit_s: input.time_limit_s,
        };
        let t0 = Instant::now();
        let timeout = self.settings.reply_timeout_s;
        let reply = self.exchange(&msg, timeout, &format!("cycle {cycle}"));
        let took = t0.elapsed().as_secs_f64();
        match reply {
            Ok(FromController::Plan(wire)) if wire.cycle == cycle => {
                // The same rule as the over-budget count: budget plus its tolerance.
                if over_budget(took, input.time_limit_s) {
                    let mut p = fallback();
                    p.stats.extra.insert("late_reply_s".into(), took);
                    return p;
                }
                wire.into_plan(input.ego.gear)
            }
            Ok(FromController::Plan(wire)) => {
                self.set_fault(format!(
                    "cycle {cycle}: the plan answers cycle {}",
                    wire.cycle
                ));
                fallback()
            }
            Ok(other) => {
                self.set_fault(format!("cycle {cycle}: expected `plan`, got {other:?}"));
                fallback()
            }
            Err(e) => {
                self.set_fault(e.to_string());
                fallback()
            }
        }
    }

    fn fault(&self) -> Option<String> {
        self.fault.clone()
    }

    fn finish(&mut self) -> Vec<Artifact> {
        let mut out = Vec::new();
        let mut exit = None;
        if let Some(p) = self.process.as_mut() {
            if self.fault.is_none() {
                let end = serde_json::to_string(&ToController::End).unwrap_or_default();
                let _ = p.send(&end);
                if self.settings.transcript {
                    self.transcript.extend_from_slice(
                        b"{\"dir\":\"to-controller\",\"msg\":{\"type\":\"end\"}}\n",
                    );
                }
            }
            exit = p.stop(Duration::from_secs(2)).map(|s| s.to_string());
            out.push(Artifact {
                name: "controller.stderr".into(),
                bytes: p.stderr(),
            });
        }
        let mut info = self.ready.take().unwrap_or_else(|| serde_json::json!({}));
        info["exit"] = exit.map_or(serde_json::Value::Null, serde_json::Value::String);
        info["command"] = serde_json::json!(self.settings.command);
        out.push(Artifact {
            name: "controller.json".into(),
            bytes: serde_json::to_vec_pretty(&info).unwrap_or_default(),
        });
        if self.settings.transcript {
            out.push(Artifact {
                name: "protocol.jsonl".into(),
                bytes: std::mem::take(&mut self.transcript),
            });
        }
        self.process = None;
        out
    }
}
