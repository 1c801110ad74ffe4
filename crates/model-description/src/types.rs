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
    #[serde(rename = "VendorAnnotations", default)]
    pub vendor_annotations: Annotations,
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

/// `<SimpleType>`: a named type that variables refer to with `declaredType`. Exactly one of
/// the five options is set in a valid description (the schema's choice); the kit's own FMUs
/// use Real types only.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "Real", default)]
    pub real: Option<RealAttributes>,
    #[serde(rename = "Integer", default)]
    pub integer: Option<IntegerAttributes>,
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<EmptyType>,
    #[serde(rename = "String", default)]
    pub string: Option<EmptyType>,
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<EnumerationType>,
}

impl SimpleType {
    /// The base type of the simple type; `None` when it has no type element.
    pub fn base_type(&self) -> Option<BaseType> {
        if self.real.is_some() {
            Some(BaseType::Real)
        } else if self.integer.is_some() {
            Some(BaseType::Integer)
        } else if self.boolean.is_some() {
            Some(BaseType::Boolean)
        } else if self.string.is_some() {
            Some(BaseType::String)
        } else if self.enumeration.is_some() {
            Some(BaseType::Enumeration)
        } else {
            None
        }
    }
}

/// The `<Boolean/>` and `<String/>` elements of a `<SimpleType>`, which have no attributes.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct EmptyType {}

/// `<Enumeration>` of a `<SimpleType>`: the items that the values of its variables name.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    #[serde(rename = "Item", default)]
    pub items: Vec<EnumerationItem>,
}

impl EnumerationType {
    /// The item with the given name.
    pub fn item(&self, name: &str) -> Option<&EnumerationItem> {
        self.items.iter().find(|item| item.name == name)
    }
}

/// `<Item>` of an enumeration type: a name for one integer value.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub struct EnumerationItem {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

/// `<VendorAnnotations>` of the root and `<Annotations>` of a variable: the names of the tools
/// that annotate; what a tool writes inside its `<Tool>` element is skipped.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Annotations {
    #[serde(rename = "Tool", default)]
    pub tools: Vec<ToolAnnotation>,
}

/// `<Tool name="...">`, with its content skipped.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ToolAnnotation {
    #[serde(rename = "@name")]
    pub name: String,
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
///
/// Read with one optional field per type element, so that unknown children are skipped and a
/// variable without exactly one type element is refused with its name.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawScalarVariable")]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    /// `local` when the attribute is absent.
    pub causality: Causality,
    /// `continuous` when the attribute is absent.
    pub variability: Variability,
    /// As written; [`ScalarVariable::initial_or_default`] applies the standard's defaults.
    pub initial: Option<Initial>,
    /// The type element. An `<Enumeration>` element is read as [`VariableValue::Integer`]
    /// with [`IntegerAttributes::enumeration`] set (see [`ValueKind`]).
    pub value: VariableValue,
    /// The `<Annotations>` child (empty when there is none).
    pub annotations: Annotations,
}

/// The XML shape of `<ScalarVariable>`: one optional field per type element.
#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Causality,
    #[serde(rename = "@variability", default)]
    variability: Variability,
    #[serde(rename = "@initial", default)]
    initial: Option<Initial>,
    #[serde(rename = "Real", default)]
    real: Option<RealAttributes>,
    #[serde(rename = "Integer", default)]
    integer: Option<IntegerAttributes>,
    #[serde(rename = "Boolean", default)]
    boolean: Option<BooleanAttributes>,
    #[serde(rename = "String", default)]
    string: Option<StringAttributes>,
    #[serde(rename = "Enumeration", default)]
    enumeration: Option<EnumerationAttributes>,
    #[serde(rename = "Annotations", default)]
    annotations: Annotations,
}

/// The `<Enumeration>` element of a variable, where `declaredType` is required.
#[derive(Deserialize)]
struct EnumerationAttributes {
    #[serde(rename = "@declaredType")]
    declared_type: String,
    #[serde(rename = "@quantity", default)]
    quantity: Option<String>,
    #[serde(rename = "@min", default)]
    min: Option<i32>,
    #[serde(rename = "@max", default)]
    max: Option<i32>,
    #[serde(rename = "@start", default)]
    start: Option<i32>,
}

impl TryFrom<RawScalarVariable> for ScalarVariable {
    type Error = String;

    fn try_from(raw: RawScalarVariable) -> Result<Self, Self::Error> {
        let mut values = Vec::with_capacity(1);
        values.extend(raw.real.map(VariableValue::Real));
        values.extend(raw.integer.map(VariableValue::Integer));
        values.extend(raw.boolean.map(VariableValue::Boolean));
        values.extend(raw.string.map(VariableValue::String));
        values.extend(raw.enumeration.map(|e| {
            VariableValue::Integer(IntegerAttributes {
                declared_type: Some(e.declared_type),
                quantity: e.quantity,
                min: e.min,
                max: e.max,
                start: e.start,
                enumeration: true,
            })
        }));
        if values.len() != 1 {
            return Err(format!(
                "variable \"{}\" has {} type elements (Real, Integer, Boolean, String or \
                 Enumeration), it needs exactly one",
                raw.name,
                values.len()
            ));
        }
        Ok(ScalarVariable {
            name: raw.name,
            value_reference: raw.value_reference,
            description: raw.description,
            causality: raw.causality,
            variability: raw.variability,
            initial: raw.initial,
            value: values.remove(0),
            annotations: raw.annotations,
        })
    }
}

impl ScalarVariable {
    /// The kind of the variable at the C interface: which fmi2Get/fmi2Set functions carry it
    /// and which value-reference space it is in. An Enumeration is [`ValueKind::Integer`].
    pub fn kind(&self) -> ValueKind {
        match self.value {
            VariableValue::Real(_) => ValueKind::Real,
            VariableValue::Integer(_) => ValueKind::Integer,
            VariableValue::Boolean(_) => ValueKind::Boolean,
            VariableValue::String(_) => ValueKind::String,
        }
    }

    /// The base type of the variable, as its type element names it.
    pub fn base_type(&self) -> BaseType {
        match &self.value {
            VariableValue::Real(_) => BaseType::Real,
            VariableValue::Integer(i) if i.enumeration => BaseType::Enumeration,
            VariableValue::Integer(_) => BaseType::Integer,
            VariableValue::Boolean(_) => BaseType::Boolean,
            VariableValue::String(_) => BaseType::String,
        }
    }

    /// `declaredType` of the type element: the name of a `<SimpleType>`. Always present on an
    /// Enumeration.
    pub fn declared_type(&self) -> Option<&str> {
        match &self.value {
            VariableValue::Real(r) => r.declared_type.as_deref(),
            VariableValue::Integer(i) => i.declared_type.as_deref(),
            VariableValue::Boolean(b) => b.declared_type.as_deref(),
            VariableValue::String(s) => s.declared_type.as_deref(),
        }
    }

    /// `initial` as written, or the default FMI 2.0 gives the combination of causality and
    /// variability (section 2.2.7); `None` where no `initial` applies (inputs, the independent
    /// variable) or the combination is not allowed.
    pub fn initial_or_default(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        use Causality as C;
        use Variability as V;
        match (self.variability, self.causality) {
            (V::Constant, C::Output | C::Local) => Some(Initial::Exact),
            (V::Fixed | V::Tunable, C::Parameter) => Some(Initial::Exact),
            (V::Fixed | V::Tunable, C::CalculatedParameter | C::Local) => Some(Initial::Calculated),
            (V::Discrete | V::Continuous, C::Output | C::Local) => Some(Initial::Calculated),
            _ => None,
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

    /// The definition (factor and offset) of a Real variable's display unit, from the unit
    /// definitions of its unit.
    pub fn display_unit_definition<'a>(
        &'a self,
        description: &'a ModelDescription,
    ) -> Option<&'a DisplayUnit> {
        let (unit, display) = (self.unit(description)?, self.display_unit(description)?);
        description
            .unit_definitions
            .units
            .iter()
            .find(|u| u.name == unit)?
            .display_units
            .iter()
            .find(|d| d.name == display)
    }

    /// The min and max of a Real variable: its own, else those of its declared type.
    pub fn real_range(&self, description: &ModelDescription) -> (Option<f64>, Option<f64>) {
        let VariableValue::Real(real) = &self.value else {
            return (None, None);
        };
        let declared = real
            .declared_type
            .as_deref()
            .and_then(|name| description.declared_type(name));
        (
            real.min.or(declared.and_then(|d| d.min)),
            real.max.or(declared.and_then(|d| d.max)),
        )
    }
}

impl ModelDescription {
    /// The Real attributes of a `<SimpleType>` by name.
    pub fn declared_type(&self, name: &str) -> Option<&RealAttributes> {
        self.simple_type(name).and_then(|t| t.real.as_ref())
    }

    /// The `<SimpleType>` with the given name.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions
            .simple_types
            .iter()
            .find(|t| t.name == name)
    }

    /// The items of an Enumeration variable's declared type; `None` when the variable is not
    /// an Enumeration or its declaredType names no enumeration type.
    pub fn enumeration_items(&self, variable: &ScalarVariable) -> Option<&[EnumerationItem]> {
        if variable.base_type() != BaseType::Enumeration {
            return None;
        }
        self.simple_type(variable.declared_type()?)?
            .enumeration
            .as_ref()
            .map(|e| e.items.as_slice())
    }

    /// The other variables that share `variable`'s value reference and kind: its aliases, which
    /// FMI 2.0 allows (they name one value). In declaration order, without `variable` itself.
    pub fn aliases_of<'a>(&'a self, variable: &ScalarVariable) -> Vec<&'a ScalarVariable> {
        self.model_variables
            .variables
            .iter()
            .filter(|v| {
                v.kind() == variable.kind()
                    && v.value_reference == variable.value_reference
                    && v.name != variable.name
            })
            .collect()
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

/// The kind of a variable at the C interface: the family of fmi2Get/fmi2Set functions and the
/// value-reference space. FMI 2.0 gets and sets Enumerations with fmi2GetInteger and
/// fmi2SetInteger and counts them with the Integers when value references must be unique, so an
/// Enumeration variable is of kind `Integer`; [`BaseType`] tells the two apart.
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

/// The base type of a variable or simple type: the name of its type element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    /// The kind at the C interface (an Enumeration travels as an Integer).
    pub fn value_kind(self) -> ValueKind {
        match self {
            BaseType::Real => ValueKind::Real,
            BaseType::Integer | BaseType::Enumeration => ValueKind::Integer,
            BaseType::Boolean => ValueKind::Boolean,
            BaseType::String => ValueKind::String,
        }
    }
}

impl std::fmt::Display for BaseType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        })
    }
}

/// The typed element inside a `<ScalarVariable>`, by kind (see [`ValueKind`]).
#[derive(Debug, Clone, PartialEq)]
pub enum VariableValue {
    Real(RealAttributes),
    /// An `<Integer>` or an `<Enumeration>` element.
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
    #[serde(rename = "@relativeQuantity", default)]
    pub relative_quantity: bool,
    #[serde(rename = "@min", default)]
    pub min: Option<f64>,
    #[serde(rename = "@max", default)]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default)]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", default)]
    pub unbounded: bool,
    #[serde(rename = "@start", default)]
    pub start: Option<f64>,
    /// The 1-based index in ModelVariables of the state this variable is the derivative of.
    #[serde(rename = "@derivative", default)]
    pub derivative: Option<u32>,
    /// Whether the FMU may reinitialise this state at an event.
    #[serde(rename = "@reinit", default)]
    pub reinit: bool,
}

/// The attributes of an `<Integer>` element, and of an `<Enumeration>` element, which has the
/// same ones (with `declaredType` required).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct IntegerAttributes {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default)]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<i32>,
    #[serde(rename = "@max", default)]
    pub max: Option<i32>,
    #[serde(rename = "@start", default)]
    pub start: Option<i32>,
    /// `true` when the element is `<Enumeration>`: the values are those of the items of the
    /// declared type ([`ModelDescription::enumeration_items`]).
    #[serde(skip)]
    pub enumeration: bool,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct BooleanAttributes {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default)]
    pub start: Option<bool>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct StringAttributes {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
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
    #[serde(rename = "@dependenciesKind", default)]
    pub dependencies_kind: Option<String>,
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
