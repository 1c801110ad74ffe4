//! The C types of the FMI 2.0 API, as declared by the standard's headers
//! (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`).
//!
//! Declared here rather than taken from `fmi-sys` at run time: that crate carries a
//! `#[no_mangle]` logger helper, which would otherwise be exported from every FMU. The test
//! `types_match_the_standard_headers` proves these declarations identical to `fmi-sys`'s
//! bindgen output of the official headers, and every exported symbol is checked against the
//! `fmi2*TYPE` aliases below at compile time.
#![allow(
    non_camel_case_types,
    non_upper_case_globals,
    non_snake_case,
    dead_code
)]

pub type fmi2Component = *mut ::std::ffi::c_void;
pub type fmi2ComponentEnvironment = *mut ::std::ffi::c_void;
pub type fmi2FMUstate = *mut ::std::ffi::c_void;
pub type fmi2ValueReference = ::std::ffi::c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = ::std::ffi::c_int;
pub type fmi2Boolean = ::std::ffi::c_int;
pub type fmi2Char = ::std::ffi::c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = ::std::ffi::c_char;
pub const fmi2Status_fmi2OK: fmi2Status = 0;
pub const fmi2Status_fmi2Warning: fmi2Status = 1;
pub const fmi2Status_fmi2Discard: fmi2Status = 2;
pub const fmi2Status_fmi2Error: fmi2Status = 3;
pub const fmi2Status_fmi2Fatal: fmi2Status = 4;
pub const fmi2Status_fmi2Pending: fmi2Status = 5;
pub type fmi2Status = ::std::ffi::c_uint;
pub const fmi2Type_fmi2ModelExchange: fmi2Type = 0;
pub const fmi2Type_fmi2CoSimulation: fmi2Type = 1;
pub type fmi2Type = ::std::ffi::c_uint;
pub const fmi2StatusKind_fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2StatusKind_fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2StatusKind_fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2StatusKind_fmi2Terminated: fmi2StatusKind = 3;
pub type fmi2StatusKind = ::std::ffi::c_uint;
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut ::std::ffi::c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut ::std::ffi::c_void)>;
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;
#[repr(C)]
#[derive(Debug, Copy, Clone)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}
#[repr(C)]
#[derive(Debug, Copy, Clone)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}
pub type fmi2GetTypesPlatformTYPE = Option<unsafe extern "C" fn() -> *const ::std::ffi::c_char>;
pub type fmi2GetVersionTYPE = Option<unsafe extern "C" fn() -> *const ::std::ffi::c_char>;
pub type fmi2SetDebugLoggingTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        loggingOn: fmi2Boolean,
        nCategories: usize,
        categories: *const fmi2String,
    ) -> fmi2Status,
>;
pub type fmi2InstantiateTYPE = Option<
    unsafe extern "C" fn(
        instanceName: fmi2String,
        fmuType: fmi2Type,
        fmuGUID: fmi2String,
        fmuResourceLocation: fmi2String,
        functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        loggingOn: fmi2Boolean,
    ) -> fmi2Component,
>;
pub type fmi2FreeInstanceTYPE = Option<unsafe extern "C" fn(c: fmi2Component)>;
pub type fmi2SetupExperimentTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        toleranceDefined: fmi2Boolean,
        tolerance: fmi2Real,
        startTime: fmi2Real,
        stopTimeDefined: fmi2Boolean,
        stopTime: fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2EnterInitializationModeTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2ExitInitializationModeTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2TerminateTYPE = Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2ResetTYPE = Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2GetRealTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2GetIntegerTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Integer,
    ) -> fmi2Status,
>;
pub type fmi2GetBooleanTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Boolean,
    ) -> fmi2Status,
>;
pub type fmi2GetStringTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2String,
    ) -> fmi2Status,
>;
pub type fmi2SetRealTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2SetIntegerTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Integer,
    ) -> fmi2Status,
>;
pub type fmi2SetBooleanTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Boolean,
    ) -> fmi2Status,
>;
pub type fmi2SetStringTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2String,
    ) -> fmi2Status,
>;
pub type fmi2GetFMUstateTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status>;
pub type fmi2SetFMUstateTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status>;
pub type fmi2FreeFMUstateTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status>;
pub type fmi2SerializedFMUstateSizeTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status,
>;
pub type fmi2SerializeFMUstateTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
        serializedState: *mut fmi2Byte,
        size: usize,
    ) -> fmi2Status,
>;
pub type fmi2DeSerializeFMUstateTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        serializedState: *const fmi2Byte,
        size: usize,
        FMUstate: *mut fmi2FMUstate,
    ) -> fmi2Status,
>;
pub type fmi2GetDirectionalDerivativeTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vUnknown_ref: *const fmi2ValueReference,
        nUnknown: usize,
        vKnown_ref: *const fmi2ValueReference,
        nKnown: usize,
        dvKnown: *const fmi2Real,
        dvUnknown: *mut fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2EnterEventModeTYPE = Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2NewDiscreteStatesTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status>;
pub type fmi2EnterContinuousTimeModeTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2CompletedIntegratorStepTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
        enterEventMode: *mut fmi2Boolean,
        terminateSimulation: *mut fmi2Boolean,
    ) -> fmi2Status,
>;
pub type fmi2SetTimeTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, time: fmi2Real) -> fmi2Status>;
pub type fmi2SetContinuousStatesTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status>;
pub type fmi2GetDerivativesTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status,
>;
pub type fmi2GetEventIndicatorsTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status,
>;
pub type fmi2GetContinuousStatesTYPE =
    Option<unsafe extern "C" fn(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status>;
pub type fmi2GetNominalsOfContinuousStatesTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status,
>;
pub type fmi2SetRealInputDerivativesTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *const fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2GetRealOutputDerivativesTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *mut fmi2Real,
    ) -> fmi2Status,
>;
pub type fmi2DoStepTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real,
        noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    ) -> fmi2Status,
>;
pub type fmi2CancelStepTYPE = Option<unsafe extern "C" fn(c: fmi2Component) -> fmi2Status>;
pub type fmi2GetStatusTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status,
>;
pub type fmi2GetRealStatusTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status,
>;
pub type fmi2GetIntegerStatusTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Integer,
    ) -> fmi2Status,
>;
pub type fmi2GetBooleanStatusTYPE = Option<
    unsafe extern "C" fn(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Boolean,
    ) -> fmi2Status,
>;
pub type fmi2GetStringStatusTYPE = Option<
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status,
>;

#[cfg(test)]
mod tests {
    use fmi_sys::fmi2 as header;
    use std::mem::{align_of, offset_of, size_of};

    /// Compiles only if `A` and `B` are the same type.
    fn same<A, B>()
    where
        A: Same<B>,
    {
    }
    trait Same<T> {}
    impl<T> Same<T> for T {}

    #[test]
    fn types_match_the_standard_headers() {
        same::<super::fmi2Component, header::fmi2Component>();
        same::<super::fmi2ValueReference, header::fmi2ValueReference>();
        same::<super::fmi2Boolean, header::fmi2Boolean>();
        same::<super::fmi2String, header::fmi2String>();
        same::<super::fmi2Status, header::fmi2Status>();
        same::<super::fmi2CallbackLogger, header::fmi2CallbackLogger>();
        same::<super::fmi2GetTypesPlatformTYPE, header::fmi2GetTypesPlatformTYPE>();
        same::<super::fmi2GetVersionTYPE, header::fmi2GetVersionTYPE>();
        same::<super::fmi2SetDebugLoggingTYPE, header::fmi2SetDebugLoggingTYPE>();
        same::<super::fmi2FreeInstanceTYPE, header::fmi2FreeInstanceTYPE>();
        same::<super::fmi2SetupExperimentTYPE, header::fmi2SetupExperimentTYPE>();
        same::<super::fmi2EnterInitializationModeTYPE, header::fmi2EnterInitializationModeTYPE>();
        same::<super::fmi2ExitInitializationModeTYPE, header::fmi2ExitInitializationModeTYPE>();
        same::<super::fmi2TerminateTYPE, header::fmi2TerminateTYPE>();
        same::<super::fmi2ResetTYPE, header::fmi2ResetTYPE>();
        same::<super::fmi2GetRealTYPE, header::fmi2GetRealTYPE>();
        same::<super::fmi2GetIntegerTYPE, header::fmi2GetIntegerTYPE>();
        same::<super::fmi2GetBooleanTYPE, header::fmi2GetBooleanTYPE>();
        same::<super::fmi2GetStringTYPE, header::fmi2GetStringTYPE>();
        same::<super::fmi2SetRealTYPE, header::fmi2SetRealTYPE>();
        same::<super::fmi2SetIntegerTYPE, header::fmi2SetIntegerTYPE>();
        same::<super::fmi2SetBooleanTYPE, header::fmi2SetBooleanTYPE>();
        same::<super::fmi2SetStringTYPE, header::fmi2SetStringTYPE>();
        same::<super::fmi2GetFMUstateTYPE, header::fmi2GetFMUstateTYPE>();
        same::<super::fmi2SetFMUstateTYPE, header::fmi2SetFMUstateTYPE>();
        same::<super::fmi2FreeFMUstateTYPE, header::fmi2FreeFMUstateTYPE>();
        same::<super::fmi2SerializedFMUstateSizeTYPE, header::fmi2SerializedFMUstateSizeTYPE>();
        same::<super::fmi2SerializeFMUstateTYPE, header::fmi2SerializeFMUstateTYPE>();
        same::<super::fmi2DeSerializeFMUstateTYPE, header::fmi2DeSerializeFMUstateTYPE>();
        same::<super::fmi2GetDirectionalDerivativeTYPE, header::fmi2GetDirectionalDerivativeTYPE>();
        same::<super::fmi2EnterEventModeTYPE, header::fmi2EnterEventModeTYPE>();
        same::<super::fmi2EnterContinuousTimeModeTYPE, header::fmi2EnterContinuousTimeModeTYPE>();
        same::<super::fmi2CompletedIntegratorStepTYPE, header::fmi2CompletedIntegratorStepTYPE>();
        same::<super::fmi2SetTimeTYPE, header::fmi2SetTimeTYPE>();
        same::<super::fmi2SetContinuousStatesTYPE, header::fmi2SetContinuousStatesTYPE>();
        same::<super::fmi2GetDerivativesTYPE, header::fmi2GetDerivativesTYPE>();
        same::<super::fmi2GetEventIndicatorsTYPE, header::fmi2GetEventIndicatorsTYPE>();
        same::<super::fmi2GetContinuousStatesTYPE, header::fmi2GetContinuousStatesTYPE>();
        same::<
            super::fmi2GetNominalsOfContinuousStatesTYPE,
            header::fmi2GetNominalsOfContinuousStatesTYPE,
        >();
        same::<super::fmi2SetRealInputDerivativesTYPE, header::fmi2SetRealInputDerivativesTYPE>();
        same::<super::fmi2GetRealOutputDerivativesTYPE, header::fmi2GetRealOutputDerivativesTYPE>();
        same::<super::fmi2DoStepTYPE, header::fmi2DoStepTYPE>();
        same::<super::fmi2CancelStepTYPE, header::fmi2CancelStepTYPE>();
        same::<super::fmi2GetStatusTYPE, header::fmi2GetStatusTYPE>();
        same::<super::fmi2GetRealStatusTYPE, header::fmi2GetRealStatusTYPE>();
        same::<super::fmi2GetIntegerStatusTYPE, header::fmi2GetIntegerStatusTYPE>();
        same::<super::fmi2GetBooleanStatusTYPE, header::fmi2GetBooleanStatusTYPE>();
        same::<super::fmi2GetStringStatusTYPE, header::fmi2GetStringStatusTYPE>();
        // Instantiate and NewDiscreteStates take pointers to structs, which are distinct Rust
        // types in the two declarations: their layouts must agree field by field.
        same::<super::fmi2CallbackAllocateMemory, header::fmi2CallbackAllocateMemory>();
        same::<super::fmi2CallbackFreeMemory, header::fmi2CallbackFreeMemory>();
        same::<super::fmi2StepFinished, header::fmi2StepFinished>();
        assert_eq!(
            size_of::<super::fmi2CallbackFunctions>(),
            size_of::<header::fmi2CallbackFunctions>()
        );
        assert_eq!(
            align_of::<super::fmi2CallbackFunctions>(),
            align_of::<header::fmi2CallbackFunctions>()
        );
        assert_eq!(
            offset_of!(super::fmi2CallbackFunctions, logger),
            offset_of!(header::fmi2CallbackFunctions, logger)
        );
        assert_eq!(
            offset_of!(super::fmi2CallbackFunctions, componentEnvironment),
            offset_of!(header::fmi2CallbackFunctions, componentEnvironment)
        );
        assert_eq!(
            offset_of!(super::fmi2CallbackFunctions, stepFinished),
            offset_of!(header::fmi2CallbackFunctions, stepFinished)
        );
        assert_eq!(
            size_of::<super::fmi2EventInfo>(),
            size_of::<header::fmi2EventInfo>()
        );
        assert_eq!(
            offset_of!(super::fmi2EventInfo, nextEventTime),
            offset_of!(header::fmi2EventInfo, nextEventTime)
        );
        assert_eq!(super::fmi2Status_fmi2Fatal, header::fmi2Status_fmi2Fatal);
        assert_eq!(
            super::fmi2Type_fmi2CoSimulation,
            header::fmi2Type_fmi2CoSimulation
        );
        assert_eq!(
            super::fmi2StatusKind_fmi2Terminated,
            header::fmi2StatusKind_fmi2Terminated
        );
    }
}
