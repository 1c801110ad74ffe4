//! The SteeringGear FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{Fmu, OK, every_tenth, largest_difference};
use std::sync::LazyLock;
use steering_gear_fmu::vr;

static FMU: LazyLock<Fmu> =
    LazyLock::new(|| Fmu::load("steering_gear_fmu", &steering_gear_fmu::MODEL_INFO));

/// A command that exercises the relay, the band and the rate limit: 10 deg steps both ways.
fn command(t: f64) -> f64 {
    let degrees: f64 = match (t / 15.0) as u32 % 4 {
        0 => 10.0,
        1 => -5.0,
        2 => 0.5,
        _ => -20.0,
    };
    degrees.to_radians()
}

fn subject() -> Subject<'static> {
    Subject {
        fmu: &FMU,
        input: vr::delta_c,
        input_signal: command,
        outputs: &[vr::delta, vr::delta_t, vr::delta_rate],
        fixed_parameter: vr::DB,
        setup: &[(vr::f1, 0.6), (vr::t1, 3.0), (vr::f2, 0.3), (vr::t2, 5.0)],
        step: 0.1,
    }
}

fmi2_harness::conformance_tests!(subject());

/// Runs the FMU with communication step `h` for 300 s and returns delta sampled every 0.1 s.
fn rudder_every_tenth(h: f64) -> Vec<f64> {
    let i = FMU.instantiate("grid");
    assert_eq!(
        i.set_real(&[vr::f1, vr::t1, vr::f2, vr::t2], &[0.6, 100.0, 0.3, 200.0]),
        OK
    );
    i.initialize(0.0, Some(300.0));
    every_tenth(
        &i,
        h,
        3000,
        // The command changes on the 0.1 s grid only, so both runs see the same input.
        |i, k| {
            assert_eq!(
                i.set_real(&[vr::delta_c], &[command(k as f64 * 0.1 * 5.0)]),
                OK
            )
        },
        |i| i.real(vr::delta),
    )
}

#[test]
fn results_do_not_depend_on_the_communication_step() {
    let worst = largest_difference(&rudder_every_tenth(0.1), &rudder_every_tenth(0.001));
    assert!(worst < 1e-6, "largest difference {worst} rad");
}

#[test]
fn fault_parameters_are_tunable_during_the_run() {
    let i = FMU.instantiate("tunable");
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[vr::delta_c], &[30f64.to_radians()]), OK);
    for n in 0..20 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    // K1 cut to 30 % from now on: the telemotor slows to 1.2 deg/s.
    assert_eq!(
        i.set_real(&[vr::f1, vr::t1], &[0.3, 2.0]),
        OK,
        "{}",
        i.last_error()
    );
    let before = i.real(vr::delta_t);
    for n in 20..30 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    let after = i.real(vr::delta_t);
    let speed = (after - before).to_degrees() / 1.0;
    assert!((speed - 1.2).abs() < 1e-9, "telemotor speed {speed} deg/s");
}

fmi2_harness::fuzz_tests!(subject(), 100_000, 3);

#[test]
fn a_rudder_offset_set_while_stepping_moves_delta_from_its_onset_only() {
    let offset = 3f64.to_radians();
    let run = |faulted: bool| {
        let i = FMU.instantiate("offset");
        i.initialize(0.0, None);
        let mut rows = Vec::new();
        for n in 0..400 {
            let t = f64::from(n) * 0.1;
            if faulted && n == 50 {
                // Set while stepping, onset in the future, as a scenario does it.
                assert_eq!(
                    i.set_real(&[vr::rudder_offset, vr::t_offset], &[offset, 20.0]),
                    OK,
                    "{}",
                    i.last_error()
                );
            }
            assert_eq!(i.set_real(&[vr::delta_c], &[command(t)]), OK);
            assert_eq!(i.do_step(t, 0.1), OK, "{}", i.last_error());
            rows.push((t + 0.1, i.real(vr::delta), i.real(vr::delta_t)));
        }
        rows
    };
    let (healthy, slipped) = (run(false), run(true));
    for ((t, delta, telemotor), (_, delta_slipped, telemotor_slipped)) in
        healthy.iter().zip(&slipped)
    {
        assert_eq!(telemotor.to_bits(), telemotor_slipped.to_bits(), "t = {t}");
        if *t < 20.0 - 1e-9 {
            assert_eq!(delta.to_bits(), delta_slipped.to_bits(), "t = {t}");
        } else {
            assert_eq!(*delta_slipped, delta + offset, "t = {t}");
        }
    }
    let i = FMU.instantiate("bad offset");
    assert_eq!(
        i.set_real(&[vr::rudder_offset], &[f64::NAN]),
        fmi2_harness::ERROR
    );
    assert!(
        i.last_error().contains("rudder_offset"),
        "{}",
        i.last_error()
    );
}
