//! The content of a system structure: the system, its components, connectors, connections
//! and parameter bindings, each with the position it was read from.

use super::archive::TempDir;
use super::uri::resolve_uri;
use super::validation::ValidationError;
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A place in a source file; line and column count from 1, the column in characters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// A system structure: the top-level system, its default experiment and where the files it
/// refers to are found.
///
/// For an `.ssp` archive the content is unpacked into a private temporary folder that lives as
/// long as this value (or any clone of it), so the FMU paths from
/// [`component_file`](Self::component_file) are real files that an FMU loader can open.
#[derive(Debug, Clone)]
pub struct SystemStructure {
    /// The `name` attribute of `<ssd:SystemStructureDescription>`.
    pub name: String,
    /// The `version` attribute (the SSD format version, "1.0" for SSP 1.0), if given.
    pub version: Option<String>,
    pub system: System,
    pub default_experiment: Option<DefaultExperiment>,
    /// The folder that relative component sources and parameter files resolve against: the
    /// folder of the `.ssd`, or the unpacked archive.
    pub base_dir: PathBuf,
    /// The `.ssd` as named in messages (`archive.ssp!/SystemStructure.ssd` inside an archive);
    /// the positions of the elements of [`system`](Self::system) refer to this file.
    pub ssd_file: PathBuf,
    pub(super) unpacked: Option<Arc<TempDir>>,
}

/// The `<ssd:DefaultExperiment>`: suggested start and stop times, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`, 0 when absent.
    pub start_time: f64,
    /// `stopTime`, if given.
    pub stop_time: Option<f64>,
}

/// The `<ssd:System>`: its own connectors, its components and how they are connected.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    pub name: String,
    /// The connectors of the system itself (its interface to the outside).
    pub connectors: Vec<Connector>,
    /// The `<ssd:Component>` elements, in document order.
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// Bindings at system level: their parameter names are hierarchical (`component.variable`)
    /// or name system connectors.
    pub parameter_bindings: Vec<ParameterBinding>,
    pub position: Position,
}

/// An `<ssd:Component>`: one FMU instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// The instance name, unique within the system.
    pub name: String,
    /// The `source` URI as written, e.g. `resources/SteeringGear.fmu`; see
    /// [`SystemStructure::component_file`] for the file it names.
    pub source: String,
    /// The `type` attribute, a MIME type; [`FMU_MIME_TYPE`] when absent.
    pub kind: String,
    pub connectors: Vec<Connector>,
    /// Bindings whose parameter names are the component's variable names.
    pub parameter_bindings: Vec<ParameterBinding>,
    pub position: Position,
}

/// An `<ssd:Connector>`: a variable of a component, or of the system, that connections join.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    /// From the `<ssc:Real>`, `<ssc:Integer>`, ... child. SSP makes it optional: `None` means
    /// the type is the one of the FMU variable of the same name.
    pub value_type: Option<ConnectorType>,
    /// The `unit` attribute of the type element, if any.
    pub unit: Option<String>,
    pub position: Position,
}

/// The `kind` attribute of a connector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ConnectorKind {
    Input,
    Output,
    /// Both; SSP 1.0 means it for signal dictionary references.
    InOut,
    Parameter,
    /// A parameter the component computes during initialization.
    CalculatedParameter,
}

impl ConnectorKind {
    pub(crate) fn parse(text: &str) -> Option<Self> {
        Some(match text {
            "input" => ConnectorKind::Input,
            "output" => ConnectorKind::Output,
            "inout" => ConnectorKind::InOut,
            "parameter" => ConnectorKind::Parameter,
            "calculatedParameter" => ConnectorKind::CalculatedParameter,
            _ => return None,
        })
    }

    pub(crate) fn is_signal_source(self) -> bool {
        matches!(self, ConnectorKind::Output | ConnectorKind::InOut)
    }

    pub(crate) fn is_signal_target(self) -> bool {
        matches!(self, ConnectorKind::Input | ConnectorKind::InOut)
    }
}

impl fmt::Display for ConnectorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::InOut => "inout",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
        })
    }
}

/// The value type of a connector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ConnectorType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
    Binary,
}

impl fmt::Display for ConnectorType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// An `<ssd:Connection>`. An absent element names a connector of the system itself.
///
/// SSP does not tie the direction of the data flow to "start" and "end": the connector kinds
/// decide it (an output drives an input whichever end it is). [`System::flow`] tells the
/// direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub start_element: Option<String>,
    pub start_connector: String,
    pub end_element: Option<String>,
    pub end_connector: String,
    /// An `<ssc:LinearTransformation>` applied to the value on its way.
    pub linear_transformation: Option<LinearTransformation>,
    pub position: Position,
}

/// `target = factor * source + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearTransformation {
    pub factor: f64,
    pub offset: f64,
}

/// An `<ssd:ParameterBinding>`: values for parameters (or start values), inline or from an
/// `.ssv` file.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterBinding {
    /// The `source` attribute (an `.ssv` file relative to the `.ssd`), `None` for inline values.
    pub source: Option<String>,
    /// Prepended to every parameter name before it is matched (`""` when absent).
    pub prefix: String,
    pub values: Vec<ParameterValue>,
    /// The file the values were read from (the `.ssd` itself for inline values); the positions
    /// of the values refer to it.
    pub values_file: PathBuf,
    pub position: Position,
}

/// One `<ssv:Parameter>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValue {
    pub name: String,
    pub value: Value,
    pub position: Position,
}

/// A parameter value: the model-description crate's [`Value`](model_description::Value), by
/// whose rules it becomes a value of its variable. An `<ssv:Enumeration>` names an item, so it
/// is read as a String.
pub use model_description::Value;

/// The parameter value a component receives once all bindings are combined; see
/// [`System::parameters_for`].
#[derive(Debug, Clone, PartialEq)]
pub struct BoundParameter<'a> {
    /// The variable name inside the component.
    pub name: String,
    pub value: &'a Value,
    /// Where the winning value was written.
    pub file: &'a Path,
    pub position: Position,
}

/// One end of a connection in the direction the data flows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Endpoint<'a> {
    /// `None` for a connector of the system itself.
    pub element: Option<&'a str>,
    pub connector: &'a str,
}

impl fmt::Display for Endpoint<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.element {
            Some(element) => write!(f, "{element}.{}", self.connector),
            None => write!(f, "system connector {}", self.connector),
        }
    }
}

/// The direction of a connection: `from` drives `to`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Flow<'a> {
    pub from: Endpoint<'a>,
    pub to: Endpoint<'a>,
}

impl SystemStructure {
    /// The file a component's `source` names: relative URIs (the usual
    /// `resources/X.fmu`) resolve against [`base_dir`](Self::base_dir); `file:` URIs and
    /// absolute paths are taken as they are; percent-escapes are decoded. Other URI schemes
    /// and fragments (`#...`) are refused with the reason.
    pub fn component_file(&self, component: &Component) -> Result<PathBuf, String> {
        resolve_uri(&self.base_dir, &component.source)
    }

    /// Whether the content lives in a temporary folder unpacked from an `.ssp` archive.
    pub fn is_unpacked_archive(&self) -> bool {
        self.unpacked.is_some()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Direction {
    StartToEnd,
    EndToStart,
}

/// Which way data moves between connectors of these kinds, or `None` where SSP forbids the
/// pairing. Between two components (or two system connectors) an output (or inout) drives an
/// input (or inout) and a calculatedParameter a parameter, whichever end is written first.
/// Between the system and a component the kinds agree: inputs and parameters flow inwards,
/// outputs and calculated parameters outwards.
pub(super) fn direction(
    start_is_system: bool,
    start: ConnectorKind,
    end_is_system: bool,
    end: ConnectorKind,
) -> Option<Direction> {
    use ConnectorKind::*;
    if start_is_system != end_is_system {
        let kind = match (start, end) {
            (InOut, other) | (other, InOut) => other,
            (start, end) if start == end => start,
            _ => return None,
        };
        let inwards = matches!(kind, Input | Parameter | InOut);
        return Some(if inwards == start_is_system {
            Direction::StartToEnd
        } else {
            Direction::EndToStart
        });
    }
    match (start, end) {
        (CalculatedParameter, Parameter) => Some(Direction::StartToEnd),
        (Parameter, CalculatedParameter) => Some(Direction::EndToStart),
        (start, end) if start.is_signal_source() && end.is_signal_target() => {
            Some(Direction::StartToEnd)
        }
        (start, end) if start.is_signal_target() && end.is_signal_source() => {
            Some(Direction::EndToStart)
        }
        _ => None,
    }
}

pub(super) fn oriented(connection: &Connection, direction: Direction) -> Flow<'_> {
    let start = Endpoint {
        element: connection.start_element.as_deref(),
        connector: &connection.start_connector,
    };
    let end = Endpoint {
        element: connection.end_element.as_deref(),
        connector: &connection.end_connector,
    };
    match direction {
        Direction::StartToEnd => Flow {
            from: start,
            to: end,
        },
        Direction::EndToStart => Flow {
            from: end,
            to: start,
        },
    }
}

impl System {
    /// The first component named `name`.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// The connector `connector` of the component `element`, or of the system for `None`.
    pub fn connector(&self, element: Option<&str>, connector: &str) -> Option<&Connector> {
        let connectors = match element {
            Some(name) => &self.component(name)?.connectors,
            None => &self.connectors,
        };
        connectors.iter().find(|c| c.name == connector)
    }

    /// The direction data flows on `connection`, decided by the kinds of its connectors (see
    /// [`SystemStructure::validate`] for the rules); `None` if an end is unknown or the kinds
    /// do not fit together.
    pub fn flow<'a>(&'a self, connection: &'a Connection) -> Option<Flow<'a>> {
        let start = self.connector(
            connection.start_element.as_deref(),
            &connection.start_connector,
        )?;
        let end = self.connector(connection.end_element.as_deref(), &connection.end_connector)?;
        let direction = direction(
            connection.start_element.is_none(),
            start.kind,
            connection.end_element.is_none(),
            end.kind,
        )?;
        Some(oriented(connection, direction))
    }

    pub(crate) fn resolve<'a>(
        &'a self,
        file: &Path,
        connection: &Connection,
        element: Option<&str>,
        connector: &str,
    ) -> Result<&'a Connector, ValidationError> {
        let (owner, connectors) = match element {
            Some(name) => match self.component(name) {
                Some(component) => (format!("component {name:?}"), &component.connectors),
                None => {
                    return Err(ValidationError::UnknownComponent {
                        file: file.to_path_buf(),
                        position: connection.position,
                        name: name.to_string(),
                    });
                }
            },
            None => ("the system".to_string(), &self.connectors),
        };
        connectors
            .iter()
            .find(|c| c.name == connector)
            .ok_or_else(|| ValidationError::UnknownConnector {
                file: file.to_path_buf(),
                position: connection.position,
                owner,
                connector: connector.to_string(),
            })
    }

    /// The values component `component` receives from all parameter bindings, in the order of
    /// first mention. Later bindings override earlier ones at the same level, and the system's
    /// bindings (names `component.variable` after the prefix) override the component's own.
    pub fn parameters_for(&self, component: &str) -> Vec<BoundParameter<'_>> {
        let mut bound: Vec<BoundParameter<'_>> = Vec::new();
        let mut slot: HashMap<String, usize> = HashMap::new();
        let own = self
            .component(component)
            .map(|c| c.parameter_bindings.as_slice())
            .unwrap_or_default();
        let qualifier = format!("{component}.");
        let mut entries: Vec<(String, &ParameterBinding, &ParameterValue)> = Vec::new();
        for binding in own {
            for value in &binding.values {
                entries.push((format!("{}{}", binding.prefix, value.name), binding, value));
            }
        }
        for binding in &self.parameter_bindings {
            for value in &binding.values {
                let full = format!("{}{}", binding.prefix, value.name);
                if let Some(name) = full.strip_prefix(&qualifier) {
                    entries.push((name.to_string(), binding, value));
                }
            }
        }
        for (name, binding, value) in entries {
            let parameter = BoundParameter {
                name: name.clone(),
                value: &value.value,
                file: &binding.values_file,
                position: value.position,
            };
            match slot.get(&name) {
                Some(&index) => bound[index] = parameter,
                None => {
                    slot.insert(name, bound.len());
                    bound.push(parameter);
                }
            }
        }
        bound
    }
}
