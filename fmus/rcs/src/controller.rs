//! The sampled reconfigurable controller: FC1, the residual generator, the compensator and
//! (for the reference-model scheme) the lower loop FC2 + ANFIS + reference ship.

use anfis::Anfis;
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use serde::{Deserialize, Serialize};

use crate::autopilot::{AutopilotParams, FuzzyAutopilot};
use crate::compensator::{Compensator, CompensatorParams, CompensatorSample};
use model_params::positive;

use crate::error::RcsError;
use crate::identifier::{ActuatorModel, check_identifier};
use crate::sensor_check::{NomotoModel, SensorCheck, SensorCheckParams};
use crate::wave_filter::{WaveEstimate, WaveFilter, WaveFilterKind, WaveFilterParams};

/// Sample time the shipped identifier was trained at, s.
pub const IDENTIFIER_SAMPLE_TIME: f64 = 0.1;

/// How the residual `d = delta_measured - delta_hat` is generated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ResidualScheme {
    /// The paper's basic RCS (Fig. 10): a lower loop inside the controller, in which FC2 steers
    /// a reference ship (a second Mariner) through the free-running ANFIS (the healthy
    /// actuator); `delta_hat` is the ANFIS output, and `psi_ref` the reference ship's heading.
    #[default]
    ReferenceModel,
    /// Noriega and Wang's scheme (Fig. 9): the ANFIS runs free on the same autopilot command
    /// `u` that the real actuator gets, taken *before* `c` is added. The model then answers
    /// "how would a healthy gear respond to what the autopilot asks?", independent of the
    /// compensation, so `c` enters the residual only through the real actuator and the residual
    /// falls when `c` has the right sign. Fed with `u + c`, the model would follow the
    /// compensation too: the residual would then compare two responses to the same compensated
    /// command, its dependence on `c` would be only the small (and sign-changing) difference
    /// between faulty and healthy gear, and the integrating law would wind up. No reference
    /// ship runs; `psi_ref` reports the measured heading.
    NoriegaWang,
}

/// Everything the controller needs besides the FIS.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RcsConfig {
    /// Sample time, s. Must be the identifier's training rate
    /// ([`IDENTIFIER_SAMPLE_TIME`] for the shipped FIS): the ANFIS is a discrete-time model.
    pub ts: f64,
    /// FC1 and FC2 (identical structure and parameters, as in the paper).
    pub autopilot: AutopilotParams,
    /// Switch, selector, gains and anti-windup of the compensator.
    pub compensator: CompensatorParams,
    /// Residual generation.
    pub scheme: ResidualScheme,
    /// The wave filter FC1 steers on (off by default).
    pub wave_filter: WaveFilterParams,
    /// The rudder sensor consistency check (off by default), which predicts with the wave
    /// filter's Nomoto model.
    pub sensor_check: SensorCheckParams,
}

impl Default for RcsConfig {
    fn default() -> Self {
        Self {
            ts: IDENTIFIER_SAMPLE_TIME,
            autopilot: AutopilotParams::default(),
            compensator: CompensatorParams::default(),
            scheme: ResidualScheme::default(),
            wave_filter: WaveFilterParams::default(),
            sensor_check: SensorCheckParams::default(),
        }
    }
}

impl RcsConfig {
    /// Validates every part.
    ///
    /// # Errors
    /// The first offending field, see [`RcsError`].
    pub fn validate(&self) -> Result<(), RcsError> {
        positive("ts", self.ts)?;
        self.autopilot.validate()?;
        self.compensator.validate()?;
        self.wave_filter.validate()?;
        self.sensor_check.validate()
    }
}

/// Measurements and set point for one sample, SI: rad, rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RcsInputs {
    /// Heading of the real ship, rad (continuous or wrapped; errors are wrapped inside).
    pub psi: f64,
    /// Yaw rate of the real ship, rad/s, positive to starboard.
    pub r: f64,
    /// Measured (actual) rudder angle, rad, positive giving a positive yaw rate.
    pub delta_measured: f64,
    /// Desired heading, rad.
    pub psi_d: f64,
}

/// Results of one sample, SI: rad.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RcsOutputs {
    /// Command to the steering gear `clamp(u + c, ±hard_over)`, rad.
    pub delta_c: f64,
    /// FC1's command, rad.
    pub u: f64,
    /// Compensation, rad (0 while the compensator is off).
    pub c: f64,
    /// Residual `delta_measured - delta_hat`, rad.
    pub d: f64,
    /// ANFIS estimate of the healthy rudder angle, rad.
    pub delta_hat: f64,
    /// Heading of the reference ship, rad ([`ResidualScheme::ReferenceModel`]); the measured
    /// heading under [`ResidualScheme::NoriegaWang`].
    pub psi_ref: f64,
    /// The heading FC1 steered on, rad: the wave filter's low-frequency estimate, or the
    /// measured heading with the filter off.
    pub psi_lf: f64,
    /// The yaw rate FC1 steered on, rad/s: the wave filter's low-frequency estimate, or the
    /// measured yaw rate with the filter off.
    pub r_lf: f64,
    /// The wave filter's estimate of the wave yaw, rad (0 with the filter off).
    pub psi_wave_hat: f64,
    /// The consistency residual of the rudder sensor check, rad/s: the yaw rate the measured
    /// rudder predicts minus the one measured (0 with the check off).
    pub yaw_consistency: f64,
    /// The check's CUSUM statistic, rad (0 with the check off).
    pub consistency_sum: f64,
    /// The check has detected a rudder sensor fault (latched); the compensator is blocked.
    pub sensor_fault: bool,
}

/// The reconfigurable control system as one sampled controller.
///
/// # Units
///
/// SI (rad, rad/s) at this API, because the FMU exposes SI. Inside, everything is in degrees:
/// the ANFIS was trained in degrees and the fuzzy sets are designed in degrees.
///
/// # One sample ([`RcsController::sample`], every `ts`)
///
/// ```text
/// delta_hat(t) = ANFIS(delta_hat(t-1), delta_hat(t-2), v(t-1), v(t-2))   free run, clamped
/// d(t)         = delta_measured(t) - delta_hat(t)
/// u(t)         = FC1(psi_d - psi(t), r(t))                  filter off
///              = FC1(psi_d - psi_lf(t), r_lf(t))            the wave filter's estimates
/// v(t)         = FC2(psi_d - psi_ref(t), r_ref(t))     ReferenceModel (reference ship then
///                                                       steps Ts with rudder delta_hat(t))
///              = u(t)                                  NoriegaWang
/// fault(t)     = the rudder sensor check on delta_measured and r (or r_lf)  when on
/// c(t)         = C1 or C2 of d (see the compensator module), 0 when off,
///                leaked to 0 once fault(t) (see Compensator::blocked)
/// delta_c(t)   = clamp(u(t) + c(t), ±hard_over)         held by the gear until the next sample
/// ```
///
/// The measured rudder angle at `t` is the gear's response to the commands up to `t - Ts`,
/// exactly as the identifier's training pairs were formed, so `d` compares like with like.
///
/// # Start
///
/// On the first sample the lower loop is aligned with the plant: the reference ship starts on
/// the measured heading and yaw rate (other states zero, i.e. at the design speed), and the
/// identifier at rest at the measured rudder angle.
///
/// # Serialisation
///
/// The type derives serde so that an FMU can snapshot it. [`Anfis`] has no serde
/// implementation of its own, so the FIS is serialised as its versioned JSON text
/// ([`Anfis::to_json`]) inside the snapshot: a restored controller is self-contained and cannot
/// silently continue with a different identifier. Use a serializer that round-trips `f64`
/// exactly (e.g. `serde_json` with `float_roundtrip`) for a bit-identical continuation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RcsController {
    config: RcsConfig,
    #[serde(with = "fis_as_json")]
    fis: Anfis,
    fc1: FuzzyAutopilot,
    fc2: FuzzyAutopilot,
    compensator: Compensator,
    /// `None` until the first sample has aligned the lower loop with the plant.
    lower_loop: Option<LowerLoop>,
    /// `delta_c` of the previous sample, deg (the gear lag seen by the compensator).
    previous_command_deg: Option<f64>,
    samples: u64,
    /// Runs only while the configuration's wave filter is not off.
    #[serde(default)]
    wave_filter: WaveFilter,
    /// Runs only while the configuration's check is on.
    #[serde(default)]
    sensor_check: SensorCheck,
}

/// The identifier state and, for the reference-model scheme, the reference ship.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct LowerLoop {
    identifier: ActuatorModel,
    reference_ship: Option<Mariner>,
}

impl RcsController {
    /// A controller with the given configuration and identifier (the trained FIS of the
    /// healthy gear, degrees, `[y(t-1), y(t-2), u(t-1), u(t-2)] -> y(t)`).
    ///
    /// # Errors
    /// An invalid configuration or a FIS without the identifier's structure.
    pub fn new(config: RcsConfig, fis: Anfis) -> Result<Self, RcsError> {
        config.validate()?;
        check_identifier(&fis)?;
        reference_hull(InitialConditions::default()).map_err(RcsError::Hull)?;
        let fc1 = FuzzyAutopilot::new(config.autopilot, config.ts)?;
        let fc2 = fc1.clone();
        Ok(Self {
            config,
            fis,
            fc1,
            fc2,
            compensator: Compensator::new(),
            lower_loop: None,
            previous_command_deg: None,
            samples: 0,
            wave_filter: WaveFilter::new(),
            sensor_check: SensorCheck::new(),
        })
    }

    /// One controller sample; call every `ts` seconds. Non-finite measurements do not poison
    /// the state (the compensator holds, the fuzzy inputs fall back to ZE).
    pub fn sample(&mut self, inputs: RcsInputs) -> RcsOutputs {
        let hard_over = self.config.autopilot.hard_over_deg;
        let psi = inputs.psi.to_degrees();
        let r = inputs.r.to_degrees();
        let delta_measured = inputs.delta_measured.to_degrees();
        let psi_d = inputs.psi_d.to_degrees();

        let scheme = self.config.scheme;
        let ts = self.config.ts;
        let lower = match &mut self.lower_loop {
            Some(lower) => lower,
            None => self.lower_loop.insert(LowerLoop::aligned_with(
                scheme,
                inputs,
                if delta_measured.is_finite() {
                    delta_measured
                } else {
                    0.0
                },
            )),
        };

        let delta_hat = lower.identifier.estimate_deg(&self.fis, hard_over);
        let d = delta_measured - delta_hat;
        // Off: FC1 gets the measurements exactly as without a filter (no arithmetic added).
        let filtered = match self.config.wave_filter.kind {
            WaveFilterKind::Off => None,
            WaveFilterKind::Passive | WaveFilterKind::Kalman => Some(
                self.wave_filter
                    .sample(
                        &self.config.wave_filter,
                        ts,
                        inputs.psi,
                        inputs.r,
                        inputs.delta_measured,
                    )
                    // The configuration was validated, so this cannot fail; if it did, FC1
                    // would steer on the measurements.
                    .unwrap_or(WaveEstimate {
                        psi_lf: inputs.psi,
                        r_lf: inputs.r,
                        psi_wave: 0.0,
                    }),
            ),
        };
        let u = match filtered {
            None => self.fc1.command_deg(psi_d - psi, r),
            Some(estimate) => self.fc1.command_deg(
                psi_d - estimate.psi_lf.to_degrees(),
                estimate.r_lf.to_degrees(),
            ),
        };
        let (model_input, psi_ref) = match &mut lower.reference_ship {
            Some(ship) => {
                let psi_ref = ship.heading();
                let r_ref = ship.yaw_rate().to_degrees();
                let v = self.fc2.command_deg(psi_d - psi_ref.to_degrees(), r_ref);
                ship.step(delta_hat.to_radians(), ts);
                (v, psi_ref)
            }
            None => (u, inputs.psi),
        };
        let gear_lag = match self.previous_command_deg {
            Some(command) => command - delta_measured,
            None => 0.0,
        };
        // Off: no arithmetic added, the compensator runs exactly as without the check.
        let check = self.config.sensor_check.on.then(|| {
            let filter = &self.config.wave_filter;
            self.sensor_check.sample(
                &self.config.sensor_check,
                NomotoModel {
                    gain: filter.nomoto_gain,
                    time_constant: filter.nomoto_time_constant,
                },
                ts,
                inputs.delta_measured,
                // At sea the gyro carries the wave yaw rate, which no rudder explains.
                filtered.map_or(inputs.r, |e| e.r_lf),
            )
        });
        let c = if check.is_some_and(|report| report.fault) {
            self.compensator.blocked(&self.config.compensator, d, ts)
        } else {
            self.compensator.update(
                &self.config.compensator,
                CompensatorSample {
                    residual_deg: d,
                    autopilot_command_deg: u,
                    gear_lag_deg: gear_lag,
                },
                ts,
                hard_over,
            )
        };
        let delta_c = (u + c).clamp(-hard_over, hard_over);
        self.previous_command_deg = Some(delta_c);
        lower.identifier.advance(delta_hat, model_input);
        self.samples += 1;

        RcsOutputs {
            delta_c: delta_c.to_radians(),
            u: u.to_radians(),
            c: c.to_radians(),
            d: d.to_radians(),
            delta_hat: delta_hat.to_radians(),
            psi_ref,
            psi_lf: filtered.map_or(inputs.psi, |e| e.psi_lf),
            r_lf: filtered.map_or(inputs.r, |e| e.r_lf),
            psi_wave_hat: filtered.map_or(0.0, |e| e.psi_wave),
            yaw_consistency: check.map_or(0.0, |report| report.residual),
            consistency_sum: check.map_or(0.0, |report| report.statistic),
            sensor_fault: check.is_some_and(|report| report.fault),
        }
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &RcsConfig {
        &self.config
    }

    /// Replaces the compensator settings (the paper's switches, gains, anti-windup) between
    /// samples. Turning the compensator off sets `c` to 0 at the next sample.
    ///
    /// # Errors
    /// Invalid settings; the old ones are kept.
    pub fn set_compensator(&mut self, params: CompensatorParams) -> Result<(), RcsError> {
        params.validate()?;
        self.config.compensator = params;
        Ok(())
    }

    /// Replaces the wave filter's settings between samples. Switching its kind (off, passive,
    /// Kalman) starts the new filter at the next sample from the measurements; changing only
    /// its other settings keeps its state (the model is discretised again).
    ///
    /// # Errors
    /// Invalid settings; the old ones are kept.
    pub fn set_wave_filter(&mut self, params: WaveFilterParams) -> Result<(), RcsError> {
        params.validate()?;
        if params.kind != self.config.wave_filter.kind {
            self.wave_filter.reset();
        }
        self.config.wave_filter = params;
        Ok(())
    }

    /// Replaces the rudder sensor check's settings between samples. Switching it on or off
    /// starts it afresh (not started, no fault) at the next sample; changing only its other
    /// settings keeps its state.
    ///
    /// # Errors
    /// Invalid settings; the old ones are kept.
    pub fn set_sensor_check(&mut self, params: SensorCheckParams) -> Result<(), RcsError> {
        params.validate()?;
        if params.on != self.config.sensor_check.on {
            self.sensor_check.reset();
        }
        self.config.sensor_check = params;
        Ok(())
    }

    /// The rudder sensor check's state.
    #[must_use]
    pub fn sensor_check(&self) -> &SensorCheck {
        &self.sensor_check
    }

    /// The wave filter's state.
    #[must_use]
    pub fn wave_filter(&self) -> &WaveFilter {
        &self.wave_filter
    }

    /// The identifier.
    #[must_use]
    pub fn fis(&self) -> &Anfis {
        &self.fis
    }

    /// FC1, the autopilot of the real ship.
    #[must_use]
    pub fn fc1(&self) -> &FuzzyAutopilot {
        &self.fc1
    }

    /// FC2, the autopilot of the reference ship.
    #[must_use]
    pub fn fc2(&self) -> &FuzzyAutopilot {
        &self.fc2
    }

    /// The compensator state.
    #[must_use]
    pub fn compensator(&self) -> &Compensator {
        &self.compensator
    }

    /// The reference ship, once the first sample has created it
    /// ([`ResidualScheme::ReferenceModel`] only).
    #[must_use]
    pub fn reference_ship(&self) -> Option<&Mariner> {
        self.lower_loop.as_ref()?.reference_ship.as_ref()
    }

    /// The identifier's free-run state, once the first sample has created it.
    #[must_use]
    pub fn identifier_state(&self) -> Option<&ActuatorModel> {
        self.lower_loop.as_ref().map(|l| &l.identifier)
    }

    /// Number of samples taken since creation or [`reset`](Self::reset).
    #[must_use]
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Back to the state after [`new`](Self::new): integrals and `c` at 0, the lower loop to
    /// be aligned again at the next sample.
    pub fn reset(&mut self) {
        self.fc1 = FuzzyAutopilot::new(self.config.autopilot, self.config.ts)
            .expect("the configuration was validated");
        self.fc2 = self.fc1.clone();
        self.compensator.reset();
        self.lower_loop = None;
        self.previous_command_deg = None;
        self.samples = 0;
        self.wave_filter.reset();
        self.sensor_check.reset();
    }
}

impl LowerLoop {
    fn aligned_with(scheme: ResidualScheme, inputs: RcsInputs, rudder_deg: f64) -> Self {
        let reference_ship = match scheme {
            ResidualScheme::ReferenceModel => {
                let finite_or_zero = |x: f64| if x.is_finite() { x } else { 0.0 };
                let init = InitialConditions {
                    heading: finite_or_zero(inputs.psi),
                    yaw_rate: finite_or_zero(inputs.r),
                    rudder: rudder_deg.to_radians(),
                    ..InitialConditions::default()
                };
                // Finite initial conditions always validate; the fallback is the hull that
                // `RcsController::new` has already built once, so it cannot fail either.
                reference_hull(init)
                    .or_else(|_| reference_hull(InitialConditions::default()))
                    .ok()
            }
            ResidualScheme::NoriegaWang => None,
        };
        Self {
            identifier: ActuatorModel::at_rest(rudder_deg),
            reference_ship,
        }
    }
}

fn reference_hull(init: InitialConditions) -> Result<Mariner, mariner::ParameterError> {
    Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        init,
        DEFAULT_INTEGRATOR_STEP,
        0.0,
    )
}

/// Serialises the FIS as its own versioned JSON text.
mod fis_as_json {
    use anfis::Anfis;
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(fis: &Anfis, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&fis.to_json())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Anfis, D::Error> {
        let text = String::deserialize(deserializer)?;
        Anfis::from_json(&text).map_err(D::Error::custom)
    }
}
