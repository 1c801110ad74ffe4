//! The FMI 2.0 Co-Simulation export layer shared by every FMU of this project.
//!
//! A model is a plain Rust type implementing [`Fmu`]; one line,
//! `fmi2_export::export_fmu!(MyModel);`, emits the 44 `fmi2*` C functions of the standard for
//! it. The layer, not the model, owns everything the standard asks of an FMU:
//!
//! - the state machine of FMI 2.0.4 section 4.2.4, per function ([`lifecycle`]);
//! - the checks of every argument: instance handles, NULL pointers, value references, types,
//!   causality and variability, non-finite Reals, min/max ranges, the GUID, the resource URI;
//! - logging through the importer's callback with the format `"%s"`, the log categories and
//!   `fmi2SetDebugLogging` ([`logging`]);
//! - panics caught at the boundary (fmi2Fatal and a message, never an unwinding importer);
//! - FMU states: get, set, free, and a versioned, checksummed serialisation ([`snapshot`]);
//! - `fmi2DoStep` with the communication point checked against the FMU's time, `h > 0`, the
//!   stop time, variable step sizes, and fmi2Discard only together with terminated = true.
//!
//! Every exported symbol is checked at compile time against the `fmi2*TYPE` alias that the
//! standard's header declares for it ([`types`], proven identical to `fmi-sys`'s bindgen
//! output of the official headers), so a signature cannot drift.

pub mod ffi;
pub mod instance;
pub mod lifecycle;
pub mod logging;
mod model;
pub mod snapshot;
pub mod types;
pub mod uri;

#[cfg(test)]
mod tests;

pub use model::{Events, Experiment, Fmu, InstantiationContext, ModelError, StepOutcome};
pub use model_description;

/// Used by [`export_fmu!`]; not part of the API.
#[doc(hidden)]
pub mod __private {
    pub use crate::types as fmi2;
}

/// Exports the 44 FMI 2.0 functions for the model type `$model` (which implements [`Fmu`]).
///
/// Use it once, in the cdylib crate of an FMU: `fmi2_export::export_fmu!(SteeringGearFmu);`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[allow(unsafe_code, non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            use super::*;
            use $crate::__private::fmi2 as c;
            use $crate::ffi;
            use $crate::lifecycle::Function;

            static REGISTRY: ffi::Registry<$model> = ffi::Registry::new();

            const UNSUPPORTED_DERIVATIVES: &str =
                "not provided: the model description declares providesDirectionalDerivative=\"false\"";
            const UNSUPPORTED_INPUT_DERIVATIVES: &str =
                "not provided: the model description declares canInterpolateInputs=\"false\"";
            const UNSUPPORTED_OUTPUT_DERIVATIVES: &str =
                "not provided: the model description declares maxOutputDerivativeOrder=\"0\"";

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                ffi::types_platform()
            }
            const _: c::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                ffi::version()
            }
            const _: c::fmi2GetVersionTYPE = Some(fmi2GetVersion);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: c::fmi2Component,
                logging_on: c::fmi2Boolean,
                n_categories: usize,
                categories: *const c::fmi2String,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointers.
                unsafe { ffi::set_debug_logging(&REGISTRY, c, logging_on, n_categories, categories) }
            }
            const _: c::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: c::fmi2String,
                fmu_type: c::fmi2Type,
                guid: c::fmi2String,
                resource_location: c::fmi2String,
                functions: *const c::fmi2CallbackFunctions,
                visible: c::fmi2Boolean,
                logging_on: c::fmi2Boolean,
            ) -> c::fmi2Component {
                // SAFETY: forwarded unchanged from the importer, which owns the pointers.
                unsafe {
                    ffi::instantiate(
                        &REGISTRY,
                        instance_name,
                        fmu_type,
                        guid,
                        resource_location,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }
            const _: c::fmi2InstantiateTYPE = Some(fmi2Instantiate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: c::fmi2Component) {
                ffi::free_instance(&REGISTRY, c)
            }
            const _: c::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: c::fmi2Component,
                tolerance_defined: c::fmi2Boolean,
                tolerance: c::fmi2Real,
                start_time: c::fmi2Real,
                stop_time_defined: c::fmi2Boolean,
                stop_time: c::fmi2Real,
            ) -> c::fmi2Status {
                ffi::setup_experiment(&REGISTRY, c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time)
            }
            const _: c::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);

            $crate::export_fmu!(@simple fmi2EnterInitializationMode, fmi2EnterInitializationModeTYPE, EnterInitializationMode);
            $crate::export_fmu!(@simple fmi2ExitInitializationMode, fmi2ExitInitializationModeTYPE, ExitInitializationMode);
            $crate::export_fmu!(@simple fmi2Terminate, fmi2TerminateTYPE, Terminate);
            $crate::export_fmu!(@simple fmi2Reset, fmi2ResetTYPE, Reset);
            $crate::export_fmu!(@simple fmi2CancelStep, fmi2CancelStepTYPE, CancelStep);
            $crate::export_fmu!(@simple fmi2EnterEventMode, fmi2EnterEventModeTYPE, EnterEventMode);
            $crate::export_fmu!(@simple fmi2EnterContinuousTimeMode, fmi2EnterContinuousTimeModeTYPE, EnterContinuousTimeMode);

            $crate::export_fmu!(@values fmi2GetReal, fmi2GetRealTYPE, get_real, *mut c::fmi2Real);
            $crate::export_fmu!(@values fmi2GetInteger, fmi2GetIntegerTYPE, get_integer, *mut c::fmi2Integer);
            $crate::export_fmu!(@values fmi2GetBoolean, fmi2GetBooleanTYPE, get_boolean, *mut c::fmi2Boolean);
            $crate::export_fmu!(@values fmi2GetString, fmi2GetStringTYPE, get_string, *mut c::fmi2String);
            $crate::export_fmu!(@values fmi2SetReal, fmi2SetRealTYPE, set_real, *const c::fmi2Real);
            $crate::export_fmu!(@values fmi2SetInteger, fmi2SetIntegerTYPE, set_integer, *const c::fmi2Integer);
            $crate::export_fmu!(@values fmi2SetBoolean, fmi2SetBooleanTYPE, set_boolean, *const c::fmi2Boolean);
            $crate::export_fmu!(@values fmi2SetString, fmi2SetStringTYPE, set_string, *const c::fmi2String);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: c::fmi2Component, state: *mut c::fmi2FMUstate) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::get_fmu_state(&REGISTRY, c, state) }
            }
            const _: c::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: c::fmi2Component, state: c::fmi2FMUstate) -> c::fmi2Status {
                ffi::set_fmu_state(&REGISTRY, c, state)
            }
            const _: c::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: c::fmi2Component, state: *mut c::fmi2FMUstate) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::free_fmu_state(&REGISTRY, c, state) }
            }
            const _: c::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: c::fmi2Component,
                state: c::fmi2FMUstate,
                size: *mut usize,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::serialized_fmu_state_size(&REGISTRY, c, state, size) }
            }
            const _: c::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: c::fmi2Component,
                state: c::fmi2FMUstate,
                buffer: *mut c::fmi2Byte,
                size: usize,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the buffer.
                unsafe { ffi::serialize_fmu_state(&REGISTRY, c, state, buffer, size) }
            }
            const _: c::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: c::fmi2Component,
                buffer: *const c::fmi2Byte,
                size: usize,
                state: *mut c::fmi2FMUstate,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointers.
                unsafe { ffi::deserialize_fmu_state(&REGISTRY, c, buffer, size, state) }
            }
            const _: c::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: c::fmi2Component,
                _unknowns: *const c::fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const c::fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const c::fmi2Real,
                _dv_unknown: *mut c::fmi2Real,
            ) -> c::fmi2Status {
                ffi::unsupported(&REGISTRY, c, Function::GetDirectionalDerivative, UNSUPPORTED_DERIVATIVES)
            }
            const _: c::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: c::fmi2Component,
                _vr: *const c::fmi2ValueReference,
                _nvr: usize,
                _order: *const c::fmi2Integer,
                _value: *const c::fmi2Real,
            ) -> c::fmi2Status {
                ffi::unsupported(&REGISTRY, c, Function::SetRealInputDerivatives, UNSUPPORTED_INPUT_DERIVATIVES)
            }
            const _: c::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: c::fmi2Component,
                _vr: *const c::fmi2ValueReference,
                _nvr: usize,
                _order: *const c::fmi2Integer,
                _value: *mut c::fmi2Real,
            ) -> c::fmi2Status {
                ffi::unsupported(&REGISTRY, c, Function::GetRealOutputDerivatives, UNSUPPORTED_OUTPUT_DERIVATIVES)
            }
            const _: c::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: c::fmi2Component,
                current_communication_point: c::fmi2Real,
                communication_step_size: c::fmi2Real,
                no_set_fmu_state_prior_to_current_point: c::fmi2Boolean,
            ) -> c::fmi2Status {
                ffi::do_step(
                    &REGISTRY,
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }
            const _: c::fmi2DoStepTYPE = Some(fmi2DoStep);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: c::fmi2Component,
                kind: c::fmi2StatusKind,
                value: *mut c::fmi2Status,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::get_status(&REGISTRY, c, Function::GetStatus, kind, value, |_| None) }
            }
            const _: c::fmi2GetStatusTYPE = Some(fmi2GetStatus);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: c::fmi2Component,
                kind: c::fmi2StatusKind,
                value: *mut c::fmi2Real,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe {
                    ffi::get_status(&REGISTRY, c, Function::GetRealStatus, kind, value, |v| match v {
                        $crate::instance::StatusValue::Real(x) => Some(x),
                        _ => None,
                    })
                }
            }
            const _: c::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: c::fmi2Component,
                kind: c::fmi2StatusKind,
                value: *mut c::fmi2Integer,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::get_status(&REGISTRY, c, Function::GetIntegerStatus, kind, value, |_| None) }
            }
            const _: c::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: c::fmi2Component,
                kind: c::fmi2StatusKind,
                value: *mut c::fmi2Boolean,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe {
                    ffi::get_status(&REGISTRY, c, Function::GetBooleanStatus, kind, value, |v| match v {
                        $crate::instance::StatusValue::Boolean(b) => Some(b as c::fmi2Boolean),
                        _ => None,
                    })
                }
            }
            const _: c::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: c::fmi2Component,
                kind: c::fmi2StatusKind,
                value: *mut c::fmi2String,
            ) -> c::fmi2Status {
                // SAFETY: forwarded unchanged from the importer, which owns the pointer.
                unsafe { ffi::get_status(&REGISTRY, c, Function::GetStringStatus, kind, value, |_| None) }
            }
            const _: c::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);

            // Model Exchange: exported because importers look every symbol up, refused in any state.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: c::fmi2Component, _info: *mut c::fmi2EventInfo) -> c::fmi2Status {
                ffi::simple_call(&REGISTRY, c, Function::NewDiscreteStates)
            }
            const _: c::fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: c::fmi2Component,
                _no_set_prior: c::fmi2Boolean,
                _enter_event_mode: *mut c::fmi2Boolean,
                _terminate_simulation: *mut c::fmi2Boolean,
            ) -> c::fmi2Status {
                ffi::simple_call(&REGISTRY, c, Function::CompletedIntegratorStep)
            }
            const _: c::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: c::fmi2Component, _time: c::fmi2Real) -> c::fmi2Status {
                ffi::simple_call(&REGISTRY, c, Function::SetTime)
            }
            const _: c::fmi2SetTimeTYPE = Some(fmi2SetTime);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: c::fmi2Component, _x: *const c::fmi2Real, _nx: usize) -> c::fmi2Status {
                ffi::simple_call(&REGISTRY, c, Function::SetContinuousStates)
            }
            const _: c::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);

            $crate::export_fmu!(@me_array fmi2GetDerivatives, fmi2GetDerivativesTYPE, GetDerivatives);
            $crate::export_fmu!(@me_array fmi2GetEventIndicators, fmi2GetEventIndicatorsTYPE, GetEventIndicators);
            $crate::export_fmu!(@me_array fmi2GetContinuousStates, fmi2GetContinuousStatesTYPE, GetContinuousStates);
            $crate::export_fmu!(@me_array fmi2GetNominalsOfContinuousStates, fmi2GetNominalsOfContinuousStatesTYPE, GetNominalsOfContinuousStates);

            /// The registry of this FMU's live instances, for leak checks in tests.
            #[allow(dead_code)]
            pub fn live_instances() -> usize {
                REGISTRY.live_instances()
            }
        }
    };
    (@simple $name:ident, $alias:ident, $function:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: c::fmi2Component) -> c::fmi2Status {
            ffi::simple_call(&REGISTRY, c, Function::$function)
        }
        const _: c::$alias = Some($name);
    };
    (@values $name:ident, $alias:ident, $shim:ident, $pointer:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: c::fmi2Component,
            vr: *const c::fmi2ValueReference,
            nvr: usize,
            value: $pointer,
        ) -> c::fmi2Status {
            // SAFETY: forwarded unchanged from the importer, which owns the arrays.
            unsafe { ffi::$shim(&REGISTRY, c, vr, nvr, value) }
        }
        const _: c::$alias = Some($name);
    };
    (@me_array $name:ident, $alias:ident, $function:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: c::fmi2Component, _values: *mut c::fmi2Real, _n: usize) -> c::fmi2Status {
            ffi::simple_call(&REGISTRY, c, Function::$function)
        }
        const _: c::$alias = Some($name);
    };
}
