//! The Mariner FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{DISCARD, ERROR, Instance, Library, OK, cdylib_path, fmi2 as c};
use std::f64::consts::TAU;
use std::sync::LazyLock;

const GUID: &str = "{4fd71460-8a54-4822-93a8-c8b362aa5b28}";
const DELTA: u32 = 0;
const PSI: u32 = 1;
const R: u32 = 2;
const U: u32 = 3;
const V: u32 = 4;
const SPEED: u32 = 5;
const NORTH: u32 = 6;
const EAST: u32 = 7;
const DELTA_ACTUAL: u32 = 8;
const U0: u32 = 10;
const L: u32 = 11;
const INTEGRATOR_STEP: u32 = 14;
const PSI_START: u32 = 20;
const NORTH_START: u32 = 21;
const EAST_START: u32 = 22;
const U_START: u32 = 23;
const V_START: u32 = 24;
const R_START: u32 = 25;
const INTERNAL_RUDDER: u32 = 0;

const OUTPUTS: [u32; 8] = [PSI, R, U, V, SPEED, NORTH, EAST, DELTA_ACTUAL];
const DESIGN_SPEED: f64 = 7.7175;

static LIBRARY: LazyLock<Library> = LazyLock::new(|| Library::load(cdylib_path("mariner_fmu")));

/// A rudder pattern of 10 to 35 deg changes every 2 s, so that the short runs of the generic
/// checks see the hull respond in both directions.
fn rudder(t: f64) -> f64 {
    let degrees: f64 = match (t / 2.0) as u32 % 4 {
        0 => 15.0,
        1 => -10.0,
        2 => 20.0,
        _ => -15.0,
    };
    degrees.to_radians()
}

fn subject() -> Subject<'static> {
    Subject {
        library: &LIBRARY,
        guid: GUID,
        resource_uri: None,
        input: DELTA,
        input_signal: rudder,
        outputs: &OUTPUTS,
        fixed_parameter: U0,
        setup: &[(PSI_START, 0.5), (R_START, 0.002), (V_START, 0.1)],
        step: 0.1,
    }
}

fmi2_harness::conformance_tests!("mariner_fmu", subject());

fn instance(name: &str) -> Instance<'static> {
    LIBRARY
        .instantiate(Some(name), Some(GUID), None, false)
        .unwrap_or_else(|messages| panic!("fmi2Instantiate failed: {messages:?}"))
}

fn real(i: &Instance<'_>, vr: u32) -> f64 {
    i.get_real(&[vr])
        .unwrap_or_else(|_| panic!("{}", i.last_error()))[0]
}

/// Holds `delta` over `steps` steps of `h` from `t0`; returns the time reached.
fn hold(i: &Instance<'_>, delta: f64, t0: f64, h: f64, steps: usize) -> f64 {
    assert_eq!(i.set_real(&[DELTA], &[delta]), OK, "{}", i.last_error());
    for n in 0..steps {
        let t = t0 + n as f64 * h;
        assert_eq!(i.do_step(t, h), OK, "at t = {t}: {}", i.last_error());
    }
    t0 + steps as f64 * h
}

/// A rudder that changes every 0.1 s: a sine of 20 deg amplitude and 120 s period, sampled
/// on the 0.1 s grid, with a 25 deg kick every 100 s.
fn grid_rudder(tenth: usize) -> f64 {
    let t = tenth as f64 * 0.1;
    let kick = if tenth % 1000 < 50 { 25.0 } else { 0.0 };
    (20.0 * (TAU * t / 120.0).sin() + kick).to_radians()
}

/// Runs the FMU with communication step `h` over `stop` s and returns psi every 0.1 s.
fn heading_every_tenth(h: f64, stop: f64) -> Vec<f64> {
    let i = instance("grid");
    i.initialize(0.0, Some(stop));
    let per_tenth = (0.1 / h).round() as usize;
    let steps = (stop / h).round() as usize;
    let mut samples = Vec::with_capacity(steps / per_tenth);
    for n in 0..steps {
        let t = n as f64 * h;
        // The rudder changes on the 0.1 s grid only, so both runs see the same input.
        assert_eq!(i.set_real(&[DELTA], &[grid_rudder(n / per_tenth)]), OK);
        assert_eq!(i.do_step(t, h), OK, "{}", i.last_error());
        if (n + 1) % per_tenth == 0 {
            samples.push(real(&i, PSI));
        }
    }
    samples
}

#[test]
fn results_do_not_depend_on_the_communication_step() {
    let coarse = heading_every_tenth(0.1, 600.0);
    let fine = heading_every_tenth(0.01, 600.0);
    assert_eq!(coarse.len(), 6000);
    assert_eq!(coarse.len(), fine.len());
    let worst = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "largest heading difference {worst} rad");
    // The run did manoeuvre: the check is not comparing two straight lines.
    let swing = coarse.iter().fold(0.0_f64, |m, psi| m.max(psi.abs()));
    assert!(swing > 10f64.to_radians(), "largest heading {swing} rad");
}

/// The acceptance fact of the paper and of MSS: 20 deg of rudder to starboard, held from a
/// straight course at the design speed, settles into a turn at about 0.59 deg/s and 6.4 m/s.
#[test]
fn twenty_degrees_of_rudder_gives_the_known_steady_turn() {
    let i = instance("turn-20");
    i.initialize(0.0, None);
    assert!((real(&i, SPEED) - DESIGN_SPEED).abs() < 1e-12);
    let t = hold(&i, 20f64.to_radians(), 0.0, 0.1, 6000);
    let yaw_rate = real(&i, R).to_degrees();
    let speed = real(&i, SPEED);
    assert!(real(&i, PSI) > 0.0, "a positive rudder turns to starboard");
    assert!(
        (yaw_rate - 0.59).abs() < 0.03,
        "steady yaw rate {yaw_rate} deg/s"
    );
    assert!((speed - 6.4).abs() < 0.1, "steady speed {speed} m/s");
    // Steady indeed: another minute changes neither.
    hold(&i, 20f64.to_radians(), t, 0.1, 600);
    assert!((real(&i, R).to_degrees() - yaw_rate).abs() < 1e-3);
    assert!((real(&i, SPEED) - speed).abs() < 1e-3);
    // U is the total speed of the velocity outputs.
    let (u, v) = (real(&i, U), real(&i, V));
    assert!(((DESIGN_SPEED + u).hypot(v) - real(&i, SPEED)).abs() < 1e-12);
    assert!(u < 0.0, "the turn costs speed");
    assert!(
        v < 0.0,
        "a ship turning to starboard drifts to port at the midship"
    );
}

#[test]
fn a_port_rudder_turns_to_port() {
    let i = instance("turn-port");
    i.initialize(0.0, None);
    hold(&i, -20f64.to_radians(), 0.0, 0.1, 600);
    assert!(real(&i, PSI) < 0.0);
    assert!(real(&i, R) < 0.0);
    assert!(real(&i, EAST) < 0.0, "heading north, a port turn goes west");
    assert!(real(&i, NORTH) > 0.0);
}

#[test]
fn heading_is_continuous_and_not_wrapped() {
    let i = instance("circles");
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[DELTA], &[35f64.to_radians()]), OK);
    let mut previous = real(&i, PSI);
    let h = 0.5;
    for n in 0..2400 {
        assert_eq!(i.do_step(n as f64 * h, h), OK, "{}", i.last_error());
        let psi = real(&i, PSI);
        assert!(
            (0.0..0.02).contains(&(psi - previous)),
            "heading jumped from {previous} to {psi} rad"
        );
        previous = psi;
    }
    assert!(
        previous > TAU,
        "after 1200 s at 35 deg the heading is {previous} rad"
    );
}

#[test]
fn outputs_before_the_first_step_are_the_start_values() {
    let i = instance("start");
    let starts = [
        (PSI_START, 1.0),
        (NORTH_START, 100.0),
        (EAST_START, -50.0),
        (U_START, -0.5),
        (V_START, 0.1),
        (R_START, -0.003),
    ];
    for (vr, value) in starts {
        assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
    }
    assert_eq!(i.set_real(&[DELTA], &[0.1]), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    let expected = [
        1.0,
        -0.003,
        -0.5,
        0.1,
        (DESIGN_SPEED - 0.5).hypot(0.1),
        100.0,
        -50.0,
        0.1,
    ];
    assert_eq!(
        i.get_real(&OUTPUTS).unwrap(),
        expected,
        "in initialisation mode"
    );
    assert_eq!(i.exit_init(), OK, "{}", i.last_error());
    assert_eq!(
        i.get_real(&OUTPUTS).unwrap(),
        expected,
        "after initialisation"
    );
    // Parameters read back as set.
    assert_eq!(
        i.get_real(&[PSI_START, U0, L]).unwrap(),
        [1.0, DESIGN_SPEED, 160.93]
    );
    assert_eq!(i.get_boolean(&[INTERNAL_RUDDER]).unwrap(), [0]);
}

#[test]
fn direct_rudder_is_the_input_without_limits() {
    let i = instance("direct");
    i.initialize(0.0, None);
    // 60 deg: the hull applies whatever the steering gear reports.
    assert_eq!(i.set_real(&[DELTA], &[60f64.to_radians()]), OK);
    assert_eq!(
        real(&i, DELTA_ACTUAL),
        60f64.to_radians(),
        "direct feedthrough"
    );
    assert_eq!(i.do_step(0.0, 0.1), OK);
    assert_eq!(real(&i, DELTA_ACTUAL), 60f64.to_radians());
    assert_eq!(i.set_real(&[DELTA], &[-0.2]), OK);
    assert_eq!(real(&i, DELTA_ACTUAL), -0.2);
}

#[test]
fn internal_rudder_servo_is_rate_limited_and_saturated() {
    let i = instance("servo");
    assert_eq!(
        i.set_boolean(&[INTERNAL_RUDDER], &[1]),
        OK,
        "{}",
        i.last_error()
    );
    i.initialize(0.0, None);
    assert_eq!(i.set_debug_logging(true, &["logEvents"]), OK);
    assert_eq!(i.set_real(&[DELTA], &[20f64.to_radians()]), OK);
    assert_eq!(real(&i, DELTA_ACTUAL), 0.0, "the servo starts amidships");
    let h = 0.1;
    let mut previous = 0.0;
    let mut fastest: f64 = 0.0;
    for n in 0..300 {
        assert_eq!(i.do_step(n as f64 * h, h), OK, "{}", i.last_error());
        let delta = real(&i, DELTA_ACTUAL);
        fastest = fastest.max((delta - previous).to_degrees() / h);
        previous = delta;
        if n == 9 {
            // At the rate limit for the first 3 s.
            assert!(
                (delta.to_degrees() - 5.0).abs() < 1e-9,
                "{delta} rad after 1 s"
            );
        }
    }
    assert!(fastest <= 5.0 + 1e-9, "rudder rate {fastest} deg/s");
    assert!(fastest > 5.0 - 1e-9, "the servo does run at its limit");
    assert!(
        (previous.to_degrees() - 20.0).abs() < 1e-3,
        "{previous} rad after 30 s"
    );
    assert!(
        real(&i, R) > 0.0,
        "the positive command still turns to starboard"
    );

    // A 50 deg command saturates at the 40 deg rudder_limit, and says so.
    let t = hold(&i, 50f64.to_radians(), 30.0, h, 200);
    assert!((real(&i, DELTA_ACTUAL).to_degrees() - 40.0).abs() < 1e-6);
    assert_eq!(
        real(&i, DELTA),
        50f64.to_radians(),
        "the input reads back unchanged"
    );
    hold(&i, 0.0, t, h, 10);
    let events: Vec<String> = i
        .messages()
        .into_iter()
        .filter(|m| m.category == "logEvents")
        .map(|m| m.text)
        .collect();
    assert_eq!(events.len(), 2, "{events:?}");
    assert!(events[0].contains("t = 30") && events[0].contains("saturated"));
    assert!(events[1].contains("back within"));
}

fn exit_init_error(settings: &[(u32, f64)]) -> String {
    let i = instance("bad-parameters");
    for &(vr, value) in settings {
        assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
    }
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), ERROR, "{settings:?} was accepted");
    let message = i.last_error();
    assert!(message.contains("fmi2ExitInitializationMode"), "{message}");
    message
}

#[test]
fn bad_parameters_fail_initialisation_naming_the_parameter() {
    // A start state with no speed through the water: each value is valid, together not.
    let message = exit_init_error(&[(U_START, -DESIGN_SPEED)]);
    assert!(
        message.contains("`u_start`") && message.contains("total speed"),
        "{message}"
    );
    // Values that must be positive have a positive min: the setter refuses zero already (a
    // zero or subnormal integrator step would make one step run for ever).
    for (vr, name) in [
        (U0, "U0"),
        (INTEGRATOR_STEP, "integrator_step"),
        (L, "\"L\""),
    ] {
        let i = instance("zero");
        assert_eq!(i.set_real(&[vr], &[0.0]), ERROR);
        let error = i.last_error();
        assert!(
            error.contains(name) && error.contains("below its min"),
            "{error}"
        );
    }
    let i = instance("negative");
    assert_eq!(i.set_real(&[U0], &[-1.0]), ERROR);
    assert!(i.last_error().contains("min"), "{}", i.last_error());
}

#[test]
fn leaving_the_valid_range_terminates_the_simulation() {
    let i = instance("absurd");
    // A surge perturbation of six times the design speed is outside the model's range.
    assert_eq!(i.set_real(&[U_START], &[6.0 * DESIGN_SPEED]), OK);
    i.initialize(0.0, None);
    let before = i.get_real(&OUTPUTS).unwrap();
    assert_eq!(i.do_step(0.0, 0.1), DISCARD);
    assert!(i.last_error().is_empty(), "a discard is not an error");
    let discard = i
        .messages()
        .into_iter()
        .find(|m| m.status == DISCARD)
        .expect("the reason is logged");
    assert!(discard.text.contains("valid range"), "{}", discard.text);
    assert_eq!(i.boolean_status(c::fmi2StatusKind_fmi2Terminated), Ok(true));
    assert_eq!(
        i.real_status(c::fmi2StatusKind_fmi2LastSuccessfulTime),
        Ok(0.0)
    );
    // The outputs stay those of the last valid time.
    assert_eq!(i.get_real(&OUTPUTS).unwrap(), before);
    assert_eq!(i.terminate(), OK, "{}", i.last_error());
    assert_eq!(i.do_step(0.0, 0.1), ERROR, "no further steps");
}

#[test]
fn the_variable_tables_agree_with_a_search_of_the_model_description() {
    mariner_fmu::MODEL_INFO
        .verify_index()
        .expect("direct tables and binary search agree");
}

fmi2_harness::fuzz_tests!(
    subject(),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../model-descriptions/Mariner.xml"
    ),
    100_000,
    1
);
