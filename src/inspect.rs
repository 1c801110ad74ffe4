//! `ship-cosim inspect`: an FMU's variables with their types, units and ranges (SI and display
//! units side by side), its enumeration types with their items; or a system's components,
//! connections and Gauss-Seidel order.

use cosim::ssp::SystemStructure;
use model_description::{BaseType, ModelDescription, ScalarVariable, VariableValue};
use std::fmt::Write as _;

/// The text `inspect` prints for an FMU.
pub fn describe_fmu(description: &ModelDescription) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} ({}), FMI {}, GUID {}",
        description.model_name,
        description.model_identifier().unwrap_or("?"),
        description.fmi_version,
        description.guid
    );
    if let Some(about) = &description.description {
        let _ = writeln!(text, "{about}");
    }
    let rows: Vec<[String; 8]> = description
        .model_variables
        .variables
        .iter()
        .map(|variable| row(variable, description))
        .collect();
    let header = [
        "variable",
        "vr",
        "type",
        "causality",
        "variability",
        "start",
        "min",
        "max",
    ]
    .map(String::from);
    let mut widths = header.clone().map(|h| h.chars().count());
    for row in &rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    for row in std::iter::once(&header).chain(&rows) {
        let cells: Vec<String> = row
            .iter()
            .zip(widths)
            .map(|(cell, width)| format!("{cell:<width$}"))
            .collect();
        let _ = writeln!(text, "{}", cells.join("  ").trim_end());
    }
    for simple_type in &description.type_definitions.simple_types {
        if let Some(enumeration) = &simple_type.enumeration {
            let items: Vec<String> = enumeration
                .items
                .iter()
                .map(|item| format!("{} = {}", item.name, item.value))
                .collect();
            let _ = writeln!(
                text,
                "enumeration {}: {}",
                simple_type.name,
                items.join(", ")
            );
        }
    }
    text
}

/// One variable: name, value reference, type, causality, variability, start, min, max.
fn row(variable: &ScalarVariable, description: &ModelDescription) -> [String; 8] {
    let base_type = variable.base_type();
    let type_name = match (base_type, variable.declared_type()) {
        (BaseType::Enumeration, Some(declared)) => format!("Enumeration ({declared})"),
        _ => base_type.to_string(),
    };
    let (start, min, max) = match &variable.value {
        VariableValue::Real(real) => {
            let shown = |value: Option<f64>| {
                value.map_or(String::new(), |v| real_text(v, variable, description))
            };
            let (min, max) = variable.real_range(description);
            (shown(real.start), shown(min), shown(max))
        }
        VariableValue::Integer(integer) => {
            let items = description.enumeration_items(variable).unwrap_or_default();
            let shown = |value: Option<i32>| {
                value.map_or(String::new(), |v| {
                    match items.iter().find(|item| item.value == v) {
                        Some(item) => format!("{v} ({})", item.name),
                        None => v.to_string(),
                    }
                })
            };
            (shown(integer.start), shown(integer.min), shown(integer.max))
        }
        VariableValue::Boolean(boolean) => (
            boolean.start.map(|b| b.to_string()).unwrap_or_default(),
            String::new(),
            String::new(),
        ),
        VariableValue::String(string) => (
            string
                .start
                .as_ref()
                .map(|s| format!("{s:?}"))
                .unwrap_or_default(),
            String::new(),
            String::new(),
        ),
    };
    [
        variable.name.clone(),
        variable.value_reference.to_string(),
        type_name,
        variable.causality.as_str().to_string(),
        variable.variability.as_str().to_string(),
        start,
        min,
        max,
    ]
}

/// A Real value in its SI unit, and in its display unit where it has one:
/// `0.174533 rad (10 deg)`.
fn real_text(value: f64, variable: &ScalarVariable, description: &ModelDescription) -> String {
    let unit = variable.unit(description);
    let si = match unit {
        Some(unit) => format!("{} {unit}", number(value)),
        None => number(value),
    };
    match variable.display_unit_definition(description) {
        // FMI 2.0: value in the display unit = factor * value in the unit + offset.
        Some(display) => format!(
            "{si} ({} {})",
            number(display.factor * value + display.offset),
            display.name
        ),
        None => si,
    }
}

/// A number with at most six significant digits, without trailing zeros.
fn number(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return value.to_string();
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (5 - magnitude).clamp(0, 15) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The text `inspect` prints for a system.
pub fn describe_system(structure: &SystemStructure) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "system \"{}\" in {}",
        structure.system.name,
        structure.ssd_file.display()
    );
    for component in &structure.system.components {
        match structure.component_file(component) {
            Ok(file) => {
                let _ = writeln!(text, "  component {}: {}", component.name, file.display());
            }
            Err(message) => {
                let _ = writeln!(text, "  component {}: {message}", component.name);
            }
        }
    }
    for connection in &structure.system.connections {
        if let Some(flow) = structure.system.flow(connection) {
            let _ = writeln!(text, "  {} -> {}", flow.from, flow.to);
        }
    }
    let order = cosim::schedule::execution_order(&structure.system);
    let _ = writeln!(
        text,
        "  Gauss-Seidel order: {}",
        order.names(&structure.system).join(", ")
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contract(id: &str) -> ModelDescription {
        model_description::read(model_description::contract(id)).unwrap()
    }

    fn line_of<'a>(text: &'a str, variable: &str) -> &'a str {
        text.lines()
            .find(|line| line.split_whitespace().next() == Some(variable))
            .unwrap_or_else(|| panic!("no line for {variable} in\n{text}"))
    }

    #[test]
    fn start_min_and_max_show_si_and_display_units() {
        let text = describe_fmu(&contract("RcsController"));
        let c_max = line_of(&text, "c_max");
        assert!(c_max.contains("0.174533 rad (10 deg)"), "{c_max}");
        let text = describe_fmu(&contract("SteeringGear"));
        let db = line_of(&text, "DB");
        assert!(db.contains("0.0174533 rad (1 deg)"), "{db}");
        let f1 = line_of(&text, "f1");
        assert!(f1.contains("Real"), "{f1}");
    }

    #[test]
    fn enumerations_show_their_items() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/foreign-fmu/modelDescription.xml"
        );
        let text = describe_fmu(&model_description::read(path).unwrap());
        let mode = line_of(&text, "mode");
        assert!(mode.contains("Enumeration (Mode)"), "{mode}");
        assert!(mode.contains("1 (pass)"), "{mode}");
        assert!(
            text.contains("enumeration Mode: pass = 1, invert = 2, hold = 3"),
            "{text}"
        );
        let oil = line_of(&text, "oil_temperature");
        assert!(oil.contains("313.15 K (40 degC)"), "{oil}");
    }

    #[test]
    fn numbers_keep_six_significant_digits() {
        assert_eq!(number(0.17453292519943295), "0.174533");
        assert_eq!(number(10.000000000000002), "10");
        assert_eq!(number(313.15), "313.15");
        assert_eq!(number(-2.5e-7), "-0.00000025");
        assert_eq!(number(0.0), "0");
    }
}
