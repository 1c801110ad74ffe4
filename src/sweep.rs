//! Parameter sweeps of the closed loop: a grid of scenarios (fault factors and onset times,
//! compensator settings, course changes, any parameter of any component) run in parallel on a
//! pool of threads, each scenario scored with the closed-loop metrics, into one CSV and a heat
//! map of a chosen metric.
//!
//! The grid is written in a sweep file (YAML or JSON):
//!
//! ```yaml
//! system: ../experiments/b6-1/SystemStructure.ssd   # relative to this file
//! stop: 300                                         # s
//! step: 0.1                                         # s (default 0.1)
//! algorithm: gauss-seidel                           # or jacobi (default gauss-seidel)
//! scenario: ../experiments/b6-1/scenario.json       # optional, applied to every run
//! set: {gear.t1: 20, gear.t2: 80}                   # optional, for every run
//! axes:
//!   - {name: f1, parameter: gear.f1, values: [0.2, 0.5, 1.0]}
//!   - {name: course (deg), parameter: rcs.psi_d, unit: deg, values: [10, 30]}
//!   - name: compensator
//!     levels:
//!       - {label: "off", set: {rcs.compensator_on: false}}
//!       - {label: C1, set: {rcs.compensator_on: true, rcs.compensator: 1}}
//! heatmap: {x: f1, y: compensator, metric: overshoot_deg, reduce: mean}
//! ```
//!
//! Values are SI unless an axis says `unit: deg` (then they are degrees, converted to rad).
//! Every scenario is the product of one level of each axis; they are numbered with the last
//! axis varying fastest.
//!
//! Each worker thread loads the system once and runs its scenarios one after another on it,
//! resetting the FMUs (`fmi2Reset`) in between: loading (unzipping, `dlopen`) would otherwise
//! cost more than a 300 s run. A run gives the same numbers on any thread and in any order.

use crate::execution::{
    self, Algorithm, Binding, Execution, ExecutionError, Probe, ProbeReader, ScenarioManipulator,
};
use crate::experiments::CLOSED_LOOP_VARIABLES;
use crate::scenario::Scenario;
use crate::slave::Value;
use crate::ssp::SystemStructure;
use closed_loop::{LoopSample, MetricOptions, Metrics};
use model_description::{Causality, ValueKind};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Why a sweep could not be read or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Syntax { path: String, message: String },
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
    #[error("{path}: {source}")]
    Execution {
        path: String,
        source: ExecutionError,
    },
    #[error("cannot start {threads} worker threads: {message}")]
    Pool { threads: usize, message: String },
    #[error("{path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
}

/// A value as the sweep file writes it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    Boolean(bool),
    Integer(i64),
    Real(f64),
    Text(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    system: PathBuf,
    stop: f64,
    step: Option<f64>,
    algorithm: Option<String>,
    scenario: Option<PathBuf>,
    #[serde(default)]
    set: BTreeMap<String, Scalar>,
    axes: Vec<RawAxis>,
    heatmap: Option<RawHeatMap>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    name: String,
    parameter: Option<String>,
    unit: Option<String>,
    values: Option<Vec<f64>>,
    levels: Option<Vec<RawLevel>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLevel {
    label: String,
    set: BTreeMap<String, Scalar>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeatMap {
    x: String,
    y: String,
    metric: Option<String>,
    reduce: Option<String>,
}

/// One level of an axis: its label in the CSV and the variables it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub label: String,
    /// (component.variable, value) in SI.
    pub set: Vec<(String, Scalar)>,
}

/// One swept quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub levels: Vec<Level>,
}

/// How the cells of a heat map combine the scenarios that differ in the other axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduce {
    Mean,
    Max,
    Min,
}

/// What to draw: `metric` over the levels of axes `x` and `y`.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMapSpec {
    pub x: String,
    pub y: String,
    pub metric: String,
    pub reduce: Reduce,
}

/// A sweep file, read and checked on its own (names are checked against the system by
/// [`run`]).
#[derive(Debug, Clone)]
pub struct Sweep {
    pub path: PathBuf,
    pub system: PathBuf,
    pub stop: f64,
    pub step: f64,
    pub algorithm: Option<Algorithm>,
    pub scenario: Option<PathBuf>,
    fixed: Vec<(String, Scalar)>,
    pub axes: Vec<Axis>,
    pub heat_map: Option<HeatMapSpec>,
}

/// Reads one metric of a run as a number (NaN where it has none).
pub type MetricOf = fn(&Metrics) -> f64;

/// The metrics written for every scenario: (CSV column, value).
pub const METRICS: [(&str, MetricOf); 12] = [
    ("overshoot_deg", |m| m.overshoot_deg),
    ("t90_s", |m| m.t90_s.unwrap_or(f64::NAN)),
    ("steady_error_deg", |m| m.steady_error_deg),
    ("heading_iae_deg_s", |m| m.heading_iae_deg_s),
    ("command_total_variation_deg", |m| {
        m.command_total_variation_deg
    }),
    ("command_reversals", |m| m.command_reversals as f64),
    ("shortest_reversal_interval_s", |m| {
        m.shortest_reversal_interval_s.unwrap_or(f64::NAN)
    }),
    ("autopilot_total_variation_deg", |m| {
        m.autopilot_total_variation_deg
    }),
    ("max_abs_c_deg", |m| m.max_abs_c_deg),
    ("rms_c_deg", |m| m.rms_c_deg),
    ("rms_residual_deg", |m| m.rms_residual_deg),
    ("steady_mean_error_deg", |m| m.steady_mean_error_deg),
];

fn metric_index(name: &str) -> Option<usize> {
    METRICS.iter().position(|(n, _)| *n == name)
}

fn scalar_text(value: &Scalar) -> String {
    match value {
        Scalar::Boolean(b) => b.to_string(),
        Scalar::Integer(i) => i.to_string(),
        Scalar::Real(r) => r.to_string(),
        Scalar::Text(t) => t.clone(),
    }
}

impl Sweep {
    /// Reads a sweep file (`.yaml`, `.yml` or `.json`).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Sweep, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Sweep::parse(&text, path)
    }

    /// Parses sweep text; `path` names it in messages, decides the format by its extension
    /// and anchors the relative paths inside.
    pub fn parse(text: &str, path: &Path) -> Result<Sweep, SweepError> {
        let name = path.display().to_string();
        let syntax = |message: String| SweepError::Syntax {
            path: name.clone(),
            message,
        };
        let invalid = |message: String| SweepError::Invalid {
            path: name.clone(),
            message,
        };
        let raw: RawSweep = match path.extension().and_then(|e| e.to_str()) {
            Some("json") => serde_json::from_str(text)
                .map_err(|e| syntax(format!("line {}, column {}: {e}", e.line(), e.column())))?,
            Some("yaml" | "yml") => {
                serde_yaml_ng::from_str(text).map_err(|e| syntax(e.to_string()))?
            }
            _ => {
                return Err(invalid(
                    "a sweep file must end in .yaml, .yml or .json".into(),
                ));
            }
        };
        let base = path.parent().unwrap_or(Path::new("."));
        if !(raw.stop.is_finite() && raw.stop > 0.0) {
            return Err(invalid(format!(
                "stop must be a positive number of seconds, not {}",
                raw.stop
            )));
        }
        let step = raw.step.unwrap_or(0.1);
        if !(step.is_finite() && step > 0.0 && step <= raw.stop) {
            return Err(invalid(format!(
                "step must be a positive number of seconds no longer than stop, not {step}"
            )));
        }
        if raw.stop / step > 1e9 {
            return Err(invalid(format!(
                "stop / step = {:e} communication steps per scenario is too many",
                raw.stop / step
            )));
        }
        let algorithm = match raw.algorithm.as_deref() {
            None | Some("gauss-seidel") => None,
            Some("jacobi") => Some(Algorithm::Jacobi),
            Some(other) => {
                return Err(invalid(format!(
                    "algorithm \"{other}\": expected jacobi or gauss-seidel"
                )));
            }
        };
        if raw.axes.is_empty() {
            return Err(invalid("axes: at least one axis is needed".into()));
        }
        let mut axes = Vec::new();
        for raw_axis in raw.axes {
            let axis_error =
                |message: String| invalid(format!("axis \"{}\": {message}", raw_axis.name));
            if raw_axis.name.trim().is_empty() {
                return Err(invalid("an axis has an empty name".into()));
            }
            if axes.iter().any(|a: &Axis| a.name == raw_axis.name) {
                return Err(axis_error("two axes have this name".into()));
            }
            let levels = match (&raw_axis.parameter, &raw_axis.values, &raw_axis.levels) {
                (Some(parameter), Some(values), None) => {
                    let factor = match raw_axis.unit.as_deref() {
                        None => 1.0,
                        Some("deg") => std::f64::consts::PI / 180.0,
                        Some(other) => {
                            return Err(axis_error(format!(
                                "unit \"{other}\": values are SI, or deg (converted to rad)"
                            )));
                        }
                    };
                    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
                        return Err(axis_error(format!("the value {bad} is not finite")));
                    }
                    values
                        .iter()
                        .map(|&v| Level {
                            label: v.to_string(),
                            set: vec![(parameter.clone(), Scalar::Real(v * factor))],
                        })
                        .collect::<Vec<_>>()
                }
                (None, None, Some(levels)) => {
                    if raw_axis.unit.is_some() {
                        return Err(axis_error(
                            "unit applies to a parameter axis, not to levels".into(),
                        ));
                    }
                    levels
                        .iter()
                        .map(|l| Level {
                            label: l.label.clone(),
                            set: l.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
                        })
                        .collect()
                }
                _ => {
                    return Err(axis_error(
                        "give either `parameter` with `values`, or `levels`".into(),
                    ));
                }
            };
            if levels.is_empty() {
                return Err(axis_error("no values".into()));
            }
            axes.push(Axis {
                name: raw_axis.name,
                levels,
            });
        }
        let count = axes
            .iter()
            .try_fold(1_usize, |n, a| n.checked_mul(a.levels.len()));
        match count {
            Some(n) if n <= 10_000_000 => {}
            _ => {
                return Err(invalid(
                    "the grid has more than 10 million scenarios".into(),
                ));
            }
        }
        let heat_map = match raw.heatmap {
            None => None,
            Some(h) => {
                for axis in [&h.x, &h.y] {
                    if !axes.iter().any(|a| &a.name == axis) {
                        return Err(invalid(format!(
                            "heatmap: no axis named \"{axis}\" (the axes are {})",
                            axis_names(&axes)
                        )));
                    }
                }
                if h.x == h.y {
                    return Err(invalid("heatmap: x and y must be different axes".into()));
                }
                let metric = h
                    .metric
                    .unwrap_or_else(|| "command_total_variation_deg".into());
                if metric_index(&metric).is_none() {
                    return Err(invalid(format!(
                        "heatmap: no metric \"{metric}\" (the metrics are {})",
                        METRICS.map(|(n, _)| n).join(", ")
                    )));
                }
                let reduce = match h.reduce.as_deref() {
                    None | Some("mean") => Reduce::Mean,
                    Some("max") => Reduce::Max,
                    Some("min") => Reduce::Min,
                    Some(other) => {
                        return Err(invalid(format!(
                            "heatmap: reduce \"{other}\": expected mean, max or min"
                        )));
                    }
                };
                Some(HeatMapSpec {
                    x: h.x,
                    y: h.y,
                    metric,
                    reduce,
                })
            }
        };
        Ok(Sweep {
            path: path.to_path_buf(),
            system: base.join(raw.system),
            stop: raw.stop,
            step,
            algorithm,
            scenario: raw.scenario.map(|s| base.join(s)),
            fixed: raw.set.into_iter().collect(),
            axes,
            heat_map,
        })
    }

    /// The number of scenarios of the grid.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.levels.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The level of each axis in scenario `index` (the last axis varies fastest).
    pub fn levels_of(&self, mut index: usize) -> Vec<usize> {
        let mut levels = vec![0; self.axes.len()];
        for (slot, axis) in levels.iter_mut().zip(&self.axes).rev() {
            *slot = index % axis.levels.len();
            index /= axis.levels.len();
        }
        levels
    }

    fn error(&self, message: String) -> SweepError {
        SweepError::Invalid {
            path: self.path.display().to_string(),
            message,
        }
    }
}

fn axis_names(axes: &[Axis]) -> String {
    axes.iter()
        .map(|a| format!("\"{}\"", a.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A value converted to the kind of its variable.
fn value_for(value: &Scalar, kind: ValueKind) -> Option<Value> {
    Some(match (value, kind) {
        (Scalar::Real(r), ValueKind::Real) => Value::Real(*r),
        (Scalar::Integer(i), ValueKind::Real) => Value::Real(*i as f64),
        (Scalar::Integer(i), ValueKind::Integer) => Value::Integer(i32::try_from(*i).ok()?),
        (Scalar::Real(r), ValueKind::Integer) if r.fract() == 0.0 && r.abs() < 2e9 => {
            Value::Integer(*r as i32)
        }
        (Scalar::Boolean(b), ValueKind::Boolean) => Value::Boolean(*b),
        (Scalar::Integer(i @ (0 | 1)), ValueKind::Boolean) => Value::Boolean(*i == 1),
        (Scalar::Text(t), ValueKind::String) => Value::String(t.clone()),
        _ => return None,
    })
}

/// The sweep's assignments resolved against the loaded system.
#[derive(Debug, Clone)]
struct Resolved {
    fixed: Vec<Binding>,
    /// Per axis, per level.
    levels: Vec<Vec<Vec<Binding>>>,
}

fn resolve(sweep: &Sweep, execution: &Execution) -> Result<Resolved, SweepError> {
    let one = |path: &str, value: &Scalar, context: &str| -> Result<Binding, SweepError> {
        let fail = |message: String| sweep.error(format!("{context}: {message}"));
        let (component, name) = path
            .split_once('.')
            .ok_or_else(|| fail(format!("\"{path}\" is not of the form component.variable")))?;
        let probe = execution
            .probe(path)
            .map_err(|e| fail(format!("\"{component}\": {e}")))?;
        let variable = probe.variable;
        if !matches!(variable.causality, Causality::Parameter | Causality::Input) {
            return Err(fail(format!(
                "{component}.{name} is {:?}, not a parameter or an input",
                variable.causality
            )));
        }
        let value = value_for(value, variable.kind).ok_or_else(|| {
            fail(format!(
                "{} does not fit the {} variable {component}.{name}",
                scalar_text(value),
                variable.kind
            ))
        })?;
        Ok((probe.slave, variable, value))
    };
    let fixed = sweep
        .fixed
        .iter()
        .map(|(path, value)| one(path, value, "set"))
        .collect::<Result<Vec<_>, _>>()?;
    let mut levels = Vec::new();
    for axis in &sweep.axes {
        let mut of_axis = Vec::new();
        for level in &axis.levels {
            let context = format!("axis \"{}\", level {}", axis.name, level.label);
            of_axis.push(
                level
                    .set
                    .iter()
                    .map(|(path, value)| one(path, value, &context))
                    .collect::<Result<Vec<_>, _>>()?,
            );
        }
        levels.push(of_axis);
    }
    Ok(Resolved { fixed, levels })
}

/// The outcome of one scenario.
#[derive(Debug, Clone)]
pub struct Row {
    pub index: usize,
    /// The level of each axis.
    pub levels: Vec<usize>,
    /// The metrics, or why the run failed (with the time).
    pub outcome: Result<Metrics, String>,
    /// Wall time of the run on its thread, s.
    pub seconds: f64,
}

/// Collects the closed-loop samples of a run for [`Metrics::of`] as [`experiments::metrics`]
/// takes them from a recorded series (degrees; from the first point after the start), without
/// keeping a table of rows.
struct LoopObserver {
    /// The probes of [`CLOSED_LOOP_VARIABLES`], in that order.
    reader: ProbeReader,
    samples: Vec<LoopSample>,
    points: usize,
}

impl execution::Observer for LoopObserver {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        self.points += 1;
        if self.points == 1 {
            // The state before the controller's first sample, which the metrics leave out.
            return Ok(());
        }
        let mut row = [0.0; CLOSED_LOOP_VARIABLES.len()];
        self.reader.read(execution, &mut row)?;
        // The order of CLOSED_LOOP_VARIABLES.
        let [psi, psi_d, r, u, c, delta_c, delta, delta_hat, d] = row.map(f64::to_degrees);
        self.samples.push(LoopSample {
            t: time,
            psi,
            psi_d,
            psi_ref: f64::NAN,
            u,
            c,
            delta_c,
            delta,
            delta_hat,
            d,
            r,
        });
        Ok(())
    }
}

/// A loaded system that runs scenarios one after another.
struct Worker<'a> {
    sweep: &'a Sweep,
    resolved: &'a Resolved,
    scenario: Option<Scenario>,
    execution: Execution,
    base: Vec<Binding>,
    probes: Vec<Probe>,
    used: bool,
}

fn load(sweep: &Sweep) -> Result<(Execution, Vec<Binding>, Vec<Probe>), SweepError> {
    let system = sweep.system.display().to_string();
    let execution_error = |source: ExecutionError| SweepError::Execution {
        path: sweep.path.display().to_string(),
        source,
    };
    let structure = SystemStructure::from_path(&sweep.system).map_err(|e| SweepError::Invalid {
        path: sweep.path.display().to_string(),
        message: format!("system {system}: {e}"),
    })?;
    let (mut execution, base) =
        Execution::from_system(&structure, sweep.step).map_err(execution_error)?;
    if let Some(algorithm) = &sweep.algorithm {
        execution.set_algorithm(algorithm.clone());
    }
    let mut probes = Vec::new();
    for variable in CLOSED_LOOP_VARIABLES {
        probes.push(execution.probe(variable).map_err(|e| {
            sweep.error(format!(
                "the sweep scores the closed loop and records {}: {e}",
                CLOSED_LOOP_VARIABLES.join(", ")
            ))
        })?);
    }
    Ok((execution, base, probes))
}

impl<'a> Worker<'a> {
    fn new(
        sweep: &'a Sweep,
        resolved: &'a Resolved,
        scenario: Option<Scenario>,
    ) -> Result<Self, SweepError> {
        let (execution, base, probes) = load(sweep)?;
        Ok(Worker {
            sweep,
            resolved,
            scenario,
            execution,
            base,
            probes,
            used: false,
        })
    }

    fn run(&mut self, index: usize) -> Row {
        let started = Instant::now();
        let levels = self.sweep.levels_of(index);
        let outcome = self.run_levels(&levels);
        Row {
            index,
            levels,
            outcome,
            seconds: started.elapsed().as_secs_f64(),
        }
    }

    fn run_levels(&mut self, levels: &[usize]) -> Result<Metrics, String> {
        if self.used {
            if let Err(e) = self.execution.reset() {
                // An FMU that cannot reset (one that failed fatally, say) is loaded anew.
                let (execution, _, _) = load(self.sweep).map_err(|l| format!("{e}; {l}"))?;
                self.execution = execution;
            }
        }
        self.used = true;
        let mut parameters = self.base.clone();
        let chosen = levels
            .iter()
            .enumerate()
            .flat_map(|(axis, &level)| &self.resolved.levels[axis][level]);
        for (slave, variable, value) in self.resolved.fixed.iter().chain(chosen) {
            let same = |b: &Binding| {
                b.0 == *slave
                    && b.1.value_reference == variable.value_reference
                    && b.1.kind == variable.kind
            };
            match parameters.iter_mut().find(|b| same(b)) {
                Some(existing) => existing.2 = value.clone(),
                None => parameters.push((*slave, variable.clone(), value.clone())),
            }
        }
        let execution = &mut self.execution;
        execution.set_stop_time(Some(self.sweep.stop));
        execution
            .initialize(&parameters)
            .map_err(|e| e.to_string())?;
        let mut manipulator = match &self.scenario {
            Some(scenario) => Some(
                ScenarioManipulator::new(scenario.clone(), execution).map_err(|e| e.to_string())?,
            ),
            None => None,
        };
        let points = (self.sweep.stop / self.sweep.step).ceil() as usize + 1;
        let mut observer = LoopObserver {
            reader: ProbeReader::new(self.probes.clone()),
            samples: Vec::with_capacity(points),
            points: 0,
        };
        let outcome = execution::run(
            execution,
            self.sweep.stop,
            manipulator
                .as_mut()
                .map(|m| m as &mut dyn execution::Manipulator),
            &mut [&mut observer],
            |_| {},
        );
        if let Some(failure) = outcome.failure {
            return Err(failure.to_string());
        }
        // The course change is the set point the controller got at its first sample.
        let course_change_deg = observer
            .samples
            .first()
            .map(|s| s.psi_d)
            .ok_or("the run has no point after the start")?;
        Ok(Metrics::of(
            &observer.samples,
            course_change_deg,
            &MetricOptions::default(),
        ))
    }
}

/// Runs every scenario of `sweep` on `threads` threads; `progress` is called with the number
/// of finished scenarios. The rows come back in scenario order; a scenario that fails has its
/// error in its row and does not stop the others.
pub fn run(
    sweep: &Sweep,
    threads: usize,
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<Row>, SweepError> {
    // Load once here, so that a system or name error is reported before any thread starts.
    let scenario = match &sweep.scenario {
        Some(path) => Some(Scenario::from_path(path).map_err(|e| SweepError::Invalid {
            path: sweep.path.display().to_string(),
            message: e.to_string(),
        })?),
        None => None,
    };
    let resolved = {
        let (execution, _, _) = load(sweep)?;
        if let Some(scenario) = &scenario {
            ScenarioManipulator::new(scenario.clone(), &execution).map_err(|source| {
                SweepError::Execution {
                    path: sweep.path.display().to_string(),
                    source,
                }
            })?;
        }
        resolve(sweep, &execution)?
    };
    let threads = threads.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|e| SweepError::Pool {
            threads,
            message: e.to_string(),
        })?;
    let count = sweep.len();
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<Row>>> = Mutex::new(vec![None; count]);
    let load_failure: Mutex<Option<SweepError>> = Mutex::new(None);
    pool.broadcast(|_| {
        let mut worker = match Worker::new(sweep, &resolved, scenario.clone()) {
            Ok(worker) => worker,
            Err(error) => {
                *load_failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(error);
                return;
            }
        };
        loop {
            let index = next.fetch_add(1, Ordering::Relaxed);
            if index >= count {
                break;
            }
            let row = worker.run(index);
            rows.lock().unwrap_or_else(|p| p.into_inner())[index] = Some(row);
            progress(finished.fetch_add(1, Ordering::Relaxed) + 1);
        }
    });
    let rows = rows.into_inner().unwrap_or_else(|p| p.into_inner());
    if rows.iter().any(Option::is_none) {
        if let Some(error) = load_failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(error);
        }
    }
    // Scenarios no thread could take (every worker failed to load) are reported as failed.
    Ok(rows
        .into_iter()
        .enumerate()
        .map(|(index, row)| {
            row.unwrap_or_else(|| Row {
                index,
                levels: sweep.levels_of(index),
                outcome: Err("not run: no worker could load the system".into()),
                seconds: 0.0,
            })
        })
        .collect())
}

/// The rows as CSV: index, one column per axis (its level's label), the metrics, the run's
/// wall time and its error (empty when it ran through).
pub fn write_csv(sweep: &Sweep, rows: &[Row], path: &Path) -> Result<(), SweepError> {
    let io = |source| SweepError::Write {
        path: path.display().to_string(),
        source,
    };
    let mut writer = csv::Writer::from_path(path).map_err(|e| io(std::io::Error::other(e)))?;
    let mut header = vec!["scenario".to_string()];
    header.extend(sweep.axes.iter().map(|a| a.name.clone()));
    header.extend(METRICS.iter().map(|(n, _)| n.to_string()));
    header.push("run_seconds".into());
    header.push("error".into());
    writer
        .write_record(&header)
        .map_err(|e| io(std::io::Error::other(e)))?;
    for row in rows {
        let mut record = vec![row.index.to_string()];
        for (axis, &level) in sweep.axes.iter().zip(&row.levels) {
            record.push(axis.levels[level].label.clone());
        }
        match &row.outcome {
            Ok(metrics) => {
                record.extend(METRICS.iter().map(|(_, f)| f(metrics).to_string()));
                record.push(format!("{:.6}", row.seconds));
                record.push(String::new());
            }
            Err(error) => {
                record.extend(METRICS.iter().map(|_| String::new()));
                record.push(format!("{:.6}", row.seconds));
                record.push(error.clone());
            }
        }
        writer
            .write_record(&record)
            .map_err(|e| io(std::io::Error::other(e)))?;
    }
    writer.flush().map_err(io)
}

/// The grid of a heat map: `values[y level][x level]`, the chosen metric reduced over the
/// other axes (failed scenarios left out; a cell with none is NaN).
pub fn heat_map_values(sweep: &Sweep, spec: &HeatMapSpec, rows: &[Row]) -> Vec<Vec<f64>> {
    let position = |name: &str| sweep.axes.iter().position(|a| a.name == name);
    let (Some(x), Some(y), Some(metric)) = (
        position(&spec.x),
        position(&spec.y),
        metric_index(&spec.metric),
    ) else {
        return Vec::new();
    };
    let (columns, lines) = (sweep.axes[x].levels.len(), sweep.axes[y].levels.len());
    let mut cells: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); columns]; lines];
    for row in rows {
        if let Ok(metrics) = &row.outcome {
            let value = (METRICS[metric].1)(metrics);
            if value.is_finite() {
                cells[row.levels[y]][row.levels[x]].push(value);
            }
        }
    }
    cells
        .into_iter()
        .map(|line| {
            line.into_iter()
                .map(|values| {
                    if values.is_empty() {
                        return f64::NAN;
                    }
                    match spec.reduce {
                        Reduce::Mean => values.iter().sum::<f64>() / values.len() as f64,
                        Reduce::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        Reduce::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
                    }
                })
                .collect()
        })
        .collect()
}

/// Draws the heat map of `spec` (PNG or SVG by the extension).
pub fn draw_heat_map(
    sweep: &Sweep,
    spec: &HeatMapSpec,
    rows: &[Row],
    path: &Path,
) -> Result<(), crate::plot::PlotError> {
    let position = |name: &str| sweep.axes.iter().position(|a| a.name == name);
    let labels = |axis: Option<usize>| -> Vec<String> {
        axis.map(|a| {
            sweep.axes[a]
                .levels
                .iter()
                .map(|l| l.label.clone())
                .collect()
        })
        .unwrap_or_default()
    };
    let (x_levels, y_levels) = (labels(position(&spec.x)), labels(position(&spec.y)));
    let values = heat_map_values(sweep, spec, rows);
    let others: Vec<&str> = sweep
        .axes
        .iter()
        .map(|a| a.name.as_str())
        .filter(|n| *n != spec.x && *n != spec.y)
        .collect();
    let reduce = match spec.reduce {
        Reduce::Mean => "mean",
        Reduce::Max => "max",
        Reduce::Min => "min",
    };
    let title = if others.is_empty() {
        spec.metric.clone()
    } else {
        format!("{} ({reduce} over {})", spec.metric, others.join(", "))
    };
    crate::plot::heat_map(
        path,
        &crate::plot::HeatMap {
            title: &title,
            x_label: &spec.x,
            y_label: &spec.y,
            x_levels: &x_levels,
            y_levels: &y_levels,
            values: &values,
            metric: &spec.metric,
        },
    )
}
