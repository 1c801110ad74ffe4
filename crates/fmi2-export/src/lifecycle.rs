//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4).
//!
//! Every exported function names itself with a [`Function`]; before it does anything it asks
//! [`Function::allowed_in`] whether the instance's [`LifeCycle`] state permits the call. The
//! table below is the standard's table of allowed calling sequences for Co-Simulation, column
//! by column; a call in any other state is answered with "Illegal call sequence" and fmi2Error.

use serde::{Deserialize, Serialize};

/// The states of an FMI 2.0 co-simulation slave. This FMU steps synchronously, so the
/// asynchronous states stepInProgress and stepCanceled are never entered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LifeCycle {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl LifeCycle {
    const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub fn name(self) -> &'static str {
        match self {
            LifeCycle::Instantiated => "instantiated",
            LifeCycle::InitializationMode => "initializationMode",
            LifeCycle::StepComplete => "stepComplete",
            LifeCycle::StepFailed => "stepFailed",
            LifeCycle::Terminated => "terminated",
            LifeCycle::Error => "error",
            LifeCycle::Fatal => "fatal",
        }
    }
}

/// Every function of the FMI 2.0 C API that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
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
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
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
    // Model Exchange: never allowed in a Co-Simulation FMU.
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

use LifeCycle::*;

const fn mask(states: &[LifeCycle]) -> u16 {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i].bit();
        i += 1;
    }
    bits
}

/// All states in which the instance exists and has not failed fatally.
const ANY_LIVE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);
const AFTER_INSTANTIATED: u16 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);
const SETTABLE: u16 = mask(&[Instantiated, InitializationMode, StepComplete]);
const STATUS: u16 = mask(&[StepComplete, StepFailed, Terminated]);

impl Function {
    /// The C name of the function, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFmuState => "fmi2GetFMUstate",
            Function::SetFmuState => "fmi2SetFMUstate",
            Function::FreeFmuState => "fmi2FreeFMUstate",
            Function::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFmuState => "fmi2SerializeFMUstate",
            Function::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
            Function::EnterEventMode => "fmi2EnterEventMode",
            Function::NewDiscreteStates => "fmi2NewDiscreteStates",
            Function::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Function::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Function::SetTime => "fmi2SetTime",
            Function::SetContinuousStates => "fmi2SetContinuousStates",
            Function::GetDerivatives => "fmi2GetDerivatives",
            Function::GetEventIndicators => "fmi2GetEventIndicators",
            Function::GetContinuousStates => "fmi2GetContinuousStates",
            Function::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// Whether the function is one of Model Exchange, which a Co-Simulation FMU never accepts.
    pub fn is_model_exchange(self) -> bool {
        matches!(
            self,
            Function::EnterEventMode
                | Function::NewDiscreteStates
                | Function::EnterContinuousTimeMode
                | Function::CompletedIntegratorStep
                | Function::SetTime
                | Function::SetContinuousStates
                | Function::GetDerivatives
                | Function::GetEventIndicators
                | Function::GetContinuousStates
                | Function::GetNominalsOfContinuousStates
        )
    }

    fn allowed_states(self) -> u16 {
        match self {
            Function::SetDebugLogging | Function::Reset => ANY_LIVE,
            // Freeing must stay possible after a fatal error, or the importer leaks the instance.
            Function::FreeInstance => ANY_LIVE | Fatal.bit(),
            Function::SetupExperiment | Function::EnterInitializationMode => Instantiated.bit(),
            Function::ExitInitializationMode => InitializationMode.bit(),
            Function::Terminate => mask(&[StepComplete, StepFailed]),
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => AFTER_INSTANTIATED,
            Function::SetReal
            | Function::SetInteger
            | Function::SetBoolean
            | Function::SetString
            | Function::SetRealInputDerivatives => SETTABLE,
            Function::GetFmuState
            | Function::SetFmuState
            | Function::FreeFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => ANY_LIVE,
            Function::GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, Terminated, Error])
            }
            Function::DoStep => StepComplete.bit(),
            // Only in stepInProgress, which a synchronous FMU never enters.
            Function::CancelStep => 0,
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => STATUS,
            Function::EnterEventMode
            | Function::NewDiscreteStates
            | Function::EnterContinuousTimeMode
            | Function::CompletedIntegratorStep
            | Function::SetTime
            | Function::SetContinuousStates
            | Function::GetDerivatives
            | Function::GetEventIndicators
            | Function::GetContinuousStates
            | Function::GetNominalsOfContinuousStates => 0,
        }
    }

    /// Whether the state machine permits this call in `state`.
    pub fn allowed_in(self, state: LifeCycle) -> bool {
        self.allowed_states() & state.bit() != 0
    }
}

/// Every function, for tests that sweep the whole table.
pub const ALL_FUNCTIONS: &[Function] = &[
    Function::SetDebugLogging,
    Function::FreeInstance,
    Function::SetupExperiment,
    Function::EnterInitializationMode,
    Function::ExitInitializationMode,
    Function::Terminate,
    Function::Reset,
    Function::GetReal,
    Function::GetInteger,
    Function::GetBoolean,
    Function::GetString,
    Function::SetReal,
    Function::SetInteger,
    Function::SetBoolean,
    Function::SetString,
    Function::GetFmuState,
    Function::SetFmuState,
    Function::FreeFmuState,
    Function::SerializedFmuStateSize,
    Function::SerializeFmuState,
    Function::DeSerializeFmuState,
    Function::GetDirectionalDerivative,
    Function::SetRealInputDerivatives,
    Function::GetRealOutputDerivatives,
    Function::DoStep,
    Function::CancelStep,
    Function::GetStatus,
    Function::GetRealStatus,
    Function::GetIntegerStatus,
    Function::GetBooleanStatus,
    Function::GetStringStatus,
    Function::EnterEventMode,
    Function::NewDiscreteStates,
    Function::EnterContinuousTimeMode,
    Function::CompletedIntegratorStep,
    Function::SetTime,
    Function::SetContinuousStates,
    Function::GetDerivatives,
    Function::GetEventIndicators,
    Function::GetContinuousStates,
    Function::GetNominalsOfContinuousStates,
];

/// Every state, for tests that sweep the whole table.
pub const ALL_STATES: &[LifeCycle] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_in_step_complete() {
        for &state in ALL_STATES {
            assert_eq!(
                Function::DoStep.allowed_in(state),
                state == StepComplete,
                "{state:?}"
            );
        }
    }

    #[test]
    fn setup_and_enter_initialization_only_when_instantiated() {
        for &state in ALL_STATES {
            assert_eq!(
                Function::SetupExperiment.allowed_in(state),
                state == Instantiated
            );
            assert_eq!(
                Function::EnterInitializationMode.allowed_in(state),
                state == Instantiated
            );
            assert_eq!(
                Function::ExitInitializationMode.allowed_in(state),
                state == InitializationMode
            );
        }
    }

    #[test]
    fn getters_not_before_initialization_and_setters_not_after_stepping_ends() {
        assert!(!Function::GetReal.allowed_in(Instantiated));
        assert!(Function::GetReal.allowed_in(Terminated));
        assert!(Function::SetReal.allowed_in(StepComplete));
        assert!(!Function::SetReal.allowed_in(Terminated));
        assert!(!Function::SetReal.allowed_in(StepFailed));
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        for &function in ALL_FUNCTIONS {
            assert_eq!(
                function.allowed_in(Fatal),
                function == Function::FreeInstance,
                "{function:?}"
            );
        }
    }

    #[test]
    fn model_exchange_functions_are_never_allowed() {
        let exchange: Vec<_> = ALL_FUNCTIONS
            .iter()
            .filter(|f| f.is_model_exchange())
            .collect();
        assert_eq!(exchange.len(), 10);
        for function in exchange {
            assert!(
                ALL_STATES.iter().all(|&s| !function.allowed_in(s)),
                "{function:?}"
            );
        }
        assert!(!Function::DoStep.is_model_exchange());
        assert!(!Function::CancelStep.is_model_exchange());
    }

    #[test]
    fn every_function_has_a_distinct_c_name() {
        let names: std::collections::HashSet<_> = ALL_FUNCTIONS.iter().map(|f| f.name()).collect();
        assert_eq!(names.len(), ALL_FUNCTIONS.len());
        // 41 functions take an instance; with Instantiate, GetTypesPlatform, GetVersion: 44.
        assert_eq!(ALL_FUNCTIONS.len() + 3, 44);
    }
}
