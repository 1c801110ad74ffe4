//! The **SteeringGear** FMU: the two-loop electro-hydraulic steering gear of the `steering-gear`
//! crate, bound to the FMI 2.0 Co-Simulation export layer.
//!
//! Interface (SI units; the model description in `model-descriptions/SteeringGear.xml` is the
//! source of truth, and the value references below are generated from it):
//! - input `delta_c` (rad): commanded rudder angle, saturated at `±hard_over`;
//! - outputs `delta` (rad, actual rudder angle), `delta_t` (rad, telemotor position),
//!   `delta_rate` (rad/s), `relay_state` (-1, 0, +1);
//! - fixed parameters `DB`, `H`, `K1`, `PB`, `N`, `hard_over`, `relay_convention`,
//!   `delta_t_start`, `delta_start`; tunable fault parameters `f1`, `t1`, `f2`, `t2` and the
//!   rudder offset fault `rudder_offset`, `t_offset` (a tiller slipped on the stock: the rudder,
//!   and so `delta`, stands `rudder_offset` from where the gear puts it; not in the paper).
//!
//! Sign convention: a positive command gives a positive rudder angle, which turns the Mariner
//! to starboard (positive yaw rate). The gear is integrated exactly between events, so its
//! results do not depend on the communication step.

use fmi2_export::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
use serde::{Deserialize, Serialize};
use steering_gear::{Faults, RelayConvention, RudderOffset, SteeringGear, SteeringGearParams};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The FMU's whole state: parameters as set by the importer, the held input and the gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteeringGearFmu {
    params: SteeringGearParams,
    faults: Faults,
    #[serde(default)]
    rudder_offset: RudderOffset,
    telemotor_start: f64,
    rudder_start: f64,
    command: f64,
    /// Built by fmi2ExitInitializationMode from the parameters.
    gear: Option<SteeringGear>,
}

fn model_error(error: steering_gear::ParamError) -> ModelError {
    ModelError::new(format!("parameter {}: {error}", error.parameter()))
}

impl SteeringGearFmu {
    fn build_gear(&self, start_time: f64) -> Result<SteeringGear, ModelError> {
        let mut gear = SteeringGear::new(
            self.params,
            self.faults,
            start_time,
            self.telemotor_start,
            self.rudder_start,
        )
        .map_err(model_error)?;
        gear.set_rudder_offset(self.rudder_offset)
            .map_err(model_error)?;
        Ok(gear)
    }

    /// Before initialisation ends the outputs follow the start values.
    fn current_gear(&self) -> Result<std::borrow::Cow<'_, SteeringGear>, ModelError> {
        match &self.gear {
            Some(gear) => Ok(std::borrow::Cow::Borrowed(gear)),
            None => self.build_gear(0.0).map(std::borrow::Cow::Owned),
        }
    }
}

impl Fmu for SteeringGearFmu {
    fn info() -> &'static fmi2_export::model_description::info::ModelInfo {
        &MODEL_INFO
    }

    fn instantiate(_: &InstantiationContext) -> Result<Self, ModelError> {
        Ok(SteeringGearFmu {
            params: SteeringGearParams::default(),
            faults: Faults::default(),
            rudder_offset: RudderOffset::NONE,
            telemotor_start: 0.0,
            rudder_start: 0.0,
            command: 0.0,
            gear: None,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let p = &self.params;
        Ok(match vr {
            vr::delta_c => self.command,
            vr::delta => self.current_gear()?.rudder_angle(),
            vr::delta_t => self.current_gear()?.telemotor_position(),
            vr::delta_rate => self.current_gear()?.rudder_rate(),
            vr::DB => p.dead_band,
            vr::H => p.hysteresis,
            vr::K1 => p.telemotor_speed_k1,
            vr::PB => p.proportional_band,
            vr::N => p.max_rudder_rate,
            vr::hard_over => p.hard_over,
            vr::f1 => self.faults.f1,
            vr::t1 => self.faults.t1,
            vr::f2 => self.faults.f2,
            vr::t2 => self.faults.t2,
            vr::rudder_offset => self.rudder_offset.size,
            vr::t_offset => self.rudder_offset.onset,
            vr::delta_t_start => self.telemotor_start,
            vr::delta_start => self.rudder_start,
            _ => return Err(ModelError::new(format!("no Real variable {vr}"))),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let p = &mut self.params;
        match vr {
            vr::delta_c => self.command = value,
            vr::DB => p.dead_band = value,
            vr::H => p.hysteresis = value,
            vr::K1 => p.telemotor_speed_k1 = value,
            vr::PB => p.proportional_band = value,
            vr::N => p.max_rudder_rate = value,
            vr::hard_over => p.hard_over = value,
            vr::f1 | vr::t1 | vr::f2 | vr::t2 => {
                let mut faults = self.faults;
                match vr {
                    vr::f1 => faults.f1 = value,
                    vr::t1 => faults.t1 = value,
                    vr::f2 => faults.f2 = value,
                    _ => faults.t2 = value,
                }
                faults.validate().map_err(model_error)?;
                if let Some(gear) = &mut self.gear {
                    gear.set_faults(faults).map_err(model_error)?;
                }
                self.faults = faults;
            }
            vr::rudder_offset | vr::t_offset => {
                let mut offset = self.rudder_offset;
                if vr == vr::rudder_offset {
                    offset.size = value;
                } else {
                    offset.onset = value;
                }
                offset.validate().map_err(model_error)?;
                if let Some(gear) = &mut self.gear {
                    gear.set_rudder_offset(offset).map_err(model_error)?;
                }
                self.rudder_offset = offset;
            }
            vr::delta_t_start => self.telemotor_start = value,
            vr::delta_start => self.rudder_start = value,
            _ => return Err(ModelError::new(format!("no settable Real variable {vr}"))),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            vr::relay_state => Ok(i32::from(self.current_gear()?.relay_state())),
            vr::relay_convention => Ok(match self.params.relay_convention {
                RelayConvention::CentredHysteresis => 1,
                RelayConvention::DeadBandEdge => 2,
            }),
            _ => Err(ModelError::new(format!("no Integer variable {vr}"))),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        match (vr, value) {
            (vr::relay_convention, 1) => {
                self.params.relay_convention = RelayConvention::CentredHysteresis
            }
            (vr::relay_convention, 2) => {
                self.params.relay_convention = RelayConvention::DeadBandEdge
            }
            (vr::relay_convention, other) => {
                return Err(ModelError::new(format!(
                    "relay_convention must be 1 or 2, got {other}"
                )));
            }
            _ => {
                return Err(ModelError::new(format!(
                    "no settable Integer variable {vr}"
                )));
            }
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        self.gear = Some(self.build_gear(experiment.start_time)?);
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError> {
        let gear = self
            .gear
            .as_mut()
            .ok_or_else(|| ModelError::new("the gear was not initialised"))?;
        // The master's clock is the reference; fault onsets are absolute times on it.
        gear.set_time(time).map_err(model_error)?;
        let relay_before = gear.relay_state();
        gear.step(self.command, step);
        if events.enabled() {
            let end = time + step;
            let faults = self.faults;
            if faults.f1 != 1.0 && time < faults.t1 && faults.t1 <= end {
                events.report(|| {
                    format!(
                        "t = {}: K1 fault, telemotor gain x {}",
                        faults.t1, faults.f1
                    )
                });
            }
            if faults.f2 != 1.0 && time < faults.t2 && faults.t2 <= end {
                events.report(|| {
                    format!(
                        "t = {}: K2 fault, rudder-loop gain x {}",
                        faults.t2, faults.f2
                    )
                });
            }
            let offset = self.rudder_offset;
            if offset.size != 0.0 && time < offset.onset && offset.onset <= end {
                events.report(|| {
                    format!(
                        "t = {}: rudder offset fault, the rudder stands {} rad off the gear",
                        offset.onset, offset.size
                    )
                });
            }
            let relay_after = gear.relay_state();
            if relay_after != relay_before {
                events.report(|| format!("t = {end}: relay {relay_before} -> {relay_after}"));
            }
        }
        Ok(StepOutcome::Completed)
    }
}

fmi2_export::export_fmu!(SteeringGearFmu);
