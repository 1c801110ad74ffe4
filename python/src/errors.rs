//! The engine's errors as Python exceptions, with the engine's own messages (file, line,
//! column, FMU, variable and time, whatever the error knows).
//!
//! Errors are carried out of the engine thread as a [`Failure`] (plain data, `Send`) and become
//! a `PyErr` on the Python side.

use cosim::execution::ExecutionError;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _shipcosim,
    ShipCosimError,
    PyException,
    "Base class of the errors of the shipcosim engine."
);
create_exception!(
    _shipcosim,
    SystemStructureError,
    ShipCosimError,
    "A system structure (SSD, SSP) that cannot be read, is invalid or does not fit its FMUs."
);
create_exception!(
    _shipcosim,
    ScenarioError,
    ShipCosimError,
    "A scenario that cannot be read or whose events do not fit the system."
);
create_exception!(
    _shipcosim,
    FmuError,
    ShipCosimError,
    "An FMU that cannot be loaded, or that failed a call (with the call and the time)."
);
create_exception!(
    _shipcosim,
    SimulationError,
    ShipCosimError,
    "A run that stopped early; the results up to the failure are in its `results`."
);
create_exception!(
    _shipcosim,
    SweepError,
    ShipCosimError,
    "A sweep file or grid that cannot be read or run."
);

/// Which Python exception an error becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    SystemStructure,
    Scenario,
    Fmu,
    Simulation,
    Sweep,
    /// A bad argument: `ValueError`.
    Value,
    /// An argument of the wrong type: `TypeError`.
    Type,
}

/// An error on its way to Python.
#[derive(Debug, Clone)]
pub struct Failure {
    pub kind: Kind,
    pub message: String,
}

impl Failure {
    pub fn new(kind: Kind, message: impl Into<String>) -> Self {
        Failure {
            kind,
            message: message.into(),
        }
    }
}

/// The message of an error and of the errors it wraps, as the command line prints them: each
/// source that adds something, after a colon.
pub fn chain(error: &dyn std::error::Error) -> String {
    let mut message = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        let text = cause.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
        source = cause.source();
    }
    message
}

impl From<&ExecutionError> for Failure {
    fn from(error: &ExecutionError) -> Self {
        use ExecutionError as E;
        let kind = match error {
            E::Ssp(_) | E::Validation(_) | E::System { .. } => Kind::SystemStructure,
            E::Scenario(_) | E::ScenarioMismatch(_) => Kind::Scenario,
            E::Slave(_) => Kind::Fmu,
            // What the caller asked for does not fit: a bad argument.
            E::InvalidStep(_)
            | E::NotAVariablePath(_)
            | E::UnknownComponent { .. }
            | E::StopNotAfterStart { .. }
            | E::Order(_)
            | E::NotSettable { .. }
            | E::Value { .. } => Kind::Value,
            // A live run's events (the studio's), and results that could not be written.
            E::EventInThePast { .. } => Kind::Scenario,
            E::NoStopTime | E::Finished(_) | E::Results(_) => Kind::Simulation,
        };
        Failure::new(kind, chain(error))
    }
}

impl From<ExecutionError> for Failure {
    fn from(error: ExecutionError) -> Self {
        Failure::from(&error)
    }
}

impl From<Failure> for PyErr {
    fn from(failure: Failure) -> PyErr {
        let message = failure.message;
        match failure.kind {
            Kind::SystemStructure => SystemStructureError::new_err(message),
            Kind::Scenario => ScenarioError::new_err(message),
            Kind::Fmu => FmuError::new_err(message),
            Kind::Simulation => SimulationError::new_err(message),
            Kind::Sweep => SweepError::new_err(message),
            Kind::Value => PyValueError::new_err(message),
            Kind::Type => PyTypeError::new_err(message),
        }
    }
}

/// Adds the exception classes to the module.
pub fn add(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("ShipCosimError", py.get_type::<ShipCosimError>())?;
    module.add(
        "SystemStructureError",
        py.get_type::<SystemStructureError>(),
    )?;
    module.add("ScenarioError", py.get_type::<ScenarioError>())?;
    module.add("FmuError", py.get_type::<FmuError>())?;
    module.add("SimulationError", py.get_type::<SimulationError>())?;
    module.add("SweepError", py.get_type::<SweepError>())?;
    Ok(())
}
