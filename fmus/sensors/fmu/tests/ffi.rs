//! The Sensors FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{ERROR, Fmu, Instance, OK};
use sensors_fmu::vr;
use std::sync::LazyLock;

static FMU: LazyLock<Fmu> = LazyLock::new(|| Fmu::load("sensors_fmu", &sensors_fmu::MODEL_INFO));

/// A wave yaw of two harmonics, about 1 deg, as the sea state would give.
fn wave_yaw(t: f64) -> f64 {
    0.012 * (0.6 * t).sin() + 0.006 * (1.1 * t + 0.4).sin()
}

fn subject() -> Subject<'static> {
    Subject {
        fmu: &FMU,
        input: vr::psi_wave,
        input_signal: wave_yaw,
        outputs: &[vr::psi_m, vr::r_m, vr::delta_m],
        fixed_parameter: vr::psi_bias,
        setup: SETUP,
        step: 0.1,
    }
}

/// Inputs and a bias that make every output non-zero.
const SETUP: &[(u32, f64)] = &[
    (vr::psi, 0.7),
    (vr::r, 0.004),
    (vr::delta, -0.03),
    (vr::delta_bias, 0.001),
];

/// An instance with [`SETUP`] applied, ready to step at t = 0.
fn ready(name: &str) -> Instance<'static> {
    let i = FMU.instantiate(name);
    for &(vr, value) in SETUP {
        assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
    }
    i.initialize(0.0, None);
    i
}

fmi2_harness::conformance_tests!(subject());

const INPUTS: [u32; 4] = [vr::psi, vr::r, vr::delta, vr::psi_wave];
const OUTPUTS: [u32; 3] = [vr::psi_m, vr::r_m, vr::delta_m];

/// Values of every kind: signed zeros, subnormals, huge and tiny, several turns, cancellation.
const VALUES: [f64; 11] = [
    0.0,
    -0.0,
    5e-324,
    -2.2e-308,
    0.1,
    -0.1,
    0.523_598_775_598_298_8,
    -3.0,
    12.6,
    1e300,
    -1e300,
];

fn set_inputs(i: &Instance<'_>, psi: f64, r: f64, delta: f64, psi_wave: f64) {
    assert_eq!(
        i.set_real(&INPUTS, &[psi, r, delta, psi_wave]),
        OK,
        "{}",
        i.last_error()
    );
}

fn output_bits(i: &Instance<'_>) -> [u64; 3] {
    let values = i.get_real(&OUTPUTS).expect("outputs");
    [values[0], values[1], values[2]].map(f64::to_bits)
}

/// The measured heading of ideal sensors: the IEEE sum, or psi itself in calm water.
fn expected_heading(psi: f64, psi_wave: f64) -> f64 {
    if psi_wave == 0.0 { psi } else { psi + psi_wave }
}

#[test]
fn the_measured_heading_is_the_exact_sum_and_the_rest_pass_through() {
    let i = FMU.instantiate("sum");
    i.initialize(0.0, None);
    let mut n = 0;
    for psi in VALUES {
        for psi_wave in VALUES {
            let (r, delta) = (psi_wave / 3.0, -psi);
            set_inputs(&i, psi, r, delta, psi_wave);
            // Direct feedthrough: the outputs answer the inputs just set, before any step...
            let expected = [expected_heading(psi, psi_wave), r, delta].map(f64::to_bits);
            assert_eq!(
                output_bits(&i),
                expected,
                "psi {psi:e}, psi_wave {psi_wave:e}"
            );
            // ...and a step leaves them as they are.
            assert_eq!(i.do_step(f64::from(n) * 0.1, 0.1), OK, "{}", i.last_error());
            n += 1;
            assert_eq!(output_bits(&i), expected, "after a step");
        }
    }
}

#[test]
fn calm_water_keeps_the_heading_bit_for_bit_including_a_negative_zero() {
    let i = FMU.instantiate("calm");
    i.initialize(0.0, None);
    for calm in [0.0, -0.0] {
        set_inputs(&i, -0.0, -0.0, -0.0, calm);
        assert_eq!(output_bits(&i), [(-0.0f64).to_bits(); 3]);
    }
    // A plain sum would have given +0 here; a non-zero wave yaw gives the IEEE sum.
    set_inputs(&i, 0.25, 0.0, 0.0, -0.25);
    assert_eq!(i.real(vr::psi_m).to_bits(), 0.0f64.to_bits());
    // The rate gyro: a calm wave yaw rate of either sign keeps r's bits, a non-zero one adds.
    for calm in [0.0, -0.0] {
        set_inputs(&i, 0.25, -0.0, 0.0, 0.0);
        assert_eq!(i.set_real(&[vr::r_wave], &[calm]), OK);
        assert_eq!(i.real(vr::r_m).to_bits(), (-0.0f64).to_bits());
    }
    set_inputs(&i, 0.25, 0.003, 0.0, 0.0);
    assert_eq!(i.set_real(&[vr::r_wave], &[-0.0071]), OK);
    assert_eq!(i.real(vr::r_m).to_bits(), (0.003f64 + -0.0071).to_bits());
    assert_eq!(
        i.real(vr::psi_m),
        0.25,
        "the compass does not see the yaw rate"
    );
}

#[test]
fn outputs_are_readable_in_initialisation_mode_and_follow_the_start_values() {
    let i = FMU.instantiate("init");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.get_real(&OUTPUTS), Ok(vec![0.0; 3]));
    set_inputs(&i, 1.5, 0.01, 0.2, 0.03);
    assert_eq!(i.get_real(&OUTPUTS), Ok(vec![1.5 + 0.03, 0.01, 0.2]));
    assert_eq!(i.exit_init(), OK);
    assert_eq!(i.get_real(&OUTPUTS), Ok(vec![1.5 + 0.03, 0.01, 0.2]));
}

#[test]
fn biases_shift_their_own_measurement_and_are_fixed() {
    let i = FMU.instantiate("biases");
    assert_eq!(
        i.set_real(
            &[vr::psi_bias, vr::r_bias, vr::delta_bias],
            &[0.01, -0.002, 0.05]
        ),
        OK
    );
    i.initialize(0.0, None);
    set_inputs(&i, 0.4, 0.003, -0.1, 0.02);
    assert_eq!(
        i.get_real(&OUTPUTS),
        Ok(vec![(0.4 + 0.02) + 0.01, 0.003 - 0.002, -0.1 + 0.05])
    );
    assert_eq!(
        i.get_real(&[vr::psi_bias, vr::r_bias, vr::delta_bias]),
        Ok(vec![0.01, -0.002, 0.05])
    );
    assert_eq!(i.set_real(&[vr::delta_bias], &[0.0]), ERROR);
    assert!(
        i.last_error().contains("fixed parameter"),
        "{}",
        i.last_error()
    );
}

#[test]
fn an_fmu_state_restores_the_inputs_bit_for_bit() {
    let i = FMU.instantiate("state");
    i.initialize(0.0, None);
    set_inputs(&i, -0.0, 1e-310, -0.2, 0.0);
    let saved = output_bits(&i);
    let state = i.get_state().expect("fmi2GetFMUstate");
    let bytes = i.serialize(state).expect("serialise");

    set_inputs(&i, 2.0, 0.5, 0.3, 0.1);
    assert_eq!(i.do_step(0.0, 0.1), OK);
    assert_ne!(output_bits(&i), saved);
    assert_eq!(i.set_state(state), OK, "{}", i.last_error());
    assert_eq!(output_bits(&i), saved, "rolled back in place");
    assert_eq!(
        i.get_real(&INPUTS)
            .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()),
        Ok([-0.0, 1e-310, -0.2, 0.0].map(f64::to_bits).to_vec())
    );

    let j = FMU.instantiate("restored");
    let restored = j.deserialize(&bytes).expect("deserialise");
    assert_eq!(j.set_state(restored), OK, "{}", j.last_error());
    assert_eq!(output_bits(&j), saved, "restored in a fresh instance");
    // The restored instance is stepping at t = 0 and measures new inputs as usual.
    assert_eq!(j.do_step(0.0, 0.1), OK, "{}", j.last_error());
    set_inputs(&j, 0.5, 0.0, 0.0, 0.25);
    assert_eq!(j.real(vr::psi_m), 0.75);
}

#[test]
fn unknown_value_references_and_outputs_are_refused_with_a_reason() {
    for unknown in [5, 9, 13, 19, 23, 987_654] {
        let i = ready("unknown-get");
        assert_eq!(i.get_real(&[unknown]), Err(ERROR));
        assert!(
            i.last_error()
                .contains(&format!("value reference {unknown}")),
            "{}",
            i.last_error()
        );
        let i = ready("unknown-set");
        assert_eq!(i.set_real(&[unknown], &[0.0]), ERROR);
        assert!(
            i.last_error().contains(&unknown.to_string()),
            "{}",
            i.last_error()
        );
    }
    // psi is a Real: the Integer and Boolean functions refuse its value reference.
    let i = ready("integer");
    assert_eq!(i.get_integer(&[vr::psi]), Err(ERROR));
    assert!(i.last_error().contains("Integer"), "{}", i.last_error());
    let i = ready("boolean");
    assert_eq!(i.set_boolean(&[vr::psi], &[1]), ERROR);
    assert!(i.last_error().contains("Boolean"), "{}", i.last_error());
    for output in OUTPUTS {
        let i = ready("output");
        assert_eq!(i.set_real(&[output], &[0.0]), ERROR);
        assert!(
            i.last_error().contains("it is an output"),
            "{}",
            i.last_error()
        );
    }
}

#[test]
fn results_do_not_depend_on_the_communication_step() {
    // The outputs at t = 0.1 k for the wave yaw sampled there, stepped with h = 0.1 s and
    // h = 0.02 s (the inputs set on the 0.1 s grid only).
    let run = |h: f64| -> Vec<[u64; 3]> {
        let i = ready("grid");
        let per_tenth = (0.1 / h).round() as usize;
        let mut rows = Vec::new();
        let mut point = 0.0;
        for k in 0..300 {
            assert_eq!(i.set_real(&[vr::psi_wave], &[wave_yaw(k as f64 * 0.1)]), OK);
            rows.push(output_bits(&i));
            for _ in 0..per_tenth {
                assert_eq!(i.do_step(point, h), OK, "{}", i.last_error());
                point += h;
            }
        }
        rows
    };
    assert_eq!(run(0.1), run(0.02));
}

fmi2_harness::fuzz_tests!(subject(), 100_000, 4);
