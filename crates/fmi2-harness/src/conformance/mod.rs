//! Checks every FMU of the project must pass through its C interface. Each FMU's test file
//! calls these with a [`Subject`] describing a few of its variables.

mod concurrency;
mod states;
mod table;

pub use concurrency::{instances_are_independent, many_instances_on_many_threads};
pub use states::{fmu_states_round_trip, states_round_trip_at_random_points};
pub use table::state_machine_table_through_the_c_abi;

use crate::{ERROR, Fmu, Instance, OK, fmi2 as c};
use std::ffi::CString;

/// What the generic checks need to know of an FMU.
pub struct Subject<'a> {
    pub fmu: &'a Fmu,
    /// A Real input (value reference) and a value to drive it with at time t.
    pub input: u32,
    pub input_signal: fn(f64) -> f64,
    /// Real outputs whose values are compared.
    pub outputs: &'a [u32],
    /// A fixed Real parameter (cannot be set while stepping).
    pub fixed_parameter: u32,
    /// Parameters to set before initialisation, e.g. to make the run interesting.
    pub setup: &'a [(u32, f64)],
    pub step: f64,
}

impl Subject<'_> {
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.fmu.instantiate(name)
    }

    /// An instance ready to step at t = 0 with the setup parameters applied.
    pub fn ready(&self, name: &str) -> Instance<'_> {
        let instance = self.instantiate(name);
        for &(vr, value) in self.setup {
            assert_eq!(
                instance.set_real(&[vr], &[value]),
                OK,
                "{}",
                instance.last_error()
            );
        }
        instance.initialize(0.0, None);
        instance
    }

    /// Steps `instance` from step index `from` to `to`, returning the outputs after each step.
    pub fn run(&self, instance: &Instance<'_>, from: usize, to: usize) -> Vec<Vec<f64>> {
        let mut rows = Vec::new();
        for n in from..to {
            let t = n as f64 * self.step;
            assert_eq!(
                instance.set_real(&[self.input], &[(self.input_signal)(t)]),
                OK
            );
            assert_eq!(
                instance.do_step(t, self.step),
                OK,
                "{}",
                instance.last_error()
            );
            rows.push(instance.get_real(self.outputs).expect("outputs"));
        }
        rows
    }
}

/// The library exports exactly the 44 FMI 2.0 functions.
pub fn exports_exactly_the_fmi_functions(path: &std::path::Path) {
    let mut symbols = crate::exported_symbols(path).expect("nm");
    symbols.sort();
    let mut expected: Vec<String> = crate::FMI2_FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    expected.sort();
    assert_eq!(symbols, expected, "exported symbols of {}", path.display());
}

/// fmi2Instantiate answers NULL, with a logged reason, to every malformed request.
pub fn bad_instantiations_are_refused(subject: &Subject<'_>) {
    let library = &subject.fmu.library;
    let resources = subject.fmu.resource_uri.as_deref();
    let guid = subject.fmu.guid();
    type Outcome<'a> = Result<Instance<'a>, Vec<crate::Message>>;
    let cases: [(&str, Outcome<'_>, &str); 5] = [
        (
            "wrong GUID",
            library.instantiate(
                Some("a"),
                Some("{00000000-0000-0000-0000-000000000000}"),
                resources,
                false,
            ),
            "GUID",
        ),
        (
            "NULL GUID",
            library.instantiate(Some("a"), None, resources, false),
            "fmuGUID",
        ),
        (
            "NULL name",
            library.instantiate(None, Some(guid), resources, false),
            "instanceName",
        ),
        (
            "empty name",
            library.instantiate(Some(""), Some(guid), resources, false),
            "instanceName",
        ),
        (
            "Model Exchange",
            library.instantiate_typed(
                Some("a"),
                c::fmi2Type_fmi2ModelExchange,
                Some(guid),
                resources,
                false,
            ),
            "ModelExchange",
        ),
    ];
    for (case, outcome, expected) in cases {
        match outcome {
            Ok(_) => panic!("{case}: fmi2Instantiate accepted it"),
            Err(messages) => assert!(
                messages
                    .iter()
                    .any(|m| m.status == ERROR && m.text.contains(expected)),
                "{case}: {messages:?}"
            ),
        }
    }
    // No callbacks at all: NULL, and nothing to log with.
    let name = CString::new("a").unwrap();
    let guid = CString::new(guid).unwrap();
    // SAFETY: a NULL callback struct is what is being tested; the FMU must not read it.
    let component = unsafe {
        library.binding.fmi2Instantiate(
            name.as_ptr(),
            c::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(component.is_null());
}

fn expect_illegal(instance: &Instance<'_>, status: c::fmi2Status, what: &str) {
    assert_eq!(status, ERROR, "{what}");
    assert!(
        instance.last_error().contains("Illegal call sequence"),
        "{what}: {}",
        instance.last_error()
    );
}

/// The state machine, sampled through the C ABI: illegal calls, then the error state (the
/// whole table is swept by [`state_machine_table_through_the_c_abi`]).
pub fn call_sequences_are_enforced(subject: &Subject<'_>) {
    let i = subject.instantiate("sequence-1");
    expect_illegal(
        &i,
        i.do_step(0.0, subject.step),
        "fmi2DoStep when instantiated",
    );
    assert_eq!(i.reset(), OK);
    expect_illegal(
        &i,
        i.exit_init(),
        "fmi2ExitInitializationMode when instantiated",
    );
    assert_eq!(i.reset(), OK);
    expect_illegal(
        &i,
        i.get_real(subject.outputs).unwrap_err(),
        "fmi2GetReal when instantiated",
    );
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    expect_illegal(&i, i.setup(0.0, None), "fmi2SetupExperiment when stepping");
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    expect_illegal(
        &i,
        i.enter_init(),
        "fmi2EnterInitializationMode when stepping",
    );
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    assert_eq!(i.terminate(), OK);
    expect_illegal(
        &i,
        i.do_step(0.0, subject.step),
        "fmi2DoStep after fmi2Terminate",
    );
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    assert_eq!(i.terminate(), OK);
    expect_illegal(&i, i.terminate(), "fmi2Terminate twice");
    // Model Exchange functions are refused in every state.
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    // SAFETY: a live component; the FMU refuses the call before it looks at the pointer.
    let status = unsafe { i.library.binding.fmi2SetTime(i.component, 1.0) };
    expect_illegal(&i, status, "fmi2SetTime");
    assert_eq!(i.reset(), OK);
    // After an error, the instance refuses stepping until it is reset.
    i.initialize(0.0, None);
    assert_eq!(i.do_step(0.0, -1.0), ERROR);
    expect_illegal(
        &i,
        i.do_step(0.0, subject.step),
        "fmi2DoStep in the error state",
    );
    assert_eq!(i.reset(), OK);
    i.initialize(0.0, None);
    assert_eq!(i.do_step(0.0, subject.step), OK);
}

fn expect_error(instance: &Instance<'_>, status: c::fmi2Status, what: &str, needle: &str) {
    assert_eq!(status, ERROR, "{what}");
    let message = instance.last_error();
    assert!(
        message.contains(needle),
        "{what}: the message {message:?} should contain {needle:?}"
    );
}

/// Value references, NULL pointers, non-finite values, step sizes, communication points, stop
/// time, stale handles: each an error status with a log message that names the problem.
pub fn bad_arguments_are_errors(subject: &Subject<'_>) {
    bad_values_and_pointers_are_errors(subject);
    bad_steps_and_handles_are_errors(subject);
}

/// Unknown value references, non-finite values, fixed parameters, NULL arrays, foreign FMU
/// states, unknown log categories.
fn bad_values_and_pointers_are_errors(subject: &Subject<'_>) {
    let b = &subject.fmu.library.binding;
    let fresh = || subject.ready("arguments");

    let i = fresh();
    expect_error(
        &i,
        i.get_real(&[987_654]).unwrap_err(),
        "unknown Real vr",
        "987654",
    );
    let i = fresh();
    expect_error(
        &i,
        i.set_real(&[987_654], &[1.0]),
        "unknown Real vr (set)",
        "987654",
    );
    let i = fresh();
    expect_error(
        &i,
        i.get_integer(&[987_654]).unwrap_err(),
        "unknown Integer vr",
        "987654",
    );
    let i = fresh();
    expect_error(
        &i,
        i.get_boolean(&[987_654]).unwrap_err(),
        "unknown Boolean vr",
        "987654",
    );
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let i = fresh();
        expect_error(
            &i,
            i.set_real(&[subject.input], &[bad]),
            "non-finite input",
            "not finite",
        );
    }
    let i = fresh();
    expect_error(
        &i,
        i.set_real(&[subject.fixed_parameter], &[1.0]),
        "fixed parameter while stepping",
        "fixed parameter",
    );
    let i = fresh();
    // SAFETY: the NULL arrays are what is being tested; the FMU must refuse them.
    let status = unsafe { b.fmi2GetReal(i.component, std::ptr::null(), 1, [0.0].as_mut_ptr()) };
    expect_error(&i, status, "NULL vr", "vr is NULL");
    let i = fresh();
    // SAFETY: as above.
    let status = unsafe {
        b.fmi2GetReal(
            i.component,
            [subject.input].as_ptr(),
            1,
            std::ptr::null_mut(),
        )
    };
    expect_error(&i, status, "NULL value", "value is NULL");
    let i = fresh();
    // SAFETY: as above.
    let status =
        unsafe { b.fmi2SetReal(i.component, [subject.input].as_ptr(), 1, std::ptr::null()) };
    expect_error(&i, status, "NULL value (set)", "value is NULL");
    let i = fresh();
    // SAFETY: zero elements with NULL arrays is a valid, empty call.
    let status = unsafe { b.fmi2GetReal(i.component, std::ptr::null(), 0, std::ptr::null_mut()) };
    assert_eq!(status, OK, "an empty call is fine");
    let i = fresh();
    // SAFETY: as above.
    let status = unsafe { b.fmi2GetFMUstate(i.component, std::ptr::null_mut()) };
    expect_error(&i, status, "NULL FMUstate pointer", "FMUstate is NULL");
    let i = fresh();
    // SAFETY: the FMU looks the handle up; it never dereferences it.
    let status = unsafe { b.fmi2SetFMUstate(i.component, 0xdead_beef_usize as c::fmi2FMUstate) };
    expect_error(&i, status, "foreign FMUstate", "not an FMU state");
    let i = fresh();
    let status = i.set_debug_logging(true, &["logNoSuchCategory"]);
    expect_error(&i, status, "unknown log category", "logNoSuchCategory");
}

/// Step sizes, communication points, the stop time, NULL and stale instance handles.
fn bad_steps_and_handles_are_errors(subject: &Subject<'_>) {
    let b = &subject.fmu.library.binding;
    let fresh = || subject.ready("arguments");
    for (h, needle) in [
        (0.0, "> 0"),
        (-0.1, "> 0"),
        (f64::NAN, "> 0"),
        (f64::INFINITY, "> 0"),
    ] {
        let i = fresh();
        expect_error(&i, i.do_step(0.0, h), &format!("step size {h}"), needle);
    }
    let i = fresh();
    expect_error(
        &i,
        i.do_step(1.0, subject.step),
        "wrong communication point",
        "not the FMU's time",
    );
    let i = fresh();
    expect_error(
        &i,
        i.do_step(f64::NAN, subject.step),
        "NaN communication point",
        "not finite",
    );
    let i = subject.instantiate("stop-time");
    i.initialize(0.0, Some(1.0));
    expect_error(&i, i.do_step(0.0, 1.5), "past the stop time", "stop time");

    // Calls with a NULL or stale instance handle: an error, no crash.
    // SAFETY: the FMU looks handles up in its registry and never dereferences them.
    unsafe {
        assert_eq!(b.fmi2DoStep(std::ptr::null_mut(), 0.0, 0.1, 1), ERROR);
        assert_eq!(
            b.fmi2DoStep(0x1234_usize as c::fmi2Component, 0.0, 0.1, 1),
            ERROR
        );
    }
    let stale = {
        let i = fresh();
        i.component
    };
    // SAFETY: as above; `stale` was freed when its Instance dropped.
    unsafe {
        assert_eq!(b.fmi2DoStep(stale, 0.0, 0.1, 1), ERROR);
        b.fmi2FreeInstance(stale);
        b.fmi2FreeInstance(std::ptr::null_mut());
    }
}

/// Messages reach the logger formatted with "%s": a '%' in a message arrives intact.
pub fn logging_goes_through_the_callback(subject: &Subject<'_>) {
    let i = subject.ready("logging");
    assert_eq!(i.set_debug_logging(true, &["logCalls"]), OK);
    assert_eq!(i.do_step(0.0, subject.step), OK);
    assert!(
        i.messages()
            .iter()
            .any(|m| m.status == OK && m.category == "logCalls" && m.text.contains("fmi2DoStep"))
    );
    // An error message that contains a '%' (the variable's value printed as %).
    let i = subject.ready("percent");
    let _ = i.set_debug_logging(true, &["no%sSuch%n"]);
    assert!(i.last_error().contains("no%sSuch%n"), "{}", i.last_error());
}

/// The table generated into the FMU from its model description (the GUID, the identifier and
/// the variables the tests take their value references from) is the contract's, read here
/// from the XML; its direct per-type index agrees with a search of the table.
pub fn the_generated_table_is_the_contract(fmu: &Fmu) {
    let info = fmu.info;
    let contract = fmu.contract();
    let description = model_description::read(&contract)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", contract.display()));
    assert_eq!(info.guid, description.guid, "GUID");
    assert_eq!(
        Some(info.model_identifier),
        description.model_identifier(),
        "model identifier"
    );
    let mut from_xml: Vec<_> = description
        .model_variables
        .variables
        .iter()
        .map(|v| {
            (
                v.kind(),
                v.value_reference,
                v.name.as_str(),
                v.causality,
                v.variability,
            )
        })
        .collect();
    from_xml.sort_by_key(|v| (v.0, v.1));
    let generated: Vec<_> = info
        .variables
        .iter()
        .map(|v| {
            (
                v.kind,
                v.value_reference,
                v.name,
                v.causality,
                v.variability,
            )
        })
        .collect();
    assert_eq!(generated, from_xml, "variables of {}", contract.display());
    let categories: Vec<&str> = description
        .log_categories
        .categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(info.log_categories, categories.as_slice(), "log categories");
    info.verify_index()
        .expect("direct tables and binary search agree");
}

/// Emits one `#[test]` per generic check for the FMU whose [`Subject`] the expression builds.
#[macro_export]
macro_rules! conformance_tests {
    ($subject:expr) => {
        #[test]
        fn exports_exactly_the_fmi_functions() {
            $crate::conformance::exports_exactly_the_fmi_functions(&$subject.fmu.library.path);
        }
        #[test]
        fn the_generated_table_is_the_contract() {
            $crate::conformance::the_generated_table_is_the_contract($subject.fmu);
        }
        #[test]
        fn bad_instantiations_are_refused() {
            $crate::conformance::bad_instantiations_are_refused(&$subject);
        }
        #[test]
        fn state_machine_table_through_the_c_abi() {
            $crate::conformance::state_machine_table_through_the_c_abi(&$subject);
        }
        #[test]
        fn call_sequences_are_enforced() {
            $crate::conformance::call_sequences_are_enforced(&$subject);
        }
        #[test]
        fn bad_arguments_are_errors() {
            $crate::conformance::bad_arguments_are_errors(&$subject);
        }
        #[test]
        fn fmu_states_round_trip() {
            $crate::conformance::fmu_states_round_trip(&$subject);
        }
        #[test]
        fn instances_are_independent() {
            $crate::conformance::instances_are_independent(&$subject);
        }
        #[test]
        fn logging_goes_through_the_callback() {
            $crate::conformance::logging_goes_through_the_callback(&$subject);
        }
        #[test]
        fn states_round_trip_at_random_points() {
            $crate::conformance::states_round_trip_at_random_points(&$subject, 256, 1);
        }
        #[test]
        fn many_instances_on_many_threads() {
            $crate::conformance::many_instances_on_many_threads(&$subject, 16);
        }
    };
}

/// Emits the test of generated call sequences for an FMU: `FMI_FUZZ_CASES` sequences (else
/// `$cases`) of up to 40 calls, checked by [`crate::fuzz`]'s oracle against the FMU's
/// contract (its model description, read from the XML), seeded with `$seed` (`FMI_FUZZ_SEED`
/// overrides it).
#[macro_export]
macro_rules! fuzz_tests {
    ($subject:expr, $cases:expr, $seed:expr) => {
        #[test]
        fn generated_call_sequences_get_the_statuses_the_standard_prescribes() {
            let subject = $subject;
            let interface = $crate::fuzz::Interface::read(subject.fmu.contract());
            let cases = $crate::fuzz::cases_from_env($cases);
            let seed = std::env::var("FMI_FUZZ_SEED")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or($seed);
            let counts = $crate::fuzz::campaign(&subject, &interface, cases, 40, seed);
            eprintln!(
                "{} (seed {seed}): {counts:?}",
                subject.fmu.info.model_identifier
            );
            assert_eq!(counts.sequences, u64::from(cases));
            // The campaign reaches the interesting states, not only the errors, and makes
            // calls whose outcome the standard leaves to the model in known-good instances,
            // where they must succeed.
            assert!(counts.steps_taken > counts.sequences, "{counts:?}");
            assert!(counts.known_good > counts.sequences, "{counts:?}");
            assert!(counts.ok > counts.errors / 4, "{counts:?}");
        }
    };
}
