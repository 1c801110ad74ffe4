//! The RcsController FMU through its C interface, as an importer sees it.

use fmi2_harness::conformance::Subject;
use fmi2_harness::{ERROR, Fmu, OK, every_tenth, logged_error, resource_uri, workspace_root};
use rcs_controller_fmu::vr;
use std::sync::LazyLock;

/// The controller reads its trained identifier from the resources folder: the checked-in one.
static FMU: LazyLock<Fmu> = LazyLock::new(|| {
    Fmu::load("rcs_controller_fmu", &rcs_controller_fmu::MODEL_INFO)
        .with_resources(&workspace_root().join("identification"))
});

const OUTPUTS: [u32; 6] = [vr::delta_c, vr::u, vr::c, vr::d, vr::delta_hat, vr::psi_ref];

/// The desired heading, stepping to 30 deg: the controller's outputs then move.
fn desired_heading(t: f64) -> f64 {
    if t < 1.0 { 0.0 } else { 30f64.to_radians() }
}

fn subject() -> Subject<'static> {
    Subject {
        fmu: &FMU,
        input: vr::psi_d,
        input_signal: desired_heading,
        outputs: &OUTPUTS,
        fixed_parameter: vr::Ts,
        setup: &[],
        step: 0.1,
    }
}

fmi2_harness::conformance_tests!(subject());

#[test]
fn a_missing_or_corrupt_identifier_fails_instantiation_naming_the_file() {
    let empty = std::env::temp_dir().join(format!("rcs-no-fis-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let uri = resource_uri(&empty);
    let refused = |name: &str, uri: Option<&str>| {
        FMU.try_instantiate(name, uri)
            .err()
            .unwrap_or_else(|| panic!("{name}: fmi2Instantiate gave an instance"))
    };
    let messages = refused("missing", Some(&uri));
    assert!(
        logged_error(&messages, "steering_gear_anfis.json"),
        "{messages:?}"
    );
    std::fs::write(
        empty.join("steering_gear_anfis.json"),
        "{\"format\": \"anfis-fis\", \"version\": 1",
    )
    .unwrap();
    let messages = refused("corrupt", Some(&uri));
    assert!(
        logged_error(&messages, "steering_gear_anfis.json"),
        "{messages:?}"
    );
    let messages = refused("none", None);
    assert!(
        messages.iter().any(|m| m.text.contains("resource")),
        "{messages:?}"
    );
    std::fs::remove_dir_all(&empty).unwrap();
}

/// Outputs every 0.1 s with communication step `h` and inputs changing on the 0.1 s grid.
fn outputs_on_the_grid(h: f64) -> Vec<Vec<f64>> {
    let i = FMU.instantiate("grid");
    i.initialize(0.0, None);
    every_tenth(
        &i,
        h,
        60,
        |i, k| {
            let grid = k as f64 * 0.1;
            assert_eq!(
                i.set_real(
                    &[vr::psi_d, vr::psi, vr::r, vr::delta],
                    &[desired_heading(grid), 0.01 * grid, 0.0, 0.0]
                ),
                OK
            );
        },
        |i| i.get_real(&OUTPUTS).unwrap(),
    )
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
    let i = FMU.instantiate("switches");
    // The gear-lag freeze would (rightly) hold c while the rudder is stuck: switch it off.
    assert_eq!(i.set_real(&[vr::gear_lag_limit], &[0.0]), OK);
    i.initialize(0.0, None);
    // Compensator off: c stays 0 even with a large residual (a rudder stuck at 0).
    for n in 0..100 {
        assert_eq!(i.set_real(&[vr::psi_d], &[1f64.to_radians()]), OK);
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), OK);
    }
    assert_eq!(i.real(vr::c), 0.0);
    assert!(
        i.real(vr::d).abs() > 1f64.to_radians(),
        "the stuck rudder makes a residual"
    );
    // Switch C1 on: the first compensating sample is c = -k1 d (k1 = 0.05), so a rudder
    // behind the estimate (d < 0) raises the command and one ahead of it (d > 0) lowers it.
    assert_eq!(
        i.set_boolean(&[vr::compensator_on], &[1]),
        OK,
        "{}",
        i.last_error()
    );
    assert_eq!(i.do_step(10.0, 0.1), OK);
    let [c, d] = [i.real(vr::c), i.real(vr::d)];
    assert!(d.abs() > 0.1f64.to_radians(), "d = {d}");
    assert!((c + 0.05 * d).abs() < 1e-12, "c = {c}, d = {d}");
    // And off again: c returns to 0 at the next sample.
    assert_eq!(i.set_boolean(&[vr::compensator_on], &[0]), OK);
    assert_eq!(i.do_step(10.1, 0.1), OK);
    assert_eq!(i.real(vr::c), 0.0);
    assert_eq!(
        i.set_integer(&[vr::compensator], &[3]),
        ERROR,
        "only C1 and C2 exist"
    );
}

fmi2_harness::fuzz_tests!(subject(), 100_000, 2);
