//! Checks of a model description beyond what `fmpy validate` covers.
//!
//! fmpy 0.3.32 validates the schema and the ModelStructure but not, for example, that value
//! references are unique per type or that inputs carry no `initial` attribute (the standard
//! forbids both). These checks run in the build script of every FMU crate, so a broken
//! description fails the build, and again in the test suite against the packed FMUs.

use crate::{Causality, Initial, ModelDescription, ValueKind, Variability, VariableValue};
use std::collections::{HashMap, HashSet};

/// Every problem found, one sentence each; empty when the description is sound.
pub fn problems(description: &ModelDescription) -> Vec<String> {
    let mut problems = Vec::new();
    let variables = &description.model_variables.variables;

    match &description.co_simulation {
        None => problems.push("no <CoSimulation> element".to_string()),
        Some(cs) if cs.model_identifier.is_empty() => {
            problems.push("<CoSimulation> has an empty modelIdentifier".to_string())
        }
        Some(_) => {}
    }
    if description.model_exchange.is_some() {
        problems
            .push("declares <ModelExchange>, which this export layer does not implement".into());
    }
    if description.guid.trim().is_empty() {
        problems.push("empty guid".to_string());
    }

    let mut names = HashSet::new();
    let mut references: HashMap<(ValueKind, u32), &str> = HashMap::new();
    let units: HashSet<&str> = description
        .unit_definitions
        .units
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    let types: HashSet<&str> = description
        .type_definitions
        .simple_types
        .iter()
        .map(|t| t.name.as_str())
        .collect();

    for variable in variables {
        let name = variable.name.as_str();
        if !names.insert(name) {
            problems.push(format!("variable name \"{name}\" is declared twice"));
        }
        if name == "time" {
            problems.push("a variable named \"time\" confuses FMIL-based tools".to_string());
        }
        let key = (variable.kind(), variable.value_reference);
        if let Some(other) = references.insert(key, name) {
            problems.push(format!(
                "{} value reference {} is used by both \"{other}\" and \"{name}\"",
                key.0, key.1
            ));
        }
        if variable.causality == Causality::Input && variable.initial.is_some() {
            problems.push(format!(
                "input \"{name}\" has an initial attribute, which FMI 2.0 forbids for inputs"
            ));
        }
        let start_present = match &variable.value {
            VariableValue::Real(r) => r.start.is_some(),
            VariableValue::Integer(i) => i.start.is_some(),
            VariableValue::Boolean(b) => b.start.is_some(),
            VariableValue::String(s) => s.start.is_some(),
        };
        let start_required = matches!(variable.causality, Causality::Parameter | Causality::Input)
            || variable.variability == Variability::Constant
            || matches!(variable.initial, Some(Initial::Exact | Initial::Approx));
        if start_required && !start_present {
            problems.push(format!("\"{name}\" needs a start value"));
        }
        if variable.initial == Some(Initial::Calculated) && start_present {
            problems.push(format!(
                "\"{name}\" has initial=\"calculated\" and must not have a start value"
            ));
        }
        if variable.causality == Causality::Parameter
            && !matches!(
                variable.variability,
                Variability::Fixed | Variability::Tunable
            )
        {
            problems.push(format!("parameter \"{name}\" must be fixed or tunable"));
        }
        match &variable.value {
            VariableValue::Real(real) => {
                for (what, value) in [("start", real.start), ("min", real.min), ("max", real.max)] {
                    if value.is_some_and(|v| !v.is_finite()) {
                        problems.push(format!("\"{name}\": {what} is not finite"));
                    }
                }
                if let (Some(start), Some(min)) = (real.start, real.min) {
                    if start < min {
                        problems.push(format!("\"{name}\": start {start} is below min {min}"));
                    }
                }
                if let (Some(start), Some(max)) = (real.start, real.max) {
                    if start > max {
                        problems.push(format!("\"{name}\": start {start} is above max {max}"));
                    }
                }
                if let Some(unit) = &real.unit {
                    if !units.contains(unit.as_str()) {
                        problems.push(format!("\"{name}\": unit \"{unit}\" is not defined"));
                    }
                }
                if let Some(declared) = &real.declared_type {
                    if !types.contains(declared.as_str()) {
                        problems.push(format!(
                            "\"{name}\": declaredType \"{declared}\" is not defined"
                        ));
                    }
                }
                if let (Some(unit), Some(display)) = (
                    variable.unit(description),
                    variable.display_unit(description),
                ) {
                    let known = description
                        .unit_definitions
                        .units
                        .iter()
                        .find(|u| u.name == unit)
                        .is_some_and(|u| u.display_units.iter().any(|d| d.name == display));
                    if !known {
                        problems.push(format!(
                            "\"{name}\": display unit \"{display}\" is not defined for unit \"{unit}\""
                        ));
                    }
                }
            }
            VariableValue::Integer(integer) => {
                if let (Some(start), Some(min)) = (integer.start, integer.min) {
                    if start < min {
                        problems.push(format!("\"{name}\": start {start} is below min {min}"));
                    }
                }
                if let (Some(start), Some(max)) = (integer.start, integer.max) {
                    if start > max {
                        problems.push(format!("\"{name}\": start {start} is above max {max}"));
                    }
                }
            }
            VariableValue::Boolean(_) | VariableValue::String(_) => {}
        }
    }

    // ModelStructure: exactly the outputs, in order, once each; indices in range.
    let output_indices: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    let listed: Vec<usize> = description
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    if listed != output_indices {
        problems.push(format!(
            "ModelStructure/Outputs lists indices {listed:?}, the outputs are at {output_indices:?}"
        ));
    }
    let expected_initial: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i + 1)
        .collect();
    let listed_initial: Vec<usize> = description
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    if listed_initial != expected_initial {
        problems.push(format!(
            "ModelStructure/InitialUnknowns lists indices {listed_initial:?}, expected {expected_initial:?}"
        ));
    }
    let all_unknowns = description
        .model_structure
        .outputs
        .unknowns
        .iter()
        .chain(&description.model_structure.initial_unknowns.unknowns);
    for unknown in all_unknowns {
        if let Some(deps) = unknown.dependency_indices() {
            match deps {
                Err(message) => problems.push(format!("Unknown {}: {message}", unknown.index)),
                Ok(deps) => {
                    for dep in deps {
                        if dep == 0 || dep > variables.len() {
                            problems.push(format!(
                                "Unknown {}: dependency {dep} is out of range",
                                unknown.index
                            ));
                        }
                    }
                }
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOUND: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit></UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0" unit="rad" displayUnit="deg"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Real start="1" min="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed"><Integer start="1" min="1" max="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    fn problems_of(text: &str) -> Vec<String> {
        problems(&crate::parse(text, "test").expect("parses"))
    }

    #[test]
    fn a_sound_description_has_no_problems() {
        assert_eq!(problems_of(SOUND), Vec::<String>::new());
    }

    #[test]
    fn duplicate_value_reference_of_the_same_type_is_reported() {
        let text = SOUND.replace(
            r#"name="k" valueReference="2""#,
            r#"name="k" valueReference="1""#,
        );
        let found = problems_of(&text);
        assert!(
            found.iter().any(|p| p.contains("value reference 1")),
            "{found:?}"
        );
    }

    #[test]
    fn initial_on_an_input_is_reported() {
        let text = SOUND.replace(
            r#"causality="input" variability="continuous""#,
            r#"causality="input" variability="continuous" initial="exact""#,
        );
        let found = problems_of(&text);
        assert!(
            found.iter().any(|p| p.contains("initial attribute")),
            "{found:?}"
        );
    }

    #[test]
    fn wrong_model_structure_is_reported() {
        let text = SOUND.replace(
            r#"<Outputs><Unknown index="2" dependencies=""/></Outputs>"#,
            "<Outputs/>",
        );
        let found = problems_of(&text);
        assert!(
            found.iter().any(|p| p.contains("ModelStructure/Outputs")),
            "{found:?}"
        );
    }

    #[test]
    fn undefined_display_unit_and_bad_start_are_reported() {
        let text = SOUND
            .replace(r#"displayUnit="deg""#, r#"displayUnit="grad""#)
            .replace(r#"<Integer start="1""#, r#"<Integer start="3""#);
        let found = problems_of(&text);
        assert!(found.iter().any(|p| p.contains("\"grad\"")), "{found:?}");
        assert!(found.iter().any(|p| p.contains("above max")), "{found:?}");
    }
}
