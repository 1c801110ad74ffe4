//! The recorded results of a run: columns as NumPy arrays, the CSV as fmpy writes it, and the
//! closed-loop metrics the sweep computes.

use crate::errors::{Failure, Kind};
use cosim::timeseries::TimeSeries;
use numpy::PyArray1;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ship_cosim::sweep::{self, MetricSet};
use std::path::PathBuf;
use std::sync::Arc;

/// The results of one run: `time` and one column per recorded variable (SI units), each a
/// NumPy `float64` array made once from the recording.
#[pyclass(module = "shipcosim._shipcosim", frozen)]
pub struct Results {
    /// Column 0 is the time.
    columns: Vec<Py<PyArray1<f64>>>,
    names: Vec<String>,
    series: Arc<TimeSeries>,
    /// The scenario events that fired: (time, what).
    fired: Vec<(f64, String)>,
    end_time: f64,
    steps: u64,
    seconds: f64,
}

/// The columns of a recording (made on the engine thread, without the GIL).
pub fn columns_of(series: &TimeSeries) -> Vec<Vec<f64>> {
    (0..series.names.len())
        .map(|k| series.rows.iter().map(|row| row[k]).collect())
        .collect()
}

impl Results {
    pub fn new(
        py: Python<'_>,
        series: TimeSeries,
        columns: Vec<Vec<f64>>,
        fired: Vec<(f64, String)>,
        end_time: f64,
        steps: u64,
        seconds: f64,
    ) -> Results {
        // One move of each whole column into its array: no copy, no per-sample object.
        let columns = columns
            .into_iter()
            .map(|column| PyArray1::from_vec(py, column).unbind())
            .collect();
        Results {
            columns,
            names: series.names.clone(),
            series: Arc::new(series),
            fired,
            end_time,
            steps,
            seconds,
        }
    }
}

#[pymethods]
impl Results {
    /// The communication points, s.
    #[getter]
    fn time(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.columns[0].clone_ref(py)
    }

    /// The recorded variables, as `component.variable`, in the order of the columns.
    #[getter]
    fn variables(&self) -> Vec<String> {
        self.names[1..].to_vec()
    }

    /// The scenario events that fired, as `(time, description)`.
    #[getter]
    fn events(&self) -> Vec<(f64, String)> {
        self.fired.clone()
    }

    /// The time the run reached, s (the stop time, or the failure's).
    #[getter]
    fn end_time(&self) -> f64 {
        self.end_time
    }

    /// The communication steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    /// The run's wall time, s.
    #[getter]
    fn wall_time(&self) -> f64 {
        self.seconds
    }

    fn __len__(&self) -> usize {
        self.series.rows.len()
    }

    fn __contains__(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// A column by name, `"time"` or `"component.variable"`.
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        match self.names.iter().position(|n| n == name) {
            Some(k) => Ok(self.columns[k].clone_ref(py)),
            None => Err(PyKeyError::new_err(format!(
                "\"{name}\" was not recorded; the results have {}",
                self.names.join(", ")
            ))),
        }
    }

    /// Writes the results as CSV in fmpy's format (a quoted header, `time` first), the same
    /// bytes `ship-cosim run --output` writes.
    fn to_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let series = Arc::clone(&self.series);
        py.detach(move || series.write(&path))
            .map_err(|e| Failure::new(Kind::Simulation, crate::errors::chain(&e)).into())
    }

    /// The closed-loop metrics the sweep computes, by their sweep column names: those of the
    /// calm water always, and those at sea when `sea` is true (they need `ship.north` and
    /// `ship.east` recorded). The run must have recorded the closed-loop variables
    /// (`ship.psi`, `rcs.psi_d`, `ship.r`, `rcs.u`, `rcs.c`, `rcs.delta_c`, `gear.delta`,
    /// `rcs.delta_hat`, `rcs.d`). With `detection` true, also those of the rudder sensor
    /// check (which need `rcs.sensor_fault` and `rcs.consistency_sum`, and imply `sea`).
    #[pyo3(signature = (sea = false, detection = false))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        sea: bool,
        detection: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let set = match (sea, detection) {
            (_, true) => MetricSet::Detection,
            (true, false) => MetricSet::Sea,
            (false, false) => MetricSet::Calm,
        };
        let scores = sweep::scores_of_series(&self.series, set)
            .map_err(|e| Failure::new(Kind::Value, crate::errors::chain(&e)))?;
        let dict = PyDict::new(py);
        for name in set.names() {
            dict.set_item(name, scores.value(name).unwrap_or(f64::NAN))?;
        }
        Ok(dict)
    }

    /// The columns as a dict of NumPy arrays, `time` first (what `to_pandas` builds on).
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, column) in self.names.iter().zip(&self.columns) {
            dict.set_item(name, column.clone_ref(py))?;
        }
        Ok(dict)
    }

    /// The columns as a `pandas.DataFrame`, `time` first (pandas must be installed).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        let columns = self.columns(py)?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("columns", self.names.clone())?;
        pandas.call_method("DataFrame", (columns,), Some(&kwargs))
    }

    fn __repr__(&self) -> String {
        format!(
            "Results({} points to t = {} s, {} variables)",
            self.series.rows.len(),
            self.end_time,
            self.names.len() - 1
        )
    }
}
