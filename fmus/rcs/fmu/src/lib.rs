//! The **RcsController** FMU: the reconfigurable control system of the `rcs` crate (fuzzy
//! autopilot FC1/FC2, the ANFIS identifier of the healthy steering gear, the residual and the
//! compensators C1/C2) bound to the FMI 2.0 Co-Simulation export layer.
//!
//! Interface (SI units; `model-descriptions/RcsController.xml` is the source of truth):
//! inputs `psi`, `r`, `delta` (measured rudder), `psi_d`; outputs `delta_c` (= u + c, to the
//! steering gear), `u`, `c`, `d`, `delta_hat`, `psi_ref`, and the wave filter's `psi_lf`,
//! `r_lf` (what FC1 steers on) and `psi_wave_hat`; the paper's switches `compensator_on` and
//! `compensator` (1 = C1, 2 = C2), the gains `k1`, `k2`, the wave filter's kind `wave_filter`
//! (1 = off, 2 = passive, 3 = Kalman) and its `wave_frequency` are tunable.
//!
//! **Rudder sensor check** (beyond the paper, see `rcs::sensor_check`): the tunable Boolean
//! `sensor_check` switches it on, `check_threshold`, `check_allowance`, `trim_time` and
//! `arming_time` set it; the outputs `sensor_fault` (latched), `yaw_consistency` (rad/s) and
//! `consistency_sum` (rad) report it, and the onset of a fault is logged in `logEvents`.
//!
//! **Wave filter settings.** Before initialisation each setting is checked against its own
//! range as it is set (the importer sets them one by one, in any order); the checks between
//! settings (the notch deeper than `wave_damping`, gains that place the poles at
//! `observer_bandwidth`) are made when initialisation ends, and while running on every change
//! of a tunable one. Each refusal is an error whose message names the parameter; a refused
//! value is not kept.
//!
//! **Sampling.** The controller samples at `start + k Ts` whatever the communication step. A
//! sample at `t_k` uses the inputs set for the communication step that contains `t_k` (they are
//! held over the step); its outputs are visible from the end of that step and held until the
//! next sample. The first sample, at the start time, is taken by the first fmi2DoStep; until
//! then the outputs are 0 (no command yet), so an importer that propagates initial values and
//! one that starts its connections at 0 see the same system.
//!
//! **Resources.** fmi2Instantiate loads the trained identifier from
//! `resources/steering_gear_anfis.json`; a missing or corrupt file makes it return NULL with a
//! message naming the file.

use fmi2_export::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
use rcs::{
    CompensatorKind, RcsConfig, RcsController, RcsInputs, RcsOutputs, ResidualScheme,
    SensorCheckParams, WaveFilterKind, WaveFilterParams,
};
use serde::{Deserialize, Serialize};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The file of the trained identifier inside `resources/`.
pub const FIS_RESOURCE: &str = "steering_gear_anfis.json";

/// The FMU's whole state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RcsFmu {
    config: RcsConfig,
    /// The identifier as loaded from the resources (the controller keeps its own copy).
    fis_json: String,
    inputs: RcsInputs,
    outputs: RcsOutputs,
    controller: Option<RcsController>,
    start_time: f64,
    /// Index of the next sample: it is due at `start_time + next_sample * Ts`.
    next_sample: u64,
}

fn model_error(error: rcs::RcsError) -> ModelError {
    ModelError::new(format!("parameter {}: {error}", error.parameter()))
}

/// 0 switches an optional anti-windup element off.
fn optional(value: f64) -> Option<f64> {
    (value > 0.0).then_some(value)
}

impl RcsFmu {
    fn apply_compensator(&mut self) -> Result<(), ModelError> {
        self.config.compensator.validate().map_err(model_error)?;
        if let Some(controller) = &mut self.controller {
            controller
                .set_compensator(self.config.compensator)
                .map_err(model_error)?;
        }
        Ok(())
    }

    /// Takes the wave filter settings `params` if they are valid: each against its own range
    /// before initialisation, all together once the controller runs.
    fn apply_wave_filter(&mut self, params: WaveFilterParams) -> Result<(), ModelError> {
        match &mut self.controller {
            Some(controller) => controller.set_wave_filter(params).map_err(model_error)?,
            None => params.validate_ranges().map_err(model_error)?,
        }
        self.config.wave_filter = params;
        Ok(())
    }

    /// Takes the sensor check's settings `params` if they are valid.
    fn apply_sensor_check(&mut self, params: SensorCheckParams) -> Result<(), ModelError> {
        match &mut self.controller {
            Some(controller) => controller.set_sensor_check(params).map_err(model_error)?,
            None => params.validate().map_err(model_error)?,
        }
        self.config.sensor_check = params;
        Ok(())
    }

    fn sample(&mut self, events: &mut Events, time: f64) {
        let Some(controller) = &mut self.controller else {
            return;
        };
        let before = self.outputs;
        self.outputs = controller.sample(self.inputs);
        let hard_over = self.config.autopilot.hard_over_deg.to_radians();
        if events.enabled()
            && self.outputs.delta_c.abs() >= hard_over
            && before.delta_c.abs() < hard_over
        {
            events.report(|| format!("t = {time}: rudder command at hard over"));
        }
        if events.enabled() && self.outputs.sensor_fault && !before.sensor_fault {
            let outputs = self.outputs;
            events.report(|| {
                format!(
                    "t = {time}: rudder sensor fault: the yaw response disagrees with the \
                     measured rudder (consistency residual {:.3e} rad/s, CUSUM {:.4} rad); \
                     the compensator is blocked",
                    outputs.yaw_consistency, outputs.consistency_sum
                )
            });
        }
    }
}

impl Fmu for RcsFmu {
    fn info() -> &'static fmi2_export::model_description::info::ModelInfo {
        &MODEL_INFO
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, ModelError> {
        let dir = context.resource_dir.as_ref().ok_or_else(|| {
            ModelError::new(format!(
                "no resource location given: the identifier {FIS_RESOURCE} cannot be loaded"
            ))
        })?;
        let path = dir.join(FIS_RESOURCE);
        let fis_json = std::fs::read_to_string(&path)
            .map_err(|e| ModelError::new(format!("cannot read {}: {e}", path.display())))?;
        let fis = anfis::Anfis::from_json(&fis_json)
            .map_err(|e| ModelError::new(format!("{}: {e}", path.display())))?;
        let config = RcsConfig::default();
        // Check the identifier now, not at the end of initialisation: a wrong file is an
        // instantiation error.
        RcsController::new(config, fis)
            .map_err(|e| ModelError::new(format!("{}: {e}", path.display())))?;
        Ok(RcsFmu {
            config,
            fis_json,
            inputs: RcsInputs::default(),
            outputs: RcsOutputs::default(),
            controller: None,
            start_time: 0.0,
            next_sample: 0,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let a = &self.config.autopilot;
        let c = &self.config.compensator;
        let w = &self.config.wave_filter;
        Ok(match vr {
            vr::psi => self.inputs.psi,
            vr::r => self.inputs.r,
            vr::delta => self.inputs.delta_measured,
            vr::psi_d => self.inputs.psi_d,
            vr::delta_c => self.outputs.delta_c,
            vr::u => self.outputs.u,
            vr::c => self.outputs.c,
            vr::d => self.outputs.d,
            vr::delta_hat => self.outputs.delta_hat,
            vr::psi_ref => self.outputs.psi_ref,
            vr::psi_lf => self.outputs.psi_lf,
            vr::r_lf => self.outputs.r_lf,
            vr::psi_wave_hat => self.outputs.psi_wave_hat,
            vr::yaw_consistency => self.outputs.yaw_consistency,
            vr::consistency_sum => self.outputs.consistency_sum,
            vr::check_threshold => self.config.sensor_check.threshold,
            vr::check_allowance => self.config.sensor_check.allowance,
            vr::trim_time => self.config.sensor_check.trim_time,
            vr::arming_time => self.config.sensor_check.arming_time,
            vr::wave_frequency => w.wave_frequency,
            vr::wave_damping => w.wave_damping,
            vr::nomoto_gain => w.nomoto_gain,
            vr::nomoto_time_constant => w.nomoto_time_constant,
            vr::notch_damping => w.notch_damping,
            vr::cutoff_ratio => w.cutoff_ratio,
            vr::observer_bandwidth => w.observer_bandwidth,
            vr::q_wave => w.q_wave,
            vr::q_yaw => w.q_yaw,
            vr::q_bias => w.q_bias,
            vr::r_heading => w.r_heading,
            vr::k1 => c.gain_c1,
            // The library works in degrees: 1/deg -> 1/rad.
            vr::k2 => c.gain_c2.to_degrees(),
            vr::c_max => c.bound_deg.to_radians(),
            vr::leak_time => c.leak_time_s.unwrap_or(0.0),
            vr::gear_lag_limit => c.gear_lag_limit_deg.unwrap_or(0.0).to_radians(),
            vr::c_rate_limit => c.rate_limit_deg_s.unwrap_or(0.0).to_radians(),
            vr::Ts => self.config.ts,
            vr::error_scale => a.error_scale_deg.to_radians(),
            vr::yaw_rate_scale => a.yaw_rate_scale_deg_s.to_radians(),
            vr::output_scale => a.output_scale_deg.to_radians(),
            vr::integral_gain => a.integral_gain_per_s,
            vr::integral_limit => a.integral_limit_deg.to_radians(),
            vr::integral_band => a.integral_band_deg.to_radians(),
            vr::hard_over => a.hard_over_deg.to_radians(),
            _ => return Err(ModelError::new(format!("no Real variable {vr}"))),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let mut filter = self.config.wave_filter;
        let field = match vr {
            vr::wave_frequency => Some(&mut filter.wave_frequency),
            vr::wave_damping => Some(&mut filter.wave_damping),
            vr::nomoto_gain => Some(&mut filter.nomoto_gain),
            vr::nomoto_time_constant => Some(&mut filter.nomoto_time_constant),
            vr::notch_damping => Some(&mut filter.notch_damping),
            vr::cutoff_ratio => Some(&mut filter.cutoff_ratio),
            vr::observer_bandwidth => Some(&mut filter.observer_bandwidth),
            vr::q_wave => Some(&mut filter.q_wave),
            vr::q_yaw => Some(&mut filter.q_yaw),
            vr::q_bias => Some(&mut filter.q_bias),
            vr::r_heading => Some(&mut filter.r_heading),
            _ => None,
        };
        if let Some(field) = field {
            *field = value;
            return self.apply_wave_filter(filter);
        }
        let mut check = self.config.sensor_check;
        let field = match vr {
            vr::check_threshold => Some(&mut check.threshold),
            vr::check_allowance => Some(&mut check.allowance),
            vr::trim_time => Some(&mut check.trim_time),
            vr::arming_time => Some(&mut check.arming_time),
            _ => None,
        };
        if let Some(field) = field {
            *field = value;
            return self.apply_sensor_check(check);
        }
        let a = &mut self.config.autopilot;
        let c = &mut self.config.compensator;
        let mut compensator_changed = true;
        match vr {
            vr::psi => self.inputs.psi = value,
            vr::r => self.inputs.r = value,
            vr::delta => self.inputs.delta_measured = value,
            vr::psi_d => self.inputs.psi_d = value,
            vr::k1 => c.gain_c1 = value,
            vr::k2 => c.gain_c2 = value.to_radians(),
            vr::c_max => c.bound_deg = value.to_degrees(),
            vr::leak_time => c.leak_time_s = optional(value),
            vr::gear_lag_limit => c.gear_lag_limit_deg = optional(value).map(f64::to_degrees),
            vr::c_rate_limit => c.rate_limit_deg_s = optional(value).map(f64::to_degrees),
            _ => {
                compensator_changed = false;
                match vr {
                    vr::Ts => self.config.ts = value,
                    vr::error_scale => a.error_scale_deg = value.to_degrees(),
                    vr::yaw_rate_scale => a.yaw_rate_scale_deg_s = value.to_degrees(),
                    vr::output_scale => a.output_scale_deg = value.to_degrees(),
                    vr::integral_gain => a.integral_gain_per_s = value,
                    vr::integral_limit => a.integral_limit_deg = value.to_degrees(),
                    vr::integral_band => a.integral_band_deg = value.to_degrees(),
                    vr::hard_over => a.hard_over_deg = value.to_degrees(),
                    _ => return Err(ModelError::new(format!("no settable Real variable {vr}"))),
                }
            }
        }
        let is_input = matches!(vr, vr::psi | vr::r | vr::delta | vr::psi_d);
        if compensator_changed && !is_input {
            self.apply_compensator()?;
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            vr::compensator => Ok(match self.config.compensator.selector {
                CompensatorKind::C1 => 1,
                CompensatorKind::C2 => 2,
            }),
            vr::scheme => Ok(match self.config.scheme {
                ResidualScheme::ReferenceModel => 1,
                ResidualScheme::NoriegaWang => 2,
            }),
            vr::wave_filter => Ok(self.config.wave_filter.kind.number()),
            _ => Err(ModelError::new(format!("no Integer variable {vr}"))),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        if vr == vr::wave_filter {
            let kind = WaveFilterKind::from_number(value).map_err(model_error)?;
            return self.apply_wave_filter(WaveFilterParams {
                kind,
                ..self.config.wave_filter
            });
        }
        match (vr, value) {
            (vr::compensator, 1) => self.config.compensator.selector = CompensatorKind::C1,
            (vr::compensator, 2) => self.config.compensator.selector = CompensatorKind::C2,
            (vr::scheme, 1) => self.config.scheme = ResidualScheme::ReferenceModel,
            (vr::scheme, 2) => self.config.scheme = ResidualScheme::NoriegaWang,
            (vr::compensator | vr::scheme, other) => {
                return Err(ModelError::new(format!("must be 1 or 2, got {other}")));
            }
            _ => {
                return Err(ModelError::new(format!(
                    "no settable Integer variable {vr}"
                )));
            }
        }
        if vr == vr::compensator {
            self.apply_compensator()?;
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            vr::compensator_on => Ok(self.config.compensator.on),
            vr::sensor_check => Ok(self.config.sensor_check.on),
            vr::sensor_fault => Ok(self.outputs.sensor_fault),
            _ => Err(ModelError::new(format!("no Boolean variable {vr}"))),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        match vr {
            vr::compensator_on => {
                self.config.compensator.on = value;
                self.apply_compensator()
            }
            vr::sensor_check => self.apply_sensor_check(SensorCheckParams {
                on: value,
                ..self.config.sensor_check
            }),
            _ => Err(ModelError::new(format!(
                "no settable Boolean variable {vr}"
            ))),
        }
    }

    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        let fis = anfis::Anfis::from_json(&self.fis_json)
            .map_err(|e| ModelError::new(format!("identifier: {e}")))?;
        self.controller = Some(RcsController::new(self.config, fis).map_err(model_error)?);
        self.start_time = experiment.start_time;
        self.next_sample = 0;
        self.outputs = RcsOutputs::default();
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError> {
        let ts = self.config.ts;
        let end = time + step;
        // Samples due inside [time, end): a sample time within a millionth of Ts of the end
        // belongs to the next step, so that steps of exactly Ts take one sample each.
        loop {
            let due = self.start_time + self.next_sample as f64 * ts;
            if due >= end - 1e-6 * ts {
                break;
            }
            self.sample(events, due.max(time));
            self.next_sample += 1;
        }
        Ok(StepOutcome::Completed)
    }
}

fmi2_export::export_fmu!(RcsFmu);
