//! Checks every FMU of the project must pass through its C interface. Each FMU's test file
//! calls these with a [`Subject`] describing a few of its variables.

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

/// The state machine, sampled through the C ABI (the full table is tested in the export layer).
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

/// Get, serialise, deserialise and set an FMU state: the continuation is bit-for-bit the same;
/// rolling back and redoing with a smaller step works; corrupt buffers are errors.
pub fn fmu_states_round_trip(subject: &Subject<'_>) {
    let split = 40;
    let end = 80;
    let i = subject.ready("state-a");
    subject.run(&i, 0, split);
    let state = i.get_state().expect("fmi2GetFMUstate");
    let bytes = i.serialize(state).expect("serialise");
    let reference = subject.run(&i, split, end);

    // Restore in a second instance from the serialised bytes.
    let j = subject.instantiate("state-b");
    let restored = j.deserialize(&bytes).expect("deserialise");
    assert_eq!(j.set_state(restored), OK, "{}", j.last_error());
    let continuation = subject.run(&j, split, end);
    assert_eq!(
        continuation, reference,
        "continuation after a serialised round trip"
    );

    // Roll back in place and continue: identical again.
    assert_eq!(i.set_state(state), OK);
    assert_eq!(
        subject.run(&i, split, end),
        reference,
        "continuation after fmi2SetFMUstate"
    );

    // Roll back and redo the step in two halves: allowed, and ends at the same time.
    assert_eq!(i.set_state(state), OK);
    let t = split as f64 * subject.step;
    assert_eq!(i.do_step(t, subject.step / 2.0), OK, "{}", i.last_error());
    assert_eq!(
        i.do_step(t + subject.step / 2.0, subject.step / 2.0),
        OK,
        "{}",
        i.last_error()
    );
    let time = i
        .real_status(c::fmi2StatusKind_fmi2LastSuccessfulTime)
        .expect("time");
    assert!((time - (t + subject.step)).abs() < 1e-12);

    // Corruption anywhere is detected.
    for position in [0, 9, bytes.len() / 2, bytes.len() - 1] {
        let mut corrupt = bytes.clone();
        corrupt[position] ^= 0x5a;
        let k = subject.instantiate("state-corrupt");
        expect_error(
            &k,
            k.deserialize(&corrupt).unwrap_err(),
            "corrupt state",
            "serialised FMU state",
        );
    }
    let k = subject.instantiate("state-truncated");
    expect_error(
        &k,
        k.deserialize(&bytes[..bytes.len() / 3]).unwrap_err(),
        "truncated state",
        "truncated",
    );

    // Freeing: the handle is gone afterwards and the pointer is set to NULL.
    let mut handle = state;
    assert_eq!(i.free_state(&mut handle), OK);
    assert!(handle.is_null());
    assert_eq!(i.set_state(state), ERROR);
}

/// Instances in one process stay independent, stepped interleaved or on parallel threads.
pub fn instances_are_independent(subject: &Subject<'_>) {
    let alone = {
        let i = subject.ready("alone");
        subject.run(&i, 0, 60)
    };
    // Interleaved with an instance driven by a different input.
    let a = subject.ready("a");
    let b = subject.ready("b");
    let mut rows = Vec::new();
    for n in 0..60 {
        let t = n as f64 * subject.step;
        assert_eq!(
            b.set_real(&[subject.input], &[-(subject.input_signal)(t) * 0.5]),
            OK
        );
        assert_eq!(b.do_step(t, subject.step), OK);
        rows.extend(subject.run(&a, n, n + 1));
    }
    assert_eq!(rows, alone, "interleaved with another instance");
    // On four threads at once.
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                scope.spawn(move || {
                    let i = subject.ready(&format!("thread-{k}"));
                    subject.run(&i, 0, 60)
                })
            })
            .collect();
        for handle in handles {
            assert_eq!(
                handle.join().expect("thread"),
                alone,
                "stepped on its own thread"
            );
        }
    });
}

/// FMU states at random points of a run (proptest picks the point, how far the instance runs
/// on before it is rolled back, and a divisor for the redone step): get, serialise, free,
/// deserialise and set, in the same instance and in a fresh one, and the continuation is
/// bit-for-bit the uninterrupted run; rolling back and redoing the step in 2 to 8 smaller
/// steps works, ends at the same time, and equals a fresh run of the same steps.
pub fn states_round_trip_at_random_points(subject: &Subject<'_>, cases: u32) {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestCaseError, TestRunner};
    const END: usize = 160;
    let reference = {
        let i = subject.ready("uninterrupted");
        subject.run(&i, 0, END)
    };
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (1..END - 10, 1..40usize, 2..=8u32);
    let result = runner.run(&strategy, |(split, wander, divisor)| {
        let i = subject.ready("round-trip");
        prop_assert_eq!(&subject.run(&i, 0, split), &reference[..split]);
        let state = i.get_state().expect("fmi2GetFMUstate");
        let bytes = i.serialize(state).expect("serialise");
        let mut handle = state;
        prop_assert_eq!(i.free_state(&mut handle), OK);
        // Run on with another input, as a master trying a step would, then roll back.
        for n in split..(split + wander).min(END) {
            let t = n as f64 * subject.step;
            prop_assert_eq!(
                i.set_real(&[subject.input], &[-(subject.input_signal)(t)]),
                OK
            );
            prop_assert_eq!(i.do_step(t, subject.step), OK, "{}", i.last_error());
        }
        let restored = i.deserialize(&bytes).expect("deserialise");
        prop_assert_eq!(i.set_state(restored), OK, "{}", i.last_error());
        prop_assert_eq!(
            &subject.run(&i, split, END),
            &reference[split..],
            "in place"
        );
        // The same bytes in a fresh instance.
        let j = subject.instantiate("fresh");
        let restored = j.deserialize(&bytes).expect("deserialise");
        prop_assert_eq!(j.set_state(restored), OK, "{}", j.last_error());
        prop_assert_eq!(
            &subject.run(&j, split, END),
            &reference[split..],
            "fresh instance"
        );
        // Roll back and redo the step at `split` in `divisor` smaller steps.
        prop_assert_eq!(j.set_state(restored), OK);
        let redo = |k: &Instance<'_>| -> Result<Vec<f64>, TestCaseError> {
            let t = split as f64 * subject.step;
            let h = subject.step / f64::from(divisor);
            prop_assert_eq!(
                k.set_real(&[subject.input], &[(subject.input_signal)(t)]),
                OK
            );
            for m in 0..divisor {
                let point = t + f64::from(m) * h;
                prop_assert_eq!(k.do_step(point, h), OK, "{}", k.last_error());
            }
            let time = k
                .real_status(c::fmi2StatusKind_fmi2LastSuccessfulTime)
                .expect("time");
            prop_assert!((time - (t + subject.step)).abs() < 1e-9, "ends at {}", time);
            let outputs = k.get_real(subject.outputs).expect("outputs");
            prop_assert!(outputs.iter().all(|v| v.is_finite()), "{:?}", outputs);
            Ok(outputs)
        };
        let redone = redo(&j)?;
        let replay = subject.ready("replay");
        subject.run(&replay, 0, split);
        prop_assert_eq!(redo(&replay)?, redone, "the redo replays bit for bit");
        Ok(())
    });
    if let Err(error) = result {
        panic!("FMU state round trip failed: {error}");
    }
}

/// Many instances in one process, each stepped on a thread of its own at the same time and
/// driven by an input of its own, give bit for bit what each gives alone.
pub fn many_instances_on_many_threads(subject: &Subject<'_>, instances: usize) {
    let scaled = |k: usize, t: f64| (subject.input_signal)(t) * (1.0 - 0.05 * k as f64);
    let run = |k: usize| -> Vec<Vec<f64>> {
        let i = subject.ready(&format!("instance-{k}"));
        (0..120)
            .map(|n| {
                let t = n as f64 * subject.step;
                assert_eq!(i.set_real(&[subject.input], &[scaled(k, t)]), OK);
                assert_eq!(i.do_step(t, subject.step), OK, "{}", i.last_error());
                i.get_real(subject.outputs).expect("outputs")
            })
            .collect()
    };
    let alone: Vec<_> = (0..instances).map(run).collect();
    let barrier = std::sync::Barrier::new(instances);
    let together: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..instances)
            .map(|k| {
                let (run, barrier) = (&run, &barrier);
                scope.spawn(move || {
                    barrier.wait();
                    run(k)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    for (k, (a, b)) in alone.iter().zip(&together).enumerate() {
        assert_eq!(a, b, "instance {k} on its own thread");
    }
    // The inputs differ, so the runs do (a test that cannot fail otherwise).
    assert_ne!(alone[0], alone[instances - 1]);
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

/// The whole state-machine table through the exported symbols: every function that takes an
/// instance, called in every state an importer can reach with legal calls (instantiated,
/// initialization mode, step complete, terminated, error), must answer "Illegal call
/// sequence" exactly where the FMI 2.0 table (`fmi2_export::lifecycle`) forbids it.
pub fn state_machine_table_through_the_c_abi(subject: &Subject<'_>) {
    use fmi2_export::lifecycle::{ALL_FUNCTIONS, Function, LifeCycle};
    let states = [
        LifeCycle::Instantiated,
        LifeCycle::InitializationMode,
        LifeCycle::StepComplete,
        LifeCycle::Terminated,
        LifeCycle::Error,
    ];
    for state in states {
        for &function in ALL_FUNCTIONS {
            if function == Function::FreeInstance {
                continue; // freeing is allowed everywhere an instance exists; tested on drop
            }
            let instance = subject.instantiate("table");
            match state {
                LifeCycle::Instantiated => {}
                LifeCycle::InitializationMode => assert_eq!(instance.enter_init(), OK),
                LifeCycle::StepComplete => instance.initialize(0.0, None),
                LifeCycle::Terminated => {
                    instance.initialize(0.0, None);
                    assert_eq!(instance.terminate(), OK);
                }
                _ => assert_eq!(instance.do_step(0.0, subject.step), ERROR),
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
                "{} in {}: status {status}",
                function.name(),
                state.name()
            );
            if !allowed {
                assert_eq!(status, ERROR, "{} in {}", function.name(), state.name());
            }
        }
    }
}

/// Calls `function` through its C symbol with well-formed arguments.
fn call_through_c(
    instance: &Instance<'_>,
    function: fmi2_export::lifecycle::Function,
    subject: &Subject<'_>,
) -> c::fmi2Status {
    use fmi2_export::lifecycle::Function as F;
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
    let me = |which| crate::fuzz::call_model_exchange(b, component, which);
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
            F::GetFmuState => b.fmi2GetFMUstate(component, &mut state),
            F::SetFmuState => b.fmi2SetFMUstate(component, 0x40 as c::fmi2FMUstate),
            F::FreeFmuState => b.fmi2FreeFMUstate(component, &mut state),
            F::SerializedFmuStateSize => {
                b.fmi2SerializedFMUstateSize(component, 0x40 as c::fmi2FMUstate, &mut size)
            }
            F::SerializeFmuState => b.fmi2SerializeFMUstate(
                component,
                0x40 as c::fmi2FMUstate,
                [0i8; 4].as_mut_ptr(),
                4,
            ),
            F::DeSerializeFmuState => {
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
            F::EnterEventMode => me(0),
            F::NewDiscreteStates => me(1),
            F::EnterContinuousTimeMode => me(2),
            F::CompletedIntegratorStep => me(3),
            F::SetTime => me(4),
            F::SetContinuousStates => me(5),
            F::GetDerivatives => me(6),
            F::GetEventIndicators => me(7),
            F::GetContinuousStates => me(8),
            F::GetNominalsOfContinuousStates => me(9),
        }
    }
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
            $crate::conformance::states_round_trip_at_random_points(&$subject, 256);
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
            // The campaign reaches the interesting states, not only the errors.
            assert!(counts.steps_taken > counts.sequences, "{counts:?}");
            assert!(counts.ok > counts.errors / 4, "{counts:?}");
        }
    };
}
