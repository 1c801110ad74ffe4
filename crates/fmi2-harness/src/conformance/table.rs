//! The FMI 2.0 state-machine table, swept through the exported symbols.

use super::Subject;
use crate::{ERROR, Instance, OK, fmi2 as c};
use std::ffi::CString;

/// The whole state-machine table through the exported symbols: every function that takes an
/// instance, called in every state an importer can reach with legal calls (instantiated,
/// initialization mode, step complete, terminated, error), must answer "Illegal call
/// sequence" exactly where the FMI 2.0 table forbids it. The table is the harness's own
/// oracle ([`crate::fuzz::Function`]), written from the standard, not the export layer's.
pub fn state_machine_table_through_the_c_abi(subject: &Subject<'_>) {
    use crate::fuzz::{Function, State};
    let states = [
        State::Instantiated,
        State::Init,
        State::StepComplete,
        State::Terminated,
        State::Error,
    ];
    for state in states {
        for &function in Function::ALL {
            if function == Function::FreeInstance {
                continue; // freeing is allowed everywhere an instance exists; tested on drop
            }
            let instance = subject.instantiate("table");
            match state {
                State::Instantiated => {}
                State::Init => assert_eq!(instance.enter_init(), OK),
                State::StepComplete => instance.initialize(0.0, None),
                State::Terminated => {
                    instance.initialize(0.0, None);
                    assert_eq!(instance.terminate(), OK);
                }
                State::Error => assert_eq!(instance.do_step(0.0, subject.step), ERROR),
                State::StepFailed => unreachable!("not reached by every FMU"),
            }
            let before = instance.messages().len();
            let status = call_through_c(&instance, function, subject);
            let illegal = instance.messages()[before..]
                .iter()
                .any(|m| m.status == ERROR && m.text.contains("Illegal call sequence"));
            let allowed = function.allowed_in(state);
            assert_eq!(
                illegal,
                !allowed,
                "{function:?} in {}: status {status}",
                state.name()
            );
            if !allowed {
                assert_eq!(status, ERROR, "{function:?} in {}", state.name());
            }
        }
    }
}

/// Calls `function` through its C symbol with well-formed arguments.
fn call_through_c(
    instance: &Instance<'_>,
    function: crate::fuzz::Function,
    subject: &Subject<'_>,
) -> c::fmi2Status {
    use crate::fuzz::Function as F;
    let b = &instance.library.binding;
    let component = instance.component;
    let vr = [subject.input];
    let mut real = [0.0f64];
    let mut integer = [0i32];
    let mut string: [c::fmi2String; 1] = [std::ptr::null()];
    let mut state: c::fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut status_value: c::fmi2Status = 0;
    let text = CString::new("x").unwrap();
    let strings = [text.as_ptr()];
    // SAFETY: every pointer passed is valid for the number of elements announced (one), and
    // the component is live.
    unsafe {
        match function {
            F::SetDebugLogging => b.fmi2SetDebugLogging(component, 0, 0, std::ptr::null()),
            F::FreeInstance => OK,
            F::SetupExperiment => b.fmi2SetupExperiment(component, 0, 0.0, 0.0, 0, 0.0),
            F::EnterInitializationMode => b.fmi2EnterInitializationMode(component),
            F::ExitInitializationMode => b.fmi2ExitInitializationMode(component),
            F::Terminate => b.fmi2Terminate(component),
            F::Reset => b.fmi2Reset(component),
            F::GetReal => b.fmi2GetReal(component, vr.as_ptr(), 1, real.as_mut_ptr()),
            F::GetInteger => b.fmi2GetInteger(component, vr.as_ptr(), 0, integer.as_mut_ptr()),
            F::GetBoolean => b.fmi2GetBoolean(component, vr.as_ptr(), 0, integer.as_mut_ptr()),
            F::GetString => b.fmi2GetString(component, vr.as_ptr(), 0, string.as_mut_ptr()),
            F::SetReal => b.fmi2SetReal(component, vr.as_ptr(), 1, [0.0].as_ptr()),
            F::SetInteger => b.fmi2SetInteger(component, vr.as_ptr(), 0, [0].as_ptr()),
            F::SetBoolean => b.fmi2SetBoolean(component, vr.as_ptr(), 0, [0].as_ptr()),
            F::SetString => b.fmi2SetString(component, vr.as_ptr(), 0, strings.as_ptr()),
            F::GetFMUstate => b.fmi2GetFMUstate(component, &mut state),
            F::SetFMUstate => b.fmi2SetFMUstate(component, 0x40 as c::fmi2FMUstate),
            F::FreeFMUstate => b.fmi2FreeFMUstate(component, &mut state),
            F::SerializedFMUstateSize => {
                b.fmi2SerializedFMUstateSize(component, 0x40 as c::fmi2FMUstate, &mut size)
            }
            F::SerializeFMUstate => b.fmi2SerializeFMUstate(
                component,
                0x40 as c::fmi2FMUstate,
                [0i8; 4].as_mut_ptr(),
                4,
            ),
            F::DeSerializeFMUstate => {
                b.fmi2DeSerializeFMUstate(component, [0i8; 4].as_ptr(), 4, &mut state)
            }
            F::GetDirectionalDerivative => b.fmi2GetDirectionalDerivative(
                component,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                [1.0].as_ptr(),
                real.as_mut_ptr(),
            ),
            F::SetRealInputDerivatives => b.fmi2SetRealInputDerivatives(
                component,
                vr.as_ptr(),
                1,
                [1].as_ptr(),
                [0.0].as_ptr(),
            ),
            F::GetRealOutputDerivatives => b.fmi2GetRealOutputDerivatives(
                component,
                vr.as_ptr(),
                1,
                [1].as_ptr(),
                real.as_mut_ptr(),
            ),
            F::DoStep => b.fmi2DoStep(component, 0.0, subject.step, 1),
            F::CancelStep => b.fmi2CancelStep(component),
            F::GetStatus => b.fmi2GetStatus(
                component,
                c::fmi2StatusKind_fmi2DoStepStatus,
                &mut status_value,
            ),
            F::GetRealStatus => b.fmi2GetRealStatus(
                component,
                c::fmi2StatusKind_fmi2LastSuccessfulTime,
                real.as_mut_ptr(),
            ),
            F::GetIntegerStatus => b.fmi2GetIntegerStatus(
                component,
                c::fmi2StatusKind_fmi2DoStepStatus,
                integer.as_mut_ptr(),
            ),
            F::GetBooleanStatus => b.fmi2GetBooleanStatus(
                component,
                c::fmi2StatusKind_fmi2Terminated,
                integer.as_mut_ptr(),
            ),
            F::GetStringStatus => b.fmi2GetStringStatus(
                component,
                c::fmi2StatusKind_fmi2PendingStatus,
                string.as_mut_ptr(),
            ),
            F::ModelExchange(which) => crate::fuzz::call_model_exchange(b, component, which),
        }
    }
}
