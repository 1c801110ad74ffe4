//! Checks of a system structure as a whole, every problem reported with its file and line.

use super::FMU_MIME_TYPE;
use super::archive::Naming;
use super::model::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A problem found by [`SystemStructure::validate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationError {
    #[error("{}, {position}: a second component named {name:?} (the first is at {first})", .file.display())]
    DuplicateComponent {
        file: PathBuf,
        position: Position,
        name: String,
        first: Position,
    },
    #[error("{}, {position}: {owner} has a second connector named {name:?} (the first is at {first})", .file.display())]
    DuplicateConnector {
        file: PathBuf,
        position: Position,
        owner: String,
        name: String,
        first: Position,
    },
    #[error("{}, {position}: component {component:?} has the type {kind:?}; only FMUs ({FMU_MIME_TYPE}) are supported", .file.display())]
    UnsupportedComponentType {
        file: PathBuf,
        position: Position,
        component: String,
        kind: String,
    },
    #[error("{}, {position}: the source {source_uri:?} of component {component:?} cannot be resolved: {reason}", .file.display())]
    UnresolvableSource {
        file: PathBuf,
        position: Position,
        component: String,
        source_uri: String,
        reason: String,
    },
    #[error("{}, {position}: the FMU of component {component:?} is missing: no file {}", .file.display(), .path.display())]
    MissingFmu {
        file: PathBuf,
        position: Position,
        component: String,
        path: PathBuf,
    },
    #[error("{}, {position}: the connection names the unknown component {name:?}", .file.display())]
    UnknownComponent {
        file: PathBuf,
        position: Position,
        name: String,
    },
    #[error("{}, {position}: the connection names {owner}'s unknown connector {connector:?}", .file.display())]
    UnknownConnector {
        file: PathBuf,
        position: Position,
        owner: String,
        connector: String,
    },
    #[error("{}, {position}: the connection joins {start} ({start_type}) to {end} ({end_type}): the types differ", .file.display())]
    TypeMismatch {
        file: PathBuf,
        position: Position,
        start: String,
        start_type: ConnectorType,
        end: String,
        end_type: ConnectorType,
    },
    #[error("{}, {position}: the connection joins {start} ({start_kind}) to {end} ({end_kind}): {rule}", .file.display())]
    CausalityMismatch {
        file: PathBuf,
        position: Position,
        start: String,
        start_kind: ConnectorKind,
        end: String,
        end_kind: ConnectorKind,
        rule: &'static str,
    },
    #[error("{}, {position}: {target} is driven by a second connection (the first is at {first})", .file.display())]
    DrivenTwice {
        file: PathBuf,
        position: Position,
        target: String,
        first: Position,
    },
}

/// Every problem [`SystemStructure::validate`] found, in file order.
pub type ValidationErrors = crate::errors::Errors<ValidationError>;

impl SystemStructure {
    /// Checks the system as a whole and reports every problem, each with the file and line of
    /// the offending element:
    /// - two components with one name, or two connectors with one name on one owner;
    /// - a component that is not an FMU, whose source cannot be resolved, or whose FMU file is
    ///   missing;
    /// - a connection that names an unknown component or connector;
    /// - a connection whose ends have different declared types;
    /// - a connection whose connector kinds break the SSP rules: between two components (or
    ///   two system connectors) an output joins an input, or a calculatedParameter a parameter;
    ///   between the system and a component both kinds are the same;
    /// - an input (or parameter, or system output) driven by more than one connection.
    pub fn validate(&self) -> Result<(), ValidationErrors> {
        let mut errors = Vec::new();
        check_duplicate_connectors(
            &self.ssd_file,
            "the system",
            &self.system.connectors,
            &mut errors,
        );
        self.check_components(&mut errors);
        self.check_connections(&mut errors);
        if errors.is_empty() {
            Ok(())
        } else {
            errors.sort_by_key(validation_position);
            Err(crate::errors::Errors(errors))
        }
    }

    /// Unique names and connectors, FMU components only, sources that resolve to a file.
    fn check_components(&self, errors: &mut Vec<ValidationError>) {
        let file = &self.ssd_file;
        let mut first_component: HashMap<&str, Position> = HashMap::new();
        for component in &self.system.components {
            if let Some(&first) = first_component.get(component.name.as_str()) {
                errors.push(ValidationError::DuplicateComponent {
                    file: file.clone(),
                    position: component.position,
                    name: component.name.clone(),
                    first,
                });
            } else {
                first_component.insert(&component.name, component.position);
            }
            check_duplicate_connectors(
                file,
                &format!("component {:?}", component.name),
                &component.connectors,
                errors,
            );
            if component.kind != FMU_MIME_TYPE {
                errors.push(ValidationError::UnsupportedComponentType {
                    file: file.clone(),
                    position: component.position,
                    component: component.name.clone(),
                    kind: component.kind.clone(),
                });
                continue;
            }
            match self.component_file(component) {
                Err(reason) => errors.push(ValidationError::UnresolvableSource {
                    file: file.clone(),
                    position: component.position,
                    component: component.name.clone(),
                    source_uri: component.source.clone(),
                    reason,
                }),
                Ok(path) if !path.is_file() => errors.push(ValidationError::MissingFmu {
                    file: file.clone(),
                    position: component.position,
                    component: component.name.clone(),
                    path: self.shown_path(&path),
                }),
                Ok(_) => {}
            }
        }
    }

    /// Known ends, equal types, kinds that make a direction, and no target driven twice.
    fn check_connections(&self, errors: &mut Vec<ValidationError>) {
        let file = &self.ssd_file;
        let system = &self.system;
        let mut driven: HashMap<Endpoint<'_>, Position> = HashMap::new();
        for connection in &system.connections {
            let start = system.resolve(
                file,
                connection,
                connection.start_element.as_deref(),
                &connection.start_connector,
            );
            let end = system.resolve(
                file,
                connection,
                connection.end_element.as_deref(),
                &connection.end_connector,
            );
            let (start, end) = match (start, end) {
                (Ok(start), Ok(end)) => (start, end),
                (start, end) => {
                    errors.extend(start.err());
                    errors.extend(end.err());
                    continue;
                }
            };
            let start_label = endpoint_label(connection.start_element.as_deref(), start);
            let end_label = endpoint_label(connection.end_element.as_deref(), end);
            if let (Some(start_type), Some(end_type)) = (start.value_type, end.value_type) {
                if start_type != end_type {
                    errors.push(ValidationError::TypeMismatch {
                        file: file.clone(),
                        position: connection.position,
                        start: start_label.clone(),
                        start_type,
                        end: end_label.clone(),
                        end_type,
                    });
                }
            }
            let start_is_system = connection.start_element.is_none();
            let end_is_system = connection.end_element.is_none();
            match direction(start_is_system, start.kind, end_is_system, end.kind) {
                None => errors.push(ValidationError::CausalityMismatch {
                    file: file.clone(),
                    position: connection.position,
                    start: start_label,
                    start_kind: start.kind,
                    end: end_label,
                    end_kind: end.kind,
                    rule: if start_is_system == end_is_system {
                        "an output must drive an input, or a calculatedParameter a parameter"
                    } else {
                        "a connection between the system and a component joins connectors of \
                         the same kind"
                    },
                }),
                Some(direction) => {
                    let flow = oriented(connection, direction);
                    if let Some(&first) = driven.get(&flow.to) {
                        errors.push(ValidationError::DrivenTwice {
                            file: file.clone(),
                            position: connection.position,
                            target: flow.to.to_string(),
                            first,
                        });
                    } else {
                        driven.insert(flow.to, connection.position);
                    }
                }
            }
        }
    }

    /// A path inside the unpacked archive as the user knows it (`archive.ssp!/...`).
    fn shown_path(&self, path: &Path) -> PathBuf {
        Naming::of(self.unpacked.as_deref()).shown(path)
    }
}

fn validation_position(error: &ValidationError) -> Position {
    match error {
        ValidationError::DuplicateComponent { position, .. }
        | ValidationError::DuplicateConnector { position, .. }
        | ValidationError::UnsupportedComponentType { position, .. }
        | ValidationError::UnresolvableSource { position, .. }
        | ValidationError::MissingFmu { position, .. }
        | ValidationError::UnknownComponent { position, .. }
        | ValidationError::UnknownConnector { position, .. }
        | ValidationError::TypeMismatch { position, .. }
        | ValidationError::CausalityMismatch { position, .. }
        | ValidationError::DrivenTwice { position, .. } => *position,
    }
}

fn check_duplicate_connectors(
    file: &Path,
    owner: &str,
    connectors: &[Connector],
    errors: &mut Vec<ValidationError>,
) {
    let mut first: HashMap<&str, Position> = HashMap::new();
    for connector in connectors {
        if let Some(&first) = first.get(connector.name.as_str()) {
            errors.push(ValidationError::DuplicateConnector {
                file: file.to_path_buf(),
                position: connector.position,
                owner: owner.to_string(),
                name: connector.name.clone(),
                first,
            });
        } else {
            first.insert(&connector.name, connector.position);
        }
    }
}

fn endpoint_label(element: Option<&str>, connector: &Connector) -> String {
    Endpoint {
        element,
        connector: &connector.name,
    }
    .to_string()
}
