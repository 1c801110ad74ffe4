//! The RcsController FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{ERROR, Library, OK, cdylib_path};
use std::path::PathBuf;
use std::sync::LazyLock;

const GUID: &str = "{4160dfd8-167b-4d19-b63a-a036ed43a8c6}";
const PSI: u32 = 0;
const R: u32 = 1;
const DELTA: u32 = 2;
const PSI_D: u32 = 3;
const DELTA_C: u32 = 10;
const U: u32 = 11;
const C: u32 = 12;
const D: u32 = 13;
const DELTA_HAT: u32 = 14;
const PSI_REF: u32 = 15;
const TS: u32 = 30;

static LIBRARY: LazyLock<Library> =
    LazyLock::new(|| Library::load(cdylib_path("rcs_controller_fmu")));

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

/// A resources folder holding the trained identifier (the checked-in one).
fn resource_uri() -> String {
    let dir = root()
        .join("identification")
        .canonicalize()
        .expect("identification/ exists");
    format!("file://{}/", dir.display())
}

/// The desired heading, stepping to 30 deg: the controller's outputs then move.
fn desired_heading(t: f64) -> f64 {
    if t < 1.0 { 0.0 } else { 30f64.to_radians() }
}

fn subject() -> Subject<'static> {
    Subject {
        library: &LIBRARY,
        guid: GUID,
        resource_uri: Some(resource_uri()),
        input: PSI_D,
        input_signal: desired_heading,
        outputs: &[DELTA_C, U, C, D, DELTA_HAT, PSI_REF],
        fixed_parameter: TS,
        setup: &[],
        step: 0.1,
    }
}

fmi2_harness::conformance_tests!("rcs_controller_fmu", subject());

#[test]
fn a_missing_or_corrupt_identifier_fails_instantiation_naming_the_file() {
    let empty = std::env::temp_dir().join(format!("rcs-no-fis-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let uri = format!("file://{}/", empty.display());
    let messages = LIBRARY
        .instantiate(Some("missing"), Some(GUID), Some(&uri), false)
        .err()
        .expect("NULL");
    assert!(
        messages
            .iter()
            .any(|m| m.status == ERROR && m.text.contains("steering_gear_anfis.json")),
        "{messages:?}"
    );
    std::fs::write(
        empty.join("steering_gear_anfis.json"),
        "{\"format\": \"anfis-fis\", \"version\": 1",
    )
    .unwrap();
    let messages = LIBRARY
        .instantiate(Some("corrupt"), Some(GUID), Some(&uri), false)
        .err()
        .expect("NULL");
    assert!(
        messages
            .iter()
            .any(|m| m.status == ERROR && m.text.contains("steering_gear_anfis.json")),
        "{messages:?}"
    );
    let messages = LIBRARY
        .instantiate(Some("none"), Some(GUID), None, false)
        .err()
        .expect("NULL");
    assert!(
        messages.iter().any(|m| m.text.contains("resource")),
        "{messages:?}"
    );
    std::fs::remove_dir_all(&empty).unwrap();
}

/// Outputs every 0.1 s with communication step `h` and inputs changing on the 0.1 s grid.
fn outputs_on_the_grid(h: f64) -> Vec<Vec<f64>> {
    let i = LIBRARY
        .instantiate(Some("grid"), Some(GUID), Some(&resource_uri()), false)
        .unwrap();
    i.initialize(0.0, None);
    let per_tenth = (0.1 / h).round() as usize;
    let mut rows = Vec::new();
    for n in 0..(60 * per_tenth) {
        let t = n as f64 * h;
        let grid = (n / per_tenth) as f64 * 0.1;
        assert_eq!(
            i.set_real(
                &[PSI_D, PSI, R, DELTA],
                &[desired_heading(grid), 0.01 * grid, 0.0, 0.0]
            ),
            OK
        );
        assert_eq!(i.do_step(t, h), OK, "{}", i.last_error());
        if (n + 1) % per_tenth == 0 {
            rows.push(i.get_real(&[DELTA_C, U, C, D, DELTA_HAT, PSI_REF]).unwrap());
        }
    }
    rows
}

#[test]
fn sampling_is_at_k_ts_whatever_the_communication_step() {
    let coarse = outputs_on_the_grid(0.1);
    let fine = outputs_on_the_grid(0.025);
    assert_eq!(coarse, fine);
    let command: Vec<f64> = coarse.iter().map(|row| row[0]).collect();
    assert!(
        command.iter().any(|c| c.to_degrees() > 5.0),
        "the autopilot answers the 30 deg step"
    );
}

#[test]
fn the_paper_switches_change_during_a_run() {
    const GEAR_LAG_LIMIT: u32 = 24;
    let i = LIBRARY
        .instantiate(Some("switches"), Some(GUID), Some(&resource_uri()), false)
        .unwrap();
    // The gear-lag freeze would (rightly) hold c while the rudder is stuck: switch it off.
    assert_eq!(i.set_real(&[GEAR_LAG_LIMIT], &[0.0]), OK);
    i.initialize(0.0, None);
    // Compensator off: c stays 0 even with a large residual (a rudder stuck at 0).
    for n in 0..100 {
        assert_eq!(i.set_real(&[PSI_D], &[1f64.to_radians()]), OK);
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    assert_eq!(i.get_real(&[C]).unwrap()[0], 0.0);
    assert!(
        i.get_real(&[D]).unwrap()[0].abs() > 1f64.to_radians(),
        "the stuck rudder makes a residual"
    );
    // Switch C1 on: the first compensating sample is c = -k1 d (k1 = 0.05), so a rudder
    // behind the estimate (d < 0) raises the command and one ahead of it (d > 0) lowers it.
    assert_eq!(i.set_boolean(&[0], &[1]), OK, "{}", i.last_error());
    assert_eq!(i.do_step(10.0, 0.1), OK);
    let [c, d] = [i.get_real(&[C]).unwrap()[0], i.get_real(&[D]).unwrap()[0]];
    assert!(d.abs() > 0.1f64.to_radians(), "d = {d}");
    assert!((c + 0.05 * d).abs() < 1e-12, "c = {c}, d = {d}");
    // And off again: c returns to 0 at the next sample.
    assert_eq!(i.set_boolean(&[0], &[0]), OK);
    assert_eq!(i.do_step(10.1, 0.1), OK);
    assert_eq!(i.get_real(&[C]).unwrap()[0], 0.0);
    assert_eq!(i.set_integer(&[0], &[3]), ERROR, "only C1 and C2 exist");
}

#[test]
fn the_variable_tables_agree_with_a_search_of_the_model_description() {
    rcs_controller_fmu::MODEL_INFO
        .verify_index()
        .expect("direct tables and binary search agree");
}

fmi2_harness::fuzz_tests!(
    subject(),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../model-descriptions/RcsController.xml"
    ),
    100_000,
    2
);
