//! FMU states in a sequence: get, set, free, serialise, deserialise.

use super::or_null;
use super::oracle::{Expect, Function};
use super::run::{Judged, Learn, Run, fail};
use super::strategy::{Bytes, StateRef};
use crate::{OK, fmi2 as c};
use proptest::test_runner::TestCaseError;

impl Run<'_> {
    /// fmi2GetFMUstate into a new state (`into` is None or NULL) or into an existing one.
    pub(super) fn get_state(&mut self, into: Option<&StateRef>) -> Result<Judged, TestCaseError> {
        let (b, component) = self.live();
        let (mut handle, index) = match into {
            None => (std::ptr::null_mut(), None),
            Some(which) => self.state_handle(which),
        };
        let valid = into.is_none() || index.is_some() || matches!(into, Some(StateRef::Null));
        // SAFETY: a pointer to our handle variable.
        let status = unsafe { b.fmi2GetFMUstate(component, &mut handle) };
        let expect = self.expect(Function::GetFMUstate, valid);
        let learn = match index {
            Some(i) => {
                if status == OK && expect == Expect::Ok && self.states[i].0 != handle {
                    return Err(fail(
                        "fmi2GetFMUstate into an existing state changed its handle".into(),
                    ));
                }
                Learn::Replaced(i, self.model)
            }
            None => Learn::NewState(handle, self.model),
        };
        Ok(Judged::new(status, expect).learning(learn))
    }

    pub(super) fn set_state(&mut self, which: &StateRef) -> Judged {
        let (b, component) = self.live();
        let (handle, index) = self.state_handle(which);
        // SAFETY: the handle is one of ours, stale, foreign or NULL: the FMU must check.
        let status = unsafe { b.fmi2SetFMUstate(component, handle) };
        let expect = self.expect(Function::SetFMUstate, index.is_some());
        let learn = index.map_or(Learn::Nothing, |i| Learn::Restored(self.states[i].1));
        Judged::new(status, expect).learning(learn)
    }

    pub(super) fn free_state(&mut self, which: &StateRef) -> Result<Judged, TestCaseError> {
        let (b, component) = self.live();
        let (mut handle, index) = self.state_handle(which);
        let null = handle.is_null();
        // SAFETY: a pointer to our handle variable.
        let status = unsafe { b.fmi2FreeFMUstate(component, &mut handle) };
        // Freeing a NULL state is ignored, as the standard says.
        let expect = self.expect(Function::FreeFMUstate, index.is_some() || null);
        if status == OK && expect == Expect::Ok && !handle.is_null() {
            return Err(fail("fmi2FreeFMUstate left the handle non-NULL".into()));
        }
        let learn = index.map_or(Learn::Nothing, Learn::Freed);
        Ok(Judged::new(status, expect).learning(learn))
    }

    pub(super) fn serialized_size(&mut self, state: &StateRef, null_size: bool) -> Judged {
        let (b, component) = self.live();
        let (handle, index) = self.state_handle(state);
        let mut size = 0usize;
        // SAFETY: a pointer to our size, or NULL on purpose.
        let status = unsafe {
            b.fmi2SerializedFMUstateSize(component, handle, or_null(null_size, &mut size))
        };
        let expect = self.expect(
            Function::SerializedFMUstateSize,
            index.is_some() && !null_size,
        );
        Judged::new(status, expect)
    }

    /// The size query, then fmi2SerializeFMUstate into a buffer `size_delta` bytes longer or
    /// shorter than the size.
    pub(super) fn serialize(&mut self, state: &StateRef, size_delta: i8) -> Judged {
        let (b, component) = self.live();
        let (handle, index) = self.state_handle(state);
        let mut size = 0usize;
        // Ask for the size first (an importer does the same).
        // SAFETY: a pointer to our size.
        let sized = unsafe { b.fmi2SerializedFMUstateSize(component, handle, &mut size) };
        if sized != OK {
            // The size query failed (a bad handle, or an illegal state): judge it.
            let expect = self.expect(Function::SerializedFMUstateSize, index.is_some());
            return Judged::new(sized, expect);
        }
        let length = (size as i64 + i64::from(size_delta)).max(0) as usize;
        let mut buffer = vec![0u8; length.max(1)];
        // SAFETY: `buffer` holds `length` bytes (at least one).
        let status = unsafe {
            b.fmi2SerializeFMUstate(component, handle, buffer.as_mut_ptr().cast(), length)
        };
        let expect = self.expect(
            Function::SerializeFMUstate,
            index.is_some() && length >= size,
        );
        let learn = match index {
            Some(i) => {
                buffer.truncate(size);
                Learn::Serialized(buffer, self.states[i].1)
            }
            None => Learn::Nothing,
        };
        Judged::new(status, expect).learning(learn)
    }

    pub(super) fn deserialize(&mut self, bytes: &Bytes) -> Judged {
        let (b, component) = self.live();
        let saved = |i: &usize| self.saved.get(i % self.saved.len().max(1)).cloned();
        let (data, snapshot) = match bytes {
            Bytes::Saved(i) => match saved(i) {
                Some((data, snapshot)) => (data, Some(snapshot)),
                None => (b"not a state".to_vec(), None),
            },
            Bytes::Corrupt(i, position, x) => match saved(i) {
                Some((mut data, _)) => {
                    let p = position % data.len();
                    data[p] ^= x;
                    (data, None)
                }
                None => (vec![*x; 8], None),
            },
            Bytes::Truncated(i, n) => match saved(i) {
                Some((data, _)) => {
                    let keep = n % data.len();
                    (data[..keep].to_vec(), None)
                }
                None => (Vec::new(), None),
            },
            Bytes::Garbage(data) => (data.clone(), None),
            Bytes::Empty => (Vec::new(), None),
        };
        let mut handle: c::fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `data` holds its length in bytes (a dangling but aligned pointer for an
        // empty vector, which the FMU must refuse without reading).
        let status = unsafe {
            b.fmi2DeSerializeFMUstate(component, data.as_ptr().cast(), data.len(), &mut handle)
        };
        let expect = self.expect(Function::DeSerializeFMUstate, snapshot.is_some());
        let learn = snapshot.map_or(Learn::Nothing, |model| Learn::NewState(handle, model));
        Judged::new(status, expect).learning(learn)
    }
}
