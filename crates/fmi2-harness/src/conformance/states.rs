//! FMU states through the C interface: round trips, rollbacks, corrupt bytes.

use super::{Subject, expect_error};
use crate::{ERROR, Instance, OK, fmi2 as c};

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

/// FMU states at random points of a run (proptest picks the point, how far the instance runs
/// on before it is rolled back, and a divisor for the redone step): get, serialise, free,
/// deserialise and set, in the same instance and in a fresh one, and the continuation is
/// bit-for-bit the uninterrupted run; rolling back and redoing the step in 2 to 8 smaller
/// steps works, ends at the same time, and equals a fresh run of the same steps. `cases`
/// cases drawn with the fixed `seed`.
pub fn states_round_trip_at_random_points(subject: &Subject<'_>, cases: u32, seed: u64) {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestCaseError, TestRunner};
    const END: usize = 160;
    let reference = {
        let i = subject.ready("uninterrupted");
        subject.run(&i, 0, END)
    };
    // A fixed seed, so that the cases (and a failure) are the same on every run.
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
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
