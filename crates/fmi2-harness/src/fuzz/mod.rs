//! Generated FMI call sequences against an FMU through its C interface, each call checked
//! against an oracle (module `oracle`): a model of the FMI 2.0 Co-Simulation rules written here
//! from the standard (section 4.2.4, the table of allowed calling sequences, and the
//! conditions of each function), independent of the export layer's own tables.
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
//! A call the standard allows in the current state, with valid arguments, must answer
//! fmi2OK; only invalid calls may fail. Where the standard leaves the outcome to the model
//! (fmi2ExitInitializationMode, which may refuse the parameters it was given; a step the
//! model cannot take, which may end the run with fmi2Discard or fail; values read in
//! initialisation mode, from parameters not yet accepted, or in the error state) the oracle
//! still demands fmi2OK while the instance is known good: every value it was given since
//! instantiation or reset is nominal (a start value, a valid Integer or Boolean mode, an
//! input of magnitude at most 1). Only after other values may such a call answer an error
//! (or a step fmi2Discard) with a logged reason.

mod fmu_states;
mod lifecycle;
mod oracle;
mod queries;
mod run;
mod strategy;
mod values;

pub use oracle::{Function, Interface, LARGEST_STEP, State};
pub use strategy::{Bytes, Call, Point, Refs, StateRef, sequence};

use crate::conformance::Subject;
use crate::fmi2 as c;
use proptest::test_runner::{Config, TestRunner};
use run::Run;

/// Outcome counts of a campaign, for the report.
#[derive(Debug, Default, Clone, Copy)]
pub struct Counts {
    pub sequences: u64,
    pub calls: u64,
    pub ok: u64,
    pub errors: u64,
    pub discards: u64,
    pub steps_taken: u64,
    /// Calls whose outcome the standard leaves to the model (fmi2ExitInitializationMode, a
    /// valid step, a get in initialisation mode or in the error state), made when the
    /// instance was known good, so that they had to answer fmi2OK.
    pub known_good: u64,
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, other: Counts) {
        self.sequences += other.sequences;
        self.calls += other.calls;
        self.ok += other.ok;
        self.errors += other.errors;
        self.discards += other.discards;
        self.steps_taken += other.steps_taken;
        self.known_good += other.known_good;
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
