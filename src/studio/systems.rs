//! The systems the studio offers: every SSP (an `.ssd`, an `.ssp` archive, or a folder
//! holding a `SystemStructure.ssd`) under its folder, by a name relative to it. Only these
//! names are ever loaded, so that no path a page sends reaches the file system; entries that
//! resolve outside the folder (symbolic links out of it) are not offered.

use cosim::slave::LoadedFmu;
use cosim::ssp::SystemStructure;
use model_description::{BaseType, ModelDescription, ScalarVariable, VariableValue};
use serde_json::{Value as Json, json};
use std::path::{Path, PathBuf};

/// How deep under the folder systems are looked for.
const MAX_DEPTH: usize = 4;
/// At most this many systems are offered.
const MAX_SYSTEMS: usize = 500;

/// One system on offer.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Offered {
    /// Relative to the folder, with `/`: `b6-1`, `archives/b6-1.ssp`.
    pub name: String,
    pub path: PathBuf,
}

/// The systems under `root` (or `root` itself when it is a system), sorted by name.
pub fn discover(root: &Path) -> std::io::Result<Vec<Offered>> {
    let root = root.canonicalize()?;
    if is_system_file(&root) {
        let name = root
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return Ok(vec![Offered { name, path: root }]);
    }
    let mut found = Vec::new();
    if holds_system(&root, &root) {
        let name = root
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        found.push(Offered {
            name,
            path: root.clone(),
        });
        return Ok(found);
    }
    walk(&root, &root, 0, &mut found);
    found.sort();
    found.truncate(MAX_SYSTEMS);
    Ok(found)
}

/// Whether `dir` holds a `SystemStructure.ssd` that is inside `root` (not a link out of it).
fn holds_system(root: &Path, dir: &Path) -> bool {
    dir.join("SystemStructure.ssd")
        .canonicalize()
        .is_ok_and(|ssd| ssd.starts_with(root) && ssd.is_file())
}

fn is_system_file(path: &Path) -> bool {
    path.is_file()
        && path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssd") || e.eq_ignore_ascii_case("ssp"))
}

fn walk(root: &Path, dir: &Path, depth: usize, found: &mut Vec<Offered>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        // A link is followed only when it stays inside the folder.
        let Ok(real) = path.canonicalize() else {
            continue;
        };
        if !real.starts_with(root) {
            continue;
        }
        let Ok(relative) = path.strip_prefix(root) else {
            continue;
        };
        let name = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/");
        if real.is_dir() {
            if holds_system(root, &real) {
                found.push(Offered { name, path: real });
            } else if depth + 1 < MAX_DEPTH {
                walk(root, &path, depth + 1, found);
            }
        } else if is_system_file(&real) && !name.ends_with("/SystemStructure.ssd") {
            found.push(Offered { name, path: real });
        }
    }
}

/// What the page shows of a system, as `inspect` does: its components with their FMUs and
/// variables (units, display units, ranges), its connections.
pub fn describe(name: &str, path: &Path) -> Result<Json, String> {
    let structure = SystemStructure::from_path(path).map_err(|e| e.to_string())?;
    let mut components = Vec::new();
    let mut roles = serde_json::Map::new();
    let mut length = Json::Null;
    for component in &structure.system.components {
        let file = structure.component_file(component)?;
        let fmu = LoadedFmu::load(&file).map_err(|e| e.to_string())?;
        let description = fmu.description();
        let model = description.model_identifier().unwrap_or("").to_string();
        let role = match model.as_str() {
            "Mariner" => Some("ship"),
            "SteeringGear" => Some("gear"),
            "RcsController" => Some("controller"),
            "SeaState" => Some("sea"),
            "Sensors" => Some("sensors"),
            _ => None,
        };
        if let Some(role) = role {
            roles
                .entry(role)
                .or_insert_with(|| Json::from(component.name.clone()));
        }
        let variables: Vec<Json> = description
            .model_variables
            .variables
            .iter()
            .map(|v| variable(v, description))
            .collect();
        if role == Some("ship") {
            length = description
                .model_variables
                .variables
                .iter()
                .find(|v| v.name == "L")
                .and_then(|v| match &v.value {
                    VariableValue::Real(real) => real.start,
                    _ => None,
                })
                .map_or(Json::Null, Json::from);
        }
        components.push(json!({
            "name": component.name,
            "fmu": file.file_name().map(|f| f.to_string_lossy().into_owned()),
            "model": model,
            "variables": variables,
        }));
    }
    let connections: Vec<Json> = structure
        .system
        .connections
        .iter()
        .filter_map(|c| structure.system.flow(c))
        .map(|flow| json!({"from": flow.from.to_string(), "to": flow.to.to_string()}))
        .collect();
    Ok(json!({
        "name": name,
        "system": structure.system.name,
        "components": components,
        "connections": connections,
        "roles": roles,
        "length": length,
    }))
}

fn variable(v: &ScalarVariable, description: &ModelDescription) -> Json {
    let base_type = v.base_type();
    let (start, min, max) = match &v.value {
        VariableValue::Real(real) => {
            let (min, max) = v.real_range(description);
            (
                real.start.map(Json::from),
                min.map(Json::from),
                max.map(Json::from),
            )
        }
        VariableValue::Integer(integer) => (
            integer.start.map(Json::from),
            integer.min.map(Json::from),
            integer.max.map(Json::from),
        ),
        VariableValue::Boolean(boolean) => (boolean.start.map(Json::from), None, None),
        VariableValue::String(string) => (string.start.clone().map(Json::from), None, None),
    };
    let items: Vec<Json> = if base_type == BaseType::Enumeration {
        description
            .enumeration_items(v)
            .unwrap_or_default()
            .iter()
            .map(|item| json!({"name": item.name, "value": item.value}))
            .collect()
    } else {
        Vec::new()
    };
    json!({
        "name": v.name,
        "causality": v.causality.as_str(),
        "variability": v.variability.as_str(),
        "type": base_type.to_string(),
        "unit": v.unit(description),
        // As `display = factor * value + offset`.
        "display_unit": v.display_unit_definition(description).map_or(Json::Null, |d| {
            json!({"name": d.name, "factor": d.factor, "offset": d.offset})
        }),
        "start": start,
        "min": min,
        "max": max,
        "description": v.description,
        "items": items,
    })
}
