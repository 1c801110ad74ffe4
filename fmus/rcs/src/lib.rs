//! The reconfigurable control system (RCS) of Omerdic, Roberts and Vukic, "Reconfigurable
//! control system for ship course-changing/keeping" (IFAC 2002), Sections 4 and 5, in pure
//! Rust.
//!
//! * [`autopilot`]: the fuzzy heading autopilot used as FC1 and FC2 (our own PD-type design with
//!   a gated integral; the paper's rule table is not published). Rule table and membership
//!   functions are documented on [`FuzzyAutopilot`]; [`control_surface`] samples the map.
//! * [`identifier`]: the free-running ANFIS model of the healthy steering gear, with safety
//!   clamps ([`ActuatorModel`]).
//! * [`compensator`]: C1 and C2 (paper eqs. 1 and 2) with the switch and selector of Fig. 11
//!   and anti-windup beyond the paper ([`Compensator`], [`CompensatorParams`]).
//! * [`controller`]: everything as one sampled controller, [`RcsController`], with the two
//!   residual schemes ([`ResidualScheme::ReferenceModel`], Fig. 10, default;
//!   [`ResidualScheme::NoriegaWang`], Fig. 9).
//! * [`wave_filter`]: beyond the paper, the wave filter (off by default, or Fossen and
//!   Strand's passive observer, or a Kalman filter) whose low-frequency heading and yaw rate
//!   FC1 then steers on ([`WaveFilter`], [`WaveFilterParams`]).
//! * [`sensor_check`]: beyond the paper, a consistency check of the measured rudder against the
//!   ship's yaw response (off by default) that tells a rudder sensor fault from an actuator
//!   fault and then blocks the compensator ([`SensorCheck`], [`SensorCheckParams`]).
//!
//! The closed loop around the controller (the real steering gear and Mariner, the paper's runs
//! as presets and the performance metrics, with the results of the paper's runs) is the
//! `closed-loop` crate: this one knows no steering gear, only the reference ship of its lower
//! loop.
//!
//! # Units
//!
//! [`RcsController`] speaks SI (rad, rad/s) because the FMU exposes SI. Inside, and in the
//! parameter structs, angles are in degrees: the identifier was trained in degrees and the fuzzy
//! sets are designed in degrees. Positive rudder gives a positive yaw rate (Mariner convention).
//!
//! # Design choices (beyond the paper)
//!
//! * **Sign of the compensator gain:** `c(t) = c(t-1) - k1 d(t)` and
//!   `c(t) = c(t-1) - k2 sgn(d(t)) [d(t) - d(t-1)]^2` with `k1, k2 > 0` and
//!   `d = delta_measured - delta_hat`: a rudder lagging behind the healthy model (`d < 0` in a
//!   positive move) raises the command.
//! * **Anti-windup:** bound `|c|`, no increments that push `u + c` beyond hard over, no
//!   increments that widen the gap between command and rudder once the gear lags by more than
//!   `gear_lag_limit_deg` (it is then running at its rate limit), a rate limit on `c`, and a
//!   leak. Without them the paper's C1 winds up to 62 deg in run B6-2 and the ship still
//!   oscillates; the gear-lag freeze is the measure that matters most (see the compensator
//!   module).
//! * **Noriega-Wang feed:** the identifier gets the autopilot command `u` before `c` is added,
//!   so that the model answers "what would a healthy gear do with this command" independently of
//!   the compensation ([`ResidualScheme::NoriegaWang`]).

pub mod autopilot;
pub mod compensator;
pub mod controller;
mod error;
pub mod identifier;
pub mod sensor_check;
pub mod wave_filter;

pub use autopilot::{AutopilotParams, ControlSurface, FuzzyAutopilot, control_surface, wrap_deg};
pub use compensator::{Compensator, CompensatorKind, CompensatorParams, CompensatorSample};
pub use controller::{
    IDENTIFIER_SAMPLE_TIME, RcsConfig, RcsController, RcsInputs, RcsOutputs, ResidualScheme,
};
pub use error::RcsError;
pub use identifier::ActuatorModel;
pub use model_params::ParameterError;
pub use sensor_check::{NomotoModel, SensorCheck, SensorCheckParams, SensorCheckReport};
pub use wave_filter::{WaveEstimate, WaveFilter, WaveFilterKind, WaveFilterParams};
