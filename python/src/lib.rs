//! The native half of the `shipcosim` Python package: the co-simulation engine (`cosim`), the
//! paper's experiments and the sweeps of `ship-cosim`, for Python. The Python half
//! (`python/shipcosim/`) adds pandas, fmpy's CSV reading, the packaged FMUs and Dask.
//!
//! Nothing panics across the boundary: PyO3 turns a panic in a call into
//! `pyo3_runtime.PanicException`, and the engine threads catch their own (see `engine`).

use pyo3::prelude::*;

mod engine;
mod errors;
mod results;
mod simulation;
mod sweep;

/// Panics inside the engine thread, for the test that proves a panic reaches Python as an
/// exception and leaves the interpreter running.
#[pyfunction]
fn _panic_in_engine(py: Python<'_>) -> PyResult<()> {
    let engine = engine::Engine::start(py, "shipcosim-panic-test", || Ok::<_, ()>(()))?
        .map_err(|()| pyo3::exceptions::PyRuntimeError::new_err("cannot start"))?;
    engine.call(py, |_: &mut ()| -> () {
        panic!("a deliberate panic, for the tests")
    })
}

#[pymodule]
fn _shipcosim(module: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::add(module)?;
    module.add_class::<simulation::Simulation>()?;
    module.add_class::<results::Results>()?;
    module.add_class::<sweep::SweepGrid>()?;
    module.add_class::<sweep::SweepRunner>()?;
    module.add_function(wrap_pyfunction!(_panic_in_engine, module)?)?;
    Ok(())
}
