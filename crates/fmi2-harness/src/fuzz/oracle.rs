//! The oracle: the FMI 2.0 Co-Simulation rules, written here from the standard (section
//! 4.2.4: the table of allowed calling sequences, and the conditions each function states for
//! its arguments), independent of the export layer's own tables. The generated sequences and
//! the conformance sweep of the state machine both judge the FMUs by it.

use model_description::{
    Causality, Initial, ModelDescription, ValueKind, Variability, VariableValue,
};

/// The largest communication step one fmi2DoStep of this project's FMUs accepts, s (the
/// export layer refuses larger ones, so that a step of 1e300 s does not run for ever).
pub const LARGEST_STEP: f64 = 1.0e5;

/// Relative tolerance of the communication point against the FMU's time.
pub(super) const TIME_TOLERANCE: f64 = 1e-9;

/// A variable as the oracle sees it.
#[derive(Debug, Clone)]
pub(super) struct Variable {
    pub(super) vr: u32,
    pub(super) kind: ValueKind,
    pub(super) causality: Causality,
    pub(super) variability: Variability,
    pub(super) initial: Option<Initial>,
    pub(super) min: Option<f64>,
    pub(super) max: Option<f64>,
    /// The start value of a Real, Integer or Boolean variable (fmi2True is 1).
    pub(super) start: Option<f64>,
}

/// The interface the oracle needs: the variables and log categories of the model description.
#[derive(Debug, Clone)]
pub struct Interface {
    pub(super) variables: Vec<Variable>,
    pub(super) categories: Vec<String>,
}

impl Interface {
    /// The interface of the model description in the file `xml`.
    pub fn read(xml: impl AsRef<std::path::Path>) -> Interface {
        let xml = xml.as_ref();
        let description = model_description::read(xml)
            .unwrap_or_else(|e| panic!("cannot read the model description {}: {e}", xml.display()));
        Interface::of(&description)
    }

    /// # Panics
    /// When the description declares capabilities the oracle does not model: asynchronous
    /// steps, derivatives, interpolated inputs, or no FMU states.
    pub fn of(description: &ModelDescription) -> Interface {
        let co_simulation = description
            .co_simulation
            .as_ref()
            .expect("a Co-Simulation model description");
        assert!(
            !co_simulation.can_run_asynchronuously
                && !co_simulation.provides_directional_derivative
                && !co_simulation.can_interpolate_inputs
                && co_simulation.max_output_derivative_order == 0
                && co_simulation.can_get_and_set_fmu_state
                && co_simulation.can_serialize_fmu_state,
            "the oracle models synchronous FMUs with FMU states and without derivatives, \
             not {co_simulation:?}"
        );
        let variables = description
            .model_variables
            .variables
            .iter()
            .map(|v| {
                let (min, max, start) = match &v.value {
                    VariableValue::Real(r) => {
                        let (min, max) = v.real_range(description);
                        (min, max, r.start)
                    }
                    VariableValue::Integer(i) => (
                        i.min.map(f64::from),
                        i.max.map(f64::from),
                        i.start.map(f64::from),
                    ),
                    VariableValue::Boolean(b) => (None, None, b.start.map(f64::from)),
                    VariableValue::String(_) => (None, None, None),
                };
                Variable {
                    vr: v.value_reference,
                    kind: v.kind(),
                    causality: v.causality,
                    variability: v.variability,
                    initial: v.initial,
                    min,
                    max,
                    start,
                }
            })
            .collect();
        Interface {
            variables,
            categories: description
                .log_categories
                .categories
                .iter()
                .map(|c| c.name.clone())
                .collect(),
        }
    }

    pub(super) fn of_kind(&self, kind: ValueKind) -> Vec<&Variable> {
        self.variables.iter().filter(|v| v.kind == kind).collect()
    }

    pub(super) fn find(&self, kind: ValueKind, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.kind == kind && v.vr == vr)
    }

    /// A value reference no variable of `kind` has.
    pub(super) fn unused(&self, kind: ValueKind) -> u32 {
        self.variables
            .iter()
            .filter(|v| v.kind == kind)
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| m + 1)
    }
}

/// The states of the standard's state machine that a synchronous slave reaches (stepInProgress
/// and stepCanceled belong to asynchronous steps; fatal ends every test).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

use State::*;

impl State {
    /// The state's name in the standard.
    pub fn name(self) -> &'static str {
        match self {
            Instantiated => "instantiated",
            Init => "initializationMode",
            StepComplete => "stepComplete",
            StepFailed => "stepFailed",
            Terminated => "terminated",
            Error => "error",
        }
    }
}

/// Every state an instance can be in.
const LIVE: &[State] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// Where values can be read: once initialisation has begun.
const AFTER_INSTANTIATED: &[State] = &[Init, StepComplete, StepFailed, Terminated, Error];
/// Where fmi2SetXXX may be called (which variables, [`settable`] says).
const SETTABLE: &[State] = &[Instantiated, Init, StepComplete];
/// Where the status of the last step can be asked (stepInProgress too, never reached here).
const STATUS: &[State] = &[StepComplete, StepFailed, Terminated];

/// Declares [`Function`] and [`Function::ALL`] from one list of names.
macro_rules! functions {
    ($($name:ident),+ $(,)?) => {
        /// The functions of the FMI 2.0 C API that take an instance, each with the states in
        /// which the standard's Co-Simulation table allows it.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($name,)+
            /// The Model Exchange functions (`which` 0 to 9, as the fuzz calls them).
            ModelExchange(u8),
        }

        impl Function {
            /// Every function, the ten of Model Exchange included.
            pub const ALL: &[Function] = &[
                $(Function::$name,)+
                Function::ModelExchange(0),
                Function::ModelExchange(1),
                Function::ModelExchange(2),
                Function::ModelExchange(3),
                Function::ModelExchange(4),
                Function::ModelExchange(5),
                Function::ModelExchange(6),
                Function::ModelExchange(7),
                Function::ModelExchange(8),
                Function::ModelExchange(9),
            ];
        }
    };
}

functions![
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
];

impl Function {
    /// The states in which the standard allows the call.
    pub fn allowed(self) -> &'static [State] {
        use Function::*;
        match self {
            SetDebugLogging | FreeInstance | Reset => LIVE,
            SetupExperiment | EnterInitializationMode => &[Instantiated],
            ExitInitializationMode => &[Init],
            Terminate => &[StepComplete, StepFailed],
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
                AFTER_INSTANTIATED
            }
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => SETTABLE,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => LIVE,
            GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
            DoStep => &[StepComplete],
            // Only while an asynchronous step is in progress.
            CancelStep => &[],
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                STATUS
            }
            // A Co-Simulation FMU has no Model Exchange state at all.
            ModelExchange(_) => &[],
        }
    }

    pub fn allowed_in(self, state: State) -> bool {
        self.allowed().contains(&state)
    }
}

/// The oracle's view of the instance; a copy of it is what the oracle knows of an FMU state
/// it has seen made.
#[derive(Debug, Clone, Copy)]
pub(super) struct Model {
    pub(super) state: State,
    pub(super) time: f64,
    pub(super) stop: Option<f64>,
    /// Known good: every value given to the instance since it was instantiated or reset is
    /// [`nominal`]. The model must then accept whatever the standard allows: initialisation
    /// ends with fmi2OK, a valid step answers fmi2OK, and values can be read in the error
    /// state (which only an invalid call can have caused).
    pub(super) good: bool,
}

impl Model {
    pub(super) fn instantiated() -> Model {
        Model {
            state: Instantiated,
            time: 0.0,
            stop: None,
            good: true,
        }
    }
}

/// The statuses a call may answer with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Expect {
    Ok,
    Error,
    /// Model-dependent: OK, or an error with a logged reason.
    OkOrError,
    /// A step the arguments allow: OK, discard (the model ends the run) or a logged error.
    Step,
}

/// The largest magnitude of an input value the oracle counts as nominal. The kit's inputs are
/// angles (rad) and angular rates (rad/s): 1 rad is a large rudder angle or heading error,
/// well inside what every model must take.
pub(super) const NOMINAL_INPUT: f64 = 1.0;

/// Whether setting `variable` to `value` keeps a known-good instance known good: the value is
/// the variable's start value, or it is valid and either chooses among the modes an Integer
/// or Boolean declares or is an input of magnitude at most [`NOMINAL_INPUT`]. Any other
/// value of a parameter (within its range or not) may be one the model cannot start from or
/// step with, which the standard lets it refuse.
pub(super) fn nominal(variable: &Variable, value: f64) -> bool {
    if variable.start == Some(value) {
        return true;
    }
    match variable.kind {
        ValueKind::Integer => in_range(variable, value),
        ValueKind::Boolean => value == 0.0 || value == 1.0,
        ValueKind::Real => {
            variable.causality == Causality::Input
                && in_range(variable, value)
                && value.abs() <= NOMINAL_INPUT
        }
        ValueKind::String => false,
    }
}

/// Whether `variable` may be set in `state` (FMI 2.0, the conditions of fmi2SetXXX in each
/// state of the co-simulation table).
pub(super) fn settable(state: State, variable: &Variable) -> bool {
    if variable.variability == Variability::Constant {
        return false;
    }
    let initial = variable.initial.or(match variable.causality {
        Causality::Parameter => Some(Initial::Exact),
        Causality::Input => None,
        _ => Some(Initial::Calculated),
    });
    match state {
        Instantiated => {
            variable.causality == Causality::Input
                || matches!(initial, Some(Initial::Exact | Initial::Approx))
        }
        Init => variable.causality == Causality::Input || initial == Some(Initial::Exact),
        StepComplete => {
            variable.causality == Causality::Input
                || (variable.causality == Causality::Parameter
                    && variable.variability == Variability::Tunable)
        }
        _ => false,
    }
}

/// Whether `value` is one the variable's declared range admits.
pub(super) fn in_range(variable: &Variable, value: f64) -> bool {
    value.is_finite()
        && variable.min.is_none_or(|m| value >= m)
        && variable.max.is_none_or(|m| value <= m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn variable(kind: ValueKind, causality: Causality, start: Option<f64>) -> Variable {
        Variable {
            vr: 0,
            kind,
            causality,
            variability: Variability::Fixed,
            initial: None,
            min: Some(-2.0),
            max: Some(2.0),
            start,
        }
    }

    #[test]
    fn nominal_values_are_starts_modes_and_small_inputs() {
        let parameter = variable(ValueKind::Real, Causality::Parameter, Some(0.5));
        assert!(nominal(&parameter, 0.5));
        assert!(!nominal(&parameter, 0.25), "another parameter value");
        let input = variable(ValueKind::Real, Causality::Input, Some(0.0));
        assert!(nominal(&input, -1.0) && nominal(&input, 0.3));
        assert!(!nominal(&input, 1.5), "beyond the nominal magnitude");
        assert!(!nominal(&input, f64::NAN));
        let mode = variable(ValueKind::Integer, Causality::Parameter, Some(1.0));
        assert!(nominal(&mode, 2.0));
        assert!(!nominal(&mode, 3.0), "out of range");
        let switch = variable(ValueKind::Boolean, Causality::Parameter, None);
        assert!(nominal(&switch, 1.0) && nominal(&switch, 0.0));
        assert!(!nominal(&switch, 2.0));
    }

    #[test]
    fn the_table_follows_the_standard() {
        assert_eq!(Function::DoStep.allowed(), &[StepComplete]);
        assert!(Function::Terminate.allowed_in(StepFailed));
        assert!(!Function::Terminate.allowed_in(Error));
        assert!(Function::Reset.allowed_in(Error));
        assert!(!Function::GetReal.allowed_in(Instantiated));
        assert!(Function::GetReal.allowed_in(Error));
        assert!(!Function::SetReal.allowed_in(Terminated));
        assert!(Function::GetRealStatus.allowed_in(Terminated));
        assert!(!Function::GetRealStatus.allowed_in(Init));
        assert!(Function::ALL.iter().all(|f| match f {
            Function::ModelExchange(_) | Function::CancelStep => f.allowed().is_empty(),
            _ => !f.allowed().is_empty(),
        }));
        assert_eq!(
            Function::ALL.len(),
            41,
            "31 Co-Simulation and common, 10 Model Exchange"
        );
    }
}
