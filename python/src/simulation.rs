//! `shipcosim.Simulation`: the engine's `Simulation` builder, held on its own thread.

use crate::engine::Engine;
use crate::errors::{Failure, Kind, chain};
use crate::results::Results;
use cosim::execution::Algorithm;
use cosim::scenario::{Format, Scenario};
use cosim::slave::Value;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use std::path::PathBuf;

/// What lives on the engine thread.
struct State {
    simulation: cosim::Simulation,
    /// The Gauss-Seidel order the system was loaded with (from its connection graph).
    loaded_algorithm: Algorithm,
    /// Record every output until `record` names variables.
    record_all: bool,
}

/// What a run hands back across the thread: plain data.
struct Outcome {
    series: cosim::timeseries::TimeSeries,
    columns: Vec<Vec<f64>>,
    fired: Vec<(f64, String)>,
    end_time: f64,
    steps: u64,
    seconds: f64,
    failure: Option<Failure>,
}

/// A loaded system with the settings of its runs: the engine's `Simulation` builder.
///
/// Each simulation lives on a thread of its own (the FMUs belong to the thread that loaded
/// them), and every call waits for it with the GIL released: simulations in two Python
/// threads run in parallel. The settings methods return the simulation itself, so that they
/// chain: ``Simulation.load(path).step(0.1).stop(300).record([...]).run()``.
#[pyclass(module = "shipcosim._shipcosim", frozen)]
pub struct Simulation {
    engine: Engine<State>,
    path: PathBuf,
}

fn value_of(value: &Bound<'_, PyAny>) -> PyResult<Value> {
    // bool first: a Python bool is also an int.
    if value.is_instance_of::<PyBool>() {
        Ok(Value::Boolean(value.extract()?))
    } else if value.is_instance_of::<PyInt>() {
        let integer: i64 = value.extract()?;
        match i32::try_from(integer) {
            Ok(integer) => Ok(Value::Integer(integer)),
            Err(_) => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{integer} does not fit an FMI Integer (32 bits)"
            ))),
        }
    } else if value.is_instance_of::<PyFloat>() {
        Ok(Value::Real(value.extract()?))
    } else if value.is_instance_of::<PyString>() {
        Ok(Value::String(value.extract()?))
    } else {
        Err(PyTypeError::new_err(format!(
            "a value must be a bool, an int, a float or a str (an Enumeration's item name), not {}",
            value.get_type().name()?
        )))
    }
}

/// A path argument: `str` or `os.PathLike`.
fn path_of(argument: &Bound<'_, PyAny>, what: &str) -> PyResult<PathBuf> {
    argument.extract::<PathBuf>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{what} must be a path (str or os.PathLike), not {}",
            argument
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })
}

impl Simulation {
    fn call<R: Send + 'static>(
        &self,
        py: Python<'_>,
        job: impl FnOnce(&mut State) -> Result<R, Failure> + Send + 'static,
    ) -> PyResult<R> {
        self.engine.call(py, job)?.map_err(PyErr::from)
    }
}

#[pymethods]
impl Simulation {
    /// Loads a system structure: a ``SystemStructure.ssd``, a folder holding one or an
    /// ``.ssp`` archive. The algorithm is Gauss-Seidel in the order of the connection graph,
    /// the step 0.1 s; every output is recorded until :meth:`record` says otherwise.
    #[staticmethod]
    fn load(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Simulation> {
        let path = path_of(path, "the system")?;
        let load_path = path.clone();
        let engine = Engine::start(py, "shipcosim-simulation", move || {
            let simulation = cosim::Simulation::load(&load_path).map_err(Failure::from)?;
            let loaded_algorithm = simulation.execution().algorithm().clone();
            Ok::<_, Failure>(State {
                simulation,
                loaded_algorithm,
                record_all: true,
            })
        })?
        .map_err(PyErr::from)?;
        Ok(Simulation { engine, path })
    }

    /// The file the system was loaded from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The components of the system, in the order of the system structure.
    #[getter]
    fn components(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.call(py, |state| {
            Ok(state.simulation.execution().slave_names().to_vec())
        })
    }

    /// The co-simulation algorithm: ``"gauss-seidel"`` (in the order of the connection graph,
    /// or in ``order``, a list of component names) or ``"jacobi"`` (libcosim's fixed-step
    /// algorithm).
    #[pyo3(signature = (name, order = None))]
    fn algorithm<'py>(
        slf: PyRef<'py, Self>,
        name: &str,
        order: Option<Vec<String>>,
    ) -> PyResult<PyRef<'py, Self>> {
        let name = name.to_string();
        slf.call(slf.py(), move |state| match (name.as_str(), order) {
            ("jacobi", None) => {
                state.simulation.set_algorithm(Algorithm::Jacobi);
                Ok(())
            }
            ("jacobi", Some(_)) => Err(Failure::new(
                Kind::Value,
                "an order applies to the Gauss-Seidel algorithm only",
            )),
            ("gauss-seidel", None) => {
                let loaded = state.loaded_algorithm.clone();
                state.simulation.set_algorithm(loaded);
                Ok(())
            }
            ("gauss-seidel", Some(order)) => state
                .simulation
                .set_gauss_seidel_order(&order)
                .map_err(Failure::from),
            (other, _) => Err(Failure::new(
                Kind::Value,
                format!("unknown algorithm \"{other}\": \"gauss-seidel\" or \"jacobi\""),
            )),
        })?;
        Ok(slf)
    }

    /// The communication step, s.
    fn step(slf: PyRef<'_, Self>, step: f64) -> PyResult<PyRef<'_, Self>> {
        slf.call(slf.py(), move |state| {
            state.simulation.set_step(step).map_err(Failure::from)
        })?;
        Ok(slf)
    }

    /// The stop time, s (else the system's DefaultExperiment stopTime, else the scenario's
    /// end).
    fn stop(slf: PyRef<'_, Self>, stop: f64) -> PyResult<PyRef<'_, Self>> {
        if !stop.is_finite() {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "the stop time must be a finite number of seconds, not {stop}"
            )));
        }
        slf.call(slf.py(), move |state| {
            state.simulation.set_stop(stop);
            Ok(())
        })?;
        Ok(slf)
    }

    /// An OSP scenario: a file (JSON or YAML, by its extension) or a dict of the same schema
    /// (``{"events": [...], "end": ...}``), checked against the system.
    fn scenario<'py>(
        slf: PyRef<'py, Self>,
        scenario: &Bound<'py, PyAny>,
    ) -> PyResult<PyRef<'py, Self>> {
        let py = slf.py();
        let parsed = if scenario.is_instance_of::<PyDict>() {
            let json = py.import("json")?;
            let text: String = json.call_method1("dumps", (scenario,))?.extract()?;
            Scenario::parse(&text, Format::Json, "<scenario dict>")
        } else {
            let path = path_of(scenario, "a scenario")?;
            Scenario::from_path(&path)
        }
        .map_err(|e| PyErr::from(Failure::new(Kind::Scenario, chain(&e))))?;
        slf.call(py, move |state| {
            state.simulation.set_scenario(parsed).map_err(Failure::from)
        })?;
        Ok(slf)
    }

    /// Sets the start value of a parameter or input for the following runs, over the
    /// system's own binding: a bool, int, float or str (an Enumeration's item name).
    fn set<'py>(
        slf: PyRef<'py, Self>,
        component: &str,
        variable: &str,
        value: &Bound<'py, PyAny>,
    ) -> PyResult<PyRef<'py, Self>> {
        let value = value_of(value)?;
        let path = format!("{component}.{variable}");
        slf.call(slf.py(), move |state| {
            state
                .simulation
                .set_value(&path, value)
                .map_err(Failure::from)
        })?;
        Ok(slf)
    }

    /// Records these variables (``"component.variable"``) at every communication point.
    fn record<'py>(
        slf: PyRef<'py, Self>,
        variables: &Bound<'py, PyAny>,
    ) -> PyResult<PyRef<'py, Self>> {
        if variables.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err(
                "record takes a list of \"component.variable\" names, not one str",
            ));
        }
        let list: Vec<String> = variables
            .extract()
            .or_else(|_| variables.cast::<PyList>().map_err(PyErr::from)?.extract())
            .map_err(|_| {
                PyTypeError::new_err("record takes a list of \"component.variable\" names")
            })?;
        slf.call(slf.py(), move |state| {
            state
                .simulation
                .set_recorded(&list)
                .map_err(Failure::from)?;
            state.record_all = false;
            Ok(())
        })?;
        Ok(slf)
    }

    /// Runs the system from its start to the stop time and returns the :class:`Results`. A
    /// run that fails part way raises :class:`SimulationError` (or :class:`FmuError`) with the
    /// engine's message; the results up to the failure are in the exception's ``results``.
    /// A second run resets the FMUs and runs again with the same settings.
    fn run(&self, py: Python<'_>) -> PyResult<Results> {
        let outcome = self.call(py, |state| {
            if state.record_all {
                let paths = state.simulation.output_paths();
                state
                    .simulation
                    .set_recorded(&paths)
                    .map_err(Failure::from)?;
            }
            let run = state.simulation.run(&mut []).map_err(Failure::from)?;
            Ok(Outcome {
                columns: crate::results::columns_of(&run.recording),
                series: run.recording,
                fired: run.fired,
                end_time: run.end_time,
                steps: run.steps,
                seconds: run.seconds,
                failure: run.failure.as_ref().map(|failure| {
                    let mut failure = Failure::from(failure);
                    if failure.kind != Kind::Fmu {
                        failure.kind = Kind::Simulation;
                    }
                    failure.message = format!(
                        "{}; the results up to t = {} s are in the exception's results",
                        failure.message, run.end_time
                    );
                    failure
                }),
            })
        })?;
        let results = Results::new(
            py,
            outcome.series,
            outcome.columns,
            outcome.fired,
            outcome.end_time,
            outcome.steps,
            outcome.seconds,
        );
        match outcome.failure {
            None => Ok(results),
            Some(failure) => {
                let error = PyErr::from(failure);
                error.value(py).setattr("results", Py::new(py, results)?)?;
                Err(error)
            }
        }
    }

    /// Frees the FMUs now instead of when the object is collected.
    fn close(&self) {
        self.engine.close();
    }

    fn __repr__(&self) -> String {
        format!("Simulation({})", self.path.display())
    }
}
