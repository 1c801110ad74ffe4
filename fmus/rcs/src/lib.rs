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
//! * [`closed_loop`]: the real steering gear and Mariner around the controller, the paper's
//!   runs as presets ([`Scenario::a1_1`], [`Scenario::b6_1`], [`Scenario::b6_2`],
//!   [`Scenario::b6_3`]) and the performance [`Metrics`].
//!
//! # Units
//!
//! [`RcsController`] speaks SI (rad, rad/s) because the FMU exposes SI. Inside, and in the
//! parameter structs, angles are in degrees: the identifier was trained in degrees and the fuzzy
//! sets are designed in degrees. The closed-loop samples and metrics are in degrees and seconds
//! for reporting. Positive rudder gives a positive yaw rate (Mariner convention).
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
//!
//! # Results with the defaults (`cargo run -p rcs --example paper_runs`)
//!
//! 300 s, Ts = 0.1 s, 30 deg course change at t = 0; B6: K1 and K2 down 70 % at 20 s and 80 s.
//! Oscillation measure: total variation of the gear command over the run.
//!
//! | run  | overshoot | t90    | steady error | heading IAE | command TV | reversals | max \|c\| |
//! |------|-----------|--------|--------------|-------------|------------|-----------|-----------|
//! | A1-1 | 0.37 deg  | 62.8 s | 0.066 deg    | 1168 deg s  | 78 deg     | 19        | 0         |
//! | B6-1 | 8.89 deg  | 62.5 s | 9.67 deg     | 2303 deg s  | 411 deg    | 8         | 0         |
//! | B6-2 | 1.48 deg  | 62.5 s | 0.065 deg    | 1183 deg s  | 143 deg    | 32        | 7.7 deg   |
//! | B6-3 | 1.56 deg  | 62.5 s | 0.059 deg    | 1171 deg s  | 139 deg    | 20        | 5.8 deg   |
//!
//! Without compensation the autopilot, tuned for the healthy gear, falls into a wide limit
//! cycle once both gains are down (the rate-limited gear, 1.2 deg/s telemotor and 1.5 deg/s
//! rudder, cannot follow its command); both compensators prevent it and bring the heading back
//! to the healthy run's. The overshoot of about 1.5 deg that remains comes from the K1 fault
//! during the counter-rudder manoeuvre: no command can make the telemotor faster than
//! `f1 K1`. With the Noriega-Wang residual the compensators do not prevent the limit cycle
//! (they try to make the rate-limited gear as fast as the healthy one, which it cannot be);
//! they do make a gear with a weak rudder loop (K2) follow the healthy model for small
//! commands (see the tests).
//!
//! ```no_run
//! use rcs::{Scenario, run};
//!
//! let text = std::fs::read_to_string("identification/steering_gear_anfis.json")?;
//! let fis = anfis::Anfis::from_json(&text)?;
//! for scenario in Scenario::paper_runs() {
//!     let result = run(&scenario, &fis)?;
//!     println!("{}: {:?}", scenario.name, result.metrics);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod autopilot;
pub mod closed_loop;
pub mod compensator;
pub mod controller;
mod error;
pub mod identifier;

pub use autopilot::{AutopilotParams, ControlSurface, FuzzyAutopilot, control_surface, wrap_deg};
pub use closed_loop::{Compensation, LoopSample, MetricOptions, Metrics, RunResult, Scenario, run};
pub use compensator::{Compensator, CompensatorKind, CompensatorParams, CompensatorSample};
pub use controller::{
    IDENTIFIER_SAMPLE_TIME, RcsConfig, RcsController, RcsInputs, RcsOutputs, ResidualScheme,
};
pub use error::RcsError;
pub use identifier::ActuatorModel;
pub use model_params::ParameterError;
