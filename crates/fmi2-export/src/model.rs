//! The contract between a plain Rust model and the export layer.

use model_description::info::ModelInfo;
use serde::{Serialize, de::DeserializeOwned};
use std::path::PathBuf;

/// A failure reported by a model; the export layer turns it into fmi2Error plus a log message
/// that names the FMI function.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ModelError(pub String);

impl ModelError {
    pub fn new(message: impl std::fmt::Display) -> Self {
        ModelError(message.to_string())
    }
}

/// What `fmi2Instantiate` tells the model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InstantiationContext {
    pub instance_name: String,
    /// The `resources/` folder of the unpacked FMU, decoded from the `file://` URI.
    pub resource_dir: Option<PathBuf>,
}

/// The experiment set up by `fmi2SetupExperiment`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
}

/// Messages a model wants to report while it steps (a fault becoming active, a relay
/// switching): the export layer logs them under the category `logEvents`.
#[derive(Debug, Default)]
pub struct Events {
    messages: Vec<String>,
    enabled: bool,
}

impl Events {
    pub(crate) fn new(enabled: bool) -> Self {
        Events {
            messages: Vec::new(),
            enabled,
        }
    }

    /// Whether anybody listens; lets a model skip formatting messages nobody reads.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Records an event message.
    pub fn report(&mut self, message: impl FnOnce() -> String) {
        if self.enabled {
            self.messages.push(message());
        }
    }

    pub(crate) fn take(&mut self) -> Vec<String> {
        std::mem::take(&mut self.messages)
    }
}

/// How a step ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// The step reached `time + step`.
    Completed,
    /// The model cannot go on (for example a ship that left its valid range); the layer
    /// returns fmi2Discard with the terminated status set, and logs the reason.
    Terminate(String),
}

/// A co-simulation model bound to the FMI 2.0 C API by [`export_fmu!`](crate::export_fmu).
///
/// The export layer has already checked the state machine, the value reference, the type, the
/// causality and variability, finiteness and the min/max range from the model description
/// before it calls a setter; the model checks only what depends on other values.
/// The model's whole state must be in `Self` (it is cloned and serialised for FMU states).
pub trait Fmu: Clone + Serialize + DeserializeOwned + 'static {
    /// The interface, generated from the model description by the build script.
    fn info() -> &'static ModelInfo;

    /// The longest communication step one fmi2DoStep accepts, s. The models integrate with
    /// fixed internal steps or sample at a fixed rate, so an absurd step (1e300 s) would run
    /// for ever; such a call is refused with an error instead. 10^5 s is more than a day.
    const LARGEST_STEP: f64 = 1.0e5;

    /// Creates the model with the start values of the model description.
    fn instantiate(context: &InstantiationContext) -> Result<Self, ModelError>;

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Err(unknown("Real", vr))
    }
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let _ = value;
        Err(unknown("Real", vr))
    }
    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Err(unknown("Integer", vr))
    }
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        let _ = value;
        Err(unknown("Integer", vr))
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Err(unknown("Boolean", vr))
    }
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        let _ = value;
        Err(unknown("Boolean", vr))
    }
    fn get_string(&self, vr: u32) -> Result<String, ModelError> {
        Err(unknown("String", vr))
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        let _ = value;
        Err(unknown("String", vr))
    }

    /// Called by `fmi2EnterInitializationMode`; outputs must be readable afterwards.
    fn enter_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError> {
        let _ = experiment;
        Ok(())
    }

    /// Called by `fmi2ExitInitializationMode`: check the parameters as a whole and set up the
    /// states for stepping from `experiment.start_time`.
    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelError>;

    /// Advances the model from `time` to `time + step` with the inputs as last set.
    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        events: &mut Events,
    ) -> Result<StepOutcome, ModelError>;
}

fn unknown(kind: &str, vr: u32) -> ModelError {
    ModelError(format!(
        "the model has no {kind} variable with value reference {vr}"
    ))
}
