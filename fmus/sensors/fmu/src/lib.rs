//! The **Sensors** FMU: the sensor models of the `sensors` crate, bound to the FMI 2.0
//! Co-Simulation export layer. It stands between the plant and the controller so that the
//! controller's inputs are the measurements, with their errors and faults.
//!
//! Interface (SI units; the model description in `model-descriptions/Sensors.xml` is the
//! source of truth, and the value references below are generated from it):
//! - inputs `psi` (rad, true heading, continuous), `r` (rad/s, true yaw rate), `delta` (rad,
//!   true rudder angle), `psi_wave` (rad, first-order wave-induced yaw) and `r_wave` (rad/s,
//!   its rate);
//! - outputs `psi_m` (from `psi + psi_wave`), `r_m` (from `r + r_wave`) and `delta_m` (from
//!   `delta`);
//! - fixed parameters per sensor (prefix `psi_`, `r_`, `delta_`): `fs` (sample rate, Hz, > 0,
//!   10 by default), `quantum`, `sigma` (white noise), `bias`, `rw_sigma` (random walk per
//!   sqrt(s)); the Integer `seed`;
//! - tunable faults with onset times: `psi_freeze`/`psi_freeze_t`,
//!   `psi_drift_fault`/`psi_drift_fault_t` (rad/s), `delta_stuck`/`delta_stuck_t`,
//!   `delta_bias_step`/`delta_bias_step_t` (rad).
//!
//! The equations are the `sensors` crate's. With the defaults (10 Hz, every error zero, no
//! fault) the outputs are the inputs sampled and held, bit for bit, the sign of a zero
//! included ([`sensors::offset`]): a loop stepped at 0.1 s sees exactly its inputs. A sensor
//! answers, at a grid instant `t_k = k / fs`, the sample of the inputs just set, and holds it
//! until the next grid instant; its noise is drawn for `(seed, sensor, k)`, so communication
//! steps of 0.1 s and 0.02 s give the same samples.
//!
//! Sign conventions: every measurement has the sign of the quantity it measures and every
//! error adds with its own sign; the heading is clockwise from north and never wrapped; a
//! positive rudder angle gives a positive yaw rate. `r_wave` has the sign of `r`.

use fmi2_export::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
use sensors::{
    ChannelFaults, ParameterError, SensorError, SensorFaults, SensorSpec, Sensors, SensorsConfig,
    TrueMotion,
};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The fault parameters as the FMU exposes them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct FaultParameters {
    psi_freeze: bool,
    psi_freeze_t: f64,
    psi_drift_fault: f64,
    psi_drift_fault_t: f64,
    delta_stuck: bool,
    delta_stuck_t: f64,
    delta_bias_step: f64,
    delta_bias_step_t: f64,
}

impl FaultParameters {
    fn model(&self) -> SensorFaults {
        SensorFaults {
            heading: ChannelFaults {
                hold: self.psi_freeze.then_some(self.psi_freeze_t),
                ramp_rate: self.psi_drift_fault,
                ramp_onset: self.psi_drift_fault_t,
                ..ChannelFaults::NONE
            },
            yaw_rate: ChannelFaults::NONE,
            rudder: ChannelFaults {
                hold: self.delta_stuck.then_some(self.delta_stuck_t),
                step_size: self.delta_bias_step,
                step_onset: self.delta_bias_step_t,
                ..ChannelFaults::NONE
            },
        }
    }
}

/// The FMU's whole state: the parameters as set by the importer, the inputs as last set, and
/// the sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorsFmu {
    config: SensorsConfig,
    faults: FaultParameters,
    truth: TrueMotion,
    /// The start time of the experiment, known from fmi2EnterInitializationMode.
    start_time: f64,
    /// Built by fmi2ExitInitializationMode from the parameters.
    sensors: Option<Sensors>,
}

/// The FMI name of a parameter the `sensors` crate names by its field.
fn fmi_name(model_name: &'static str) -> &'static str {
    const NAMES: &[(&str, &str)] = &[
        ("heading_sample_rate", "psi_fs"),
        ("yaw_rate_sample_rate", "r_fs"),
        ("rudder_sample_rate", "delta_fs"),
        ("heading_quantum", "psi_quantum"),
        ("yaw_rate_quantum", "r_quantum"),
        ("rudder_quantum", "delta_quantum"),
        ("heading_noise_sigma", "psi_sigma"),
        ("yaw_rate_noise_sigma", "r_sigma"),
        ("rudder_noise_sigma", "delta_sigma"),
        ("heading_bias", "psi_bias"),
        ("yaw_rate_bias", "r_bias"),
        ("rudder_bias", "delta_bias"),
        ("heading_drift_sigma", "psi_rw_sigma"),
        ("yaw_rate_drift_sigma", "r_rw_sigma"),
        ("rudder_drift_sigma", "delta_rw_sigma"),
        ("heading_hold_onset", "psi_freeze_t"),
        ("heading_ramp_rate", "psi_drift_fault"),
        ("heading_ramp_onset", "psi_drift_fault_t"),
        ("rudder_hold_onset", "delta_stuck_t"),
        ("rudder_step_size", "delta_bias_step"),
        ("rudder_step_onset", "delta_bias_step_t"),
    ];
    NAMES
        .iter()
        .find(|(model, _)| *model == model_name)
        .map_or(model_name, |(_, fmi)| fmi)
}

fn parameter_error(error: ParameterError) -> ModelError {
    let error = error.renamed(fmi_name(error.parameter()));
    ModelError::new(format!("parameter {}: {error}", error.parameter()))
}

fn model_error(error: SensorError) -> ModelError {
    match error {
        SensorError::Parameter(error) => parameter_error(error),
        other => ModelError::new(other.to_string()),
    }
}

impl SensorsFmu {
    /// Before initialisation ends the outputs are measured with the parameters as they stand,
    /// at the start time.
    fn current_sensors(&self) -> Result<Cow<'_, Sensors>, ModelError> {
        match &self.sensors {
            Some(sensors) => Ok(Cow::Borrowed(sensors)),
            None => Sensors::new(self.config, self.faults.model(), self.start_time)
                .map(Cow::Owned)
                .map_err(model_error),
        }
    }

    fn spec_mut(&mut self, vr: u32) -> Option<(&mut SensorSpec, u32)> {
        // Each block of ten value references is one field; the last digit is the sensor.
        let spec = match vr % 10 {
            0 => &mut self.config.heading,
            1 => &mut self.config.yaw_rate,
            2 => &mut self.config.rudder,
            _ => return None,
        };
        Some((spec, vr - vr % 10))
    }

    fn set_fault(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let mut faults = self.faults;
        match vr {
            vr::psi_freeze_t => faults.psi_freeze_t = value,
            vr::psi_drift_fault => faults.psi_drift_fault = value,
            vr::psi_drift_fault_t => faults.psi_drift_fault_t = value,
            vr::delta_stuck_t => faults.delta_stuck_t = value,
            vr::delta_bias_step => faults.delta_bias_step = value,
            _ => faults.delta_bias_step_t = value,
        }
        self.apply_faults(faults)
    }

    fn apply_faults(&mut self, faults: FaultParameters) -> Result<(), ModelError> {
        let model = faults.model();
        model.validate().map_err(parameter_error)?;
        if let Some(sensors) = &mut self.sensors {
            sensors.set_faults(model).map_err(parameter_error)?;
        }
        self.faults = faults;
        Ok(())
    }
}

impl Fmu for SensorsFmu {
    fn info() -> &'static fmi2_export::model_description::info::ModelInfo {
        &MODEL_INFO
    }

    fn instantiate(_: &InstantiationContext) -> Result<Self, ModelError> {
        Ok(SensorsFmu {
            config: SensorsConfig::IDEAL,
            faults: FaultParameters::default(),
            truth: TrueMotion::default(),
            start_time: 0.0,
            sensors: None,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let measured = || {
            self.current_sensors()
                .map(|sensors| sensors.measure(&self.truth))
        };
        let spec = |vr: u32| match vr % 10 {
            0 => self.config.heading,
            1 => self.config.yaw_rate,
            _ => self.config.rudder,
        };
        let f = &self.faults;
        Ok(match vr {
            vr::psi => self.truth.heading,
            vr::r => self.truth.yaw_rate,
            vr::delta => self.truth.rudder,
            vr::psi_wave => self.truth.wave_yaw,
            vr::r_wave => self.truth.wave_yaw_rate,
            vr::psi_m => measured()?.heading,
            vr::r_m => measured()?.yaw_rate,
            vr::delta_m => measured()?.rudder,
            vr::psi_bias | vr::r_bias | vr::delta_bias => spec(vr).bias,
            vr::psi_fs | vr::r_fs | vr::delta_fs => spec(vr).sample_rate,
            vr::psi_quantum | vr::r_quantum | vr::delta_quantum => spec(vr).quantum,
            vr::psi_sigma | vr::r_sigma | vr::delta_sigma => spec(vr).noise_sigma,
            vr::psi_rw_sigma | vr::r_rw_sigma | vr::delta_rw_sigma => spec(vr).drift_sigma,
            vr::psi_freeze_t => f.psi_freeze_t,
            vr::psi_drift_fault => f.psi_drift_fault,
            vr::psi_drift_fault_t => f.psi_drift_fault_t,
            vr::delta_stuck_t => f.delta_stuck_t,
            vr::delta_bias_step => f.delta_bias_step,
            vr::delta_bias_step_t => f.delta_bias_step_t,
            _ => return Err(ModelError::new(format!("no Real variable {vr}"))),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        match vr {
            vr::psi => self.truth.heading = value,
            vr::r => self.truth.yaw_rate = value,
            vr::delta => self.truth.rudder = value,
            vr::psi_wave => self.truth.wave_yaw = value,
            vr::r_wave => self.truth.wave_yaw_rate = value,
            vr::psi_bias
            | vr::r_bias
            | vr::delta_bias
            | vr::psi_fs
            | vr::r_fs
            | vr::delta_fs
            | vr::psi_quantum
            | vr::r_quantum
            | vr::delta_quantum
            | vr::psi_sigma
            | vr::r_sigma
            | vr::delta_sigma
            | vr::psi_rw_sigma
            | vr::r_rw_sigma
            | vr::delta_rw_sigma => {
                // Fixed parameters: the layer lets them through before initialisation ends
                // only; fmi2ExitInitializationMode checks them as a whole.
                let Some((spec, field)) = self.spec_mut(vr) else {
                    return Err(ModelError::new(format!("no settable Real variable {vr}")));
                };
                match field {
                    vr::psi_bias => spec.bias = value,
                    vr::psi_fs => spec.sample_rate = value,
                    vr::psi_quantum => spec.quantum = value,
                    vr::psi_sigma => spec.noise_sigma = value,
                    _ => spec.drift_sigma = value,
                }
            }
            vr::psi_freeze_t
            | vr::psi_drift_fault
            | vr::psi_drift_fault_t
            | vr::delta_stuck_t
            | vr::delta_bias_step
            | vr::delta_bias_step_t => self.set_fault(vr, value)?,
            _ => return Err(ModelError::new(format!("no settable Real variable {vr}"))),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            // The seed is set from a non-negative i32, so it fits.
            vr::seed => Ok(i32::try_from(self.config.seed).unwrap_or(i32::MAX)),
            _ => Err(ModelError::new(format!("no Integer variable {vr}"))),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        match vr {
            vr::seed => {
                self.config.seed = u64::try_from(value).map_err(|_| {
                    ModelError::new(format!("parameter seed: must be >= 0, got {value}"))
                })?;
                Ok(())
            }
            _ => Err(ModelError::new(format!(
                "no settable Integer variable {vr}"
            ))),
        }
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            vr::psi_freeze => Ok(self.faults.psi_freeze),
            vr::delta_stuck => Ok(self.faults.delta_stuck),
            _ => Err(ModelError::new(format!("no Boolean variable {vr}"))),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        let mut faults = self.faults;
        match vr {
            vr::psi_freeze => faults.psi_freeze = value,
            vr::delta_stuck => faults.delta_stuck = value,
            _ => {
                return Err(ModelError::new(format!(
                    "no settable Boolean variable {vr}"
                )));
            }
        }
        self.apply_faults(faults)
    }

    fn enter_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.start_time = experiment.start_time;
        Ok(())
    }

    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.start_time = experiment.start_time;
        self.sensors = Some(
            Sensors::new(self.config, self.faults.model(), experiment.start_time)
                .map_err(model_error)?,
        );
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError> {
        let sensors = self
            .sensors
            .as_mut()
            .ok_or_else(|| ModelError::new("the sensors were not initialised"))?;
        sensors.step(&self.truth, step).map_err(model_error)?;
        if events.enabled() {
            let end = time + step;
            let f = self.faults;
            let starts = |active: bool, onset: f64| active && time < onset && onset <= end;
            if starts(f.psi_freeze, f.psi_freeze_t) {
                events.report(|| format!("t = {}: gyro freeze", f.psi_freeze_t));
            }
            if starts(f.psi_drift_fault != 0.0, f.psi_drift_fault_t) {
                events.report(|| {
                    format!(
                        "t = {}: gyro drift fault, {} rad/s",
                        f.psi_drift_fault_t, f.psi_drift_fault
                    )
                });
            }
            if starts(f.delta_stuck, f.delta_stuck_t) {
                events.report(|| format!("t = {}: rudder sensor stuck", f.delta_stuck_t));
            }
            if starts(f.delta_bias_step != 0.0, f.delta_bias_step_t) {
                events.report(|| {
                    format!(
                        "t = {}: rudder sensor bias step, {} rad",
                        f.delta_bias_step_t, f.delta_bias_step
                    )
                });
            }
        }
        Ok(StepOutcome::Completed)
    }
}

fmi2_export::export_fmu!(SensorsFmu);
