//! Checks of a model description beyond what `fmpy validate` covers.
//!
//! fmpy 0.3.32 validates the schema and the ModelStructure but not, for example, that inputs
//! carry no `initial` attribute (the standard forbids it), that alias variables agree, or that
//! an Enumeration's start value is one of its items. These checks run in the build script of
//! every FMU crate, so a broken description fails the build, again in the test suite against
//! the packed FMUs, and on descriptions of other tools' FMUs.
//!
//! Variables that share a value reference and a kind are aliases, which FMI 2.0 allows (an
//! Enumeration shares the Integers' references); the kit's own FMUs have none, which
//! [`codegen`](crate::codegen) enforces.

use crate::{
    BaseType, Causality, EnumerationType, Initial, IntegerAttributes, ModelDescription,
    RealAttributes, ScalarVariable, ValueKind, Variability, VariableValue,
};
use std::collections::{BTreeSet, HashMap, HashSet};
use std::fmt::Display;

/// Every problem found, one sentence each; empty when the description is sound.
///
/// The families of checks run in a fixed order (the description as a whole, the declared
/// types, each variable in the order of ModelVariables, the ModelStructure), so the list is
/// the same on every run and reads from the top of the file to its end.
pub fn problems(description: &ModelDescription) -> Vec<String> {
    let mut problems = Vec::new();
    check_interface(description, &mut problems);
    let types = declared_types(description, &mut problems);
    check_variables(description, &types, &mut problems);
    check_outputs(description, &mut problems);
    check_initial_unknowns(description, &mut problems);
    check_unknown_indices(description, &mut problems);
    problems
}

/// The base type of every `<SimpleType>` by name (`None`: it has no type element).
type DeclaredTypes<'a> = HashMap<&'a str, Option<BaseType>>;

/// The FMU kind the export layer implements (co-simulation only) and a GUID to check
/// instantiation against.
fn check_interface(description: &ModelDescription, problems: &mut Vec<String>) {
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
}

/// The `<SimpleType>`s: each declared once with a type element, enumerations with distinct
/// items. Returns their base types for the variables' `declaredType` check.
fn declared_types<'a>(
    description: &'a ModelDescription,
    problems: &mut Vec<String>,
) -> DeclaredTypes<'a> {
    let mut types = DeclaredTypes::new();
    for simple in &description.type_definitions.simple_types {
        let name = simple.name.as_str();
        if types.insert(name, simple.base_type()).is_some() {
            problems.push(format!("type \"{name}\" is declared twice"));
        }
        if simple.base_type().is_none() {
            problems.push(format!("type \"{name}\" has no type element"));
        }
        if let Some(enumeration) = &simple.enumeration {
            check_enumeration_items(name, enumeration, problems);
        }
    }
    types
}

/// An enumeration type needs items, and an item's name and value each identify it.
fn check_enumeration_items(name: &str, enumeration: &EnumerationType, problems: &mut Vec<String>) {
    if enumeration.items.is_empty() {
        problems.push(format!("enumeration type \"{name}\" has no items"));
    }
    let mut item_names = HashSet::new();
    let mut item_values = HashSet::new();
    for item in &enumeration.items {
        if !item_names.insert(item.name.as_str()) {
            problems.push(format!(
                "enumeration type \"{name}\": item name \"{}\" is declared twice",
                item.name
            ));
        }
        if !item_values.insert(item.value) {
            problems.push(format!(
                "enumeration type \"{name}\": item value {} is declared twice",
                item.value
            ));
        }
    }
}

/// Every variable in the order of ModelVariables, all checks of one variable before the next
/// variable's.
fn check_variables(
    description: &ModelDescription,
    types: &DeclaredTypes<'_>,
    problems: &mut Vec<String>,
) {
    let mut names = HashSet::new();
    // The first variable of each value reference, which later aliases are compared with.
    let mut references: HashMap<(ValueKind, u32), &ScalarVariable> = HashMap::new();
    let units: HashSet<&str> = description
        .unit_definitions
        .units
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    for variable in &description.model_variables.variables {
        check_name(variable, &mut names, problems);
        check_alias(variable, &mut references, problems);
        check_declared_type(variable, types, problems);
        check_attribute_combination(variable, problems);
        match &variable.value {
            VariableValue::Real(real) => {
                check_real(description, variable, real, &units, problems);
            }
            VariableValue::Integer(integer) => {
                check_integer(description, variable, integer, problems);
            }
            VariableValue::Boolean(_) | VariableValue::String(_) => {}
        }
    }
}

/// Names identify variables, and `time` is what FMIL-based tools call the independent
/// variable.
fn check_name<'a>(
    variable: &'a ScalarVariable,
    names: &mut HashSet<&'a str>,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
    if !names.insert(name) {
        problems.push(format!("variable name \"{name}\" is declared twice"));
    }
    if name == "time" {
        problems.push("a variable named \"time\" confuses FMIL-based tools".to_string());
    }
}

/// A variable that shares the kind and value reference of an earlier one is its alias.
fn check_alias<'a>(
    variable: &'a ScalarVariable,
    references: &mut HashMap<(ValueKind, u32), &'a ScalarVariable>,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
    let key = (variable.kind(), variable.value_reference);
    if let Some(first) = references.get(&key) {
        // An alias: one value, so two start values must agree.
        if let (Some(a), Some(b)) = (start_text(first), start_text(variable)) {
            if a != b {
                problems.push(format!(
                    "aliases \"{}\" and \"{name}\" ({} value reference {}) have different start values {a} and {b}",
                    first.name, key.0, key.1
                ));
            }
        }
    } else {
        references.insert(key, variable);
    }
}

/// A `declaredType` names a declared `<SimpleType>` of the variable's own base type.
fn check_declared_type(
    variable: &ScalarVariable,
    types: &DeclaredTypes<'_>,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
    if let Some(declared) = variable.declared_type() {
        match types.get(declared) {
            None => problems.push(format!(
                "\"{name}\": declaredType \"{declared}\" is not defined"
            )),
            Some(Some(base)) if *base != variable.base_type() => problems.push(format!(
                "\"{name}\": declaredType \"{declared}\" is a {base} type, the variable is {}",
                variable.base_type()
            )),
            Some(_) => {}
        }
    }
}

/// What FMI 2.0 allows or demands of a combination of causality, variability and initial,
/// including whether a start value must or must not be given.
fn check_attribute_combination(variable: &ScalarVariable, problems: &mut Vec<String>) {
    let name = variable.name.as_str();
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
}

/// A Real's start and limits, its unit and display unit, and the state it is the derivative
/// of.
fn check_real(
    description: &ModelDescription,
    variable: &ScalarVariable,
    real: &RealAttributes,
    units: &HashSet<&str>,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
    for (what, value) in [("start", real.start), ("min", real.min), ("max", real.max)] {
        if value.is_some_and(|v| !v.is_finite()) {
            problems.push(format!("\"{name}\": {what} is not finite"));
        }
    }
    check_start_within_limits(name, real.start, real.min, real.max, problems);
    if let Some(unit) = &real.unit {
        if !units.contains(unit.as_str()) {
            problems.push(format!("\"{name}\": unit \"{unit}\" is not defined"));
        }
    }
    if let Some(index) = real.derivative {
        check_derivative_attribute(description, name, index, problems);
    }
    check_display_unit(description, variable, problems);
}

/// The `derivative` attribute is the 1-based index of the Real variable it is the derivative
/// of.
fn check_derivative_attribute(
    description: &ModelDescription,
    name: &str,
    index: u32,
    problems: &mut Vec<String>,
) {
    let state = usize::try_from(index)
        .ok()
        .and_then(|i| i.checked_sub(1))
        .and_then(|i| description.model_variables.variables.get(i));
    if state.is_none_or(|s| s.kind() != ValueKind::Real) {
        problems.push(format!(
            "\"{name}\": derivative {index} is not the index of a Real variable"
        ));
    }
}

/// A display unit (the variable's own or its declared type's) is one of its unit's.
fn check_display_unit(
    description: &ModelDescription,
    variable: &ScalarVariable,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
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

/// An Integer's (or Enumeration's) start names an item of its enumeration and lies within
/// limits that are in order.
fn check_integer(
    description: &ModelDescription,
    variable: &ScalarVariable,
    integer: &IntegerAttributes,
    problems: &mut Vec<String>,
) {
    let name = variable.name.as_str();
    if let (Some(start), Some(items)) = (integer.start, description.enumeration_items(variable)) {
        if !items.iter().any(|item| item.value == start) {
            problems.push(format!(
                "\"{name}\": start {start} is not the value of an item of \"{}\"",
                variable.declared_type().unwrap_or_default()
            ));
        }
    }
    if let (Some(min), Some(max)) = (integer.min, integer.max) {
        if min > max {
            problems.push(format!("\"{name}\": min {min} is above max {max}"));
        }
    }
    check_start_within_limits(name, integer.start, integer.min, integer.max, problems);
}

/// `min <= start <= max` where both sides are given (Real and Integer alike).
fn check_start_within_limits<T: PartialOrd + Display>(
    name: &str,
    start: Option<T>,
    min: Option<T>,
    max: Option<T>,
    problems: &mut Vec<String>,
) {
    if let (Some(start), Some(min)) = (&start, min) {
        if *start < min {
            problems.push(format!("\"{name}\": start {start} is below min {min}"));
        }
    }
    if let (Some(start), Some(max)) = (&start, max) {
        if *start > max {
            problems.push(format!("\"{name}\": start {start} is above max {max}"));
        }
    }
}

/// The 1-based indices of the variables that satisfy `keep`, in the order of ModelVariables.
fn indices_where(
    variables: &[ScalarVariable],
    keep: impl Fn(&ScalarVariable) -> bool,
) -> Vec<usize> {
    variables
        .iter()
        .enumerate()
        .filter(|(_, v)| keep(v))
        .map(|(i, _)| i + 1)
        .collect()
}

/// ModelStructure/Outputs: exactly the outputs, in order, once each.
fn check_outputs(description: &ModelDescription, problems: &mut Vec<String>) {
    let output_indices = indices_where(&description.model_variables.variables, |v| {
        v.causality == Causality::Output
    });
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
}

/// Whether `initial` (as written or by default) leaves the start value to the FMU.
fn approx_or_calculated(variable: &ScalarVariable) -> bool {
    matches!(
        variable.initial_or_default(),
        Some(Initial::Approx | Initial::Calculated)
    )
}

/// ModelStructure/InitialUnknowns: the outputs and the states and derivatives (of
/// ModelStructure/Derivatives) whose initial is approx or calculated, and the calculated
/// parameters; in the order of ModelVariables.
fn check_initial_unknowns(description: &ModelDescription, problems: &mut Vec<String>) {
    let expected_initial = expected_initial_unknowns(description, problems);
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
}

/// The indices InitialUnknowns must list, sorted. A ModelStructure/Derivatives entry whose
/// variable has no `derivative` attribute is reported on the way and names no state.
fn expected_initial_unknowns(
    description: &ModelDescription,
    problems: &mut Vec<String>,
) -> Vec<usize> {
    let variables = &description.model_variables.variables;
    let mut expected_initial: BTreeSet<usize> = indices_where(variables, |v| {
        (v.causality == Causality::Output && approx_or_calculated(v))
            || v.causality == Causality::CalculatedParameter
    })
    .into_iter()
    .collect();
    for unknown in &description.model_structure.derivatives.unknowns {
        let Some(derivative) = unknown.index.checked_sub(1).and_then(|i| variables.get(i)) else {
            continue;
        };
        let state = match &derivative.value {
            VariableValue::Real(real) => real.derivative,
            _ => None,
        };
        let Some(state) = state else {
            problems.push(format!(
                "\"{}\" is listed in ModelStructure/Derivatives but has no derivative attribute",
                derivative.name
            ));
            continue;
        };
        if approx_or_calculated(derivative) {
            expected_initial.insert(unknown.index);
        }
        let state_index = state as usize;
        if variables
            .get(state_index.wrapping_sub(1))
            .is_some_and(approx_or_calculated)
        {
            expected_initial.insert(state_index);
        }
    }
    expected_initial.into_iter().collect()
}

/// Every Unknown of the ModelStructure, and each of its dependencies, is the index of a
/// variable.
fn check_unknown_indices(description: &ModelDescription, problems: &mut Vec<String>) {
    let variable_count = description.model_variables.variables.len();
    let structure = &description.model_structure;
    let all_unknowns = structure
        .outputs
        .unknowns
        .iter()
        .chain(&structure.derivatives.unknowns)
        .chain(&structure.initial_unknowns.unknowns);
    for unknown in all_unknowns {
        if unknown.index == 0 || unknown.index > variable_count {
            problems.push(format!("Unknown {} is out of range", unknown.index));
        }
        if let Some(deps) = unknown.dependency_indices() {
            match deps {
                Err(message) => problems.push(format!("Unknown {}: {message}", unknown.index)),
                Ok(deps) => {
                    for dep in deps {
                        if dep == 0 || dep > variable_count {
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
}

/// The start value of a variable as text, to compare aliases.
fn start_text(variable: &ScalarVariable) -> Option<String> {
    match &variable.value {
        VariableValue::Real(r) => r.start.map(|s| format!("{s:?}")),
        VariableValue::Integer(i) => i.start.map(|s| s.to_string()),
        VariableValue::Boolean(b) => b.start.map(|s| s.to_string()),
        VariableValue::String(s) => s.start.as_ref().map(|s| format!("{s:?}")),
    }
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
    fn aliases_with_different_start_values_are_reported() {
        // k shares u's Real value reference 0: an alias, whose start 1 contradicts u's 0.
        let text = SOUND.replace(
            r#"name="k" valueReference="2""#,
            r#"name="k" valueReference="0""#,
        );
        let found = problems_of(&text);
        assert!(
            found
                .iter()
                .any(|p| p.contains("aliases \"u\" and \"k\" (Real value reference 0)")),
            "{found:?}"
        );
        // The same start value is a sound alias.
        let agreeing = text.replace(
            r#"<Real start="1" min="0"/>"#,
            r#"<Real start="0" min="0"/>"#,
        );
        assert_eq!(problems_of(&agreeing), Vec::<String>::new());
    }

    const ENUMERATION: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
  <CoSimulation modelIdentifier="M"/>
  <TypeDefinitions>
    <SimpleType name="E"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="e" valueReference="0" causality="parameter" variability="fixed"><Enumeration declaredType="E" start="2"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    #[test]
    fn a_sound_enumeration_has_no_problems() {
        assert_eq!(problems_of(ENUMERATION), Vec::<String>::new());
    }

    #[test]
    fn an_enumeration_start_that_is_no_item_is_reported() {
        let found = problems_of(&ENUMERATION.replace(
            r#"start="2"/></ScalarVariable>
    <ScalarVariable name="n""#,
            r#"start="3"/></ScalarVariable>
    <ScalarVariable name="n""#,
        ));
        assert_eq!(
            found,
            ["\"e\": start 3 is not the value of an item of \"E\""],
            "{found:?}"
        );
    }

    #[test]
    fn an_enumeration_shares_the_integer_value_references() {
        let found = problems_of(&ENUMERATION.replace(
            r#"name="n" valueReference="1""#,
            r#"name="n" valueReference="0""#,
        ));
        // Same start (2): a sound alias of an Integer and an Enumeration.
        assert_eq!(found, Vec::<String>::new());
        let conflicting = ENUMERATION
            .replace(
                r#"name="n" valueReference="1""#,
                r#"name="n" valueReference="0""#,
            )
            .replace(r#"<Integer start="2"/>"#, r#"<Integer start="1"/>"#);
        let found = problems_of(&conflicting);
        assert!(
            found
                .iter()
                .any(|p| p.contains("aliases \"e\" and \"n\" (Integer value reference 0)")),
            "{found:?}"
        );
    }

    #[test]
    fn bad_enumeration_types_are_reported() {
        let text = ENUMERATION.replace(
            r#"<Item name="b" value="2"/>"#,
            r#"<Item name="a" value="1"/>"#,
        );
        let found = problems_of(&text);
        assert!(
            found
                .iter()
                .any(|p| p.contains("item name \"a\" is declared twice")),
            "{found:?}"
        );
        assert!(
            found
                .iter()
                .any(|p| p.contains("item value 1 is declared twice")),
            "{found:?}"
        );
        let empty = ENUMERATION.replace(
            r#"<Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration>"#,
            "<Enumeration/>",
        );
        let found = problems_of(&empty);
        assert!(
            found.iter().any(|p| p.contains("\"E\" has no items")),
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
