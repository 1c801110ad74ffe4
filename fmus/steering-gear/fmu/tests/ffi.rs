//! The SteeringGear FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{Library, OK, cdylib_path};
use std::sync::LazyLock;

const GUID: &str = "{4f469c25-1d9c-4000-8162-1a5131c7bf01}";
const DELTA_C: u32 = 0;
const DELTA: u32 = 1;
const DELTA_T: u32 = 2;
const DELTA_RATE: u32 = 3;
const DB: u32 = 10;
const F1: u32 = 20;
const T1: u32 = 21;
const F2: u32 = 22;
const T2: u32 = 23;

static LIBRARY: LazyLock<Library> =
    LazyLock::new(|| Library::load(cdylib_path("steering_gear_fmu")));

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
        library: &LIBRARY,
        guid: GUID,
        resource_uri: None,
        input: DELTA_C,
        input_signal: command,
        outputs: &[DELTA, DELTA_T, DELTA_RATE],
        fixed_parameter: DB,
        setup: &[(F1, 0.6), (T1, 3.0), (F2, 0.3), (T2, 5.0)],
        step: 0.1,
    }
}

fmi2_harness::conformance_tests!("steering_gear_fmu", subject());

/// Runs the FMU with communication step `h` and returns delta sampled every 0.1 s.
fn rudder_every_tenth(h: f64, stop: f64) -> Vec<f64> {
    let i = LIBRARY
        .instantiate(Some("grid"), Some(GUID), None, false)
        .unwrap();
    assert_eq!(i.set_real(&[F1, T1, F2, T2], &[0.6, 100.0, 0.3, 200.0]), OK);
    i.initialize(0.0, Some(stop));
    let per_tenth = (0.1 / h).round() as usize;
    let steps = (stop / h).round() as usize;
    let mut samples = Vec::new();
    for n in 0..steps {
        let t = n as f64 * h;
        // The command changes on the 0.1 s grid only, so both runs see the same input.
        let grid_time = (n / per_tenth) as f64 * 0.1;
        assert_eq!(i.set_real(&[DELTA_C], &[command(grid_time * 5.0)]), OK);
        assert_eq!(i.do_step(t, h), OK, "{}", i.last_error());
        if (n + 1) % per_tenth == 0 {
            samples.push(i.get_real(&[DELTA]).unwrap()[0]);
        }
    }
    samples
}

#[test]
fn results_do_not_depend_on_the_communication_step() {
    let coarse = rudder_every_tenth(0.1, 300.0);
    let fine = rudder_every_tenth(0.001, 300.0);
    assert_eq!(coarse.len(), fine.len());
    let worst = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "largest difference {worst} rad");
}

#[test]
fn fault_parameters_are_tunable_during_the_run() {
    let i = LIBRARY
        .instantiate(Some("tunable"), Some(GUID), None, false)
        .unwrap();
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[DELTA_C], &[30f64.to_radians()]), OK);
    for n in 0..20 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    // K1 cut to 30 % from now on: the telemotor slows to 1.2 deg/s.
    assert_eq!(i.set_real(&[F1, T1], &[0.3, 2.0]), OK, "{}", i.last_error());
    let before = i.get_real(&[DELTA_T]).unwrap()[0];
    for n in 20..30 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    let after = i.get_real(&[DELTA_T]).unwrap()[0];
    let speed = (after - before).to_degrees() / 1.0;
    assert!((speed - 1.2).abs() < 1e-9, "telemotor speed {speed} deg/s");
}

#[test]
fn the_variable_tables_agree_with_a_search_of_the_model_description() {
    steering_gear_fmu::MODEL_INFO
        .verify_index()
        .expect("direct tables and binary search agree");
}

fmi2_harness::fuzz_tests!(
    subject(),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../model-descriptions/SteeringGear.xml"
    ),
    100_000,
    3
);
