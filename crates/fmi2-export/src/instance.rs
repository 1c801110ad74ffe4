//! One FMU instance: the FMI 2.0 semantics of every call, in safe Rust.
//!
//! The C functions in [`ffi`](crate::ffi) only turn pointers into slices and strings and then
//! call the methods here, so everything below can be tested without a C importer.

use crate::lifecycle::{Function, LifeCycle};
use crate::logging::{CALLS, EVENTS, Logger, Status};
use crate::model::{Events, Experiment, Fmu, InstantiationContext, StepOutcome};
use crate::snapshot::{self, Snapshot};
use model_description::info::{ModelInfo, VariableInfo};
use model_description::{Causality, Initial, ValueKind, Variability};
use std::collections::BTreeMap;
use std::ffi::CString;

/// Relative tolerance with which `currentCommunicationPoint` must match the FMU's time:
/// importers compute `t + h` in floating point (fmpy hands over 0.10000000000000003).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The opaque handle of an FMU state as the importer sees it.
pub type StateHandle = usize;

/// The status kinds of `fmi2Get*Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
    Unknown(u32),
}

pub struct Instance<M: Fmu> {
    pub(crate) logger: Logger,
    context: InstantiationContext,
    state: LifeCycle,
    model: M,
    experiment: Experiment,
    time: f64,
    terminated: bool,
    snapshots: BTreeMap<StateHandle, Box<Snapshot<M>>>,
    next_snapshot: StateHandle,
    /// Keeps the strings returned by fmi2GetString alive until the next call, as FMI requires.
    strings: Vec<CString>,
}

type CallResult<T> = Result<T, String>;

fn info<M: Fmu>() -> &'static ModelInfo {
    M::info()
}

impl<M: Fmu> Instance<M> {
    /// `fmi2Instantiate` after the C arguments are read. On failure the message has been
    /// logged and the importer gets NULL.
    pub(crate) fn instantiate(
        mut logger: Logger,
        instance_name: Option<&str>,
        co_simulation: bool,
        guid: Option<&str>,
        resource_location: Option<&str>,
    ) -> Option<Self> {
        let fail = |logger: &mut Logger, message: String| {
            logger.log(Status::Error, &format!("fmi2Instantiate: {message}"));
            None
        };
        let name = match instance_name {
            None => return fail(&mut logger, "instanceName is NULL".into()),
            Some("") => return fail(&mut logger, "instanceName is empty".into()),
            Some(name) => name.to_string(),
        };
        if !co_simulation {
            return fail(
                &mut logger,
                format!(
                    "{} supports fmi2CoSimulation only, not fmi2ModelExchange",
                    info::<M>().model_identifier
                ),
            );
        }
        match guid {
            None => return fail(&mut logger, "fmuGUID is NULL".into()),
            Some(guid) if guid != info::<M>().guid => {
                return fail(
                    &mut logger,
                    format!(
                        "fmuGUID {guid} does not match the GUID {} of this FMU's modelDescription.xml",
                        info::<M>().guid
                    ),
                );
            }
            Some(_) => {}
        }
        let resource_dir = match resource_location {
            None | Some("") => None,
            Some(uri) => match crate::uri::file_uri_to_path(uri) {
                Ok(path) => Some(path),
                Err(message) => {
                    logger.log(
                        Status::Warning,
                        &format!("fmi2Instantiate: fmuResourceLocation {uri:?} ignored: {message}"),
                    );
                    None
                }
            },
        };
        let context = InstantiationContext {
            instance_name: name,
            resource_dir,
        };
        let model = match M::instantiate(&context) {
            Ok(model) => model,
            Err(error) => return fail(&mut logger, error.0),
        };
        logger.debug(CALLS, || {
            format!(
                "fmi2Instantiate: instance \"{}\" created",
                context.instance_name
            )
        });
        Some(Instance {
            logger,
            context,
            state: LifeCycle::Instantiated,
            model,
            experiment: Experiment::default(),
            time: 0.0,
            terminated: false,
            snapshots: BTreeMap::new(),
            next_snapshot: 0x5150,
            strings: Vec::new(),
        })
    }

    pub fn state(&self) -> LifeCycle {
        self.state
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// Runs `body` as `function`: checks the state machine first, logs and records a failure.
    pub(crate) fn call<T>(
        &mut self,
        function: Function,
        body: impl FnOnce(&mut Self) -> CallResult<T>,
    ) -> Result<T, Status> {
        if !function.allowed_in(self.state) {
            let reason = if function.is_model_exchange() {
                "Illegal call sequence: this is a Model Exchange function and the FMU implements Co-Simulation only".to_string()
            } else {
                format!(
                    "Illegal call sequence: not allowed in state {}",
                    self.state.name()
                )
            };
            return Err(self.fail(function, &reason));
        }
        match body(self) {
            Ok(value) => Ok(value),
            Err(message) => Err(self.fail(function, &message)),
        }
    }

    /// Logs a failure of `function` and enters the error state, as FMI 2.0 prescribes for fmi2Error.
    pub(crate) fn fail(&mut self, function: Function, message: &str) -> Status {
        self.logger
            .log(Status::Error, &format!("{}: {message}", function.name()));
        if self.state != LifeCycle::Fatal {
            self.state = LifeCycle::Error;
        }
        Status::Error
    }

    /// Records a panic caught at the C boundary: the model's state can no longer be trusted.
    pub(crate) fn fatal(&mut self, function: Function, message: &str) {
        self.logger.log(
            Status::Fatal,
            &format!(
                "{}: internal error (a bug in the FMU, please report it): {message}",
                function.name()
            ),
        );
        self.state = LifeCycle::Fatal;
    }

    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), Status> {
        self.call(Function::SetDebugLogging, |this| {
            this.logger.set_debug_logging(on, categories)
        })
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), Status> {
        self.call(Function::SetupExperiment, |this| {
            this.trace(|| format!("fmi2SetupExperiment(tolerance = {tolerance:?}, startTime = {start_time}, stopTime = {stop_time:?})"));
            if !start_time.is_finite() {
                return Err(format!("startTime {start_time} is not finite"));
            }
            if let Some(stop) = stop_time {
                if !stop.is_finite() || stop < start_time {
                    return Err(format!("stopTime {stop} must be finite and not before startTime {start_time}"));
                }
            }
            if let Some(tolerance) = tolerance {
                if !tolerance.is_finite() || tolerance <= 0.0 {
                    return Err(format!("tolerance {tolerance} must be finite and > 0"));
                }
            }
            this.experiment = Experiment {
                start_time,
                stop_time,
                tolerance,
            };
            this.time = start_time;
            Ok(())
        })
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Result<(), Status> {
        self.call(Function::EnterInitializationMode, |this| {
            this.trace(|| "fmi2EnterInitializationMode".into());
            let experiment = this.experiment;
            this.model
                .enter_initialization_mode(&experiment)
                .map_err(|e| e.0)?;
            this.state = LifeCycle::InitializationMode;
            Ok(())
        })
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Result<(), Status> {
        self.call(Function::ExitInitializationMode, |this| {
            this.trace(|| "fmi2ExitInitializationMode".into());
            let experiment = this.experiment;
            this.model
                .exit_initialization_mode(&experiment)
                .map_err(|e| e.0)?;
            this.time = experiment.start_time;
            this.check_outputs_finite()?;
            this.state = LifeCycle::StepComplete;
            Ok(())
        })
    }

    pub(crate) fn terminate(&mut self) -> Result<(), Status> {
        self.call(Function::Terminate, |this| {
            let time = this.time;
            this.trace(|| format!("fmi2Terminate at t = {time}"));
            this.state = LifeCycle::Terminated;
            Ok(())
        })
    }

    pub(crate) fn reset(&mut self) -> Result<(), Status> {
        self.call(Function::Reset, |this| {
            this.trace(|| "fmi2Reset".into());
            this.model = M::instantiate(&this.context).map_err(|e| e.0)?;
            this.experiment = Experiment::default();
            this.time = 0.0;
            this.terminated = false;
            this.state = LifeCycle::Instantiated;
            Ok(())
        })
    }

    fn trace(&mut self, message: impl FnOnce() -> String) {
        self.logger.debug(CALLS, message);
    }

    /// The variable `vr` of `kind`, or an error that names both.
    fn variable(kind: ValueKind, vr: u32) -> CallResult<&'static VariableInfo> {
        info::<M>()
            .variable(kind, vr)
            .ok_or_else(|| format!("no {kind} variable has value reference {vr}"))
    }

    /// Whether the variable may be set in the current state (FMI 2.0 section 4.2.4, the
    /// conditions of fmi2SetXXX in each state).
    fn check_settable(&self, variable: &VariableInfo) -> CallResult<()> {
        let name = variable.name;
        let before_stepping = matches!(
            self.state,
            LifeCycle::Instantiated | LifeCycle::InitializationMode
        );
        let settable = match variable.causality {
            _ if variable.variability == Variability::Constant => false,
            Causality::Input => true,
            Causality::Parameter => before_stepping || variable.variability == Variability::Tunable,
            Causality::Output | Causality::Local => {
                before_stepping
                    && matches!(variable.initial, Some(Initial::Exact | Initial::Approx))
            }
            Causality::CalculatedParameter | Causality::Independent => false,
        };
        if settable {
            return Ok(());
        }
        let why = match variable.causality {
            Causality::Parameter => {
                "it is a fixed parameter, which can be set only before fmi2ExitInitializationMode"
            }
            Causality::Output => "it is an output, computed by the FMU",
            Causality::CalculatedParameter => "it is a calculated parameter",
            _ if variable.variability == Variability::Constant => "it is a constant",
            _ => "it is computed by the FMU",
        };
        Err(format!(
            "variable \"{name}\" (value reference {}) cannot be set in state {}: {why}",
            variable.value_reference,
            self.state.name()
        ))
    }

    fn check_range(variable: &VariableInfo, value: f64) -> CallResult<()> {
        let name = variable.name;
        if !value.is_finite() {
            return Err(format!("variable \"{name}\": value {value} is not finite"));
        }
        if let Some(min) = variable.min {
            if value < min {
                return Err(format!(
                    "variable \"{name}\": value {value} is below its min {min}"
                ));
            }
        }
        if let Some(max) = variable.max {
            if value > max {
                return Err(format!(
                    "variable \"{name}\": value {value} is above its max {max}"
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Status> {
        self.call(Function::GetReal, |this| {
            for (vr, value) in vrs.iter().zip(values.iter_mut()) {
                let variable = Self::variable(ValueKind::Real, *vr)?;
                *value = this
                    .model
                    .get_real(*vr)
                    .map_err(|e| format!("variable \"{}\": {e}", variable.name))?;
            }
            Ok(())
        })
    }

    pub(crate) fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), Status> {
        self.call(Function::GetInteger, |this| {
            for (vr, value) in vrs.iter().zip(values.iter_mut()) {
                let variable = Self::variable(ValueKind::Integer, *vr)?;
                *value = this
                    .model
                    .get_integer(*vr)
                    .map_err(|e| format!("variable \"{}\": {e}", variable.name))?;
            }
            Ok(())
        })
    }

    pub(crate) fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Status> {
        self.call(Function::GetBoolean, |this| {
            for (vr, value) in vrs.iter().zip(values.iter_mut()) {
                let variable = Self::variable(ValueKind::Boolean, *vr)?;
                *value = this
                    .model
                    .get_boolean(*vr)
                    .map_err(|e| format!("variable \"{}\": {e}", variable.name))?;
            }
            Ok(())
        })
    }

    /// Returns the strings; they stay valid until the next call of fmi2GetString.
    pub(crate) fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], Status> {
        self.call(Function::GetString, |this| {
            let mut strings = Vec::with_capacity(vrs.len());
            for vr in vrs {
                let variable = Self::variable(ValueKind::String, *vr)?;
                let text = this
                    .model
                    .get_string(*vr)
                    .map_err(|e| format!("variable \"{}\": {e}", variable.name))?;
                strings.push(crate::logging::c_string(&text));
            }
            this.strings = strings;
            Ok(())
        })?;
        Ok(&self.strings)
    }

    /// Checks every value first, so that a call with one bad value changes nothing.
    fn set_values<T: Copy>(
        &mut self,
        function: Function,
        kind: ValueKind,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&VariableInfo, T) -> CallResult<()>,
        apply: impl Fn(&mut M, u32, T) -> Result<(), crate::ModelError>,
    ) -> Result<(), Status> {
        self.call(function, |this| {
            for (vr, value) in vrs.iter().zip(values) {
                let variable = Self::variable(kind, *vr)?;
                this.check_settable(variable)?;
                check(variable, *value)?;
            }
            // The second pass looks the variables up again (one index each) rather than
            // keeping them in a vector allocated on every call.
            for (vr, value) in vrs.iter().zip(values) {
                apply(&mut this.model, *vr, *value).map_err(|e| {
                    let name = Self::variable(kind, *vr).map_or("?", |v| v.name);
                    format!("variable \"{name}\": {e}")
                })?;
            }
            Ok(())
        })
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Status> {
        self.set_values(
            Function::SetReal,
            ValueKind::Real,
            vrs,
            values,
            Self::check_range,
            M::set_real,
        )
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Status> {
        self.set_values(
            Function::SetInteger,
            ValueKind::Integer,
            vrs,
            values,
            |variable, value| Self::check_range(variable, f64::from(value)),
            M::set_integer,
        )
    }

    /// FMI Booleans are C ints; anything but fmi2True (1) and fmi2False (0) is refused rather
    /// than guessed at.
    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Status> {
        self.set_values(
            Function::SetBoolean,
            ValueKind::Boolean,
            vrs,
            values,
            |variable, value| match value {
                0 | 1 => Ok(()),
                other => Err(format!(
                    "variable \"{}\": {other} is not an fmi2Boolean (fmi2True = 1, fmi2False = 0)",
                    variable.name
                )),
            },
            |model, vr, value| model.set_boolean(vr, value == 1),
        )
    }

    pub(crate) fn set_string(
        &mut self,
        vrs: &[u32],
        values: &[Option<&str>],
    ) -> Result<(), Status> {
        self.set_values(
            Function::SetString,
            ValueKind::String,
            vrs,
            values,
            |variable, value| match value {
                Some(_) => Ok(()),
                None => Err(format!(
                    "variable \"{}\": the string is NULL or not UTF-8",
                    variable.name
                )),
            },
            |model, vr, value| model.set_string(vr, value.unwrap_or_default()),
        )
    }

    pub(crate) fn do_step(&mut self, current_point: f64, step: f64) -> Result<Status, Status> {
        self.call(Function::DoStep, |this| {
            this.trace(|| format!("fmi2DoStep(currentCommunicationPoint = {current_point}, communicationStepSize = {step})"));
            if !current_point.is_finite() {
                return Err(format!("currentCommunicationPoint {current_point} is not finite"));
            }
            if !(step.is_finite() && step > 0.0) {
                return Err(format!("communicationStepSize must be finite and > 0, got {step}"));
            }
            if step > M::LARGEST_STEP {
                return Err(format!(
                    "communicationStepSize {step} s is longer than the {} s this FMU takes in one step",
                    M::LARGEST_STEP
                ));
            }
            let tolerance = TIME_TOLERANCE * this.time.abs().max(1.0);
            if (current_point - this.time).abs() > tolerance {
                return Err(format!(
                    "currentCommunicationPoint {current_point} is not the FMU's time {}",
                    this.time
                ));
            }
            let end = current_point + step;
            if let Some(stop) = this.experiment.stop_time {
                if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                    return Err(format!(
                        "a step from {current_point} by {step} would end at {end}, past the stop time {stop}"
                    ));
                }
            }
            let mut events = Events::new(this.logger.wants(EVENTS));
            let outcome = this.model.do_step(this.time, step, &mut events);
            for message in events.take() {
                this.logger.debug(EVENTS, || message);
            }
            match outcome.map_err(|e| format!("at t = {}: {e}", this.time))? {
                StepOutcome::Completed => {
                    // The importer's own arithmetic defines the grid: taking its t + h keeps
                    // both clocks identical, with no drift between them.
                    this.time = end;
                    this.check_outputs_finite()?;
                    Ok(Status::Ok)
                }
                StepOutcome::Terminate(reason) => {
                    this.terminated = true;
                    this.state = LifeCycle::StepFailed;
                    this.logger
                        .log(Status::Discard, &format!("fmi2DoStep: at t = {}: {reason}; the simulation must end", this.time));
                    Ok(Status::Discard)
                }
            }
        })
    }

    /// A model bug that produced a NaN must not reach the importer as a number.
    fn check_outputs_finite(&self) -> CallResult<()> {
        for variable in info::<M>().variables {
            if variable.kind == ValueKind::Real && variable.causality == Causality::Output {
                let value = self
                    .model
                    .get_real(variable.value_reference)
                    .map_err(|e| e.0)?;
                if !value.is_finite() {
                    return Err(format!(
                        "output \"{}\" became {value} at t = {}",
                        variable.name, self.time
                    ));
                }
            }
        }
        Ok(())
    }

    pub(crate) fn get_status(
        &mut self,
        function: Function,
        kind: StatusKind,
    ) -> Result<StatusValue, Status> {
        self.call(function, |this| match (function, kind) {
            (Function::GetRealStatus, StatusKind::LastSuccessfulTime) => {
                Ok(StatusValue::Real(this.time))
            }
            (Function::GetBooleanStatus, StatusKind::Terminated) => {
                Ok(StatusValue::Boolean(this.terminated))
            }
            (_, StatusKind::DoStepStatus | StatusKind::PendingStatus) => Err(format!(
                "{kind:?} is defined only for asynchronous steps, and this FMU steps synchronously"
            )),
            (_, kind) => Err(format!(
                "status kind {kind:?} is not available from this function"
            )),
        })
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            state: self.state,
            time: self.time,
            experiment: self.experiment,
            terminated: self.terminated,
        }
    }

    fn store(
        &mut self,
        existing: Option<StateHandle>,
        snapshot: Snapshot<M>,
    ) -> CallResult<StateHandle> {
        match existing {
            Some(handle) => {
                let slot = self
                    .snapshots
                    .get_mut(&handle)
                    .ok_or_else(|| format!("{handle:#x} is not an FMU state of this instance"))?;
                **slot = snapshot;
                Ok(handle)
            }
            None => {
                let handle = self.next_snapshot;
                self.next_snapshot += 0x10;
                self.snapshots.insert(handle, Box::new(snapshot));
                Ok(handle)
            }
        }
    }

    fn stored(&self, handle: StateHandle) -> CallResult<&Snapshot<M>> {
        self.snapshots.get(&handle).map(|b| &**b).ok_or_else(|| {
            format!("{handle:#x} is not an FMU state of this instance (never created, or freed)")
        })
    }

    pub(crate) fn get_fmu_state(
        &mut self,
        existing: Option<StateHandle>,
    ) -> Result<StateHandle, Status> {
        self.call(Function::GetFmuState, |this| {
            let snapshot = this.snapshot();
            this.store(existing, snapshot)
        })
    }

    pub(crate) fn set_fmu_state(&mut self, handle: StateHandle) -> Result<(), Status> {
        self.call(Function::SetFmuState, |this| {
            let snapshot = this.stored(handle)?.clone();
            this.model = snapshot.model;
            this.state = snapshot.state;
            this.time = snapshot.time;
            this.experiment = snapshot.experiment;
            this.terminated = snapshot.terminated;
            Ok(())
        })
    }

    pub(crate) fn free_fmu_state(&mut self, handle: StateHandle) -> Result<(), Status> {
        self.call(Function::FreeFmuState, |this| {
            this.snapshots.remove(&handle).map(drop).ok_or_else(|| {
                format!(
                    "{handle:#x} is not an FMU state of this instance (never created, or freed)"
                )
            })
        })
    }

    pub(crate) fn serialize_fmu_state(
        &mut self,
        function: Function,
        handle: StateHandle,
    ) -> Result<Vec<u8>, Status> {
        self.call(function, |this| {
            snapshot::serialize(this.stored(handle)?, info::<M>().guid)
        })
    }

    pub(crate) fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
        existing: Option<StateHandle>,
    ) -> Result<StateHandle, Status> {
        self.call(Function::DeSerializeFmuState, |this| {
            let snapshot = snapshot::deserialize::<M>(bytes, info::<M>().guid)?;
            if snapshot.state == LifeCycle::Fatal {
                return Err("the serialised FMU state was taken after a fatal error".into());
            }
            this.store(existing, snapshot)
        })
    }

    /// The answer to a function this FMU does not provide (its capability flag is false).
    pub(crate) fn unsupported(&mut self, function: Function, reason: &str) -> Status {
        match self.call(function, |_| Err::<(), _>(reason.to_string())) {
            Ok(()) => Status::Ok,
            Err(status) => status,
        }
    }
}

/// The value of an `fmi2Get*Status` call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StatusValue {
    Real(f64),
    Boolean(bool),
}
