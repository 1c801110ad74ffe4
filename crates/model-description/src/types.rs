//! The typed subset of the FMI 2.0 model description schema that co-simulation FMUs use.

use serde::Deserialize;

/// `<fmiModelDescription>`, the root element.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@author", default)]
    pub author: Option<String>,
    #[serde(rename = "@version", default)]
    pub version: Option<String>,
    #[serde(rename = "@generationTool", default)]
    pub generation_tool: Option<String>,
    #[serde(rename = "@variableNamingConvention", default)]
    pub variable_naming_convention: Option<String>,
    #[serde(rename = "@numberOfEventIndicators", default)]
    pub number_of_event_indicators: Option<u32>,
    #[serde(rename = "CoSimulation", default)]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "ModelExchange", default)]
    pub model_exchange: Option<ModelExchangeMarker>,
    #[serde(rename = "UnitDefinitions", default)]
    pub unit_definitions: UnitDefinitions,
    #[serde(rename = "TypeDefinitions", default)]
    pub type_definitions: TypeDefinitions,
    #[serde(rename = "LogCategories", default)]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// Only its presence matters: this project's FMUs are co-simulation only.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ModelExchangeMarker {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

/// `<CoSimulation>` and its capability flags.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit>` with its SI base-unit exponents and display units.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", default)]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default)]
    pub kg: i32,
    #[serde(rename = "@m", default)]
    pub m: i32,
    #[serde(rename = "@s", default)]
    pub s: i32,
    #[serde(rename = "@A", default)]
    pub a: i32,
    #[serde(rename = "@K", default)]
    pub k: i32,
    #[serde(rename = "@mol", default)]
    pub mol: i32,
    #[serde(rename = "@cd", default)]
    pub cd: i32,
    #[serde(rename = "@rad", default)]
    pub rad: i32,
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

/// A display unit: `display = factor * value + offset`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: only Real types (quantity, unit, display unit) are used here.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "Real", default)]
    pub real: Option<RealAttributes>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<LogCategory>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct LogCategory {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    #[serde(rename = "@tolerance", default)]
    pub tolerance: Option<f64>,
    #[serde(rename = "@stepSize", default)]
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@causality", default)]
    pub causality: Causality,
    #[serde(rename = "@variability", default)]
    pub variability: Variability,
    #[serde(rename = "@initial", default)]
    pub initial: Option<Initial>,
    #[serde(rename = "$value")]
    pub value: VariableValue,
}

impl ScalarVariable {
    /// The base type of the variable.
    pub fn kind(&self) -> ValueKind {
        match self.value {
            VariableValue::Real(_) => ValueKind::Real,
            VariableValue::Integer(_) => ValueKind::Integer,
            VariableValue::Boolean(_) => ValueKind::Boolean,
            VariableValue::String(_) => ValueKind::String,
        }
    }

    /// The unit of a Real variable: its own, or the one of its declared type.
    pub fn unit<'a>(&'a self, description: &'a ModelDescription) -> Option<&'a str> {
        let VariableValue::Real(real) = &self.value else {
            return None;
        };
        real.unit.as_deref().or_else(|| {
            description
                .declared_type(real.declared_type.as_deref()?)
                .and_then(|t| t.unit.as_deref())
        })
    }

    /// The display unit of a Real variable: its own, or the one of its declared type.
    pub fn display_unit<'a>(&'a self, description: &'a ModelDescription) -> Option<&'a str> {
        let VariableValue::Real(real) = &self.value else {
            return None;
        };
        real.display_unit.as_deref().or_else(|| {
            description
                .declared_type(real.declared_type.as_deref()?)
                .and_then(|t| t.display_unit.as_deref())
        })
    }
}

impl ModelDescription {
    /// The Real attributes of a `<SimpleType>` by name.
    pub fn declared_type(&self, name: &str) -> Option<&RealAttributes> {
        self.type_definitions
            .simple_types
            .iter()
            .find(|t| t.name == name)
            .and_then(|t| t.real.as_ref())
    }

    /// The variable with the given name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
    }

    /// The co-simulation model identifier, if the FMU supports co-simulation.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.as_str())
    }
}

/// The base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ValueKind {
    Real,
    Integer,
    Boolean,
    String,
}

impl ValueKind {
    /// The four kinds in declaration order.
    pub const ALL: [ValueKind; 4] = [
        ValueKind::Real,
        ValueKind::Integer,
        ValueKind::Boolean,
        ValueKind::String,
    ];

    /// Position in [`ValueKind::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for ValueKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ValueKind::Real => "Real",
            ValueKind::Integer => "Integer",
            ValueKind::Boolean => "Boolean",
            ValueKind::String => "String",
        })
    }
}

/// The typed element inside a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub enum VariableValue {
    Real(RealAttributes),
    Integer(IntegerAttributes),
    Boolean(BooleanAttributes),
    String(StringAttributes),
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct RealAttributes {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    #[serde(rename = "@unit", default)]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<f64>,
    #[serde(rename = "@max", default)]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default)]
    pub nominal: Option<f64>,
    #[serde(rename = "@start", default)]
    pub start: Option<f64>,
    #[serde(rename = "@derivative", default)]
    pub derivative: Option<u32>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct IntegerAttributes {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<i32>,
    #[serde(rename = "@max", default)]
    pub max: Option<i32>,
    #[serde(rename = "@start", default)]
    pub start: Option<i32>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct BooleanAttributes {
    #[serde(rename = "@start", default)]
    pub start: Option<bool>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct StringAttributes {
    #[serde(rename = "@start", default)]
    pub start: Option<String>,
}

/// `causality` of a variable (FMI 2.0 section 2.2.7).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// `variability` of a variable.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    #[default]
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", default)]
    pub outputs: UnknownList,
    #[serde(rename = "Derivatives", default)]
    pub derivatives: UnknownList,
    #[serde(rename = "InitialUnknowns", default)]
    pub initial_unknowns: UnknownList,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct UnknownList {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown index="..." dependencies="...">`: indices are 1-based positions in ModelVariables.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: usize,
    #[serde(rename = "@dependencies", default)]
    pub dependencies: Option<String>,
}

impl Unknown {
    /// The dependency indices; `None` when the attribute is absent (depends on everything).
    pub fn dependency_indices(&self) -> Option<Result<Vec<usize>, String>> {
        self.dependencies.as_ref().map(|list| {
            list.split_whitespace()
                .map(|token| {
                    token
                        .parse::<usize>()
                        .map_err(|_| format!("dependency \"{token}\" is not an index"))
                })
                .collect()
        })
    }
}
