//! One way to build a run: load a system, choose how to step it, what to change and what to
//! record, and run it, as many times as wanted.
//!
//! ```
//! use cosim::Simulation;
//!
//! // A1-1 of the paper (the FMUs packed by `cargo xtask package`): a 30 deg course change.
//! let system = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/a1-1/SystemStructure.ssd");
//! let mut simulation = Simulation::load(system)?
//!     .step(0.1)?
//!     .stop(60.0)
//!     .record(&["ship.psi", "gear.delta"])?;
//! let run = simulation.run(&mut [])?;
//! assert!(run.failure.is_none());
//! assert_eq!(run.recording.rows.len(), 601);
//! let heading_deg = run.recording.rows.last().unwrap()[1].to_degrees();
//! assert!(heading_deg > 20.0, "the ship has turned most of the way: {heading_deg} deg");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The builder keeps the order the FMI standard asks for, so that callers need not: the stop
//! time goes to `fmi2SetupExperiment`, the start values (the system's bindings, then those
//! given with [`Simulation::set`]) before initialisation, and the scenario's events are
//! resolved against the loaded system when it is given. A second [`Simulation::run`] resets the
//! FMUs (`fmi2Reset`) and runs again from the start with the same settings.

use crate::execution::{
    self, Algorithm, Binding, Execution, ExecutionError, Manipulator, Observer, Probe, Recorder,
    ScenarioEvents, Timings,
};
use crate::scenario::Scenario;
use crate::slave::Value;
use crate::ssp::SystemStructure;
use crate::timeseries::TimeSeries;
use model_description::Causality;
use std::path::{Path, PathBuf};

/// The communication step a simulation has until [`Simulation::step`] says otherwise, s.
pub const DEFAULT_STEP: f64 = 0.1;

/// A loaded system with the settings of its runs.
pub struct Simulation {
    execution: Execution,
    /// The system structure's own start values.
    system_bindings: Vec<Binding>,
    /// Start values given with [`Simulation::set`], applied after the system's.
    overrides: Vec<Binding>,
    scenario: Option<(Scenario, ScenarioEvents)>,
    stop: Option<f64>,
    recorded: Vec<Probe>,
    measure_time: bool,
    /// Whether the FMUs have run since they were loaded or reset.
    used: bool,
    path: PathBuf,
}

/// What a run did.
pub struct Run {
    pub steps: u64,
    pub end_time: f64,
    /// The failure that ended the run early, if any; the recording up to it is kept.
    pub failure: Option<ExecutionError>,
    /// The variables given to [`Simulation::record`] at every communication point.
    pub recording: TimeSeries,
    /// The scenario events that fired: (time, description).
    pub fired: Vec<(f64, String)>,
    /// The time spent in the FMUs and in the master, if measured.
    pub timings: Option<Timings>,
    /// Wall time of the run, s.
    pub seconds: f64,
}

impl Simulation {
    /// Reads a system structure (an `.ssd`, an `.ssp` archive or a folder holding one),
    /// validates it, loads and instantiates its FMUs and resolves its connections and
    /// parameter bindings. The algorithm is Gauss-Seidel in the order of the connection graph,
    /// the step [`DEFAULT_STEP`].
    pub fn load(path: impl AsRef<Path>) -> Result<Simulation, ExecutionError> {
        let path = path.as_ref();
        let structure = SystemStructure::from_path(path)?;
        let (execution, system_bindings) = Execution::from_system(&structure, DEFAULT_STEP)?;
        Ok(Simulation {
            execution,
            system_bindings,
            overrides: Vec::new(),
            scenario: None,
            stop: None,
            recorded: Vec::new(),
            measure_time: false,
            used: false,
            path: path.to_path_buf(),
        })
    }

    /// The co-simulation algorithm.
    pub fn algorithm(mut self, algorithm: Algorithm) -> Self {
        self.set_algorithm(algorithm);
        self
    }

    /// Gauss-Seidel in this order of component names (each component once).
    pub fn gauss_seidel_order(mut self, names: &[impl AsRef<str>]) -> Result<Self, ExecutionError> {
        self.set_gauss_seidel_order(names)?;
        Ok(self)
    }

    /// The communication step, s.
    pub fn step(mut self, step: f64) -> Result<Self, ExecutionError> {
        self.set_step(step)?;
        Ok(self)
    }

    /// The stop time, s. Without one, a run stops at the system's DefaultExperiment stopTime,
    /// else at the scenario's end.
    pub fn stop(mut self, stop: f64) -> Self {
        self.set_stop(stop);
        self
    }

    /// Reads an OSP scenario (JSON or YAML) and checks its events against the system.
    pub fn scenario(self, path: impl AsRef<Path>) -> Result<Self, ExecutionError> {
        let scenario = Scenario::from_path(path)?;
        self.with_scenario(scenario)
    }

    /// Takes a scenario already read (e.g. parsed from text with [`Scenario::parse`]) and
    /// checks its events against the system.
    pub fn with_scenario(mut self, scenario: Scenario) -> Result<Self, ExecutionError> {
        self.set_scenario(scenario)?;
        Ok(self)
    }

    /// Records these variables (`component.variable`) at every communication point.
    pub fn record(mut self, paths: &[impl AsRef<str>]) -> Result<Self, ExecutionError> {
        self.set_recorded(paths)?;
        Ok(self)
    }

    /// Records every output of every component.
    pub fn record_outputs(mut self) -> Result<Self, ExecutionError> {
        self.set_recorded(&self.output_paths())?;
        Ok(self)
    }

    /// Measures the time spent in each FMU's calls and in the master (reading the clock costs
    /// a little on every call).
    pub fn measure_time(mut self, on: bool) -> Self {
        self.measure_time = on;
        self
    }

    /// Sets the start value of a parameter or input `component.variable` for the following
    /// runs, over the system's own binding.
    pub fn set(mut self, path: &str, value: Value) -> Result<Self, ExecutionError> {
        self.set_value(path, value)?;
        Ok(self)
    }

    // The same settings on a simulation held by reference (a front end that keeps one between
    // calls, say). Each leaves the simulation as it was when it fails.

    /// See [`Simulation::algorithm`].
    pub fn set_algorithm(&mut self, algorithm: Algorithm) {
        self.execution.set_algorithm(algorithm);
    }

    /// See [`Simulation::gauss_seidel_order`].
    pub fn set_gauss_seidel_order(
        &mut self,
        names: &[impl AsRef<str>],
    ) -> Result<(), ExecutionError> {
        let all = self.execution.slave_names();
        let mut order = Vec::new();
        for name in names {
            let name = name.as_ref();
            let index = self.execution.slave_index(name).ok_or_else(|| {
                ExecutionError::Order(format!(
                    "no component named \"{name}\" (the system has {})",
                    all.join(", ")
                ))
            })?;
            if order.contains(&index) {
                return Err(ExecutionError::Order(format!("\"{name}\" comes twice")));
            }
            order.push(index);
        }
        if order.len() != all.len() {
            return Err(ExecutionError::Order(format!(
                "every component must come once: {}",
                all.join(", ")
            )));
        }
        self.set_algorithm(Algorithm::GaussSeidel(order));
        Ok(())
    }

    /// See [`Simulation::step`].
    pub fn set_step(&mut self, step: f64) -> Result<(), ExecutionError> {
        self.execution.set_step_size(step)
    }

    /// See [`Simulation::stop`].
    pub fn set_stop(&mut self, stop: f64) {
        self.stop = Some(stop);
    }

    /// See [`Simulation::with_scenario`].
    pub fn set_scenario(&mut self, scenario: Scenario) -> Result<(), ExecutionError> {
        let events = ScenarioEvents::new(scenario.clone(), &self.execution)?;
        self.scenario = Some((scenario, events));
        Ok(())
    }

    /// See [`Simulation::record`].
    pub fn set_recorded(&mut self, paths: &[impl AsRef<str>]) -> Result<(), ExecutionError> {
        self.recorded = paths
            .iter()
            .map(|path| self.execution.probe(path.as_ref()))
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    /// Every output of every component, as `component.variable`, in the order of the
    /// components and of their model descriptions.
    pub fn output_paths(&self) -> Vec<String> {
        let mut paths = Vec::new();
        for name in self.execution.slave_names() {
            for variable in self.execution.output_names(name).unwrap_or_default() {
                paths.push(format!("{name}.{variable}"));
            }
        }
        paths
    }

    /// See [`Simulation::set`].
    pub fn set_value(&mut self, path: &str, value: Value) -> Result<(), ExecutionError> {
        let binding = self.binding(path, value)?;
        self.set_start_value(binding);
        Ok(())
    }

    /// A start value for `component.variable`, checked against the variable.
    pub fn binding(&self, path: &str, value: Value) -> Result<Binding, ExecutionError> {
        let probe = self.execution.probe(path)?;
        let variable = probe.variable;
        if !matches!(variable.causality, Causality::Parameter | Causality::Input) {
            return Err(ExecutionError::NotSettable {
                path: path.to_string(),
                causality: variable.causality,
            });
        }
        let value = execution::conform(value, &variable, path)?;
        Ok(Binding {
            slave: probe.slave,
            variable,
            value,
        })
    }

    /// Sets a start value resolved with [`Simulation::binding`] (replacing an earlier one of
    /// the same variable).
    pub fn set_start_value(&mut self, binding: Binding) {
        let same = |b: &Binding| b.slave == binding.slave && b.variable.is(&binding.variable);
        match self.overrides.iter_mut().find(|b| same(b)) {
            Some(existing) => *existing = binding,
            None => self.overrides.push(binding),
        }
    }

    /// Forgets the start values given with [`Simulation::set`]: back to the system's own.
    pub fn clear_start_values(&mut self) {
        self.overrides.clear();
    }

    /// The loaded system.
    pub fn execution(&self) -> &Execution {
        &self.execution
    }

    /// `component.variable` as a probe, for an observer.
    pub fn probe(&self, path: &str) -> Result<Probe, ExecutionError> {
        self.execution.probe(path)
    }

    /// The file the system was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The stop time of the next run: the one given, else the system's, else the scenario's
    /// end.
    pub fn stop_time(&self) -> Option<f64> {
        self.stop
            .or(self.execution.stop_time())
            .or(self.scenario.as_ref().and_then(|(s, _)| s.end))
    }

    /// Resets the FMUs (`fmi2Reset`) and the master's state, for a run from the start.
    /// [`Simulation::run`] does it by itself before a second run.
    pub fn reset(&mut self) -> Result<(), ExecutionError> {
        self.execution.reset()?;
        self.used = false;
        Ok(())
    }

    /// Checks the stop time, resets the FMUs if they have run, tells them the stop time of
    /// this run (not the system's default experiment) and initialises them with the start
    /// values. Returns the stop time.
    fn initialize_run(&mut self) -> Result<f64, ExecutionError> {
        let stop = self.stop_time().ok_or(ExecutionError::NoStopTime)?;
        let start = self.execution.start_time();
        if !(stop.is_finite() && stop > start) {
            return Err(ExecutionError::StopNotAfterStart { stop, start });
        }
        if self.used {
            self.reset()?;
        }
        self.used = true;
        self.execution.set_stop_time(Some(stop));
        let bindings: Vec<Binding> = merged(&self.system_bindings, &self.overrides);
        self.execution.initialize(&bindings)?;
        Ok(stop)
    }

    /// Initialises the system and runs it to the stop time, the recorder and `observers`
    /// seeing every communication point. A failure before the first step is an error; a
    /// failure later ends the run, which keeps what was recorded up to it.
    pub fn run(&mut self, observers: &mut [&mut dyn Observer]) -> Result<Run, ExecutionError> {
        let started = std::time::Instant::now();
        let stop = self.initialize_run()?;
        if self.measure_time {
            self.execution.measure_time();
        }
        let mut events = self.scenario.as_ref().map(|(_, events)| events.restarted());
        let mut recorder = Recorder::new(self.recorded.clone());
        let mut all: Vec<&mut dyn Observer> = Vec::with_capacity(observers.len() + 1);
        all.push(&mut recorder);
        for observer in observers.iter_mut() {
            all.push(&mut **observer);
        }
        let outcome = execution::run(
            &mut self.execution,
            stop,
            events.as_mut().map(|e| e as &mut dyn Manipulator),
            &mut all,
            |_| {},
        );
        Ok(Run {
            steps: outcome.steps,
            end_time: outcome.end_time,
            failure: outcome.failure,
            recording: recorder.series(),
            fired: events.map(|e| e.fired).unwrap_or_default(),
            timings: self.execution.timings().cloned(),
            seconds: started.elapsed().as_secs_f64(),
        })
    }
}

/// A run advanced a step at a time by a live front end, with events added as it goes. Its
/// communication points, the events' firing and what they change are those of
/// [`Simulation::run`] with a scenario holding the same events, so that such a scenario
/// replays a live run bit for bit.
pub struct LiveRun {
    events: ScenarioEvents,
    stop: f64,
    steps: u64,
}

impl LiveRun {
    /// The stop time of the run, s.
    pub fn stop_time(&self) -> f64 {
        self.stop
    }

    /// The events of the run so far (the simulation's scenario's and those added), in the
    /// order they fire.
    pub fn events(&self) -> &[execution::TimedEvent] {
        self.events.events()
    }

    /// What fired so far: (time, description).
    pub fn fired(&self) -> &[(f64, String)] {
        &self.events.fired
    }
}

impl Simulation {
    /// Initialises the system as [`Simulation::run`] does and shows the start point to the
    /// observers; [`Simulation::advance`] then steps it. A simulation that has run is reset
    /// first.
    pub fn start_live(
        &mut self,
        observers: &mut [&mut dyn Observer],
    ) -> Result<LiveRun, ExecutionError> {
        let stop = self.initialize_run()?;
        // As `execution::run` counts them, so that the last point is the same.
        let steps = self.execution.steps_to(stop);
        self.execution.plan_steps(steps);
        let events = match &self.scenario {
            Some((_, events)) => events.restarted(),
            None => ScenarioEvents::from_events(Vec::new()),
        };
        let time = self.execution.time();
        for observer in observers.iter_mut() {
            observer.observe(time, &mut self.execution)?;
        }
        Ok(LiveRun {
            events,
            stop,
            steps,
        })
    }

    /// One communication step of a live run (its events first), shown to the observers.
    /// Returns whether the run has steps left.
    pub fn advance(
        &mut self,
        live: &mut LiveRun,
        observers: &mut [&mut dyn Observer],
    ) -> Result<bool, ExecutionError> {
        if self.execution.steps_done() >= live.steps {
            return Err(ExecutionError::Finished(live.stop));
        }
        self.execution.step(Some(&mut live.events))?;
        let time = self.execution.time();
        for observer in observers.iter_mut() {
            observer.observe(time, &mut self.execution)?;
        }
        Ok(self.execution.steps_done() < live.steps)
    }

    /// Adds the events of a scenario to a live run, checked against the system as a
    /// scenario file's are; none may come before the current time. They fire at the first
    /// communication point at or after their time, as in a file.
    pub fn add_live_events(
        &mut self,
        live: &mut LiveRun,
        scenario: Scenario,
    ) -> Result<(), ExecutionError> {
        if self.execution.steps_done() >= live.steps {
            return Err(ExecutionError::Finished(live.stop));
        }
        let added = ScenarioEvents::new(scenario, &self.execution)?;
        live.events.insert(added, self.execution.time())
    }

    /// The current communication point, s.
    pub fn time(&self) -> f64 {
        self.execution.time()
    }
}

/// The system's bindings with the overrides applied: an override replaces the binding of its
/// variable in place, or comes after the system's bindings.
fn merged(system: &[Binding], overrides: &[Binding]) -> Vec<Binding> {
    let mut bindings = system.to_vec();
    for binding in overrides {
        let same = |b: &Binding| b.slave == binding.slave && b.variable.is(&binding.variable);
        match bindings.iter_mut().find(|b| same(b)) {
            Some(existing) => existing.value = binding.value.clone(),
            None => bindings.push(binding.clone()),
        }
    }
    bindings
}
