//! One sequence's run: the instance, what the oracle knows of it, and the judgement of each
//! call. The calls themselves, by kind, are in the sibling modules.

use super::oracle::{Expect, Function, Interface, Model, State, Variable, nominal, settable};
use super::strategy::{Call, Refs, StateRef};
use super::{Counts, call_without_instance};
use crate::conformance::Subject;
use crate::{DISCARD, ERROR, FATAL, Instance, OK, fmi2 as c};
use model_description::ValueKind;
use proptest::test_runner::TestCaseError;

/// The state of one sequence's run.
pub(super) struct Run<'a> {
    pub(super) subject: &'a Subject<'a>,
    pub(super) interface: &'a Interface,
    pub(super) instance: Option<Instance<'a>>,
    /// The handle of the last freed instance, to call it again.
    pub(super) stale: Option<c::fmi2Component>,
    pub(super) model: Model,
    /// The FMU states this instance made, with what the oracle knew when each was taken.
    pub(super) states: Vec<(c::fmi2FMUstate, Model)>,
    pub(super) freed_states: Vec<c::fmi2FMUstate>,
    pub(super) saved: Vec<(Vec<u8>, Model)>,
    pub(super) counts: Counts,
}

/// A call made, for the oracle to judge.
pub(super) struct Judged {
    pub(super) status: c::fmi2Status,
    pub(super) expect: Expect,
    /// What the oracle learns if the call answered fmi2OK.
    pub(super) learn: Learn,
}

impl Judged {
    pub(super) fn new(status: c::fmi2Status, expect: Expect) -> Judged {
        Judged {
            status,
            expect,
            learn: Learn::Nothing,
        }
    }

    pub(super) fn learning(mut self, learn: Learn) -> Judged {
        self.learn = learn;
        self
    }
}

/// What a successful call tells the oracle.
pub(super) enum Learn {
    Nothing,
    /// A step that ends at this time.
    StepEnds(f64),
    /// A new FMU state, taken or deserialised, of this model.
    NewState(c::fmi2FMUstate, Model),
    /// The FMU state at this index now holds this model.
    Replaced(usize, Model),
    /// The FMU state at this index was freed.
    Freed(usize),
    /// Bytes of an FMU state of this model.
    Serialized(Vec<u8>, Model),
    /// The instance is back in this FMU state.
    Restored(Model),
}

/// The arguments of an fmi2SetXXX call, and the oracle's verdict on them.
pub(super) struct Set<T> {
    pub(super) vrs: Vec<u32>,
    pub(super) null_vr: bool,
    pub(super) values: Vec<T>,
    pub(super) valid: bool,
    /// Every value given to a variable is nominal.
    pub(super) nominal: bool,
}

impl<T> Set<T> {
    pub(super) fn n(&self) -> usize {
        self.vrs.len()
    }

    pub(super) fn vr_ptr(&self) -> *const u32 {
        if self.null_vr {
            std::ptr::null()
        } else {
            self.vrs.as_ptr()
        }
    }
}

pub(super) fn fail(message: String) -> TestCaseError {
    TestCaseError::fail(message)
}

impl<'a> Run<'a> {
    pub(super) fn new(subject: &'a Subject<'a>, interface: &'a Interface) -> Self {
        Run {
            subject,
            interface,
            instance: Some(subject.instantiate("fuzz")),
            stale: None,
            model: Model::instantiated(),
            states: Vec::new(),
            freed_states: Vec::new(),
            saved: Vec::new(),
            counts: Counts {
                sequences: 1,
                ..Counts::default()
            },
        }
    }

    /// The live instance's binding and handle.
    pub(super) fn live(&self) -> (&'a c::Fmi2Binding, c::fmi2Component) {
        let instance = self.instance.as_ref().expect("live");
        (&self.subject.fmu.library.binding, instance.component)
    }

    /// What a call the standard allows, with valid arguments, whose outcome the standard
    /// leaves to the model may answer: fmi2OK when the instance is known good, else
    /// `otherwise`.
    pub(super) fn model_dependent(&mut self, otherwise: Expect) -> Expect {
        if self.model.good {
            self.counts.known_good += 1;
            Expect::Ok
        } else {
            otherwise
        }
    }

    pub(super) fn allowed(&self, function: Function) -> bool {
        function.allowed_in(self.model.state)
    }

    /// The expectation for a call of `function` whose arguments are `valid`.
    pub(super) fn expect(&self, function: Function, valid: bool) -> Expect {
        if self.allowed(function) && valid {
            Expect::Ok
        } else {
            Expect::Error
        }
    }

    pub(super) fn state_handle(&self, which: &StateRef) -> (c::fmi2FMUstate, Option<usize>) {
        match which {
            StateRef::Live(i) if !self.states.is_empty() => {
                let i = i % self.states.len();
                (self.states[i].0, Some(i))
            }
            StateRef::Live(_) | StateRef::Foreign => (0x7777_0000 as c::fmi2FMUstate, None),
            StateRef::Freed(i) if !self.freed_states.is_empty() => {
                (self.freed_states[i % self.freed_states.len()], None)
            }
            StateRef::Freed(_) => (0x7777_0010 as c::fmi2FMUstate, None),
            StateRef::Null => (std::ptr::null_mut(), None),
        }
    }

    /// Value references of a get or set of `kind`: (refs, all valid variables or None).
    pub(super) fn resolve(
        &self,
        kind: ValueKind,
        refs: &Refs,
    ) -> (Vec<u32>, bool, Option<Vec<Variable>>) {
        let of_kind = self.interface.of_kind(kind);
        match refs {
            Refs::Valid(indices) if !of_kind.is_empty() => {
                let chosen: Vec<Variable> = indices
                    .iter()
                    .map(|i| of_kind[i % of_kind.len()].clone())
                    .collect();
                (chosen.iter().map(|v| v.vr).collect(), false, Some(chosen))
            }
            Refs::Valid(_) | Refs::WithUnknown(_) if of_kind.is_empty() => {
                (vec![self.interface.unused(kind)], false, None)
            }
            Refs::WithUnknown(i) => (
                vec![of_kind[i % of_kind.len()].vr, self.interface.unused(kind)],
                false,
                None,
            ),
            Refs::OtherKind(i) => {
                let others: Vec<u32> = self
                    .interface
                    .variables
                    .iter()
                    .filter(|v| v.kind != kind)
                    .map(|v| v.vr)
                    .filter(|vr| self.interface.find(kind, *vr).is_none())
                    .collect();
                match others.is_empty() {
                    true => (vec![self.interface.unused(kind)], false, None),
                    false => (vec![others[i % others.len()]], false, None),
                }
            }
            Refs::Empty => (Vec::new(), false, Some(Vec::new())),
            Refs::Null(n) => (vec![0; *n], true, None),
            Refs::Valid(_) => unreachable!("handled above"),
        }
    }

    /// The arguments of a set of `kind` and the oracle's verdict: whether the standard lets it
    /// succeed (every reference valid, every variable settable now, every value
    /// `acceptable`) and whether every value it gives a variable is [`nominal`]. The value
    /// for the `i`-th reference `vr` is `pick(i, vr)`.
    pub(super) fn prepare_set<T: Copy + Into<f64>>(
        &self,
        kind: ValueKind,
        refs: &Refs,
        pick: impl Fn(usize, u32) -> T,
        acceptable: impl Fn(&Variable, &T) -> bool,
    ) -> Set<T> {
        let (vrs, null_vr, variables) = self.resolve(kind, refs);
        let values: Vec<T> = vrs.iter().enumerate().map(|(i, vr)| pick(i, *vr)).collect();
        let valid = vrs.is_empty()
            || (!null_vr
                && variables.as_ref().is_some_and(|vs| {
                    vs.iter()
                        .zip(&values)
                        .all(|(v, x)| settable(self.model.state, v) && acceptable(v, x))
                }));
        // Whatever the status, a value may have reached the model (the standard does not
        // say that a refused call changes nothing).
        let nominal = null_vr
            || vrs.iter().zip(&values).all(|(vr, x)| {
                self.interface
                    .find(kind, *vr)
                    .is_none_or(|v| nominal(v, (*x).into()))
            });
        Set {
            vrs,
            null_vr,
            values,
            valid,
            nominal,
        }
    }

    /// Runs one call and checks its status.
    pub(super) fn call(&mut self, call: &Call) -> Result<(), TestCaseError> {
        let Some(instance) = self.instance.as_ref() else {
            return self.without_live_instance(call);
        };
        let before = instance.messages().len();
        let judged = match call {
            Call::Instantiate { bad } => return self.bad_instantiation(*bad),
            Call::Free => {
                self.free();
                return Ok(());
            }
            Call::Ready => return self.ready(),
            Call::Steps(n) => return self.steps(*n),
            Call::SetupExperiment {
                start,
                stop,
                tolerance,
            } => self.setup_experiment(*start, *stop, *tolerance),
            Call::EnterInit | Call::ExitInit | Call::Terminate | Call::Reset => {
                self.transition(call)
            }
            Call::DoStep { point, step } => self.do_step(point, *step),
            Call::Get {
                kind,
                refs,
                null_values,
            } => self.get(*kind, refs, *null_values)?,
            Call::SetReal { .. }
            | Call::SetInteger { .. }
            | Call::SetBoolean { .. }
            | Call::SetString { .. } => self.set(call),
            Call::GetState { into } => self.get_state(into.as_ref())?,
            Call::SetState(which) => self.set_state(which),
            Call::FreeState(which) => self.free_state(which)?,
            Call::SerializedSize { state, null_size } => self.serialized_size(state, *null_size),
            Call::Serialize { state, size_delta } => self.serialize(state, *size_delta),
            Call::Deserialize(bytes) => self.deserialize(bytes),
            Call::Status {
                function,
                kind,
                null_value,
            } => self.status(*function, *kind, *null_value)?,
            Call::SetDebugLogging {
                on,
                categories,
                null_array,
            } => self.set_debug_logging(*on, categories, *null_array),
            Call::CancelStep | Call::Unsupported(_) | Call::ModelExchange(_) => self.refused(call),
            Call::WithoutInstance(which) => return self.null_instance(*which),
        };
        self.check(before, judged.status, judged.expect, call)?;
        if judged.status == OK {
            self.learn(judged.learn);
        }
        Ok(())
    }

    fn learn(&mut self, learn: Learn) {
        match learn {
            Learn::Nothing => {}
            Learn::StepEnds(end) => {
                self.model.time = end;
                self.counts.steps_taken += 1;
            }
            Learn::NewState(handle, model) => self.states.push((handle, model)),
            Learn::Replaced(i, model) => self.states[i].1 = model,
            Learn::Freed(i) => {
                let (freed, _) = self.states.remove(i);
                self.freed_states.push(freed);
            }
            Learn::Serialized(bytes, model) => self.saved.push((bytes, model)),
            Learn::Restored(model) => self.model = model,
        }
    }

    /// Compares a status with the expectation, checks the log, and moves the oracle's state.
    pub(super) fn check(
        &mut self,
        before: usize,
        status: c::fmi2Status,
        expect: Expect,
        call: &Call,
    ) -> Result<(), TestCaseError> {
        self.counts.calls += 1;
        let instance = self.instance.as_ref().expect("live");
        if status == FATAL {
            return Err(fail(format!(
                "{call:?} answered fmi2Fatal: {}",
                instance.last_error()
            )));
        }
        let fits = match expect {
            Expect::Ok => status == OK,
            Expect::Error => status == ERROR,
            Expect::OkOrError => status == OK || status == ERROR,
            Expect::Step => status == OK || status == DISCARD || status == ERROR,
        };
        if !fits {
            return Err(fail(format!(
                "{call:?} in state {:?} (t = {}): expected {expect:?}, got status {status}; log: {:?}",
                self.model.state,
                self.model.time,
                instance.messages().get(before..).unwrap_or_default()
            )));
        }
        let logged = instance.messages()[before..]
            .iter()
            .any(|m| m.status >= ERROR || m.status == DISCARD);
        match status {
            OK => self.counts.ok += 1,
            DISCARD => self.counts.discards += 1,
            _ => self.counts.errors += 1,
        }
        if status != OK && !logged {
            return Err(fail(format!(
                "{call:?} answered {status} without logging a reason"
            )));
        }
        // The state machine of the standard: any error leads to the error state.
        self.model.state = match (status, call) {
            (ERROR, _) => State::Error,
            (DISCARD, _) => State::StepFailed,
            (_, Call::EnterInit) => State::Init,
            (_, Call::ExitInit) => State::StepComplete,
            (_, Call::Terminate) => State::Terminated,
            (_, Call::Reset) => {
                self.model = Model::instantiated();
                State::Instantiated
            }
            _ => self.model.state,
        };
        Ok(())
    }

    /// Calls when the instance has been freed: on the stale handle they must be errors; an
    /// instantiation makes a new instance.
    fn without_live_instance(&mut self, call: &Call) -> Result<(), TestCaseError> {
        let library = &self.subject.fmu.library;
        match call {
            Call::Instantiate { bad: 0 } | Call::Ready => {
                self.instance = Some(self.subject.instantiate("fuzz-again"));
                self.model = Model::instantiated();
                Ok(())
            }
            Call::Free => {
                if let Some(stale) = self.stale {
                    // SAFETY: a handle that was freed: the FMU must ignore it.
                    unsafe { library.binding.fmi2FreeInstance(stale) };
                }
                Ok(())
            }
            _ => {
                let stale = self.stale.unwrap_or(std::ptr::null_mut());
                let which = match call {
                    Call::DoStep { .. } => 0,
                    Call::Get { .. } => 1,
                    Call::SetReal { .. } => 2,
                    Call::Reset => 3,
                    Call::GetState { .. } => 4,
                    _ => 5,
                };
                let status = call_without_instance(&library.binding, stale, which);
                self.counts.calls += 1;
                self.counts.errors += 1;
                if status != ERROR {
                    return Err(fail(format!(
                        "{call:?} on a freed instance answered {status}"
                    )));
                }
                Ok(())
            }
        }
    }

    /// A call with a NULL instance while one is live: an error, and the live one untouched.
    fn null_instance(&mut self, which: u8) -> Result<(), TestCaseError> {
        let (b, _) = self.live();
        let status = call_without_instance(b, std::ptr::null_mut(), which);
        if status != ERROR {
            return Err(fail(format!(
                "a call with a NULL instance answered {status}"
            )));
        }
        self.counts.calls += 1;
        self.counts.errors += 1;
        Ok(())
    }
}
