//! Fixed-step co-simulation of a system: loading (from an SSP system structure), initialisation
//! with initial values propagated along the connections, stepping with the Jacobi (as libcosim)
//! or Gauss-Seidel algorithm, scenario events, and observers that record the results.
//!
//! Layers, as in libcosim: the [`Execution`] owns the slaves and the connections and advances
//! time as `start + n h` (no drift); the [`Algorithm`] decides the order of transfers and steps;
//! a [`Manipulator`] (the scenario) changes variables at given times; an [`Observer`] sees every
//! communication point. A new observer touches no algorithm code.

mod algorithm;
mod load;
mod modifiers;
mod observers;
mod timing;
mod transfer;

pub use algorithm::Algorithm;
pub use load::conform;
pub use modifiers::{Manipulator, Modifier, ScenarioEvents, TimedEvent};
pub use observers::{CsvRecorder, Observer, Probe, ProbeReader, Recorder};
pub use timing::Timings;

use crate::scenario::{ScenarioError, ScenarioErrors};
use crate::slave::{LoadedFmu, Slave, SlaveError, Value, VariableRef};
use crate::ssp::{SspError, SystemStructure, ValidationErrors};
use model_description::Causality;
use modifiers::Modifiers;
use std::path::PathBuf;
use std::time::Instant;
use timing::timed;
use transfer::Connections;

/// Why a system could not be set up or run. The errors of the files (system structure,
/// scenario) and of the FMUs are carried as they are, with their file, line and column.
#[derive(Debug, thiserror::Error)]
pub enum ExecutionError {
    #[error(transparent)]
    Ssp(#[from] SspError),
    #[error(transparent)]
    Validation(#[from] ValidationErrors),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A scenario whose events do not fit the system.
    #[error(transparent)]
    ScenarioMismatch(#[from] ScenarioErrors),
    #[error(transparent)]
    Slave(#[from] SlaveError),
    #[error("{file}, line {line}: component \"{component}\": {message}")]
    System {
        file: String,
        line: usize,
        component: String,
        message: String,
    },
    #[error("the step size must be a positive number of seconds, not {0}")]
    InvalidStep(f64),
    #[error("\"{0}\" is not of the form component.variable")]
    NotAVariablePath(String),
    #[error("\"{path}\": no component named \"{component}\" (the system has {known})")]
    UnknownComponent {
        path: String,
        component: String,
        known: String,
    },
    #[error(
        "no stop time: give one, or a DefaultExperiment stopTime in the system, or an end in the scenario"
    )]
    NoStopTime,
    #[error("the stop time {stop} s must be after the start time {start} s")]
    StopNotAfterStart { stop: f64, start: f64 },
    #[error("Gauss-Seidel order: {0}")]
    Order(String),
    #[error("{path} is {}, not a parameter or an input", .causality.as_str())]
    NotSettable { path: String, causality: Causality },
    #[error("{path}: {source}")]
    Value {
        path: String,
        source: model_description::CoercionError,
    },
    #[error(transparent)]
    Results(#[from] crate::timeseries::ResultsError),
    #[error("an event at t = {event} s comes before the current time {now} s")]
    EventInThePast { event: f64, now: f64 },
    #[error("the run has reached its stop time {0} s")]
    Finished(f64),
}

/// A start value bound by the system structure, set before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    pub slave: usize,
    pub variable: VariableRef,
    pub value: Value,
}

/// A loaded system, ready to initialise and step.
pub struct Execution {
    names: Vec<String>,
    slaves: Vec<Slave>,
    // The FMUs own the unpacked archives: they must outlive the slaves (dropped after them).
    _fmus: Vec<LoadedFmu>,
    connections: Connections,
    modifiers: Modifiers,
    algorithm: Algorithm,
    start: f64,
    step: f64,
    steps_done: u64,
    stop: Option<f64>,
    /// The step count [`run`] is heading for, so that observers can size their storage.
    planned_steps: Option<u64>,
    timings: Option<Timings>,
}

impl Execution {
    pub fn set_algorithm(&mut self, algorithm: Algorithm) {
        self.algorithm = algorithm;
    }

    pub fn algorithm(&self) -> &Algorithm {
        &self.algorithm
    }

    /// The Gauss-Seidel order the connection graph gives (the default algorithm).
    pub fn slave_names(&self) -> &[String] {
        &self.names
    }

    pub fn start_time(&self) -> f64 {
        self.start
    }

    pub fn set_start_time(&mut self, start: f64) {
        self.start = start;
    }

    pub fn stop_time(&self) -> Option<f64> {
        self.stop
    }

    /// The stop time given to the FMUs in fmi2SetupExperiment (call before `initialize`).
    pub fn set_stop_time(&mut self, stop: Option<f64>) {
        self.stop = stop;
    }

    /// The communication step (before `initialize`).
    pub fn set_step_size(&mut self, step: f64) -> Result<(), ExecutionError> {
        self.step = valid_step(step)?;
        Ok(())
    }

    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// The current communication point, `start + n h`, with `n h` correctly rounded when the
    /// step is the reciprocal of a whole number (0.1 s: `n / 10`, not `n * 0.1`, which can be
    /// an ulp off). That is also the time libcosim hands its FMUs (it counts integer
    /// nanoseconds), so both masters step the FMUs at bit-identical points.
    pub fn time(&self) -> f64 {
        self.time_at(self.steps_done)
    }

    /// The communication point after `n` steps.
    fn time_at(&self, n: u64) -> f64 {
        let n = n as f64;
        let per_second = (1.0 / self.step).round();
        if per_second >= 1.0 && 1.0 / per_second == self.step {
            self.start + n / per_second
        } else {
            self.start + n * self.step
        }
    }

    /// The communication steps from the start time to `stop` (the last one may end past it
    /// by less than a step; 1e-9 of a step is taken for rounding, not a step more).
    pub fn steps_to(&self, stop: f64) -> u64 {
        ((stop - self.start_time()) / self.step_size() - 1e-9)
            .ceil()
            .max(0.0) as u64
    }

    /// Plans a run of `steps` steps from the current point (for [`Execution::remaining_steps`]).
    pub fn plan_steps(&mut self, steps: u64) {
        self.planned_steps = Some(self.steps_done + steps);
    }

    /// Steps left in the current [`run`], if one is under way.
    pub fn remaining_steps(&self) -> Option<u64> {
        self.planned_steps
            .map(|planned| planned.saturating_sub(self.steps_done))
    }

    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }

    /// The names of the outputs of the component `name`.
    pub fn output_names(&self, name: &str) -> Option<Vec<String>> {
        let slave = self.slave_index(name)?;
        Some(
            self.slaves[slave]
                .variables()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.name.clone())
                .collect(),
        )
    }

    /// The slave named `name`.
    pub fn slave_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// `component.variable` as a probe.
    pub fn probe(&self, path: &str) -> Result<Probe, ExecutionError> {
        let (component, variable) = path
            .split_once('.')
            .ok_or_else(|| ExecutionError::NotAVariablePath(path.to_string()))?;
        let slave =
            self.slave_index(component)
                .ok_or_else(|| ExecutionError::UnknownComponent {
                    path: path.to_string(),
                    component: component.to_string(),
                    known: self.names.join(", "),
                })?;
        let variable = self.slaves[slave].variable(variable)?.clone();
        Ok(Probe {
            slave,
            variable,
            label: path.to_string(),
        })
    }

    pub fn get(&mut self, probe: &Probe) -> Result<Value, ExecutionError> {
        self.get_variable(probe.slave, &probe.variable)
    }

    /// Real variables of one slave by value reference, in one call.
    pub fn get_reals(
        &mut self,
        slave: usize,
        vrs: &[u32],
        values: &mut [f64],
    ) -> Result<(), ExecutionError> {
        let instance = &mut self.slaves[slave];
        Ok(timed(&mut self.timings, slave, || {
            instance.get_reals(vrs, values)
        })?)
    }

    pub fn set(
        &mut self,
        slave: usize,
        variable: &VariableRef,
        value: &Value,
    ) -> Result<(), ExecutionError> {
        let instance = &mut self.slaves[slave];
        Ok(timed(&mut self.timings, slave, || {
            instance.set(variable, value)
        })?)
    }

    /// Starts measuring the time spent in each FMU's calls and in the whole loop of
    /// [`run`] (off by default: reading the clock costs a little on every call).
    pub fn measure_time(&mut self) {
        self.timings = Some(Timings::calibrated(self.slaves.len()));
    }

    /// What [`Execution::measure_time`] has measured so far.
    pub fn timings(&self) -> Option<&Timings> {
        self.timings.as_ref()
    }

    fn get_variable(
        &mut self,
        slave: usize,
        variable: &VariableRef,
    ) -> Result<Value, ExecutionError> {
        let instance = &mut self.slaves[slave];
        Ok(timed(&mut self.timings, slave, || instance.get(variable))?)
    }

    /// Resets every FMU (`fmi2Reset`) and the master's own state, so that the same loaded
    /// system runs again from `initialize` (a sweep runs many scenarios on one load).
    pub fn reset(&mut self) -> Result<(), ExecutionError> {
        for slave in &mut self.slaves {
            slave.reset()?;
        }
        self.steps_done = 0;
        self.planned_steps = None;
        self.modifiers.clear();
        self.connections.reset();
        if self.timings.is_some() {
            self.timings = Some(Timings::calibrated(self.slaves.len()));
        }
        Ok(())
    }

    /// Initialisation mode: parameters, then the connections propagated until the inputs no
    /// longer change (at most as many passes as there are slaves, plus one), then exit.
    pub fn initialize(&mut self, parameters: &[Binding]) -> Result<(), ExecutionError> {
        let stop = self.stop;
        for slave in &mut self.slaves {
            slave.setup_experiment(self.start, stop)?;
        }
        for binding in parameters {
            self.slaves[binding.slave].set(&binding.variable, &binding.value)?;
        }
        for slave in &mut self.slaves {
            slave.enter_initialization_mode()?;
        }
        for _ in 0..=self.slaves.len() {
            if !self.transfer_all()? {
                break;
            }
        }
        for slave in &mut self.slaves {
            slave.exit_initialization_mode()?;
        }
        // Outputs may change when initialisation ends: the first step starts from those.
        self.transfer_all()?;
        Ok(())
    }

    /// Moves every connection's value (through the modifiers); true if any changed.
    fn transfer_all(&mut self) -> Result<bool, ExecutionError> {
        Ok(self
            .connections
            .transfer_all(&mut self.slaves, &self.modifiers, &mut self.timings)?)
    }
}

/// `step` if it is a positive, finite number of seconds.
fn valid_step(step: f64) -> Result<f64, ExecutionError> {
    if step.is_finite() && step > 0.0 {
        Ok(step)
    } else {
        Err(ExecutionError::InvalidStep(step))
    }
}

/// How a run ended.
#[derive(Debug)]
pub struct RunOutcome {
    pub steps: u64,
    pub end_time: f64,
    /// The failure that ended the run early, if any: the results up to it are kept.
    pub failure: Option<ExecutionError>,
}

/// Steps `execution` until `stop`, calling the observers at every point and `progress`
/// with the time; a failure mid-run ends the loop and is returned with the results so far.
pub fn run(
    execution: &mut Execution,
    stop: f64,
    mut manipulator: Option<&mut dyn Manipulator>,
    observers: &mut [&mut dyn Observer],
    mut progress: impl FnMut(f64),
) -> RunOutcome {
    let steps = execution.steps_to(stop);
    execution.plan_steps(steps);
    let observe = |execution: &mut Execution,
                   observers: &mut [&mut dyn Observer]|
     -> Result<(), ExecutionError> {
        let time = execution.time();
        for observer in observers.iter_mut() {
            observer.observe(time, execution)?;
        }
        Ok(())
    };
    if let Err(failure) = observe(execution, observers) {
        return RunOutcome {
            steps: 0,
            end_time: execution.time(),
            failure: Some(failure),
        };
    }
    for _ in 0..steps {
        let started = execution.timings.is_some().then(Instant::now);
        let stepped = match manipulator {
            Some(ref mut m) => execution.step(Some(&mut **m)),
            None => execution.step(None),
        };
        let outcome = stepped.and_then(|()| observe(execution, observers));
        if let (Some(started), Some(timings)) = (started, execution.timings.as_mut()) {
            timings.total += started.elapsed();
            timings.steps += 1;
        }
        if let Err(failure) = outcome {
            return RunOutcome {
                steps: execution.steps_done(),
                end_time: execution.time(),
                failure: Some(failure),
            };
        }
        progress(execution.time());
    }
    RunOutcome {
        steps: execution.steps_done(),
        end_time: execution.time(),
        failure: None,
    }
}

/// Where a component's FMU is, for `inspect`.
pub fn component_files(structure: &SystemStructure) -> Vec<(String, Result<PathBuf, String>)> {
    structure
        .system
        .components
        .iter()
        .map(|c| (c.name.clone(), structure.component_file(c)))
        .collect()
}
