//! Lead-vehicle predictors behind the [`ecoshift_models::prediction::Predictor`] trait.
//!
//! * [`ukf_pw`]: `ukf-pw`, the paper's Payne–Whitham traffic model ([`pw`]) with
//!   an unscented Kalman filter ([`ukf`]) fed by connected vehicles, the
//!   preceding vehicle, the ego's GPS and SPaT ([`spat`]); bad measurements are
//!   screened and counted ([`measure`]); parameters in [`config`].
//! * [`cf_rollout`]: `cf-rollout`, the observed vehicles ahead rolled forward by
//!   the intelligent driver model with parameters estimated online, stopping at
//!   closed stop lines; σ from a fixed parameter ensemble.
//! * [`baseline`]: `constant-speed`, `constant-acceleration` and the labelled
//!   `oracle` (true future, for ablations only).
//! * [`degraded`]: the oracle with a controlled, seeded error (noise, delay,
//!   bias) at a level, for the value-of-prediction curve; labelled oracle.
//! * [`guarded`]: the lead the ego can be sure of over any predictor (at rest
//!   stays at rest until seen moving; no faster than it was seen to accelerate),
//!   an experiment entry's `guard = true`.
//! * [`eval`]: RMSE and sigma coverage of the predictors over scenario suites.

pub mod baseline;
pub mod cf_rollout;
pub mod config;
pub mod degraded;
pub mod eval;
pub mod guarded;
pub mod measure;
pub mod pw;
pub mod spat;
pub mod ukf;
pub mod ukf_pw;

pub use baseline::{ConstantAcceleration, ConstantSpeed, Oracle};
pub use cf_rollout::CfRollout;
pub use config::PwConfig;
pub use degraded::{Degraded, ErrorKind, PredictionError};
pub use guarded::{GuardConfig, Guarded};
pub use ukf_pw::UkfPw;
