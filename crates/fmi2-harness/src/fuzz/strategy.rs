//! What a generated sequence is made of: the calls, their arguments, and the proptest
//! strategies that draw them.

use super::oracle::LARGEST_STEP;
use model_description::ValueKind;
use proptest::prelude::*;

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
        /// `None`: the variable's start value (0 where it has none).
        values: Vec<Option<f64>>,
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
        4 => (refs(), prop::collection::vec(prop::option::weighted(0.8, number()), 3))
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
