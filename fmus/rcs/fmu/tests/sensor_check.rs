//! The rudder sensor check of the RcsController through its C interface: its parameters are
//! refused with their names, and in a closed loop on a Nomoto ship it flags a rudder sensor
//! bias (logged, the compensator blocked) but not a real rudder offset.

use fmi2_harness::{ERROR, Fmu, Instance, OK, workspace_root};
use rcs_controller_fmu::vr;
use std::sync::LazyLock;

static FMU: LazyLock<Fmu> = LazyLock::new(|| {
    Fmu::load("rcs_controller_fmu", &rcs_controller_fmu::MODEL_INFO)
        .with_resources(&workspace_root().join("identification"))
});

#[test]
fn bad_check_parameters_are_errors_naming_them() {
    let cases: [(u32, f64, &str); 8] = [
        (vr::check_threshold, 0.0, "check_threshold"),
        (vr::check_threshold, f64::NAN, "check_threshold"),
        (vr::check_allowance, -1e-4, "check_allowance"),
        (vr::check_allowance, f64::INFINITY, "check_allowance"),
        (vr::trim_time, 0.0, "trim_time"),
        (vr::trim_time, f64::NAN, "trim_time"),
        (vr::arming_time, -1.0, "arming_time"),
        (vr::arming_time, f64::INFINITY, "arming_time"),
    ];
    for (vr, value, name) in cases {
        let i = FMU.instantiate("bad");
        assert_eq!(i.set_real(&[vr], &[value]), ERROR, "{name} = {value}");
        assert!(
            i.last_error().contains(name),
            "{name} = {value}: {}",
            i.last_error()
        );
        // The refused value is not kept.
        assert_ne!(i.real(vr).to_bits(), value.to_bits());
    }
    // While running, a tunable setting is checked at once.
    let i = FMU.instantiate("running");
    assert_eq!(i.set_boolean(&[vr::sensor_check], &[1]), OK);
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[vr::check_threshold], &[-0.01]), ERROR);
    assert!(
        i.last_error().contains("check_threshold"),
        "{}",
        i.last_error()
    );
}

/// The wave filter's default Nomoto model, which the check predicts with.
const GAIN: f64 = 0.054;
const TIME_CONSTANT: f64 = 24.0;

/// What a closed run shows.
struct Run {
    /// First time the flag was set.
    detected: Option<f64>,
    /// The largest |c| over the run, and |c| at its end, rad.
    max_c: f64,
    final_c: f64,
    /// The consistency residual at 160 s, rad/s.
    residual_at_160: f64,
    messages: Vec<String>,
}

/// 400 s of course keeping on a first-order Nomoto ship with the check's own model and a hull
/// trim of 1.1 deg (the rudder is the command, no gear); `sensor_bias` or `rudder_offset` from
/// t = 100 s; compensator C1 and the check on (armed after 60 s, its other settings the
/// defaults).
fn closed_run(i: &Instance<'_>, sensor_bias: f64, rudder_offset: f64) -> Run {
    assert_eq!(i.set_debug_logging(true, &["logEvents"]), OK);
    assert_eq!(i.set_boolean(&[vr::compensator_on], &[1]), OK);
    assert_eq!(i.set_boolean(&[vr::sensor_check], &[1]), OK);
    // Armed well before the fault at 100 s.
    assert_eq!(i.set_real(&[vr::arming_time], &[60.0]), OK);
    i.initialize(0.0, None);
    let hull_trim = 1.1_f64.to_radians();
    let a = (-0.1 / TIME_CONSTANT).exp();
    let (mut psi, mut r, mut command) = (0.0, 0.0, 0.0);
    let mut run = Run {
        detected: None,
        max_c: 0.0,
        final_c: 0.0,
        residual_at_160: 0.0,
        messages: Vec::new(),
    };
    for k in 0..4000 {
        let t = k as f64 * 0.1;
        let (bias, offset) = if t >= 100.0 {
            (sensor_bias, rudder_offset)
        } else {
            (0.0, 0.0)
        };
        let rudder = command + offset;
        assert_eq!(
            i.set_real(&[vr::psi, vr::r, vr::delta], &[psi, r, rudder + bias]),
            OK
        );
        assert_eq!(i.do_step(t, 0.1), OK, "{}", i.last_error());
        let fault = i.get_boolean(&[vr::sensor_fault]).unwrap()[0] != 0;
        if fault && run.detected.is_none() {
            run.detected = Some(t);
        }
        let c = i.real(vr::c).abs();
        run.max_c = run.max_c.max(c);
        run.final_c = c;
        if k == 1600 {
            run.residual_at_160 = i.real(vr::yaw_consistency);
        }
        command = i.real(vr::delta_c);
        // Exact over the step with the rudder held.
        let r_next = a * r + (1.0 - a) * GAIN * (rudder + hull_trim);
        psi += 0.5 * (r + r_next) * 0.1;
        r = r_next;
    }
    run.messages = i.messages().into_iter().map(|m| m.text).collect();
    run
}

#[test]
fn a_sensor_bias_is_flagged_and_blocks_the_compensator_a_rudder_offset_is_not() {
    let beta = 3_f64.to_radians();
    let i = FMU.instantiate("bias");
    let bias = closed_run(&i, beta, 0.0);
    let detected = bias.detected.expect("the sensor bias is detected");
    // About 100 s with the defaults (h = 5 deg, nu = 1.2e-3 rad/s), as in the calm B7-1.
    assert!((150.0..250.0).contains(&detected), "at {detected} s");
    assert!(bias.residual_at_160 > 0.0, "{}", bias.residual_at_160);
    let onset: Vec<_> = bias
        .messages
        .iter()
        .filter(|m| m.contains("rudder sensor fault"))
        .collect();
    assert_eq!(onset.len(), 1, "logged once: {:?}", bias.messages);
    assert!(onset[0].contains("compensator is blocked"), "{}", onset[0]);
    // The compensator had started to "compensate"; blocked, its c leaks away (20 s leak).
    assert!(bias.max_c > 0.5_f64.to_radians(), "{}", bias.max_c);
    assert!(bias.final_c < 1e-3 * bias.max_c, "{}", bias.final_c);

    let i = FMU.instantiate("offset");
    let offset = closed_run(&i, 0.0, beta);
    assert_eq!(offset.detected, None);
    assert!(
        offset.residual_at_160.abs() < 0.2 * GAIN * beta,
        "{} against the bias's {}",
        offset.residual_at_160,
        bias.residual_at_160
    );
    assert!(
        !offset.messages.iter().any(|m| m.contains("sensor fault")),
        "{:?}",
        offset.messages
    );

    // With the check off, the flag and the residual stay at their off values.
    let i = FMU.instantiate("off");
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[vr::delta], &[0.1]), OK);
    for k in 0..100 {
        assert_eq!(i.do_step(k as f64 * 0.1, 0.1), OK);
    }
    assert_eq!(i.get_boolean(&[vr::sensor_fault]).unwrap(), vec![0]);
    assert_eq!(i.real(vr::yaw_consistency), 0.0);
    assert_eq!(i.real(vr::consistency_sum), 0.0);
    // Switched on while running, it starts afresh and arms before it decides.
    assert_eq!(i.set_boolean(&[vr::sensor_check], &[1]), OK);
    assert_eq!(i.get_boolean(&[vr::sensor_check]).unwrap(), vec![1]);
    assert_eq!(i.do_step(10.0, 0.1), OK);
    assert_eq!(i.real(vr::yaw_consistency), 0.0, "aligned with the ship");
}
