//! fmi2GetXXX and fmi2SetXXX in a sequence.

use super::or_null;
use super::oracle::{Expect, Function, State, in_range, settable};
use super::run::{Judged, Run, fail};
use super::strategy::{Call, Refs};
use crate::{OK, fmi2 as c};
use model_description::ValueKind;
use proptest::test_runner::TestCaseError;
use std::ffi::CString;

impl Run<'_> {
    pub(super) fn get(
        &mut self,
        kind: ValueKind,
        refs: &Refs,
        null_values: bool,
    ) -> Result<Judged, TestCaseError> {
        let (b, component) = self.live();
        let (vrs, null_vr, variables) = self.resolve(kind, refs);
        let n = vrs.len();
        let vr_ptr = if null_vr {
            std::ptr::null()
        } else {
            vrs.as_ptr()
        };
        let null_values = null_values && n > 0;
        let mut reals = vec![0.0; n.max(1)];
        let mut ints = vec![0i32; n.max(1)];
        let mut strings: Vec<c::fmi2String> = vec![std::ptr::null(); n.max(1)];
        // SAFETY: the value arrays hold n elements (or the pointer is NULL, which the FMU must
        // refuse); vr holds n references or is NULL.
        let status = unsafe {
            match kind {
                ValueKind::Real => b.fmi2GetReal(
                    component,
                    vr_ptr,
                    n,
                    or_null(null_values, reals.as_mut_ptr()),
                ),
                ValueKind::Integer => b.fmi2GetInteger(
                    component,
                    vr_ptr,
                    n,
                    or_null(null_values, ints.as_mut_ptr()),
                ),
                ValueKind::Boolean => b.fmi2GetBoolean(
                    component,
                    vr_ptr,
                    n,
                    or_null(null_values, ints.as_mut_ptr()),
                ),
                ValueKind::String => b.fmi2GetString(
                    component,
                    vr_ptr,
                    n,
                    or_null(null_values, strings.as_mut_ptr()),
                ),
            }
        };
        let function = match kind {
            ValueKind::Real => Function::GetReal,
            ValueKind::Integer => Function::GetInteger,
            ValueKind::Boolean => Function::GetBoolean,
            ValueKind::String => Function::GetString,
        };
        let valid = n == 0 || (!null_vr && !null_values && variables.is_some());
        let allowed = self.allowed(function);
        let expect = match self.expect(function, valid) {
            // In initialisation mode outputs are computed from parameters the model has not
            // yet accepted (fmi2ExitInitializationMode judges them), and in the error state the
            // standard allows gets "for debugging" and says the values may be meaningless: a
            // model given parameters it cannot start from may have none to give. A known-good
            // one has; after initialisation every get must succeed.
            Expect::Ok if matches!(self.model.state, State::Init | State::Error) && n > 0 => {
                self.model_dependent(Expect::OkOrError)
            }
            _ if n == 0 && allowed => Expect::Ok,
            other => other,
        };
        if status == OK && kind == ValueKind::String && strings[..n].iter().any(|s| s.is_null()) {
            return Err(fail("fmi2GetString gave a NULL string".into()));
        }
        Ok(Judged::new(status, expect))
    }

    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean or fmi2SetString.
    pub(super) fn set(&mut self, call: &Call) -> Judged {
        let (b, component) = self.live();
        let (status, function, valid, nominal) = match call {
            Call::SetReal { refs, values } => {
                let start = |vr| {
                    self.interface
                        .find(ValueKind::Real, vr)
                        .and_then(|v| v.start)
                        .unwrap_or(0.0)
                };
                let pick = |i: usize, vr| values[i % values.len()].unwrap_or_else(|| start(vr));
                let set = self.prepare_set(ValueKind::Real, refs, pick, |v, x| in_range(v, *x));
                // SAFETY: n references (or NULL) and n values.
                let status =
                    unsafe { b.fmi2SetReal(component, set.vr_ptr(), set.n(), set.values.as_ptr()) };
                (status, Function::SetReal, set.valid, set.nominal)
            }
            Call::SetInteger { refs, values } => {
                let pick = |i: usize, _| values[i % values.len()];
                let set = self.prepare_set(ValueKind::Integer, refs, pick, |v, x| {
                    in_range(v, f64::from(*x))
                });
                // SAFETY: n references (or NULL) and n values.
                let status = unsafe {
                    b.fmi2SetInteger(component, set.vr_ptr(), set.n(), set.values.as_ptr())
                };
                (status, Function::SetInteger, set.valid, set.nominal)
            }
            Call::SetBoolean { refs, values } => {
                let pick = |i: usize, _| values[i % values.len()];
                let set =
                    self.prepare_set(ValueKind::Boolean, refs, pick, |_, x| *x == 0 || *x == 1);
                // SAFETY: n references (or NULL) and n values.
                let status = unsafe {
                    b.fmi2SetBoolean(component, set.vr_ptr(), set.n(), set.values.as_ptr())
                };
                (status, Function::SetBoolean, set.valid, set.nominal)
            }
            Call::SetString { refs, null_string } => {
                let (status, valid, nominal) = self.set_string(refs, *null_string);
                (status, Function::SetString, valid, nominal)
            }
            _ => unreachable!("not a set: {call:?}"),
        };
        if !nominal {
            self.model.good = false;
        }
        Judged::new(status, self.expect(function, valid))
    }

    /// fmi2SetString with `n` copies of one string, or of NULL: the status, whether the
    /// arguments are valid, and whether no String variable was given a value (the oracle
    /// knows no nominal strings).
    fn set_string(&self, refs: &Refs, null_string: bool) -> (c::fmi2Status, bool, bool) {
        let (b, component) = self.live();
        let (vrs, null_vr, variables) = self.resolve(ValueKind::String, refs);
        let n = vrs.len();
        let text = CString::new("fuzz").expect("no NUL");
        let string = if null_string {
            std::ptr::null()
        } else {
            text.as_ptr()
        };
        let strings: Vec<c::fmi2String> = vec![string; n];
        let valid = n == 0
            || (!null_vr
                && !null_string
                && variables
                    .as_ref()
                    .is_some_and(|vs| vs.iter().all(|v| settable(self.model.state, v))));
        let vr_ptr = if null_vr {
            std::ptr::null()
        } else {
            vrs.as_ptr()
        };
        // SAFETY: n references (or NULL) and n string pointers (NULL on purpose, maybe).
        let status = unsafe { b.fmi2SetString(component, vr_ptr, n, strings.as_ptr()) };
        let nominal = null_vr
            || vrs
                .iter()
                .all(|vr| self.interface.find(ValueKind::String, *vr).is_none());
        (status, valid, nominal)
    }
}
