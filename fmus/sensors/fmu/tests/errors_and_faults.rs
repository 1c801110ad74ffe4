//! The Sensors FMU's sampling, noise and faults through its C interface: the samples do not
//! depend on the communication step, faults set as tunable parameters start at their onsets
//! and hold bit for bit, FMU states restore the noise exactly, and bad parameters are FMI
//! errors with messages.

use fmi2_harness::{ERROR, Fmu, Instance, OK};
use sensors_fmu::vr;
use std::sync::LazyLock;

static FMU: LazyLock<Fmu> = LazyLock::new(|| Fmu::load("sensors_fmu", &sensors_fmu::MODEL_INFO));

const INPUTS: [u32; 4] = [vr::psi, vr::r, vr::delta, vr::psi_wave];
const OUTPUTS: [u32; 3] = [vr::psi_m, vr::r_m, vr::delta_m];

/// The true motion at t: a slow turn, a yawing rudder and a wave yaw.
fn inputs(t: f64) -> [f64; 4] {
    [
        0.2 + 0.001 * t + 0.02 * (0.4 * t).sin(),
        0.001 + 0.008 * (0.4 * t).cos(),
        0.06 * (0.1 * t).sin(),
        0.005 * (1.2 * t + 0.3).sin(),
    ]
}

/// Every error on: 10 Hz gyrocompass, 20 Hz rate gyro, 5 Hz rudder indicator (deg, deg/s).
const NOISY: &[(u32, f64)] = &[
    (vr::psi_fs, 10.0),
    (vr::psi_quantum, 0.01 * DEG),
    (vr::psi_sigma, 0.05 * DEG),
    (vr::psi_bias, 0.5 * DEG),
    (vr::psi_rw_sigma, 0.001 * DEG),
    (vr::r_fs, 20.0),
    (vr::r_sigma, 0.01 * DEG),
    (vr::r_rw_sigma, 0.0001 * DEG),
    (vr::delta_fs, 5.0),
    (vr::delta_quantum, 0.1 * DEG),
    (vr::delta_sigma, 0.05 * DEG),
    (vr::delta_bias, -0.2 * DEG),
];

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The faults of the tests, tunable: a gyro drift of 0.5 deg/min from 60 s, a freeze from
/// 100.05 s, a rudder bias step of 3 deg from 120 s, and the indicator stuck from 150 s.
const FAULTS: &[(u32, f64)] = &[
    (vr::psi_drift_fault, 0.5 * DEG / 60.0),
    (vr::psi_drift_fault_t, 60.0),
    (vr::psi_freeze_t, 100.05),
    (vr::delta_bias_step, 3.0 * DEG),
    (vr::delta_bias_step_t, 120.0),
    (vr::delta_stuck_t, 150.0),
];

fn instance(name: &str, parameters: &[(u32, f64)], seed: i32, faults: bool) -> Instance<'static> {
    let i = FMU.instantiate(name);
    for &(vr, value) in parameters {
        assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
    }
    assert_eq!(
        i.set_integer(&[vr::seed], &[seed]),
        OK,
        "{}",
        i.last_error()
    );
    if faults {
        for &(vr, value) in FAULTS {
            assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
        }
        assert_eq!(
            i.set_boolean(&[vr::psi_freeze, vr::delta_stuck], &[1, 1]),
            OK,
            "{}",
            i.last_error()
        );
    }
    i.initialize(0.0, None);
    i
}

fn output_bits(i: &Instance<'_>) -> [u64; 3] {
    let values = i.get_real(&OUTPUTS).expect("outputs");
    [values[0], values[1], values[2]].map(f64::to_bits)
}

/// The outputs at every communication point of a `duration` s run with step `h`, the inputs
/// set at every point (`every_point`) or on the 0.1 s grid only.
fn run(i: &Instance<'_>, h: f64, duration: f64, every_point: bool) -> Vec<(f64, [u64; 3])> {
    let steps = (duration / h).round() as usize;
    let per_tenth = (0.1 / h).round() as usize;
    let mut rows = Vec::new();
    for n in 0..=steps {
        let t = n as f64 * h;
        if every_point || n % per_tenth == 0 {
            let grid = if every_point {
                t
            } else {
                (n / per_tenth) as f64 * 0.1
            };
            assert_eq!(i.set_real(&INPUTS, &inputs(grid)), OK, "{}", i.last_error());
        }
        rows.push((t, output_bits(i)));
        if n < steps {
            assert_eq!(i.do_step(t, h), OK, "{}", i.last_error());
        }
    }
    rows
}

/// The rows of a run at the 0.1 s grid.
fn tenths(rows: &[(f64, [u64; 3])], h: f64) -> Vec<[u64; 3]> {
    let per_tenth = (0.1 / h).round() as usize;
    rows.iter()
        .step_by(per_tenth)
        .map(|(_, bits)| *bits)
        .collect()
}

#[test]
fn h_0_1_and_h_0_02_give_identical_samples_through_the_c_abi() {
    for every_point in [false, true] {
        let coarse = run(&instance("coarse", NOISY, 7, true), 0.1, 200.0, every_point);
        let fine = run(&instance("fine", NOISY, 7, true), 0.02, 200.0, every_point);
        // With inputs that change at every point of the fine run, the 20 Hz rate gyro's
        // samples at t_k + 0.05 s see other inputs in the two runs (held over 0.1 s in one,
        // 0.02 s in the other); the 10 Hz and 5 Hz sensors sample at common points.
        let compared = if every_point {
            vec![0, 2]
        } else {
            vec![0, 1, 2]
        };
        let pick = |rows: Vec<[u64; 3]>| -> Vec<Vec<u64>> {
            rows.iter()
                .map(|r| compared.iter().map(|&c| r[c]).collect())
                .collect()
        };
        let (a, b) = (pick(tenths(&coarse, 0.1)), pick(tenths(&fine, 0.02)));
        let first_difference = a.iter().zip(&b).position(|(a, b)| a != b);
        assert_eq!(
            first_difference, None,
            "inputs at every point: {every_point}"
        );
        assert_eq!(a.len(), 2001);
        // The noise is there, and another seed draws other samples.
        let other = run(&instance("other", NOISY, 8, true), 0.1, 200.0, every_point);
        let differing = tenths(&coarse, 0.1)
            .iter()
            .zip(tenths(&other, 0.1))
            .filter(|(a, b)| a[1] != b[1])
            .count();
        assert!(
            differing > 1900,
            "{differing} of 2001 rate-gyro samples differ"
        );
    }
}

#[test]
fn faults_set_as_tunable_parameters_start_at_their_onsets_and_hold_bit_for_bit() {
    // Error-free 10 Hz sensors, so that every change is the fault's.
    let sampled = [(vr::psi_fs, 10.0), (vr::r_fs, 10.0), (vr::delta_fs, 10.0)];
    let rows = run(&instance("faults", &sampled, 0, true), 0.1, 200.0, true);
    for (n, (t, bits)) in rows.iter().enumerate() {
        let x = inputs(n as f64 * 0.1);
        let t_k = n as f64 / 10.0;
        let heading = x[0] + x[3];
        let ramp = 0.5 * DEG / 60.0 * (t_k - 60.0);
        match n {
            0..600 => assert_eq!(bits[0], heading.to_bits(), "psi_m at {t}"),
            600 => assert_eq!(bits[0], heading.to_bits(), "the ramp is 0 at its onset"),
            601..=1000 => assert_eq!(bits[0], (heading + ramp).to_bits(), "psi_m at {t}"),
            // Frozen from the first sample after 100.05 s: the one of 100.0 s holds.
            _ => assert_eq!(bits[0], rows[1000].1[0], "psi_m frozen at {t}"),
        }
        assert_eq!(bits[1], x[1].to_bits(), "the rate gyro is healthy");
        match n {
            0..1200 => assert_eq!(bits[2], x[2].to_bits(), "delta_m at {t}"),
            1200..1500 => assert_eq!(bits[2], (x[2] + 3.0 * DEG).to_bits(), "delta_m at {t}"),
            _ => assert_eq!(bits[2], rows[1499].1[2], "delta_m stuck at {t}"),
        }
    }
}

#[test]
fn a_freeze_switched_on_while_stepping_holds_the_last_sample_and_is_logged() {
    let i = instance("switched", NOISY, 3, false);
    assert_eq!(i.set_debug_logging(true, &["logEvents"]), OK);
    let mut point = 0.0;
    let mut last = [0; 3];
    for n in 0..600 {
        assert_eq!(i.set_real(&INPUTS, &inputs(point)), OK);
        if n == 300 {
            // At t = 30 s: the gyro freezes from 40 s, the indicator sticks from 45 s.
            assert_eq!(
                i.set_real(&[vr::psi_freeze_t, vr::delta_stuck_t], &[40.0, 45.0]),
                OK
            );
            assert_eq!(
                i.set_boolean(&[vr::psi_freeze, vr::delta_stuck], &[1, 1]),
                OK
            );
            assert_eq!(i.get_boolean(&[vr::psi_freeze]), Ok(vec![1]));
        }
        let bits = output_bits(&i);
        if n > 400 {
            assert_eq!(bits[0], last[0], "psi_m frozen at {point}");
        }
        if n > 450 {
            assert_eq!(bits[2], last[2], "delta_m stuck at {point}");
        }
        if n < 400 || (n < 450 && n % 2 == 1) {
            // The noisy sensors move until their holds.
            assert_ne!(bits, last, "at {point}");
        }
        last = bits;
        assert_eq!(i.do_step(point, 0.1), OK, "{}", i.last_error());
        point += 0.1;
    }
    let events: Vec<String> = i
        .messages()
        .into_iter()
        .filter(|m| m.category == "logEvents")
        .map(|m| m.text)
        .collect();
    assert!(
        events.iter().any(|e| e.contains("t = 40: gyro freeze")),
        "{events:?}"
    );
    assert!(
        events
            .iter()
            .any(|e| e.contains("t = 45: rudder sensor stuck")),
        "{events:?}"
    );
}

#[test]
fn error_free_sampled_sensors_give_the_inputs_sampled_bit_for_bit() {
    let sampled = [(vr::psi_fs, 10.0), (vr::r_fs, 10.0), (vr::delta_fs, 10.0)];
    let rows = run(&instance("sampled", &sampled, 0, false), 0.02, 60.0, true);
    for (n, (t, bits)) in rows.iter().enumerate() {
        // The sample of t_k = k / 10 is the inputs set at the point n = 5 k.
        let x = inputs((n / 5 * 5) as f64 * 0.02);
        let expected = [x[0] + x[3], x[1], x[2]].map(f64::to_bits);
        assert_eq!(*bits, expected, "t = {t}");
    }
}

#[test]
fn an_fmu_state_restores_the_noise_and_the_walk_exactly() {
    let i = instance("state", NOISY, 11, true);
    let first = run(&i, 0.1, 50.0, true);
    let state = i.get_state().expect("fmi2GetFMUstate");
    let bytes = i.serialize(state).expect("serialise");
    let follow = |i: &Instance<'_>| -> Vec<[u64; 3]> {
        (0..500)
            .map(|n| {
                let t = 50.0 + n as f64 * 0.1;
                assert_eq!(i.set_real(&INPUTS, &inputs(t)), OK);
                assert_eq!(i.do_step(t, 0.1), OK, "{}", i.last_error());
                output_bits(i)
            })
            .collect()
    };
    let ahead = follow(&i);
    assert_eq!(i.set_state(state), OK, "{}", i.last_error());
    assert_eq!(follow(&i), ahead, "rolled back in place");
    let j = FMU.instantiate("restored");
    let restored = j.deserialize(&bytes).expect("deserialise");
    assert_eq!(j.set_state(restored), OK, "{}", j.last_error());
    assert_eq!(follow(&j), ahead, "restored in a fresh instance");
    assert!(first.len() == 501);
}

#[test]
fn bad_parameters_are_fmi_errors_with_messages() {
    // Refused by the declared ranges as they are set.
    for (vr, value, says) in [
        (vr::psi_sigma, -0.001, "below its min 0"),
        (vr::r_rw_sigma, -1e-6, "below its min 0"),
        (vr::delta_fs, -10.0, "below its min 0.001"),
        (vr::r_fs, 0.0, "below its min 0.001"),
        (vr::psi_fs, -0.0, "below its min 0.001"),
        (vr::psi_fs, 5000.0, "above its max 1000"),
        (vr::delta_quantum, -0.1, "below its min 0"),
        (vr::psi_fs, f64::NAN, "not finite"),
        (vr::psi_bias, f64::NAN, "not finite"),
        (vr::delta_bias_step_t, f64::NAN, "not finite"),
    ] {
        let i = FMU.instantiate("bad");
        assert_eq!(i.set_real(&[vr], &[value]), ERROR, "{vr} = {value}");
        assert!(i.last_error().contains(says), "{}", i.last_error());
    }
    assert_eq!(
        FMU.instantiate("seed").set_integer(&[vr::seed], &[-1]),
        ERROR
    );
    // A start time beyond the sample grid.
    let i = FMU.instantiate("far");
    assert_eq!(i.set_real(&[vr::r_fs], &[100.0]), OK);
    assert_eq!(i.setup(1e300, None), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), ERROR);
    assert!(
        i.last_error().contains("beyond the sample grid"),
        "{}",
        i.last_error()
    );
    // Fixed parameters cannot change while stepping; faults can, within their checks.
    let i = instance("stepping", NOISY, 0, false);
    assert_eq!(i.set_real(&[vr::psi_drift_fault], &[f64::INFINITY]), ERROR);
    assert!(i.last_error().contains("not finite"), "{}", i.last_error());
    let i = instance("stepping", NOISY, 0, false);
    assert_eq!(i.set_real(&[vr::psi_sigma], &[0.0]), ERROR);
    assert!(
        i.last_error().contains("fixed parameter"),
        "{}",
        i.last_error()
    );
    let i = instance("tunable", NOISY, 0, false);
    assert_eq!(i.set_real(&[vr::psi_drift_fault], &[0.001]), OK);
    assert_eq!(i.get_real(&[vr::psi_drift_fault]), Ok(vec![0.001]));
    assert_eq!(i.do_step(0.0, 0.1), OK, "{}", i.last_error());
}
