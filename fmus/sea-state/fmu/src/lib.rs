//! The **SeaState** FMU: the waves, wind and current of the `sea-state` crate, bound to the
//! FMI 2.0 Co-Simulation export layer.
//!
//! Interface (SI units; the model description in `model-descriptions/SeaState.xml` is the
//! source of truth, and the value references below are generated from it):
//! - inputs `psi` (rad, heading, clockwise from north), `U` (m/s, total speed through the
//!   water), `v` (m/s, sway through the water, + to starboard), from the Mariner's outputs;
//! - outputs `psi_wave` (rad, first-order wave yaw, added to the measured heading), `r_wave`
//!   (rad/s, its rate, added to the measured yaw rate), `zeta` (m,
//!   wave elevation at the ship), `X_ext`, `Y_ext` (N, body frame, x forward, y starboard) and
//!   `N_ext` (N m, + turns to starboard): wave drift plus wind; `current_u`, `current_v`
//!   (m/s, the current's velocity in the body frame); and their parts `X_wind` ... `N_drift`,
//!   the relative wind `wind_speed_relative`, `wind_angle_relative` and `gust_speed`;
//! - fixed parameters of the waves (`spectrum`, `Hs`, `T0`, `gamma`, `wave_direction`,
//!   `n_components`, `cutoff_frequency`, `seed`), the switch `gusts`, the ship's geometry and
//!   the yaw and drift gains; tunable `wind_speed`, `wind_direction`, `current_speed`,
//!   `current_direction`, which may change at any communication point.
//!
//! The surge through the water is `sqrt(U² - v²)`; the ship's velocity over ground, which
//! the relative wind takes, is that plus the current. `psi_wave`, `r_wave` and `zeta` depend on the
//! inputs only through the past (the phase integral); the loads and the current depend on the
//! inputs at once (direct feedthrough, as the ModelStructure declares). The outputs do not
//! depend on the communication step (see the crate `sea-state`).

use fmi2_export::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
use sea_state::{Loads, SeaState, SeaStateError, SeaStateParams, ShipMotion, SpectrumKind};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::cell::Cell;

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The FMU's whole state: parameters as set by the importer, the held inputs and the sea.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SeaStateFmu {
    params: SeaStateParams,
    motion: ShipMotion,
    /// Built by fmi2ExitInitializationMode from the parameters.
    sea: Option<SeaState>,
    /// A change of the wind or the current, reported with the next step.
    pending_change: Option<String>,
    /// The loads for the current inputs, computed at the first get after a change.
    #[serde(skip)]
    loads: Cell<Option<Loads>>,
}

/// The FMI name of a parameter the `sea-state` crate names by its field.
fn fmi_name(model_name: &'static str) -> &'static str {
    match model_name {
        "significant_height" => "Hs",
        "peak_period" => "T0",
        "components" => "n_components",
        "length" => "L",
        "start_time" => "startTime",
        other => other,
    }
}

/// The model's error with the parameter under its FMI name.
fn model_error(error: SeaStateError) -> ModelError {
    let error = error.clone().renamed(fmi_name(error.parameter()));
    ModelError::new(format!("parameter {error}"))
}

impl SeaStateFmu {
    fn build_sea(&self, start_time: f64) -> Result<SeaState, ModelError> {
        SeaState::new(self.params, start_time, self.motion).map_err(model_error)
    }

    /// Before initialisation ends the outputs are those of the start values.
    fn current_sea(&self) -> Result<Cow<'_, SeaState>, ModelError> {
        match &self.sea {
            Some(sea) => Ok(Cow::Borrowed(sea)),
            None => self.build_sea(0.0).map(Cow::Owned),
        }
    }

    fn current_loads(&self) -> Result<Loads, ModelError> {
        if let Some(loads) = self.loads.get() {
            return Ok(loads);
        }
        let loads = self.current_sea()?.loads(&self.motion);
        if self.sea.is_some() {
            self.loads.set(Some(loads));
        }
        Ok(loads)
    }

    /// A new value of a tunable parameter: checked with the others, applied to the running
    /// sea at once.
    fn set_tunable(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        let mut params = self.params;
        match name {
            "wind_speed" => params.wind_speed = value,
            "wind_direction" => params.wind_direction = value,
            "current_speed" => params.current_speed = value,
            "current_direction" => params.current_direction = value,
            other => return Err(ModelError::new(format!("no tunable parameter `{other}`"))),
        }
        params.validate_tunables().map_err(model_error)?;
        if let Some(sea) = &mut self.sea {
            sea.set_wind(params.wind_speed, params.wind_direction)
                .and_then(|()| sea.set_current(params.current_speed, params.current_direction))
                .map_err(model_error)?;
            self.pending_change = Some(format!("{name} = {value}"));
        }
        self.params = params;
        self.loads.set(None);
        Ok(())
    }
}

impl Fmu for SeaStateFmu {
    fn info() -> &'static fmi2_export::model_description::info::ModelInfo {
        &MODEL_INFO
    }

    fn instantiate(_: &InstantiationContext) -> Result<Self, ModelError> {
        Ok(SeaStateFmu {
            params: SeaStateParams::default(),
            motion: ShipMotion::default(),
            sea: None,
            pending_change: None,
            loads: Cell::new(None),
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let p = &self.params;
        let g = &p.geometry;
        Ok(match vr {
            vr::psi => self.motion.heading,
            vr::U => self.motion.speed,
            vr::v => self.motion.sway,
            vr::psi_wave => self.current_sea()?.waves().yaw,
            vr::r_wave => self.current_sea()?.waves().yaw_rate,
            vr::zeta => self.current_sea()?.waves().elevation,
            vr::gust_speed => self.current_sea()?.gust_speed(),
            vr::X_ext => self.current_loads()?.x(),
            vr::Y_ext => self.current_loads()?.y(),
            vr::N_ext => self.current_loads()?.n(),
            vr::current_u => self.current_loads()?.current_u,
            vr::current_v => self.current_loads()?.current_v,
            vr::X_wind => self.current_loads()?.x_wind,
            vr::Y_wind => self.current_loads()?.y_wind,
            vr::N_wind => self.current_loads()?.n_wind,
            vr::X_drift => self.current_loads()?.x_drift,
            vr::Y_drift => self.current_loads()?.y_drift,
            vr::N_drift => self.current_loads()?.n_drift,
            vr::wind_speed_relative => self.current_loads()?.wind_speed_relative,
            vr::wind_angle_relative => self.current_loads()?.wind_angle_relative,
            vr::Hs => p.spectrum.significant_height,
            vr::T0 => p.spectrum.peak_period,
            vr::gamma => p.spectrum.gamma,
            vr::wave_direction => p.wave_direction,
            vr::cutoff_frequency => p.cutoff_frequency,
            vr::wind_speed => p.wind_speed,
            vr::wind_direction => p.wind_direction,
            vr::current_speed => p.current_speed,
            vr::current_direction => p.current_direction,
            vr::L => p.length,
            vr::length_overall => g.length_overall,
            vr::beam => g.beam,
            vr::lateral_area => g.lateral_area,
            vr::frontal_area => g.frontal_area,
            vr::superstructure_area => g.superstructure_area,
            vr::lateral_perimeter => g.lateral_perimeter,
            vr::lateral_centroid => g.lateral_centroid,
            vr::wave_yaw_gain => p.wave_yaw_gain,
            vr::wave_yaw_damping => p.wave_yaw_damping,
            vr::draught => p.draught,
            vr::drift_coefficient_x => p.drift_coefficient_x,
            vr::drift_coefficient_y => p.drift_coefficient_y,
            vr::drift_coefficient_n => p.drift_coefficient_n,
            _ => return Err(ModelError::new(format!("no Real variable {vr}"))),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let p = &mut self.params;
        let g = &mut p.geometry;
        match vr {
            vr::psi => self.motion.heading = value,
            vr::U => self.motion.speed = value,
            vr::v => self.motion.sway = value,
            vr::wind_speed => return self.set_tunable("wind_speed", value),
            vr::wind_direction => return self.set_tunable("wind_direction", value),
            vr::current_speed => return self.set_tunable("current_speed", value),
            vr::current_direction => return self.set_tunable("current_direction", value),
            vr::Hs => p.spectrum.significant_height = value,
            vr::T0 => p.spectrum.peak_period = value,
            vr::gamma => p.spectrum.gamma = value,
            vr::wave_direction => p.wave_direction = value,
            vr::cutoff_frequency => p.cutoff_frequency = value,
            vr::L => p.length = value,
            vr::length_overall => g.length_overall = value,
            vr::beam => g.beam = value,
            vr::lateral_area => g.lateral_area = value,
            vr::frontal_area => g.frontal_area = value,
            vr::superstructure_area => g.superstructure_area = value,
            vr::lateral_perimeter => g.lateral_perimeter = value,
            vr::lateral_centroid => g.lateral_centroid = value,
            vr::wave_yaw_gain => p.wave_yaw_gain = value,
            vr::wave_yaw_damping => p.wave_yaw_damping = value,
            vr::draught => p.draught = value,
            vr::drift_coefficient_x => p.drift_coefficient_x = value,
            vr::drift_coefficient_y => p.drift_coefficient_y = value,
            vr::drift_coefficient_n => p.drift_coefficient_n = value,
            _ => return Err(ModelError::new(format!("no settable Real variable {vr}"))),
        }
        self.loads.set(None);
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        let p = &self.params;
        match vr {
            vr::spectrum => Ok(p.spectrum.kind.number()),
            vr::n_components => Ok(p.components),
            vr::seed => Ok(p.seed),
            vr::mast_groups => Ok(p.geometry.mast_groups as i32),
            _ => Err(ModelError::new(format!("no Integer variable {vr}"))),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        let p = &mut self.params;
        match vr {
            vr::spectrum => {
                p.spectrum.kind = SpectrumKind::from_number(value).map_err(model_error)?;
            }
            vr::n_components => p.components = value,
            vr::seed => p.seed = value,
            vr::mast_groups => {
                p.geometry.mast_groups = u32::try_from(value).map_err(|_| {
                    ModelError::new(format!("parameter `mast_groups` must be >= 0, got {value}"))
                })?;
            }
            _ => {
                return Err(ModelError::new(format!(
                    "no settable Integer variable {vr}"
                )));
            }
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            vr::gusts => Ok(self.params.gusts),
            _ => Err(ModelError::new(format!("no Boolean variable {vr}"))),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        match vr {
            vr::gusts => self.params.gusts = value,
            _ => {
                return Err(ModelError::new(format!(
                    "no settable Boolean variable {vr}"
                )));
            }
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.sea = Some(self.build_sea(experiment.start_time)?);
        self.pending_change = None;
        self.loads.set(None);
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError> {
        let motion = self.motion;
        let sea = self
            .sea
            .as_mut()
            .ok_or_else(|| ModelError::new("the sea state was not initialised"))?;
        sea.step(time, step, motion).map_err(model_error)?;
        self.loads.set(None);
        if let Some(change) = self.pending_change.take() {
            events.report(|| format!("t = {time}: {change}"));
        }
        Ok(StepOutcome::Completed)
    }
}

fmi2_export::export_fmu!(SeaStateFmu);
