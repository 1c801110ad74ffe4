//! Sweeps: the grid of a sweep file or dict, run locally on the Rust thread pool, or by index
//! on a runner that keeps its loaded system (a Dask worker's).

use crate::engine::Engine;
use crate::errors::{Failure, Kind, chain};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ship_cosim::sweep::{self, Row, Runner, Sweep};
use std::path::PathBuf;

fn sweep_failure(error: &dyn std::error::Error) -> Failure {
    Failure::new(Kind::Sweep, chain(error))
}

/// The rows of a sweep as columns, named and ordered as `ship-cosim sweep` writes its CSV:
/// `scenario`, one column per axis (the level's label), the metrics, `run_seconds` (rounded
/// to the microsecond, as the CSV has it) and `error` (empty when the scenario ran through).
/// A metric the run has none of is NaN, as the CSV's `NaN` or empty cell reads.
fn table<'py>(py: Python<'py>, sweep: &Sweep, rows: &[Row]) -> PyResult<Bound<'py, PyDict>> {
    let metrics = sweep.metrics.names();
    let columns = PyList::empty(py);
    columns.append("scenario")?;
    for axis in &sweep.axes {
        columns.append(&axis.name)?;
    }
    for name in &metrics {
        columns.append(*name)?;
    }
    columns.append("run_seconds")?;
    columns.append("error")?;
    let data = PyDict::new(py);
    data.set_item(
        "scenario",
        rows.iter().map(|row| row.index).collect::<Vec<_>>(),
    )?;
    for (k, axis) in sweep.axes.iter().enumerate() {
        let labels: Vec<&str> = rows
            .iter()
            .map(|row| axis.levels[row.levels[k]].label.as_str())
            .collect();
        data.set_item(&axis.name, labels)?;
    }
    for name in &metrics {
        let values: Vec<f64> = rows
            .iter()
            .map(|row| match &row.outcome {
                Ok(scores) => scores.value(name).unwrap_or(f64::NAN),
                Err(_) => f64::NAN,
            })
            .collect();
        data.set_item(*name, values)?;
    }
    let seconds: Vec<f64> = rows
        .iter()
        .map(|row| format!("{:.6}", row.seconds).parse().unwrap_or(f64::NAN))
        .collect();
    data.set_item("run_seconds", seconds)?;
    let errors: Vec<String> = rows
        .iter()
        .map(|row| match &row.outcome {
            Ok(_) => String::new(),
            Err(error) => error.to_string(),
        })
        .collect();
    data.set_item("error", errors)?;
    let result = PyDict::new(py);
    result.set_item("columns", columns)?;
    result.set_item("data", data)?;
    Ok(result)
}

/// A sweep's grid, read and checked: the system, the run settings, the axes and the metrics.
#[pyclass(module = "shipcosim._shipcosim", frozen)]
#[derive(Clone)]
pub struct SweepGrid {
    sweep: Sweep,
}

#[pymethods]
impl SweepGrid {
    /// Reads a sweep file (YAML or JSON); its paths are relative to the file.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<SweepGrid> {
        let sweep = Sweep::from_path(&path).map_err(|e| PyErr::from(sweep_failure(&e)))?;
        Ok(SweepGrid { sweep })
    }

    /// Reads a sweep from its text (YAML, or JSON, which is YAML too), as if it were the file
    /// `path`: its paths are relative to `path`'s folder, and messages name `path`.
    #[staticmethod]
    fn from_text(text: &str, path: PathBuf) -> PyResult<SweepGrid> {
        let sweep = Sweep::parse(text, &path).map_err(|e| PyErr::from(sweep_failure(&e)))?;
        Ok(SweepGrid { sweep })
    }

    fn __len__(&self) -> usize {
        self.sweep.len()
    }

    /// The system structure the sweep runs.
    #[getter]
    fn system(&self) -> PathBuf {
        self.sweep.system.clone()
    }

    /// The scenario file every run takes, if any.
    #[getter]
    fn scenario(&self) -> Option<PathBuf> {
        self.sweep.scenario.clone()
    }

    /// The files a run reads: the system structure (or its `.ssp` archive), the FMUs its
    /// components name, and the scenario file if the sweep has one.
    fn files(&self) -> PyResult<Vec<PathBuf>> {
        let system = &self.sweep.system;
        let structure = cosim::ssp::SystemStructure::from_path(system)
            .map_err(|e| PyErr::from(Failure::new(Kind::SystemStructure, chain(&e))))?;
        let mut files = Vec::new();
        if structure.is_unpacked_archive() {
            files.push(system.clone());
        } else {
            files.push(structure.ssd_file.clone());
            for component in &structure.system.components {
                let file = structure
                    .component_file(component)
                    .map_err(|e| PyErr::from(Failure::new(Kind::SystemStructure, e)))?;
                if !files.contains(&file) {
                    files.push(file);
                }
            }
        }
        if let Some(scenario) = &self.sweep.scenario {
            files.push(scenario.clone());
        }
        Ok(files)
    }

    /// The axis names, in the order of the CSV.
    #[getter]
    fn axes(&self) -> Vec<String> {
        self.sweep.axes.iter().map(|a| a.name.clone()).collect()
    }

    /// The metric columns, in the order of the CSV.
    #[getter]
    fn metrics(&self) -> Vec<&'static str> {
        self.sweep.metrics.names()
    }

    /// What scenario `index` is, as one line of text (see `Sweep::scenario_key`).
    fn key(&self, index: usize) -> PyResult<String> {
        if index >= self.sweep.len() {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "scenario {index} of a sweep of {}",
                self.sweep.len()
            )));
        }
        Ok(self.sweep.scenario_key(index))
    }

    /// The same grid on a system found elsewhere (a worker's copy of the files).
    #[pyo3(signature = (system, scenario = None))]
    fn relocated(&self, system: PathBuf, scenario: Option<PathBuf>) -> SweepGrid {
        let mut sweep = self.sweep.clone();
        sweep.system = system;
        sweep.scenario = scenario;
        SweepGrid { sweep }
    }

    /// Runs every scenario on `jobs` threads (default: one per core) with the GIL released,
    /// and returns the table as `{"columns": [...], "data": {column: values}}`.
    #[pyo3(signature = (jobs = None))]
    fn run<'py>(&self, py: Python<'py>, jobs: Option<usize>) -> PyResult<Bound<'py, PyDict>> {
        let threads = match jobs {
            Some(0) => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "jobs must be at least 1",
                ));
            }
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        let sweep = self.sweep.clone();
        let rows = py
            .detach(move || sweep::run(&sweep, threads, |_| {}))
            .map_err(|e| PyErr::from(sweep_failure(&e)))?;
        table(py, &self.sweep, &rows)
    }
}

/// One loaded system that runs scenarios of a grid by index, keeping the system between
/// calls (on a thread of its own, as a `Simulation`).
#[pyclass(module = "shipcosim._shipcosim", frozen)]
pub struct SweepRunner {
    engine: Engine<Runner>,
    grid: SweepGrid,
}

#[pymethods]
impl SweepRunner {
    /// Loads the grid's system.
    #[new]
    fn new(py: Python<'_>, grid: &SweepGrid) -> PyResult<SweepRunner> {
        let sweep = grid.sweep.clone();
        let engine = Engine::start(py, "shipcosim-sweep", move || {
            Runner::new(sweep).map_err(|e| sweep_failure(&e))
        })?
        .map_err(PyErr::from)?;
        Ok(SweepRunner {
            engine,
            grid: grid.clone(),
        })
    }

    /// Runs these scenarios one after another and returns their table (as
    /// `SweepGrid.run`).
    fn run<'py>(&self, py: Python<'py>, indices: Vec<usize>) -> PyResult<Bound<'py, PyDict>> {
        let count = self.grid.sweep.len();
        if let Some(bad) = indices.iter().find(|&&i| i >= count) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "scenario {bad} of a sweep of {count}"
            )));
        }
        let rows = self.engine.call(py, move |runner| {
            indices
                .iter()
                .map(|&index| runner.run(index))
                .collect::<Vec<_>>()
        })?;
        table(py, &self.grid.sweep, &rows)
    }
}
