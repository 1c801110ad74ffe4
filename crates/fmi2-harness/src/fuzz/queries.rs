//! Status queries, debug logging, and the functions a synchronous Co-Simulation FMU without
//! derivatives refuses (fmi2CancelStep, the derivative functions, Model Exchange).

use super::oracle::{Expect, Function};
use super::run::{Judged, Run, fail};
use super::strategy::Call;
use super::{call_model_exchange, or_null};
use crate::{OK, fmi2 as c};
use proptest::test_runner::TestCaseError;
use std::ffi::CString;

impl Run<'_> {
    /// fmi2GetStatus, fmi2GetRealStatus, ... (`function` 0 to 4) of status kind `kind`.
    pub(super) fn status(
        &mut self,
        function: u8,
        kind: i32,
        null: bool,
    ) -> Result<Judged, TestCaseError> {
        let (b, component) = self.live();
        let mut real = 0.0;
        let mut int = 0i32;
        let mut status_value: c::fmi2Status = 0;
        let mut string: c::fmi2String = std::ptr::null();
        let kind = kind as c::fmi2StatusKind;
        // SAFETY: pointers to our variables, or NULL on purpose.
        let (status, function) = unsafe {
            match function % 5 {
                0 => (
                    b.fmi2GetStatus(component, kind, or_null(null, &mut status_value)),
                    Function::GetStatus,
                ),
                1 => (
                    b.fmi2GetRealStatus(component, kind, or_null(null, &mut real)),
                    Function::GetRealStatus,
                ),
                2 => (
                    b.fmi2GetIntegerStatus(component, kind, or_null(null, &mut int)),
                    Function::GetIntegerStatus,
                ),
                3 => (
                    b.fmi2GetBooleanStatus(component, kind, or_null(null, &mut int)),
                    Function::GetBooleanStatus,
                ),
                _ => (
                    b.fmi2GetStringStatus(component, kind, or_null(null, &mut string)),
                    Function::GetStringStatus,
                ),
            }
        };
        // A synchronous slave answers fmi2LastSuccessfulTime (Real) and fmi2Terminated
        // (Boolean); the pending and do-step statuses exist only for asynchronous steps.
        let answered = matches!(
            (function, kind),
            (
                Function::GetRealStatus,
                c::fmi2StatusKind_fmi2LastSuccessfulTime
            ) | (Function::GetBooleanStatus, c::fmi2StatusKind_fmi2Terminated)
        );
        let expect = self.expect(function, answered && !null);
        if status == OK
            && function == Function::GetRealStatus
            && real.to_bits() != self.model.time.to_bits()
        {
            return Err(fail(format!(
                "fmi2LastSuccessfulTime is {real}, the oracle's time {}",
                self.model.time
            )));
        }
        Ok(Judged::new(status, expect))
    }

    /// fmi2SetDebugLogging with categories of the model description (`Some`, by index) and
    /// unknown ones (`None`).
    pub(super) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[Option<usize>],
        null_array: bool,
    ) -> Judged {
        let (b, component) = self.live();
        let known = &self.interface.categories;
        let names: Vec<CString> = categories
            .iter()
            .map(|c| match c {
                Some(i) if !known.is_empty() => {
                    CString::new(known[i % known.len()].as_str()).expect("no NUL")
                }
                _ => CString::new("noSuchCategory%s").expect("no NUL"),
            })
            .collect();
        let pointers: Vec<c::fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
        let n = pointers.len();
        let null_array = null_array && n > 0;
        let valid = !null_array && categories.iter().all(|c| c.is_some() && !known.is_empty());
        // SAFETY: n category strings, or NULL (which the FMU must refuse for n > 0).
        let status = unsafe {
            b.fmi2SetDebugLogging(
                component,
                on as c::fmi2Boolean,
                n,
                if null_array {
                    std::ptr::null()
                } else {
                    pointers.as_ptr()
                },
            )
        };
        Judged::new(status, self.expect(Function::SetDebugLogging, valid))
    }

    /// A function the FMU refuses in every state: fmi2CancelStep (there is never a step in
    /// progress), the derivative functions (the capability flags say none) and Model Exchange.
    pub(super) fn refused(&mut self, call: &Call) -> Judged {
        let (b, component) = self.live();
        let vr = [0u32];
        let mut out = [0.0f64];
        // SAFETY: a live component; one-element arrays for n = 1.
        let status = unsafe {
            match call {
                Call::CancelStep => b.fmi2CancelStep(component),
                Call::Unsupported(which) => match which % 3 {
                    0 => b.fmi2GetDirectionalDerivative(
                        component,
                        vr.as_ptr(),
                        1,
                        vr.as_ptr(),
                        1,
                        [1.0].as_ptr(),
                        out.as_mut_ptr(),
                    ),
                    1 => b.fmi2SetRealInputDerivatives(
                        component,
                        vr.as_ptr(),
                        1,
                        [1].as_ptr(),
                        [0.0].as_ptr(),
                    ),
                    _ => b.fmi2GetRealOutputDerivatives(
                        component,
                        vr.as_ptr(),
                        1,
                        [1].as_ptr(),
                        out.as_mut_ptr(),
                    ),
                },
                Call::ModelExchange(which) => call_model_exchange(b, component, *which),
                _ => unreachable!("not a refused function: {call:?}"),
            }
        };
        Judged::new(status, Expect::Error)
    }
}
