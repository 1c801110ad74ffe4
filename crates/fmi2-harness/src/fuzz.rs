//! Generated FMI call sequences against an FMU through its C interface, each call checked
//! against an oracle: a model of the FMI 2.0 Co-Simulation rules written here from the
//! standard (section 4.2.4, the table of allowed calling sequences, and the conditions of
//! each function), independent of the export layer's own tables.
//!
//! A sequence is any mix of calls in any state: the lifecycle, steps with good and bad
//! communication points and step sizes (zero, negative, NaN, infinite, huge, subnormal), gets
//! and sets with valid, foreign and invalid value references, NULL pointers, NaN and infinite
//! values, out-of-range values, FMU states (get, set, free, serialise with too small
//! buffers, deserialise corrupted and truncated bytes), status queries, unsupported and Model
//! Exchange functions, calls without an instance, repeated frees and re-instantiation. For
//! every call the oracle says which statuses the standard allows; a status outside them, a
//! fatal status, or an error without a logged reason fails the sequence, and proptest then
//! shrinks it to a minimal one. A crash ends the test process, which fails the test.
//!
//! Statuses that depend on the model (fmi2ExitInitializationMode after parameters were set to
//! extreme values, a step the model cannot take) are allowed to be OK or an error with a
//! logged reason; everything else is exact.

use crate::conformance::Subject;
use crate::{DISCARD, ERROR, FATAL, Instance, OK, fmi2 as c};
use model_description::{
    Causality, Initial, ModelDescription, ValueKind, Variability, VariableValue,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::ffi::CString;

/// The largest communication step one fmi2DoStep of this project's FMUs accepts, s (the
/// export layer refuses larger ones, so that a step of 1e300 s does not run for ever).
pub const LARGEST_STEP: f64 = 1.0e5;

/// Relative tolerance of the communication point against the FMU's time.
const TIME_TOLERANCE: f64 = 1e-9;

/// A variable as the oracle sees it.
#[derive(Debug, Clone)]
struct Variable {
    vr: u32,
    kind: ValueKind,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    min: Option<f64>,
    max: Option<f64>,
}

/// The interface the oracle needs: the variables and log categories of the model description.
#[derive(Debug, Clone)]
pub struct Interface {
    variables: Vec<Variable>,
    categories: Vec<String>,
}

impl Interface {
    /// The interface of the model description in the file `xml`.
    pub fn read(xml: impl AsRef<std::path::Path>) -> Interface {
        let xml = xml.as_ref();
        let description = model_description::read(xml)
            .unwrap_or_else(|e| panic!("cannot read the model description {}: {e}", xml.display()));
        Interface::of(&description)
    }

    pub fn of(description: &ModelDescription) -> Interface {
        let declared = |name: &Option<String>| {
            name.as_ref().and_then(|n| {
                description
                    .type_definitions
                    .simple_types
                    .iter()
                    .find(|s| &s.name == n)
            })
        };
        let variables = description
            .model_variables
            .variables
            .iter()
            .map(|v| {
                let (min, max) = match &v.value {
                    VariableValue::Real(r) => {
                        let base = declared(&r.declared_type).and_then(|t| t.real.as_ref());
                        (
                            r.min.or(base.and_then(|b| b.min)),
                            r.max.or(base.and_then(|b| b.max)),
                        )
                    }
                    VariableValue::Integer(i) => (i.min.map(f64::from), i.max.map(f64::from)),
                    _ => (None, None),
                };
                Variable {
                    vr: v.value_reference,
                    kind: v.kind(),
                    causality: v.causality,
                    variability: v.variability,
                    initial: v.initial,
                    min,
                    max,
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

    fn of_kind(&self, kind: ValueKind) -> Vec<&Variable> {
        self.variables.iter().filter(|v| v.kind == kind).collect()
    }

    fn find(&self, kind: ValueKind, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.kind == kind && v.vr == vr)
    }

    /// A value reference no variable of `kind` has.
    fn unused(&self, kind: ValueKind) -> u32 {
        self.variables
            .iter()
            .filter(|v| v.kind == kind)
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| m + 1)
    }
}

/// The states of the standard's state machine that a synchronous slave reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

use State::*;

const LIVE: &[State] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const AFTER_INSTANTIATED: &[State] = &[Init, StepComplete, StepFailed, Terminated, Error];
const SETTABLE: &[State] = &[Instantiated, Init, StepComplete];
const STATUS: &[State] = &[StepComplete, StepFailed, Terminated];

/// Which value references a get or set names.
#[derive(Debug, Clone)]
pub enum Refs {
    /// Variables of the call's type, by index into them (wrapped).
    Valid(Vec<usize>),
    /// One valid reference and one no variable of the type has.
    WithUnknown(usize),
    /// A reference of a variable of another type only.
    OtherKind(usize),
    /// `nvr = 0`.
    Empty,
    /// `vr = NULL` with `nvr = n`.
    Null(usize),
}

/// Where a step starts, relative to the FMU's time.
#[derive(Debug, Clone)]
pub enum Point {
    Current,
    Off(f64),
    NotFinite(f64),
}

/// Which FMU state a call names.
#[derive(Debug, Clone)]
pub enum StateRef {
    /// A state this instance made (by index, wrapped), if any.
    Live(usize),
    /// One it freed.
    Freed(usize),
    /// A pointer it never gave out.
    Foreign,
    Null,
}

/// What fmi2DeSerializeFMUstate is given.
#[derive(Debug, Clone)]
pub enum Bytes {
    /// Bytes serialised earlier in the sequence (by index, wrapped).
    Saved(usize),
    /// The same with one byte changed.
    Corrupt(usize, usize, u8),
    /// The same, cut short.
    Truncated(usize, usize),
    Garbage(Vec<u8>),
    Empty,
}

/// One call of a sequence.
#[derive(Debug, Clone)]
pub enum Call {
    /// With a live instance: an instantiation with bad arguments (chosen by `bad`), which
    /// must give NULL and leave the instance alone. With the instance freed: `bad = 0`
    /// instantiates anew, anything else calls the freed handle.
    Instantiate {
        bad: u8,
    },
    Free,
    /// Reset if needed, then set up and initialise: a running instance.
    Ready,
    /// `n` good steps of the subject's step size.
    Steps(u8),
    SetupExperiment {
        start: f64,
        stop: Option<f64>,
        tolerance: Option<f64>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    DoStep {
        point: Point,
        step: f64,
    },
    Get {
        kind: ValueKind,
        refs: Refs,
        null_values: bool,
    },
    SetReal {
        refs: Refs,
        values: Vec<f64>,
    },
    SetInteger {
        refs: Refs,
        values: Vec<i32>,
    },
    SetBoolean {
        refs: Refs,
        values: Vec<i32>,
    },
    SetString {
        refs: Refs,
        null_string: bool,
    },
    SetDebugLogging {
        on: bool,
        categories: Vec<Option<usize>>,
        null_array: bool,
    },
    GetState {
        into: Option<StateRef>,
    },
    SetState(StateRef),
    FreeState(StateRef),
    SerializedSize {
        state: StateRef,
        null_size: bool,
    },
    Serialize {
        state: StateRef,
        size_delta: i8,
    },
    Deserialize(Bytes),
    Status {
        function: u8,
        kind: i32,
        null_value: bool,
    },
    CancelStep,
    Unsupported(u8),
    ModelExchange(u8),
    WithoutInstance(u8),
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -2.0..2.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(5e-324),
        1 => -1e6..1e6f64,
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => Just(0.1),
        2 => Just(0.05),
        2 => Just(0.025),
        1 => Just(1.0),
        1 => Just(0.0),
        1 => Just(-0.1),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(1e300),
        1 => Just(5e-324),
        1 => Just(LARGEST_STEP * 1.5),
        1 => 0.001..3.0f64,
    ]
}

fn refs() -> impl Strategy<Value = Refs> {
    prop_oneof![
        6 => prop::collection::vec(0..64usize, 1..4).prop_map(Refs::Valid),
        1 => (0..64usize).prop_map(Refs::WithUnknown),
        1 => (0..64usize).prop_map(Refs::OtherKind),
        1 => Just(Refs::Empty),
        1 => (1..3usize).prop_map(Refs::Null),
    ]
}

fn state_ref() -> impl Strategy<Value = StateRef> {
    prop_oneof![
        6 => (0..8usize).prop_map(StateRef::Live),
        1 => (0..8usize).prop_map(StateRef::Freed),
        1 => Just(StateRef::Foreign),
        1 => Just(StateRef::Null),
    ]
}

fn kind() -> impl Strategy<Value = ValueKind> {
    prop_oneof![
        4 => Just(ValueKind::Real),
        1 => Just(ValueKind::Integer),
        1 => Just(ValueKind::Boolean),
        1 => Just(ValueKind::String),
    ]
}

fn call() -> impl Strategy<Value = Call> {
    let lifecycle = prop_oneof![
        1 => (0..5u8).prop_map(|bad| Call::Instantiate { bad }),
        1 => Just(Call::Free),
        8 => Just(Call::Ready),
        2 => (number(), prop::option::of(number()), prop::option::of(number()))
            .prop_map(|(start, stop, tolerance)| Call::SetupExperiment { start, stop, tolerance }),
        2 => Just(Call::EnterInit),
        2 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
    ];
    let stepping = prop_oneof![
        4 => (1..20u8).prop_map(Call::Steps),
        8 => step_size().prop_map(|step| Call::DoStep { point: Point::Current, step }),
        1 => (prop_oneof![Just(1.0), Just(-1.0), Just(1e10), Just(-0.5)], step_size())
            .prop_map(|(d, step)| Call::DoStep { point: Point::Off(d), step }),
        1 => (prop_oneof![Just(f64::NAN), Just(f64::INFINITY)], step_size())
            .prop_map(|(p, step)| Call::DoStep { point: Point::NotFinite(p), step }),
    ];
    let values = prop_oneof![
        4 => (kind(), refs(), prop::bool::weighted(0.05))
            .prop_map(|(kind, refs, null_values)| Call::Get { kind, refs, null_values }),
        4 => (refs(), prop::collection::vec(number(), 3))
            .prop_map(|(refs, values)| Call::SetReal { refs, values }),
        1 => (refs(), prop::collection::vec(prop_oneof![0..3i32, Just(i32::MIN), Just(i32::MAX), Just(-1)], 3))
            .prop_map(|(refs, values)| Call::SetInteger { refs, values }),
        1 => (refs(), prop::collection::vec(prop_oneof![0..2i32, Just(2), Just(-1), Just(i32::MAX)], 3))
            .prop_map(|(refs, values)| Call::SetBoolean { refs, values }),
        1 => (refs(), any::<bool>()).prop_map(|(refs, null_string)| Call::SetString { refs, null_string }),
    ];
    let states = prop_oneof![
        2 => prop::option::weighted(0.3, state_ref()).prop_map(|into| Call::GetState { into }),
        2 => state_ref().prop_map(Call::SetState),
        1 => state_ref().prop_map(Call::FreeState),
        1 => (state_ref(), prop::bool::weighted(0.1))
            .prop_map(|(state, null_size)| Call::SerializedSize { state, null_size }),
        2 => (state_ref(), prop_oneof![4 => Just(0i8), 1 => Just(-1i8), 1 => Just(16i8)])
            .prop_map(|(state, size_delta)| Call::Serialize { state, size_delta }),
        2 => prop_oneof![
            3 => (0..8usize).prop_map(Bytes::Saved),
            2 => (0..8usize, any::<usize>(), 1..=255u8).prop_map(|(i, p, x)| Bytes::Corrupt(i, p, x)),
            1 => (0..8usize, any::<usize>()).prop_map(|(i, n)| Bytes::Truncated(i, n)),
            1 => prop::collection::vec(any::<u8>(), 0..64).prop_map(Bytes::Garbage),
            1 => Just(Bytes::Empty),
        ]
        .prop_map(Call::Deserialize),
    ];
    let others = prop_oneof![
        3 => (0..5u8, prop_oneof![0..4i32, Just(7), Just(-1)], prop::bool::weighted(0.1))
            .prop_map(|(function, kind, null_value)| Call::Status { function, kind, null_value }),
        2 => (any::<bool>(), prop::collection::vec(prop::option::weighted(0.8, 0..8usize), 0..3), prop::bool::weighted(0.1))
            .prop_map(|(on, categories, null_array)| Call::SetDebugLogging { on, categories, null_array }),
        1 => Just(Call::CancelStep),
        1 => (0..3u8).prop_map(Call::Unsupported),
        1 => (0..10u8).prop_map(Call::ModelExchange),
        1 => (0..6u8).prop_map(Call::WithoutInstance),
    ];
    prop_oneof![
        3 => lifecycle,
        6 => stepping,
        4 => values,
        3 => states,
        2 => others,
    ]
}

/// A sequence of 1 to `max_len` calls.
pub fn sequence(max_len: usize) -> impl Strategy<Value = Vec<Call>> {
    prop::collection::vec(call(), 1..=max_len)
}

/// What the oracle knows of one FMU state it has seen made.
#[derive(Debug, Clone, Copy)]
struct Snapshot {
    state: State,
    time: f64,
    stop: Option<f64>,
}

/// The oracle's view of the instance.
#[derive(Debug, Clone)]
struct Model {
    state: State,
    time: f64,
    stop: Option<f64>,
}

impl Model {
    fn instantiated() -> Model {
        Model {
            state: Instantiated,
            time: 0.0,
            stop: None,
        }
    }

    fn restore(&mut self, snapshot: Snapshot) {
        self.state = snapshot.state;
        self.time = snapshot.time;
        self.stop = snapshot.stop;
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state,
            time: self.time,
            stop: self.stop,
        }
    }
}

/// The statuses a call may answer with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    Ok,
    Error,
    /// Model-dependent: OK, or an error with a logged reason.
    OkOrError,
    /// A step the arguments allow: OK, discard (the model ends the run) or a logged error.
    Step,
}

/// Outcome counts of a campaign, for the report.
#[derive(Debug, Default, Clone, Copy)]
pub struct Counts {
    pub sequences: u64,
    pub calls: u64,
    pub ok: u64,
    pub errors: u64,
    pub discards: u64,
    pub steps_taken: u64,
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, other: Counts) {
        self.sequences += other.sequences;
        self.calls += other.calls;
        self.ok += other.ok;
        self.errors += other.errors;
        self.discards += other.discards;
        self.steps_taken += other.steps_taken;
    }
}

/// The arguments of an fmi2SetXXX call, and the oracle's verdict on them.
struct Set<T> {
    vrs: Vec<u32>,
    null_vr: bool,
    values: Vec<T>,
    valid: bool,
}

impl<T> Set<T> {
    fn n(&self) -> usize {
        self.vrs.len()
    }

    fn vr_ptr(&self) -> *const u32 {
        if self.null_vr {
            std::ptr::null()
        } else {
            self.vrs.as_ptr()
        }
    }
}

/// The state of one sequence's run.
struct Run<'a> {
    subject: &'a Subject<'a>,
    interface: &'a Interface,
    instance: Option<Instance<'a>>,
    /// The handle of the last freed instance, to call it again.
    stale: Option<c::fmi2Component>,
    model: Model,
    states: Vec<(c::fmi2FMUstate, Snapshot)>,
    freed_states: Vec<c::fmi2FMUstate>,
    saved: Vec<(Vec<u8>, Snapshot)>,
    counts: Counts,
}

fn fail(message: String) -> TestCaseError {
    TestCaseError::fail(message)
}

impl<'a> Run<'a> {
    fn new(subject: &'a Subject<'a>, interface: &'a Interface) -> Self {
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

    fn allowed(&self, states: &[State]) -> bool {
        states.contains(&self.model.state)
    }

    /// The expectation for a call allowed in `states` whose arguments are `valid`.
    fn expect(&self, states: &[State], valid: bool) -> Expect {
        if self.allowed(states) && valid {
            Expect::Ok
        } else {
            Expect::Error
        }
    }

    fn state_handle(&self, which: &StateRef) -> (c::fmi2FMUstate, Option<usize>) {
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
    fn resolve(&self, kind: ValueKind, refs: &Refs) -> (Vec<u32>, bool, Option<Vec<Variable>>) {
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

    /// Whether `variable` may be set in the current state (FMI 2.0, the conditions of
    /// fmi2SetXXX in each state of the co-simulation table).
    fn settable(&self, variable: &Variable) -> bool {
        if variable.variability == Variability::Constant {
            return false;
        }
        let initial = variable.initial.or(match variable.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Input => None,
            _ => Some(Initial::Calculated),
        });
        match self.model.state {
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

    /// The arguments of a set of `kind` and whether the standard lets it succeed: every
    /// reference valid, every variable settable now, every value `acceptable`.
    fn prepare_set<T: Copy>(
        &self,
        kind: ValueKind,
        refs: &Refs,
        values: &[T],
        acceptable: impl Fn(&Variable, &T) -> bool,
    ) -> Set<T> {
        let (vrs, null_vr, variables) = self.resolve(kind, refs);
        let values: Vec<T> = (0..vrs.len()).map(|i| values[i % values.len()]).collect();
        let valid = vrs.is_empty()
            || (!null_vr
                && variables.as_ref().is_some_and(|vs| {
                    vs.iter()
                        .zip(&values)
                        .all(|(v, x)| self.settable(v) && acceptable(v, x))
                }));
        Set {
            vrs,
            null_vr,
            values,
            valid,
        }
    }

    fn in_range(variable: &Variable, value: f64) -> bool {
        value.is_finite()
            && variable.min.is_none_or(|m| value >= m)
            && variable.max.is_none_or(|m| value <= m)
    }

    /// Runs one call and checks its status.
    fn call(&mut self, call: &Call) -> Result<(), TestCaseError> {
        let Some(instance) = self.instance.as_ref() else {
            return self.without_live_instance(call);
        };
        let b = &instance.library.binding;
        let component = instance.component;
        let before = instance.messages().len();
        let mut step_end = None;
        let mut new_state: Option<c::fmi2FMUstate> = None;
        let mut serialized: Option<Vec<u8>> = None;
        let (status, expect) = match call {
            Call::Instantiate { bad } => {
                // An instance is live: a second, bad instantiation must give NULL and leave
                // this one alone.
                let library = instance.library;
                let fmu = self.subject.fmu;
                let refused = match bad % 3 {
                    0 => library.instantiate(
                        Some("x"),
                        Some("{not-the-guid}"),
                        fmu.resource_uri.as_deref(),
                        false,
                    ),
                    1 => library.instantiate(
                        None,
                        Some(fmu.guid()),
                        fmu.resource_uri.as_deref(),
                        false,
                    ),
                    _ => library.instantiate_typed(
                        Some("x"),
                        c::fmi2Type_fmi2ModelExchange,
                        Some(fmu.guid()),
                        fmu.resource_uri.as_deref(),
                        false,
                    ),
                };
                if refused.is_ok() {
                    return Err(fail("a bad fmi2Instantiate returned an instance".into()));
                }
                return Ok(());
            }
            Call::Free => {
                let instance = self.instance.take().expect("live");
                let component = instance.component;
                // SAFETY: a live component, freed once here; the harness frees it again on
                // drop, which is the repeated free the FMU must survive.
                unsafe { instance.library.binding.fmi2FreeInstance(component) };
                drop(instance);
                self.stale = Some(component);
                self.states.clear();
                self.freed_states.clear();
                return Ok(());
            }
            Call::Ready => {
                // Back to a running instance from wherever the sequence has got to.
                if !matches!(self.model.state, Instantiated | Init | StepComplete) {
                    self.call(&Call::Reset)?;
                }
                for (call, states) in [
                    (
                        Call::SetupExperiment {
                            start: 0.0,
                            stop: None,
                            tolerance: None,
                        },
                        Instantiated,
                    ),
                    (Call::EnterInit, Instantiated),
                    (Call::ExitInit, Init),
                ] {
                    if self.model.state == states {
                        self.call(&call)?;
                    }
                }
                return Ok(());
            }
            Call::Steps(n) => {
                for _ in 0..*n {
                    self.call(&Call::DoStep {
                        point: Point::Current,
                        step: self.subject.step,
                    })?;
                }
                return Ok(());
            }
            Call::SetupExperiment {
                start,
                stop,
                tolerance,
            } => {
                let valid = start.is_finite()
                    && stop.is_none_or(|s| s.is_finite() && s >= *start)
                    && tolerance.is_none_or(|t| t.is_finite() && t > 0.0);
                // SAFETY: a live component; plain numbers.
                let status = unsafe {
                    b.fmi2SetupExperiment(
                        component,
                        tolerance.is_some() as c::fmi2Boolean,
                        tolerance.unwrap_or(0.0),
                        *start,
                        stop.is_some() as c::fmi2Boolean,
                        stop.unwrap_or(0.0),
                    )
                };
                let expect = self.expect(&[Instantiated], valid);
                if status == OK && expect == Expect::Ok {
                    self.model.time = *start;
                    self.model.stop = *stop;
                }
                (status, expect)
            }
            Call::EnterInit => {
                // SAFETY: a live component.
                let status = unsafe { b.fmi2EnterInitializationMode(component) };
                (status, self.expect(&[Instantiated], true))
            }
            Call::ExitInit => {
                // SAFETY: a live component.
                let status = unsafe { b.fmi2ExitInitializationMode(component) };
                let expect = if self.allowed(&[Init]) {
                    Expect::OkOrError
                } else {
                    Expect::Error
                };
                (status, expect)
            }
            Call::Terminate => {
                // SAFETY: a live component.
                let status = unsafe { b.fmi2Terminate(component) };
                (status, self.expect(&[StepComplete, StepFailed], true))
            }
            Call::Reset => {
                // SAFETY: a live component.
                let status = unsafe { b.fmi2Reset(component) };
                (status, self.expect(LIVE, true))
            }
            Call::DoStep { point, step } => {
                let time = self.model.time;
                let point = match point {
                    Point::Current => time,
                    Point::Off(d) => time + d,
                    Point::NotFinite(p) => *p,
                };
                let end = point + step;
                let tolerance = TIME_TOLERANCE * time.abs().max(1.0);
                let valid = point.is_finite()
                    && step.is_finite()
                    && *step > 0.0
                    && *step <= LARGEST_STEP
                    && (point - time).abs() <= tolerance
                    && self
                        .model
                        .stop
                        .is_none_or(|stop| end <= stop + TIME_TOLERANCE * stop.abs().max(1.0));
                // SAFETY: a live component; plain numbers.
                let status = unsafe { b.fmi2DoStep(component, point, *step, 1) };
                let expect = if self.allowed(&[StepComplete]) && valid {
                    step_end = Some(end);
                    Expect::Step
                } else {
                    Expect::Error
                };
                (status, expect)
            }
            Call::Get {
                kind,
                refs,
                null_values,
            } => {
                let (vrs, null_vr, variables) = self.resolve(*kind, refs);
                let n = vrs.len();
                let vr_ptr = if null_vr {
                    std::ptr::null()
                } else {
                    vrs.as_ptr()
                };
                let null_values = *null_values && n > 0;
                let mut reals = vec![0.0; n.max(1)];
                let mut ints = vec![0i32; n.max(1)];
                let mut strings: Vec<c::fmi2String> = vec![std::ptr::null(); n.max(1)];
                // SAFETY: the value arrays hold n elements (or the pointer is NULL, which the
                // FMU must refuse); vr holds n references or is NULL.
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
                let valid = n == 0 || (!null_vr && !null_values && variables.is_some());
                let allowed = self.allowed(AFTER_INSTANTIATED);
                let expect = match self.expect(AFTER_INSTANTIATED, valid) {
                    // In the error state the standard allows gets "for debugging" and says the
                    // values may be meaningless: a model that failed to initialise may have
                    // none to give.
                    Expect::Ok if self.model.state == Error && n > 0 => Expect::OkOrError,
                    _ if n == 0 && allowed => Expect::Ok,
                    other => other,
                };
                if status == OK && *kind == ValueKind::String {
                    for s in &strings[..n] {
                        if s.is_null() {
                            return Err(fail("fmi2GetString gave a NULL string".into()));
                        }
                    }
                }
                (status, expect)
            }
            Call::SetReal { refs, values } => {
                let set =
                    self.prepare_set(ValueKind::Real, refs, values, |v, x| Self::in_range(v, *x));
                // SAFETY: n references (or NULL) and n values.
                let status =
                    unsafe { b.fmi2SetReal(component, set.vr_ptr(), set.n(), set.values.as_ptr()) };
                (status, self.expect(SETTABLE, set.valid))
            }
            Call::SetInteger { refs, values } => {
                let set = self.prepare_set(ValueKind::Integer, refs, values, |v, x| {
                    Self::in_range(v, f64::from(*x))
                });
                // SAFETY: n references (or NULL) and n values.
                let status = unsafe {
                    b.fmi2SetInteger(component, set.vr_ptr(), set.n(), set.values.as_ptr())
                };
                (status, self.expect(SETTABLE, set.valid))
            }
            Call::SetBoolean { refs, values } => {
                let set =
                    self.prepare_set(ValueKind::Boolean, refs, values, |_, x| *x == 0 || *x == 1);
                // SAFETY: n references (or NULL) and n values.
                let status = unsafe {
                    b.fmi2SetBoolean(component, set.vr_ptr(), set.n(), set.values.as_ptr())
                };
                (status, self.expect(SETTABLE, set.valid))
            }
            Call::SetString { refs, null_string } => {
                let (vrs, null_vr, variables) = self.resolve(ValueKind::String, refs);
                let n = vrs.len();
                let text = CString::new("fuzz").expect("no NUL");
                let strings: Vec<c::fmi2String> = (0..n)
                    .map(|_| {
                        if *null_string {
                            std::ptr::null()
                        } else {
                            text.as_ptr()
                        }
                    })
                    .collect();
                let valid = n == 0
                    || (!null_vr
                        && !null_string
                        && variables
                            .as_ref()
                            .is_some_and(|vs| vs.iter().all(|v| self.settable(v))));
                let vr_ptr = if null_vr {
                    std::ptr::null()
                } else {
                    vrs.as_ptr()
                };
                // SAFETY: n references (or NULL) and n string pointers (some NULL on purpose).
                let status = unsafe { b.fmi2SetString(component, vr_ptr, n, strings.as_ptr()) };
                (status, self.expect(SETTABLE, valid))
            }
            Call::SetDebugLogging {
                on,
                categories,
                null_array,
            } => {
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
                let null_array = *null_array && n > 0;
                let valid =
                    !null_array && categories.iter().all(|c| c.is_some() && !known.is_empty());
                // SAFETY: n category strings, or NULL (which the FMU must refuse for n > 0).
                let status = unsafe {
                    b.fmi2SetDebugLogging(
                        component,
                        *on as c::fmi2Boolean,
                        n,
                        if null_array {
                            std::ptr::null()
                        } else {
                            pointers.as_ptr()
                        },
                    )
                };
                (status, self.expect(LIVE, valid))
            }
            Call::GetState { into } => {
                let (mut handle, index) = match into {
                    None => (std::ptr::null_mut(), None),
                    Some(which) => self.state_handle(which),
                };
                let valid =
                    into.is_none() || index.is_some() || matches!(into, Some(StateRef::Null));
                // SAFETY: a pointer to our handle variable.
                let status = unsafe { b.fmi2GetFMUstate(component, &mut handle) };
                let expect = self.expect(LIVE, valid);
                if status == OK && expect == Expect::Ok {
                    let snapshot = self.model.snapshot();
                    match index {
                        Some(i) => {
                            if self.states[i].0 != handle {
                                return Err(fail(
                                    "fmi2GetFMUstate into an existing state changed its handle"
                                        .into(),
                                ));
                            }
                            self.states[i].1 = snapshot;
                        }
                        None => new_state = Some(handle),
                    }
                }
                (status, expect)
            }
            Call::SetState(which) => {
                let (handle, index) = self.state_handle(which);
                // SAFETY: the handle is one of ours, stale, foreign or NULL: the FMU must check.
                let status = unsafe { b.fmi2SetFMUstate(component, handle) };
                let expect = self.expect(LIVE, index.is_some());
                if status == OK && expect == Expect::Ok {
                    let snapshot = self.states[index.expect("valid")].1;
                    self.model.restore(snapshot);
                    return self.check(before, status, expect, call);
                }
                (status, expect)
            }
            Call::FreeState(which) => {
                let (mut handle, index) = self.state_handle(which);
                let null = handle.is_null();
                // SAFETY: a pointer to our handle variable.
                let status = unsafe { b.fmi2FreeFMUstate(component, &mut handle) };
                // Freeing a NULL state is ignored, as the standard says.
                let expect = self.expect(LIVE, index.is_some() || null);
                if status == OK && expect == Expect::Ok {
                    if !handle.is_null() {
                        return Err(fail("fmi2FreeFMUstate left the handle non-NULL".into()));
                    }
                    if let Some(i) = index {
                        let (freed, _) = self.states.remove(i);
                        self.freed_states.push(freed);
                    }
                }
                (status, expect)
            }
            Call::SerializedSize { state, null_size } => {
                let (handle, index) = self.state_handle(state);
                let mut size = 0usize;
                // SAFETY: a pointer to our size, or NULL on purpose.
                let status = unsafe {
                    b.fmi2SerializedFMUstateSize(component, handle, or_null(*null_size, &mut size))
                };
                (status, self.expect(LIVE, index.is_some() && !null_size))
            }
            Call::Serialize { state, size_delta } => {
                let (handle, index) = self.state_handle(state);
                let mut size = 0usize;
                // Ask for the size first (an importer does the same); not checked here.
                // SAFETY: a pointer to our size.
                let sized = unsafe { b.fmi2SerializedFMUstateSize(component, handle, &mut size) };
                if sized != OK {
                    // The size query failed (a bad handle, or an illegal state): judge it.
                    let expect = self.expect(LIVE, index.is_some());
                    return self.check(before, sized, expect, call);
                }
                let length = (size as i64 + i64::from(*size_delta)).max(0) as usize;
                let mut buffer = vec![0u8; length.max(1)];
                // SAFETY: `buffer` holds `length` bytes (at least one).
                let status = unsafe {
                    b.fmi2SerializeFMUstate(component, handle, buffer.as_mut_ptr().cast(), length)
                };
                let expect = self.expect(LIVE, index.is_some() && length >= size);
                if status == OK && expect == Expect::Ok {
                    buffer.truncate(size);
                    serialized = Some(buffer);
                }
                (status, expect)
            }
            Call::Deserialize(bytes) => {
                let saved = |i: &usize| self.saved.get(i % self.saved.len().max(1)).cloned();
                let (data, snapshot): (Vec<u8>, Option<Snapshot>) = match bytes {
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
                // SAFETY: `data` holds its length in bytes (a dangling but aligned pointer for
                // an empty vector, which the FMU must refuse without reading).
                let status = unsafe {
                    b.fmi2DeSerializeFMUstate(
                        component,
                        data.as_ptr().cast(),
                        data.len(),
                        &mut handle,
                    )
                };
                let expect = self.expect(LIVE, snapshot.is_some());
                if status == OK && expect == Expect::Ok {
                    self.states.push((handle, snapshot.expect("valid")));
                }
                (status, expect)
            }
            Call::Status {
                function,
                kind,
                null_value,
            } => {
                let mut real = 0.0;
                let mut int = 0i32;
                let mut status_value: c::fmi2Status = 0;
                let mut string: c::fmi2String = std::ptr::null();
                let kind_c = *kind as c::fmi2StatusKind;
                let null = *null_value;
                // SAFETY: pointers to our variables, or NULL on purpose.
                let status = unsafe {
                    match function % 5 {
                        0 => b.fmi2GetStatus(component, kind_c, or_null(null, &mut status_value)),
                        1 => b.fmi2GetRealStatus(component, kind_c, or_null(null, &mut real)),
                        2 => b.fmi2GetIntegerStatus(component, kind_c, or_null(null, &mut int)),
                        3 => b.fmi2GetBooleanStatus(component, kind_c, or_null(null, &mut int)),
                        _ => b.fmi2GetStringStatus(component, kind_c, or_null(null, &mut string)),
                    }
                };
                // A synchronous slave answers fmi2LastSuccessfulTime (Real) and fmi2Terminated
                // (Boolean); the pending and do-step statuses exist only for asynchronous steps.
                let answered = matches!(
                    (function % 5, kind_c),
                    (1, c::fmi2StatusKind_fmi2LastSuccessfulTime)
                        | (3, c::fmi2StatusKind_fmi2Terminated)
                );
                let expect = self.expect(STATUS, answered && !null);
                if status == OK && function % 5 == 1 && real.to_bits() != self.model.time.to_bits()
                {
                    return Err(fail(format!(
                        "fmi2LastSuccessfulTime is {real}, the oracle's time {}",
                        self.model.time
                    )));
                }
                (status, expect)
            }
            Call::CancelStep => {
                // SAFETY: a live component.
                let status = unsafe { b.fmi2CancelStep(component) };
                (status, Expect::Error)
            }
            Call::Unsupported(which) => {
                let vr = [0u32];
                let mut out = [0.0f64];
                // SAFETY: one-element arrays for n = 1.
                let status = unsafe {
                    match which % 3 {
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
                    }
                };
                (status, Expect::Error)
            }
            Call::ModelExchange(which) => {
                let status = call_model_exchange(b, component, *which);
                (status, Expect::Error)
            }
            Call::WithoutInstance(which) => {
                let status = call_without_instance(b, std::ptr::null_mut(), *which);
                if status != ERROR {
                    return Err(fail(format!(
                        "a call with a NULL instance answered {status}"
                    )));
                }
                self.counts.calls += 1;
                self.counts.errors += 1;
                return Ok(());
            }
        };
        self.check(before, status, expect, call)?;
        if let Some(handle) = new_state {
            self.states.push((handle, self.model.snapshot()));
        }
        if let Some(bytes) = serialized {
            let (_, index) = match call {
                Call::Serialize { state, .. } => self.state_handle(state),
                _ => unreachable!("only a serialisation gives bytes"),
            };
            let snapshot = self.states[index.expect("valid")].1;
            self.saved.push((bytes, snapshot));
        }
        if let (Some(end), OK) = (step_end, status) {
            self.model.time = end;
            self.counts.steps_taken += 1;
        }
        Ok(())
    }

    /// Compares a status with the expectation, checks the log, and moves the oracle's state.
    fn check(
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
            (ERROR, _) => Error,
            (DISCARD, _) => StepFailed,
            (_, Call::EnterInit) => Init,
            (_, Call::ExitInit) => StepComplete,
            (_, Call::Terminate) => Terminated,
            (_, Call::Reset) => {
                self.model = Model::instantiated();
                Instantiated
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
}

/// `pointer`, or NULL when `null` (the argument the FMU must refuse).
fn or_null<T>(null: bool, pointer: *mut T) -> *mut T {
    if null { std::ptr::null_mut() } else { pointer }
}

/// Calls Model Exchange function `which` (any state: a Co-Simulation FMU refuses them all).
pub(crate) fn call_model_exchange(
    b: &c::Fmi2Binding,
    component: c::fmi2Component,
    which: u8,
) -> c::fmi2Status {
    let mut real = [0.0f64];
    let mut event_info = c::fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    let (mut enter, mut terminate) = (0, 0);
    // SAFETY: a live component; one-element arrays for n = 1 and pointers to our variables.
    unsafe {
        match which % 10 {
            0 => b.fmi2EnterEventMode(component),
            1 => b.fmi2NewDiscreteStates(component, &mut event_info),
            2 => b.fmi2EnterContinuousTimeMode(component),
            3 => b.fmi2CompletedIntegratorStep(component, 1, &mut enter, &mut terminate),
            4 => b.fmi2SetTime(component, 0.0),
            5 => b.fmi2SetContinuousStates(component, real.as_ptr(), 1),
            6 => b.fmi2GetDerivatives(component, real.as_mut_ptr(), 1),
            7 => b.fmi2GetEventIndicators(component, real.as_mut_ptr(), 1),
            8 => b.fmi2GetContinuousStates(component, real.as_mut_ptr(), 1),
            _ => b.fmi2GetNominalsOfContinuousStates(component, real.as_mut_ptr(), 1),
        }
    }
}

/// Calls function `which` on `component` (NULL or freed).
fn call_without_instance(
    b: &c::Fmi2Binding,
    component: c::fmi2Component,
    which: u8,
) -> c::fmi2Status {
    let vr = [0u32];
    let mut value = [0.0f64];
    let mut state: c::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the FMU must refuse the component before touching the other arguments, which
    // are valid anyway.
    unsafe {
        match which % 6 {
            0 => b.fmi2DoStep(component, 0.0, 0.1, 1),
            1 => b.fmi2GetReal(component, vr.as_ptr(), 1, value.as_mut_ptr()),
            2 => b.fmi2SetReal(component, vr.as_ptr(), 1, value.as_ptr()),
            3 => b.fmi2Reset(component),
            4 => b.fmi2GetFMUstate(component, &mut state),
            _ => b.fmi2EnterInitializationMode(component),
        }
    }
}

/// Runs `cases` generated sequences of up to `max_len` calls against the FMU of `subject`
/// (seeded by `seed`, so a failure reproduces); panics with the shrunk failing sequence.
pub fn campaign(
    subject: &Subject<'_>,
    interface: &Interface,
    cases: u32,
    max_len: usize,
    seed: u64,
) -> Counts {
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 4096,
        ..Config::default()
    };
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        config,
        proptest::test_runner::TestRng::from_seed(
            proptest::test_runner::RngAlgorithm::ChaCha,
            &seed_bytes,
        ),
    );
    let total = std::cell::RefCell::new(Counts::default());
    let result = runner.run(&sequence(max_len), |calls| {
        let mut run = Run::new(subject, interface);
        for call in &calls {
            run.call(call)?;
        }
        *total.borrow_mut() += run.counts;
        Ok(())
    });
    if let Err(error) = result {
        panic!("generated FMI call sequence failed: {error}");
    }
    total.into_inner()
}

/// The number of sequences: `FMI_FUZZ_CASES` if set (the long campaign), else `default`.
pub fn cases_from_env(default: u32) -> u32 {
    std::env::var("FMI_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
