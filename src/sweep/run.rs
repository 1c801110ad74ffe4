//! Running the scenarios of a sweep on a pool of threads, one loaded system per thread.

use super::{DETECTION_VARIABLES, DetectionMetrics, DetectionSample, MetricSet, Scores};
use super::{Sweep, SweepError};
use crate::experiments::CLOSED_LOOP_VARIABLES;
use closed_loop::{LoopSample, MetricOptions, Metrics, Position, SeaMetrics};
use cosim::Simulation;
use cosim::execution::{self, Binding, Execution, ExecutionError, Probe, ProbeReader};
use cosim::slave::Value;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The sweep's assignments resolved against the loaded system.
#[derive(Debug, Clone)]
struct Resolved {
    fixed: Vec<Binding>,
    /// Per axis, per level.
    levels: Vec<Vec<Vec<Binding>>>,
}

fn resolve(sweep: &Sweep, simulation: &Simulation) -> Result<Resolved, SweepError> {
    let one = |path: &str, value: &Value, context: &str| -> Result<Binding, SweepError> {
        simulation
            .binding(path, value.clone())
            .map_err(|e| sweep.error(format!("{context}: {e}")))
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
#[derive(Debug)]
pub struct Row {
    pub index: usize,
    /// The level of each axis.
    pub levels: Vec<usize>,
    /// The metrics, or why the run failed (with the time).
    pub outcome: Result<Scores, RunError>,
    /// Wall time of the run on its thread, s.
    pub seconds: f64,
}

/// Why one scenario of a sweep has no metrics.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Execution(Box<ExecutionError>),
    #[error("{0}; loading the system anew failed too: {1}")]
    Reload(Box<ExecutionError>, Box<SweepError>),
    #[error("the run has no point after the start")]
    NoPoints,
    #[error("not run: no worker could load the system")]
    NotRun,
}

impl From<ExecutionError> for RunError {
    fn from(error: ExecutionError) -> Self {
        RunError::Execution(Box::new(error))
    }
}

/// Collects the closed-loop samples of a run for [`Metrics::of`] as [`experiments::metrics`]
/// takes them from a recorded series (degrees; from the first point after the start), without
/// keeping a table of rows.
struct LoopObserver {
    /// The probes of [`CLOSED_LOOP_VARIABLES`], in that order, then those of
    /// [`POSITION_VARIABLES`] at sea, then those of [`DETECTION_VARIABLES`] with
    /// [`MetricSet::Detection`].
    reader: ProbeReader,
    row: Vec<f64>,
    samples: Vec<LoopSample>,
    positions: Vec<Position>,
    detection: Vec<DetectionSample>,
    points: usize,
    at_sea: bool,
}

/// The ship's position, for the metrics at sea.
const POSITION_VARIABLES: [&str; 2] = ["ship.north", "ship.east"];

impl execution::Observer for LoopObserver {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        self.points += 1;
        if self.points == 1 {
            // The state before the controller's first sample, which the metrics leave out.
            return Ok(());
        }
        self.reader.read(execution, &mut self.row)?;
        let (closed_loop, rest) = self.row.split_at(CLOSED_LOOP_VARIABLES.len());
        let (position, detection) = rest.split_at(if self.at_sea {
            POSITION_VARIABLES.len()
        } else {
            0
        });
        if let [north, east] = *position {
            self.positions.push(Position { north, east });
        }
        if let [sensor_fault, consistency_sum] = *detection {
            self.detection.push(DetectionSample {
                t: time,
                sensor_fault,
                consistency_sum,
            });
        }
        // The order of CLOSED_LOOP_VARIABLES.
        let [psi, psi_d, r, u, c, delta_c, delta, delta_hat, d] =
            std::array::from_fn(|k| closed_loop[k].to_degrees());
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
struct Worker {
    sweep: Arc<Sweep>,
    resolved: Arc<Resolved>,
    simulation: Simulation,
    probes: Vec<Probe>,
    used: bool,
}

/// The sweep's system with its algorithm, step, stop time and scenario, and the probes of the
/// closed-loop variables.
fn load(sweep: &Sweep) -> Result<(Simulation, Vec<Probe>), SweepError> {
    let execution_error = |source: ExecutionError| SweepError::Execution {
        path: sweep.path.display().to_string(),
        source: Box::new(source),
    };
    let mut simulation = Simulation::load(&sweep.system)
        .and_then(|s| s.step(sweep.step))
        .map_err(execution_error)?
        .stop(sweep.stop);
    if let Some(algorithm) = &sweep.algorithm {
        simulation = simulation.algorithm(algorithm.clone());
    }
    if let Some(path) = &sweep.scenario {
        simulation = simulation.scenario(path).map_err(execution_error)?;
    }
    let mut probes = Vec::new();
    for variable in CLOSED_LOOP_VARIABLES {
        probes.push(simulation.probe(variable).map_err(|e| {
            sweep.error(format!(
                "the sweep scores the closed loop and records {}: {e}",
                CLOSED_LOOP_VARIABLES.join(", ")
            ))
        })?);
    }
    if sweep.metrics.at_sea() {
        for variable in POSITION_VARIABLES {
            probes.push(simulation.probe(variable).map_err(|e| {
                sweep.error(format!(
                    "metrics: sea scores the drift across the course from {}: {e}",
                    POSITION_VARIABLES.join(", ")
                ))
            })?);
        }
    }
    if sweep.metrics == MetricSet::Detection {
        for variable in DETECTION_VARIABLES {
            probes.push(simulation.probe(variable).map_err(|e| {
                sweep.error(format!(
                    "metrics: detection reads the rudder sensor check from {}: {e}",
                    DETECTION_VARIABLES.join(", ")
                ))
            })?);
        }
    }
    Ok((simulation, probes))
}

impl Worker {
    fn new(sweep: Arc<Sweep>, resolved: Arc<Resolved>) -> Result<Self, SweepError> {
        let (simulation, probes) = load(&sweep)?;
        Ok(Worker {
            sweep,
            resolved,
            simulation,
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

    fn run_levels(&mut self, levels: &[usize]) -> Result<Scores, RunError> {
        if self.used {
            if let Err(error) = self.simulation.reset() {
                // An FMU that cannot reset (one that failed fatally, say) is loaded anew.
                let (simulation, _) = load(&self.sweep)
                    .map_err(|l| RunError::Reload(Box::new(error), Box::new(l)))?;
                self.simulation = simulation;
            }
        }
        self.used = true;
        self.simulation.clear_start_values();
        let chosen = levels
            .iter()
            .enumerate()
            .flat_map(|(axis, &level)| &self.resolved.levels[axis][level]);
        for binding in self.resolved.fixed.iter().chain(chosen) {
            self.simulation.set_start_value(binding.clone());
        }
        let points = (self.sweep.stop / self.sweep.step).ceil() as usize + 1;
        let sea = self.sweep.metrics.at_sea();
        let detection = self.sweep.metrics == MetricSet::Detection;
        let mut observer = LoopObserver {
            reader: ProbeReader::new(self.probes.clone()),
            row: vec![0.0; self.probes.len()],
            samples: Vec::with_capacity(points),
            positions: Vec::with_capacity(if sea { points } else { 0 }),
            detection: Vec::with_capacity(if detection { points } else { 0 }),
            points: 0,
            at_sea: sea,
        };
        let run = self.simulation.run(&mut [&mut observer])?;
        if let Some(failure) = run.failure {
            return Err(failure.into());
        }
        // The course change is the set point the controller got at its first sample.
        let course_change_deg = observer
            .samples
            .first()
            .map(|s| s.psi_d)
            .ok_or(RunError::NoPoints)?;
        let options = MetricOptions::default();
        Ok(Scores {
            calm: Metrics::of(&observer.samples, course_change_deg, &options),
            sea: sea.then(|| SeaMetrics::of(&observer.samples, &observer.positions, &options)),
            detection: detection.then(|| DetectionMetrics::of(&observer.detection)),
        })
    }
}

/// One loaded system that runs any scenario of a sweep, by its index, on the calling thread:
/// what a worker of a distributed sweep keeps between its chunks. Its rows are those of
/// [`run`] for the same indices, bit for bit: the same loading, the same reset between
/// scenarios.
pub struct Runner(Worker);

impl Runner {
    /// Loads the sweep's system and resolves its settings against it.
    ///
    /// # Errors
    /// The system, its scenario or a setting of the sweep does not load or fit.
    pub fn new(sweep: Sweep) -> Result<Runner, SweepError> {
        let (simulation, probes) = load(&sweep)?;
        let resolved = Arc::new(resolve(&sweep, &simulation)?);
        Ok(Runner(Worker {
            sweep: Arc::new(sweep),
            resolved,
            simulation,
            probes,
            used: false,
        }))
    }

    /// Runs scenario `index` (below [`Sweep::len`]).
    pub fn run(&mut self, index: usize) -> Row {
        self.0.run(index)
    }

    /// The sweep it runs.
    pub fn sweep(&self) -> &Sweep {
        &self.0.sweep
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
    // Load once here, so that a system, scenario or name error is reported before any thread
    // starts.
    let resolved = {
        let (simulation, _) = load(sweep)?;
        Arc::new(resolve(sweep, &simulation)?)
    };
    let shared = Arc::new(sweep.clone());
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
    let rows: Mutex<Vec<Option<Row>>> = Mutex::new((0..count).map(|_| None).collect());
    let load_failure: Mutex<Option<SweepError>> = Mutex::new(None);
    pool.broadcast(|_| {
        let mut worker = match Worker::new(Arc::clone(&shared), Arc::clone(&resolved)) {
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
                outcome: Err(RunError::NotRun),
                seconds: 0.0,
            })
        })
        .collect())
}
