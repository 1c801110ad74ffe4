//! Fixed-step co-simulation of a system: loading (from an SSP system structure), initialisation
//! with initial values propagated along the connections, stepping with the Jacobi (as libcosim)
//! or Gauss-Seidel algorithm, scenario events, and observers that record the results.
//!
//! Layers, as in libcosim: the [`Execution`] owns the slaves and the connections and advances
//! time as `start + n h` (no drift); the [`Algorithm`] decides the order of transfers and steps;
//! a [`Manipulator`] (the scenario) changes variables at given times; an [`Observer`] sees every
//! communication point. A new observer touches no algorithm code.

use crate::scenario::{Action, Scenario, VariableKind};
use crate::slave::{Fmu, Slave, SlaveError, Value, VariableRef};
use crate::ssp::{self, SystemStructure};
use model_description::{Causality, ValueKind};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Why a system could not be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum ExecutionError {
    #[error(transparent)]
    Slave(#[from] SlaveError),
    #[error("{file}, line {line}: component \"{component}\": {message}")]
    System {
        file: String,
        line: usize,
        component: String,
        message: String,
    },
    #[error("{0}")]
    Invalid(String),
    /// A scenario that cannot be read or does not fit the system (the message names the file).
    #[error("{0}")]
    Scenario(String),
}

/// The co-simulation algorithm.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Algorithm {
    /// All slaves step from the same communication point with the inputs of that point; the
    /// outputs are transferred after all have stepped (libcosim's fixed-step algorithm).
    Jacobi,
    /// Slaves step one after another in this order (indices of slaves); each takes its inputs
    /// from the outputs already computed for the new point where its sources have stepped.
    GaussSeidel(Vec<usize>),
}

/// One connection between two slaves' variables.
#[derive(Debug, Clone)]
struct Link {
    from: (usize, VariableRef),
    to: (usize, VariableRef),
    /// SSP linear transformation: `to = factor * from + offset`.
    factor: f64,
    offset: f64,
}

/// The connections into one slave, prepared for the hot path: for each source slave, the Real
/// variables to read in one `fmi2GetReal`; all of them are then written in one `fmi2SetReal`.
#[derive(Debug, Default)]
struct Inbound {
    groups: Vec<SourceGroup>,
    /// Links of other types (Integer, Boolean, String), moved one by one.
    other: Vec<usize>,
    /// Scratch for the values to write (the links not held by the manipulator).
    set_vrs: Vec<u32>,
    set_values: Vec<f64>,
}

/// The Real connections out of one slave, read in one `fmi2GetReal` by [`Execution::transfer_all`].
#[derive(Debug, Default)]
struct Outbound {
    vrs: Vec<u32>,
    links: Vec<usize>,
    values: Vec<f64>,
}

#[derive(Debug)]
struct SourceGroup {
    source: usize,
    vrs: Vec<u32>,
    links: Vec<usize>,
    values: Vec<f64>,
}

/// Time spent in each slave's FMU calls and in the whole loop, when measured
/// ([`Execution::measure_time`]). Whatever the loop spends outside the FMU calls is the
/// master's own overhead.
///
/// Reading the clock around every call costs time of its own, part of it inside the measured
/// interval and part outside. Both parts are calibrated when measuring starts (timing an empty
/// call many times) and subtracted by [`Timings::fmu`] and [`Timings::master`]; the raw
/// figures stay available.
#[derive(Debug, Clone, Default)]
pub struct Timings {
    /// Per slave (in the system's order): time inside its FMU calls, raw, and the number of
    /// calls.
    pub in_fmu: Vec<Duration>,
    pub calls: Vec<u64>,
    /// The whole of the measured communication steps (manipulator, transfers, steps,
    /// observers), raw.
    pub total: Duration,
    pub steps: u64,
    /// Calibration: what timing one call adds inside and outside the measured interval.
    pub clock_inside: Duration,
    pub clock_outside: Duration,
}

impl Timings {
    fn new(slaves: usize) -> Self {
        Timings {
            in_fmu: vec![Duration::ZERO; slaves],
            calls: vec![0; slaves],
            ..Timings::default()
        }
    }

    /// Measures what [`timed`] costs for a call that does nothing: the quickest of several
    /// batches, since a batch that an interruption slowed would make the subtraction too large.
    fn calibrated(slaves: usize) -> Self {
        const CALLS: u32 = 4_000;
        let mut best: Option<(Duration, Duration)> = None;
        for _ in 0..8 {
            let mut probe = Some(Timings::new(1));
            let started = Instant::now();
            for _ in 0..CALLS {
                timed(&mut probe, 0, || std::hint::black_box(()));
            }
            let elapsed = started.elapsed();
            let inside = probe.expect("set above").in_fmu[0];
            if best.is_none_or(|(i, o)| elapsed < i + o) {
                best = Some((inside, elapsed.saturating_sub(inside)));
            }
        }
        let (inside, outside) = best.expect("eight batches");
        Timings {
            clock_inside: inside / CALLS,
            clock_outside: outside / CALLS,
            ..Timings::new(slaves)
        }
    }

    /// Time inside slave `index`'s FMU calls, the clock's share subtracted.
    pub fn fmu(&self, index: usize) -> Duration {
        self.in_fmu[index].saturating_sub(times(self.clock_inside, self.calls[index]))
    }

    /// The master's own time (outside the FMU calls), the clock's share subtracted.
    pub fn master(&self) -> Duration {
        let calls: u64 = self.calls.iter().sum();
        self.total
            .saturating_sub(self.in_fmu.iter().sum::<Duration>())
            .saturating_sub(times(self.clock_outside, calls))
    }

    /// The whole of the measured steps without the clock's cost.
    pub fn corrected_total(&self) -> Duration {
        self.master()
            + (0..self.in_fmu.len())
                .map(|i| self.fmu(i))
                .sum::<Duration>()
    }
}

fn times(duration: Duration, count: u64) -> Duration {
    Duration::from_secs_f64(duration.as_secs_f64() * count as f64)
}

/// Runs one FMU call, adding its duration to `slave`'s account when timing is on.
fn timed<T>(timings: &mut Option<Timings>, slave: usize, call: impl FnOnce() -> T) -> T {
    match timings {
        None => call(),
        Some(timings) => {
            let started = Instant::now();
            let result = call();
            timings.in_fmu[slave] += started.elapsed();
            timings.calls[slave] += 1;
            result
        }
    }
}

/// A start value bound by the system structure: (slave, variable, value).
pub type Binding = (usize, VariableRef, Value);

/// A variable addressed as `component.variable`.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub slave: usize,
    pub variable: VariableRef,
    pub label: String,
}

/// Sees every communication point (after initialisation and after every step).
pub trait Observer {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError>;
}

/// Changes variables over time (a scenario).
pub trait Manipulator {
    /// Called before the step from `time`; may set any variable of any slave.
    fn manipulate(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError>;
}

/// A loaded system, ready to initialise and step.
pub struct Execution {
    names: Vec<String>,
    slaves: Vec<Slave>,
    // The FMUs own the unpacked archives: they must outlive the slaves (dropped after them).
    _fmus: Vec<Fmu>,
    links: Vec<Link>,
    /// For each slave, its incoming connections, and its outgoing Real ones.
    inbound: Vec<Inbound>,
    outbound: Vec<Outbound>,
    /// Values the manipulator holds on variables, applied after every transfer, in the order
    /// the events came.
    held: Vec<HeldVariable>,
    /// Per link: whether the manipulator holds its target (the connection then writes nothing).
    link_held: Vec<bool>,
    /// Variables no connection writes that an event changed: their values before the first
    /// event, for a bias to add to and a reset to restore.
    unconnected_bases: Vec<(usize, VariableRef, Value)>,
    algorithm: Algorithm,
    start: f64,
    step: f64,
    steps_done: u64,
    stop: Option<f64>,
    /// The step count [`run`] is heading for, so that observers can size their storage.
    planned_steps: Option<u64>,
    /// Per link: the latest value transferred (NaN before the first), for a bias to add to and
    /// to see when initialisation has settled.
    last_transfer: Vec<f64>,
    timings: Option<Timings>,
}

#[derive(Debug, Clone)]
enum Held {
    Override(Value),
    Bias(f64),
}

#[derive(Debug, Clone)]
struct HeldVariable {
    slave: usize,
    variable: VariableRef,
    held: Held,
    /// The connection into the variable (a bias adds to the value it brings).
    link: usize,
}

/// The Real links out of each slave.
fn outbound_of(slaves: usize, links: &[Link]) -> Vec<Outbound> {
    let mut outbound: Vec<Outbound> = (0..slaves).map(|_| Outbound::default()).collect();
    for (index, link) in links.iter().enumerate() {
        if link.from.1.kind == ValueKind::Real {
            let out = &mut outbound[link.from.0];
            out.vrs.push(link.from.1.value_reference);
            out.links.push(index);
            out.values.push(0.0);
        }
    }
    outbound
}

/// Groups the links into per-target, per-source batches.
fn inbound_of(slaves: usize, links: &[Link]) -> Vec<Inbound> {
    let mut inbound: Vec<Inbound> = (0..slaves).map(|_| Inbound::default()).collect();
    for (index, link) in links.iter().enumerate() {
        let target = &mut inbound[link.to.0];
        if link.from.1.kind != ValueKind::Real {
            target.other.push(index);
            continue;
        }
        let source = link.from.0;
        let group = match target.groups.iter().position(|g| g.source == source) {
            Some(g) => &mut target.groups[g],
            None => {
                target.groups.push(SourceGroup {
                    source,
                    vrs: Vec::new(),
                    links: Vec::new(),
                    values: Vec::new(),
                });
                target.groups.last_mut().expect("just pushed")
            }
        };
        group.vrs.push(link.from.1.value_reference);
        group.links.push(index);
        group.values.push(0.0);
    }
    inbound
}

fn value_of(value: &ssp::Value) -> Value {
    match value {
        ssp::Value::Real(v) => Value::Real(*v),
        ssp::Value::Integer(v) => Value::Integer(*v as i32),
        ssp::Value::Boolean(v) => Value::Boolean(*v),
        ssp::Value::String(v) => Value::String(v.clone()),
    }
}

/// A value converted to the variable's type (an SSV `Real` for an Integer variable, say).
fn convert(value: Value, kind: ValueKind) -> Option<Value> {
    Some(match (value, kind) {
        (v, k) if v.kind() == k => v,
        (Value::Integer(i), ValueKind::Real) => Value::Real(f64::from(i)),
        (Value::Real(r), ValueKind::Integer) if r.fract() == 0.0 && r.abs() < 2e9 => {
            Value::Integer(r as i32)
        }
        (Value::Integer(i), ValueKind::Boolean) if i == 0 || i == 1 => Value::Boolean(i == 1),
        (Value::Boolean(b), ValueKind::Integer) => Value::Integer(i32::from(b)),
        _ => return None,
    })
}

impl Execution {
    /// Loads the FMUs of `structure` (validated first), instantiates them under their
    /// component names, and resolves the connections and parameter bindings.
    pub fn from_system(
        structure: &SystemStructure,
        step: f64,
    ) -> Result<(Execution, Vec<Binding>), ExecutionError> {
        structure
            .validate()
            .map_err(|e| ExecutionError::Invalid(e.to_string()))?;
        if !(step.is_finite() && step > 0.0) {
            return Err(ExecutionError::Invalid(format!(
                "the step size must be a positive number of seconds, not {step}"
            )));
        }
        let system = &structure.system;
        let file = structure.ssd_file.display().to_string();
        let mut fmus = Vec::new();
        let mut slaves = Vec::new();
        let mut names = Vec::new();
        for component in &system.components {
            let path =
                structure
                    .component_file(component)
                    .map_err(|message| ExecutionError::System {
                        file: file.clone(),
                        line: component.position.line,
                        component: component.name.clone(),
                        message,
                    })?;
            let fmu = Fmu::load(&path)?;
            slaves.push(fmu.instantiate(&component.name)?);
            names.push(component.name.clone());
            fmus.push(fmu);
        }
        let index_of = |name: &str| names.iter().position(|n| n == name);
        let mut links = Vec::new();
        for connection in &system.connections {
            let flow = system.flow(connection).ok_or_else(|| {
                ExecutionError::Invalid(format!(
                    "{file}, line {}: connection without a direction",
                    connection.position.line
                ))
            })?;
            let (Some(from), Some(to)) = (flow.from.element, flow.to.element) else {
                // Connections to the system's own connectors carry nothing inside the system.
                continue;
            };
            let resolve =
                |element: &str, connector: &str| -> Result<(usize, VariableRef), ExecutionError> {
                    let slave = index_of(element).expect("validated");
                    let variable =
                        slaves[slave]
                            .variable(connector)
                            .map_err(|_| ExecutionError::System {
                                file: file.clone(),
                                line: connection.position.line,
                                component: element.to_string(),
                                message: format!("the FMU has no variable \"{connector}\""),
                            })?;
                    Ok((slave, variable.clone()))
                };
            let from = resolve(from, flow.from.connector)?;
            let to = resolve(to, flow.to.connector)?;
            if from.1.kind != to.1.kind {
                return Err(ExecutionError::System {
                    file: file.clone(),
                    line: connection.position.line,
                    component: names[to.0].clone(),
                    message: format!(
                        "{}.{} is {} but {}.{} is {}",
                        names[from.0], from.1.name, from.1.kind, names[to.0], to.1.name, to.1.kind
                    ),
                });
            }
            let (factor, offset) = connection
                .linear_transformation
                .map_or((1.0, 0.0), |t| (t.factor, t.offset));
            links.push(Link {
                from,
                to,
                factor,
                offset,
            });
        }
        let mut parameters = Vec::new();
        for (index, component) in system.components.iter().enumerate() {
            for bound in system.parameters_for(&component.name) {
                let variable =
                    slaves[index]
                        .variable(&bound.name)
                        .map_err(|_| ExecutionError::System {
                            file: bound.file.display().to_string(),
                            line: bound.position.line,
                            component: component.name.clone(),
                            message: format!("the FMU has no variable \"{}\" to bind", bound.name),
                        })?;
                let value = convert(value_of(bound.value), variable.kind).ok_or_else(|| {
                    ExecutionError::System {
                        file: bound.file.display().to_string(),
                        line: bound.position.line,
                        component: component.name.clone(),
                        message: format!(
                            "the value {:?} does not fit the {} variable \"{}\"",
                            bound.value, variable.kind, variable.name
                        ),
                    }
                })?;
                parameters.push((index, variable.clone(), value));
            }
        }
        let order = crate::schedule::execution_order(&structure.system).components;
        let start = structure.default_experiment.map_or(0.0, |e| e.start_time);
        let stop = structure.default_experiment.and_then(|e| e.stop_time);
        Ok((
            Execution {
                inbound: inbound_of(slaves.len(), &links),
                outbound: outbound_of(slaves.len(), &links),
                link_held: vec![false; links.len()],
                unconnected_bases: Vec::new(),
                last_transfer: vec![f64::NAN; links.len()],
                names,
                slaves,
                _fmus: fmus,
                links,
                held: Vec::new(),
                algorithm: Algorithm::GaussSeidel(order),
                start,
                step,
                steps_done: 0,
                stop,
                planned_steps: None,
                timings: None,
            },
            parameters,
        ))
    }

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
        let (component, variable) = path.split_once('.').ok_or_else(|| {
            ExecutionError::Invalid(format!("\"{path}\" is not of the form component.variable"))
        })?;
        let slave = self.slave_index(component).ok_or_else(|| {
            ExecutionError::Invalid(format!(
                "\"{path}\": no component named \"{component}\" (the system has {})",
                self.names.join(", ")
            ))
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

    /// Holds `variable` at `value` (override) or at its value plus `bias` from now on; `None`
    /// releases it.
    ///
    /// A connection target is held by re-applying the value after every transfer, the bias
    /// added to the value the connection brings. A variable nothing else writes is set once:
    /// its value before the first event is kept, a bias adds to that (it does not grow step by
    /// step), and a release sets it back, as libcosim does.
    fn hold(
        &mut self,
        slave: usize,
        variable: &VariableRef,
        held: Option<Held>,
    ) -> Result<(), ExecutionError> {
        let vr = variable.value_reference;
        let link = self
            .links
            .iter()
            .position(|l| l.to.0 == slave && l.to.1.value_reference == vr);
        let Some(link) = link else {
            let position = self
                .unconnected_bases
                .iter()
                .position(|(s, v, _)| *s == slave && v.value_reference == vr);
            let base = match position {
                Some(p) => self.unconnected_bases[p].2.clone(),
                None => {
                    let base = self.get_variable(slave, variable)?;
                    self.unconnected_bases
                        .push((slave, variable.clone(), base.clone()));
                    base
                }
            };
            let value = match held {
                Some(Held::Override(value)) => value,
                Some(Held::Bias(bias)) => Value::Real(base.as_f64() + bias),
                None => {
                    self.unconnected_bases
                        .retain(|(s, v, _)| !(*s == slave && v.value_reference == vr));
                    base
                }
            };
            return self.set(slave, variable, &value);
        };
        let same = |h: &HeldVariable| h.slave == slave && h.variable.value_reference == vr;
        match held {
            Some(held) => {
                let entry = HeldVariable {
                    slave,
                    variable: variable.clone(),
                    held,
                    link,
                };
                match self.held.iter_mut().find(|h| same(h)) {
                    Some(existing) => *existing = entry,
                    None => self.held.push(entry),
                }
            }
            None => self.held.retain(|h| !same(h)),
        }
        for (index, link) in self.links.iter().enumerate() {
            self.link_held[index] = self.held.iter().any(|h| {
                h.slave == link.to.0 && h.variable.value_reference == link.to.1.value_reference
            });
        }
        // Applied now too, so that the value holds from the event on.
        self.apply_held()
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
        self.held.clear();
        self.unconnected_bases.clear();
        self.link_held.fill(false);
        self.last_transfer.fill(f64::NAN);
        if self.timings.is_some() {
            self.timings = Some(Timings::calibrated(self.slaves.len()));
        }
        Ok(())
    }

    /// Initialisation mode: parameters, then the connections propagated until the inputs no
    /// longer change (at most as many passes as there are slaves, plus one), then exit.
    pub fn initialize(
        &mut self,
        parameters: &[(usize, VariableRef, Value)],
    ) -> Result<(), ExecutionError> {
        let stop = self.stop;
        for slave in &mut self.slaves {
            slave.setup_experiment(self.start, stop)?;
        }
        for (slave, variable, value) in parameters {
            self.slaves[*slave].set(variable, value)?;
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
        self.apply_held()?;
        Ok(())
    }

    /// Moves every connection's value: one read per source slave, one write per target;
    /// true if any target changed.
    fn transfer_all(&mut self) -> Result<bool, ExecutionError> {
        let Execution {
            slaves,
            links,
            inbound,
            outbound,
            link_held,
            last_transfer,
            timings,
            ..
        } = self;
        let mut changed = false;
        for (source, out) in outbound.iter_mut().enumerate() {
            if out.vrs.is_empty() {
                continue;
            }
            let slave = &mut slaves[source];
            timed(timings, source, || {
                slave.get_reals(&out.vrs, &mut out.values)
            })?;
            for (&index, &raw) in out.links.iter().zip(&out.values) {
                let link = &links[index];
                let value = link.factor * raw + link.offset;
                // NaN before the first transfer: the first always counts as a change.
                changed |= last_transfer[index] != value;
                last_transfer[index] = value;
            }
        }
        for (target, into) in inbound.iter_mut().enumerate() {
            into.set_vrs.clear();
            into.set_values.clear();
            for group in &into.groups {
                for &index in &group.links {
                    if !link_held[index] {
                        into.set_vrs.push(links[index].to.1.value_reference);
                        into.set_values.push(last_transfer[index]);
                    }
                }
            }
            if !into.set_vrs.is_empty() {
                let (vrs, values) = (&into.set_vrs, &into.set_values);
                let slave = &mut slaves[target];
                timed(timings, target, || slave.set_reals(vrs, values))?;
            }
        }
        for target in 0..self.slaves.len() {
            for position in 0..self.inbound[target].other.len() {
                let index = self.inbound[target].other[position];
                changed |= self.transfer_other(index)?;
            }
        }
        Ok(changed)
    }

    /// Moves the values of the connections into `target`: one read per source slave and one
    /// write of all Real inputs; true if any value changed.
    fn transfer_into(&mut self, target: usize) -> Result<bool, ExecutionError> {
        let Execution {
            slaves,
            links,
            inbound,
            link_held,
            last_transfer,
            timings,
            ..
        } = self;
        let inbound = &mut inbound[target];
        let mut changed = false;
        inbound.set_vrs.clear();
        inbound.set_values.clear();
        for group in &mut inbound.groups {
            let source = &mut slaves[group.source];
            timed(timings, group.source, || {
                source.get_reals(&group.vrs, &mut group.values)
            })?;
            for (&index, &raw) in group.links.iter().zip(&group.values) {
                let link = &links[index];
                let value = link.factor * raw + link.offset;
                // NaN before the first transfer: the first always counts as a change.
                changed |= last_transfer[index] != value;
                last_transfer[index] = value;
                if !link_held[index] {
                    inbound.set_vrs.push(link.to.1.value_reference);
                    inbound.set_values.push(value);
                }
            }
        }
        if !inbound.set_vrs.is_empty() {
            let (vrs, values) = (&inbound.set_vrs, &inbound.set_values);
            let slave = &mut slaves[target];
            timed(timings, target, || slave.set_reals(vrs, values))?;
        }
        for position in 0..self.inbound[target].other.len() {
            let index = self.inbound[target].other[position];
            changed |= self.transfer_other(index)?;
        }
        Ok(changed)
    }

    /// Moves one connection of a type other than Real.
    fn transfer_other(&mut self, index: usize) -> Result<bool, ExecutionError> {
        let link = &self.links[index];
        let (from, to) = (link.from.0, link.to.0);
        let source = &mut self.slaves[from];
        let value = timed(&mut self.timings, from, || source.get(&link.from.1))?;
        let number = value.as_f64();
        let changed = self.last_transfer[index] != number;
        self.last_transfer[index] = number;
        if !self.link_held[index] {
            let target = &mut self.slaves[to];
            timed(&mut self.timings, to, || target.set(&link.to.1, &value))?;
        }
        Ok(changed)
    }

    /// Re-applies the manipulator's overrides and biases after the connections wrote.
    fn apply_held(&mut self) -> Result<(), ExecutionError> {
        let Execution {
            slaves,
            held,
            last_transfer,
            timings,
            ..
        } = self;
        for entry in held.iter() {
            let slave = &mut slaves[entry.slave];
            let value = match &entry.held {
                Held::Override(value) => value.clone(),
                Held::Bias(bias) => {
                    // Before the first transfer there is no connection value yet.
                    let base = match last_transfer[entry.link] {
                        transferred if !transferred.is_nan() => transferred,
                        _ => timed(timings, entry.slave, || slave.get(&entry.variable))?.as_f64(),
                    };
                    Value::Real(base + bias)
                }
            };
            timed(timings, entry.slave, || slave.set(&entry.variable, &value))?;
        }
        Ok(())
    }

    /// One communication step from the current point.
    pub fn step(
        &mut self,
        manipulator: Option<&mut dyn Manipulator>,
    ) -> Result<(), ExecutionError> {
        let time = self.time();
        if let Some(manipulator) = manipulator {
            manipulator.manipulate(time, self)?;
        }
        // The step handed to the FMUs is the difference of the two points, so that their own
        // `t + h` lands exactly on the next point (libcosim does the same).
        let h = self.time_at(self.steps_done + 1) - time;
        // Taken out for the step so that the order is not copied every step.
        let algorithm = std::mem::replace(&mut self.algorithm, Algorithm::Jacobi);
        let stepped = self.step_with(&algorithm, time, h);
        self.algorithm = algorithm;
        stepped?;
        self.steps_done += 1;
        self.apply_held()?;
        Ok(())
    }

    fn step_with(
        &mut self,
        algorithm: &Algorithm,
        time: f64,
        h: f64,
    ) -> Result<(), ExecutionError> {
        match algorithm {
            Algorithm::Jacobi => {
                self.apply_held()?;
                for index in 0..self.slaves.len() {
                    self.do_step(index, time, h)?;
                }
            }
            Algorithm::GaussSeidel(order) => {
                for &index in order {
                    // Inputs of this slave from its sources, already stepped or not.
                    self.transfer_into(index)?;
                    self.apply_held()?;
                    self.do_step(index, time, h)?;
                }
            }
        }
        self.transfer_all()?;
        Ok(())
    }

    fn do_step(&mut self, index: usize, time: f64, h: f64) -> Result<(), ExecutionError> {
        let slave = &mut self.slaves[index];
        slave.set_time(time);
        Ok(timed(&mut self.timings, index, || slave.do_step(h))?)
    }
}

/// The scenario as a manipulator: events fire at the first communication point at or after
/// their time (within 1e-9 s).
pub struct ScenarioManipulator {
    events: Vec<(f64, usize, VariableRef, Action)>,
    next: usize,
    /// What fired, for the log: (time, description).
    pub fired: Vec<(f64, String)>,
}

impl ScenarioManipulator {
    /// Checks the scenario against the loaded system and resolves its variables.
    pub fn new(mut scenario: Scenario, execution: &Execution) -> Result<Self, ExecutionError> {
        let lookup = |model: &str, variable: &str| -> Option<VariableKind> {
            let slave = execution.slave_index(model)?;
            let v = execution.slaves[slave].variable(variable).ok()?;
            if matches!(v.causality, Causality::Local | Causality::Independent) {
                return None;
            }
            Some(v.kind)
        };
        scenario
            .validate_against(lookup)
            .map_err(|e| ExecutionError::Scenario(e.to_string()))?;
        let mut events = Vec::new();
        for event in &scenario.events {
            let slave = execution.slave_index(&event.model).expect("validated");
            let variable = execution.slaves[slave]
                .variable(&event.variable)
                .expect("validated")
                .clone();
            events.push((event.time, slave, variable, event.action.clone()));
        }
        Ok(ScenarioManipulator {
            events,
            next: 0,
            fired: Vec::new(),
        })
    }
}

impl ScenarioManipulator {
    /// Events already resolved against the system: (time, slave, variable, action), in any
    /// order (sorted here by time; equal times keep their order).
    pub fn from_events(mut events: Vec<(f64, usize, VariableRef, Action)>) -> Self {
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        ScenarioManipulator {
            events,
            next: 0,
            fired: Vec::new(),
        }
    }
}

impl Manipulator for ScenarioManipulator {
    fn manipulate(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        while let Some((at, slave, variable, action)) = self.events.get(self.next).cloned() {
            if at > time + 1e-9 {
                break;
            }
            self.next += 1;
            let description = format!(
                "{}.{} {}",
                execution.names[slave],
                variable.name,
                action.name()
            );
            let held = match action {
                Action::Override(value) => Some(Held::Override(value_of(&value))),
                Action::Bias(bias) => Some(Held::Bias(bias)),
                Action::Reset => None,
            };
            execution.hold(slave, &variable, held)?;
            self.fired.push((time, description));
        }
        Ok(())
    }
}

/// Reads a list of probes: the Real ones of each slave in one `fmi2GetReal`, the others one
/// by one.
pub struct ProbeReader {
    probes: Vec<Probe>,
    batches: Vec<RealBatch>,
}

/// Real variables of one slave read together, and the positions (in the probe list) they go
/// to.
struct RealBatch {
    slave: usize,
    vrs: Vec<u32>,
    positions: Vec<usize>,
    values: Vec<f64>,
}

impl ProbeReader {
    pub fn new(probes: Vec<Probe>) -> Self {
        let mut batches: Vec<RealBatch> = Vec::new();
        for (position, probe) in probes.iter().enumerate() {
            if probe.variable.kind != ValueKind::Real {
                continue;
            }
            let batch = match batches.iter().position(|b| b.slave == probe.slave) {
                Some(b) => &mut batches[b],
                None => {
                    batches.push(RealBatch {
                        slave: probe.slave,
                        vrs: Vec::new(),
                        positions: Vec::new(),
                        values: Vec::new(),
                    });
                    batches.last_mut().expect("just pushed")
                }
            };
            batch.vrs.push(probe.variable.value_reference);
            batch.positions.push(position);
            batch.values.push(0.0);
        }
        ProbeReader { probes, batches }
    }

    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }

    /// The value of probe `k` into `row[k]` (Booleans as 0/1).
    pub fn read(
        &mut self,
        execution: &mut Execution,
        row: &mut [f64],
    ) -> Result<(), ExecutionError> {
        for batch in &mut self.batches {
            execution.get_reals(batch.slave, &batch.vrs, &mut batch.values)?;
            for (&position, &value) in batch.positions.iter().zip(&batch.values) {
                row[position] = value;
            }
        }
        for (position, probe) in self.probes.iter().enumerate() {
            if probe.variable.kind != ValueKind::Real {
                row[position] = execution.get(probe)?.as_f64();
            }
        }
        Ok(())
    }
}

/// Records chosen variables at every communication point, in memory (one flat table, no
/// allocation per point), written as fmpy's CSV.
pub struct Recorder {
    reader: ProbeReader,
    names: Vec<String>,
    /// Row after row, `names.len()` values each.
    values: Vec<f64>,
}

impl Recorder {
    pub fn new(probes: Vec<Probe>) -> Self {
        let mut names = vec!["time".to_string()];
        names.extend(probes.iter().map(|p| p.label.clone()));
        Recorder {
            reader: ProbeReader::new(probes),
            names,
            values: Vec::new(),
        }
    }

    /// The number of points recorded.
    pub fn len(&self) -> usize {
        self.values.len() / self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The rows recorded so far.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.names.len())
    }

    /// The recording as a time series.
    pub fn series(&self) -> crate::timeseries::TimeSeries {
        let mut series = crate::timeseries::TimeSeries::new(self.names.clone());
        series.rows = self.rows().map(<[f64]>::to_vec).collect();
        series
    }

    /// Writes the recording as fmpy's CSV.
    pub fn write(&self, path: &std::path::Path) -> Result<(), crate::timeseries::ResultsError> {
        crate::timeseries::write_rows(path, &self.names, self.rows())
    }
}

impl Observer for Recorder {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        let width = self.names.len();
        if self.values.capacity() - self.values.len() < width {
            // Room for the whole run at once, instead of doubling (and copying) as it grows.
            let remaining = execution.remaining_steps().unwrap_or(0).saturating_add(1);
            let points = remaining.clamp(1, 1 << 22) as usize;
            self.values.reserve(points * width);
        }
        let start = self.values.len();
        self.values.resize(start + width, f64::NAN);
        self.values[start] = time;
        let read = self.reader.read(execution, &mut self.values[start + 1..]);
        if read.is_err() {
            // A point that could not be read completely is not recorded.
            self.values.truncate(start);
        }
        read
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
    let steps = ((stop - execution.start_time()) / execution.step_size() - 1e-9)
        .ceil()
        .max(0.0) as u64;
    execution.planned_steps = Some(execution.steps_done() + steps);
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
