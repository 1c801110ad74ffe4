//! Loading a system: its FMUs instantiated under their component names, the connections and
//! the parameter bindings resolved against the FMUs' variables.

use super::transfer::{Connections, Endpoint, Link};
use super::{Algorithm, Binding, Execution, ExecutionError};
use crate::slave::{LoadedFmu, Slave, Value, VariableRef};
use crate::ssp::{Connection, SystemStructure};

impl Execution {
    /// Loads the FMUs of `structure` (validated first), instantiates them under their
    /// component names, and resolves the connections and parameter bindings. The bindings are
    /// the start values to hand to [`Execution::initialize`].
    pub fn from_system(
        structure: &SystemStructure,
        step: f64,
    ) -> Result<(Execution, Vec<Binding>), ExecutionError> {
        structure.validate()?;
        let step = super::valid_step(step)?;
        let (fmus, slaves) = instantiate(structure)?;
        let names: Vec<String> = slaves.iter().map(|s| s.name().to_string()).collect();
        let mut links = Vec::new();
        for connection in &structure.system.connections {
            if let Some(link) = link_of(structure, connection, &slaves)? {
                links.push(link);
            }
        }
        let bindings = bindings_of(structure, &slaves)?;
        let order = crate::schedule::execution_order(&structure.system).components;
        let start = structure.default_experiment.map_or(0.0, |e| e.start_time);
        let stop = structure.default_experiment.and_then(|e| e.stop_time);
        let execution = Execution {
            modifiers: super::Modifiers::new(links.len()),
            connections: Connections::new(slaves.len(), links),
            names,
            slaves,
            _fmus: fmus,
            algorithm: Algorithm::GaussSeidel(order),
            start,
            step,
            steps_done: 0,
            stop,
            planned_steps: None,
            timings: None,
        };
        Ok((execution, bindings))
    }
}

/// Every component's FMU loaded and instantiated under the component's name.
fn instantiate(
    structure: &SystemStructure,
) -> Result<(Vec<LoadedFmu>, Vec<Slave>), ExecutionError> {
    let file = structure.ssd_file.display().to_string();
    let mut fmus = Vec::new();
    let mut slaves = Vec::new();
    for component in &structure.system.components {
        let path =
            structure
                .component_file(component)
                .map_err(|message| ExecutionError::System {
                    file: file.clone(),
                    line: component.position.line,
                    component: component.name.clone(),
                    message,
                })?;
        let fmu = LoadedFmu::load(&path)?;
        slaves.push(fmu.instantiate(&component.name)?);
        fmus.push(fmu);
    }
    Ok((fmus, slaves))
}

/// The link a connection between two components makes; `None` for a connection to the
/// system's own connectors, which carries nothing inside the system.
fn link_of(
    structure: &SystemStructure,
    connection: &Connection,
    slaves: &[Slave],
) -> Result<Option<Link>, ExecutionError> {
    let file = structure.ssd_file.display().to_string();
    let system = &structure.system;
    let flow = system
        .flow(connection)
        .ok_or_else(|| ExecutionError::System {
            file: file.clone(),
            line: connection.position.line,
            component: connection.end_element.clone().unwrap_or_default(),
            message: "the connection has no direction".to_string(),
        })?;
    let (Some(from), Some(to)) = (flow.from.element, flow.to.element) else {
        return Ok(None);
    };
    let resolve = |element: &str, connector: &str| -> Result<Endpoint, ExecutionError> {
        let slave = slaves
            .iter()
            .position(|s| s.name() == element)
            .expect("validated: every connection names a component");
        let variable = slaves[slave]
            .variable(connector)
            .map_err(|_| ExecutionError::System {
                file: file.clone(),
                line: connection.position.line,
                component: element.to_string(),
                message: format!("the FMU has no variable \"{connector}\""),
            })?;
        Ok(Endpoint {
            slave,
            variable: variable.clone(),
        })
    };
    let from = resolve(from, flow.from.connector)?;
    let to = resolve(to, flow.to.connector)?;
    if from.variable.kind != to.variable.kind {
        let (source, target) = (slaves[from.slave].name(), slaves[to.slave].name());
        return Err(ExecutionError::System {
            file: file.clone(),
            line: connection.position.line,
            component: target.to_string(),
            message: format!(
                "{source}.{} is {} but {target}.{} is {}",
                from.variable.name, from.variable.kind, to.variable.name, to.variable.kind
            ),
        });
    }
    let (factor, offset) = connection
        .linear_transformation
        .map_or((1.0, 0.0), |t| (t.factor, t.offset));
    Ok(Some(Link {
        from,
        to,
        factor,
        offset,
    }))
}

/// The start values the parameter bindings give each component.
fn bindings_of(
    structure: &SystemStructure,
    slaves: &[Slave],
) -> Result<Vec<Binding>, ExecutionError> {
    let mut bindings = Vec::new();
    for (index, component) in structure.system.components.iter().enumerate() {
        for bound in structure.system.parameters_for(&component.name) {
            let fail = |message: String| ExecutionError::System {
                file: bound.file.display().to_string(),
                line: bound.position.line,
                component: component.name.clone(),
                message,
            };
            let variable = slaves[index].variable(&bound.name).map_err(|_| {
                fail(format!(
                    "the FMU has no variable \"{}\" to bind",
                    bound.name
                ))
            })?;
            let value = variable
                .coerce(bound.value)
                .map_err(|e| fail(format!("\"{}\": {e}", variable.name)))?;
            bindings.push(Binding {
                slave: index,
                variable: variable.clone(),
                value,
            });
        }
    }
    Ok(bindings)
}

/// `value` as a value of `variable` (by [`model_description::coerce`]'s rules); `path` names
/// the variable in the error.
pub fn conform(value: Value, variable: &VariableRef, path: &str) -> Result<Value, ExecutionError> {
    variable
        .coerce(&value)
        .map_err(|source| ExecutionError::Value {
            path: path.to_string(),
            source,
        })
}
