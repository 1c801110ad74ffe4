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

/// A fresh, initialised-ready instance with one wave filter setting changed.
fn refused_setting(vr: u32, value: f64, name: &str) {
    let i = FMU.instantiate("bad");
    assert_eq!(i.set_real(&[vr], &[value]), ERROR, "{name} = {value}");
    assert!(
        i.last_error().contains(name),
        "{name} = {value}: {}",
        i.last_error()
    );
}

#[test]
fn bad_wave_filter_parameters_are_errors_naming_them() {
    let cases: [(u32, f64, &str); 14] = [
        (vr::wave_frequency, 0.0, "wave_frequency"),
        (vr::wave_frequency, -0.5, "wave_frequency"),
        (vr::wave_frequency, f64::NAN, "wave_frequency"),
        (vr::wave_damping, f64::NAN, "wave_damping"),
        (vr::nomoto_gain, -0.05, "nomoto_gain"),
        (vr::nomoto_time_constant, 0.0, "nomoto_time_constant"),
        (vr::notch_damping, f64::INFINITY, "notch_damping"),
        (vr::cutoff_ratio, 0.9, "cutoff_ratio"),
        (vr::observer_bandwidth, f64::NAN, "observer_bandwidth"),
        (vr::q_wave, -1.0, "q_wave"),
        (vr::q_yaw, f64::INFINITY, "q_yaw"),
        (vr::q_bias, f64::NAN, "q_bias"),
        (vr::r_heading, 0.0, "r_heading"),
        (vr::r_heading, -1e-6, "r_heading"),
    ];
    for (vr, value, name) in cases {
        refused_setting(vr, value, name);
    }
    let i = FMU.instantiate("kind");
    assert_eq!(i.set_integer(&[vr::wave_filter], &[4]), ERROR);
    assert!(i.last_error().contains("wave_filter"), "{}", i.last_error());
    // Settings that are each in range but wrong together are refused at the end of
    // initialisation, naming the one to change.
    for (vr, value, name) in [
        (vr::notch_damping, 0.05, "notch_damping"),
        (vr::observer_bandwidth, 0.001, "observer_bandwidth"),
    ] {
        let i = FMU.instantiate("together");
        assert_eq!(i.set_real(&[vr], &[value]), OK, "{}", i.last_error());
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), ERROR, "{name}");
        assert!(i.last_error().contains(name), "{}", i.last_error());
    }
    // While running, a tunable setting is checked at once.
    let i = FMU.instantiate("running");
    i.initialize(0.0, None);
    assert_eq!(i.set_real(&[vr::wave_frequency], &[-1.0]), ERROR);
    assert!(
        i.last_error().contains("wave_frequency"),
        "{}",
        i.last_error()
    );
}

/// The measured heading of a slow turn with 1 deg of wave yaw at the filter's frequency.
fn wavy_heading(t: f64) -> f64 {
    0.001 * t + 1f64.to_radians() * (0.88 * t).sin()
}

#[test]
fn the_wave_filter_switches_during_a_run() {
    let i = FMU.instantiate("switch");
    i.initialize(0.0, None);
    let mut t = 0.0;
    let mut step = |i: &fmi2_harness::Instance<'_>| {
        let psi = wavy_heading(t);
        assert_eq!(
            i.set_real(&[vr::psi, vr::r, vr::delta], &[psi, 0.001, 0.0]),
            OK
        );
        assert_eq!(i.do_step(t, 0.1), OK, "{}", i.last_error());
        t += 0.1;
        let out = i
            .get_real(&[vr::psi_lf, vr::r_lf, vr::psi_wave_hat, vr::u])
            .unwrap();
        (psi, out)
    };
    let command_variation = |rows: &[(f64, Vec<f64>)]| -> f64 {
        rows.windows(2).map(|w| (w[1].1[3] - w[0].1[3]).abs()).sum()
    };
    // Off: FC1 steers on the measurements, exactly.
    let off: Vec<_> = (0..600).map(|_| step(&i)).collect();
    for (psi, out) in &off {
        assert_eq!((out[0], out[1], out[2]), (*psi, 0.001, 0.0));
    }
    // Passive from t = 60 s: it starts on the measurement, then takes the wave out.
    assert_eq!(
        i.set_integer(&[vr::wave_filter], &[2]),
        OK,
        "{}",
        i.last_error()
    );
    assert_eq!(i.get_integer(&[vr::wave_filter]).unwrap(), vec![2]);
    let passive: Vec<_> = (0..2400).map(|_| step(&i)).collect();
    assert_eq!(
        passive[0].1[0], passive[0].0,
        "aligned with the measurement"
    );
    assert_eq!(passive[0].1[1], 0.0, "started as on a steady course");
    // The filter started as on a steady course and learns the turn through its bias; once it
    // has, psi_lf follows the slow turn, 0.001 t, with under a tenth of the wave's 1 deg left.
    let settled = &passive[1800..];
    let wave_left = settled
        .iter()
        .enumerate()
        .map(|(k, (_, out))| (out[0] - 0.001 * (240.0 + 0.1 * k as f64)).abs())
        .fold(0.0, f64::max);
    assert!(
        wave_left < 0.1f64.to_radians(),
        "{}",
        wave_left.to_degrees()
    );
    assert!(
        settled
            .iter()
            .any(|(_, out)| out[2].abs() > 0.5f64.to_radians()),
        "the wave yaw is estimated"
    );
    assert!(
        command_variation(settled) < 0.5 * command_variation(&off),
        "passive {} against off {}",
        command_variation(settled),
        command_variation(&off)
    );
    // Kalman: starts again on the measurement.
    assert_eq!(
        i.set_integer(&[vr::wave_filter], &[3]),
        OK,
        "{}",
        i.last_error()
    );
    let kalman: Vec<_> = (0..1200).map(|_| step(&i)).collect();
    assert_eq!(kalman[0].1[0], kalman[0].0, "aligned with the measurement");
    assert!(command_variation(&kalman[600..]) < 0.5 * command_variation(&off));
    // A new wave frequency while running keeps the state: no jump back to the measurement.
    assert_eq!(
        i.set_real(&[vr::wave_frequency], &[0.8]),
        OK,
        "{}",
        i.last_error()
    );
    let (psi, out) = step(&i);
    assert_ne!(out[0], psi);
    assert!((out[0] - kalman.last().unwrap().1[0]).abs() < 0.01f64.to_radians());
    // And off again: the measurements, exactly.
    assert_eq!(i.set_integer(&[vr::wave_filter], &[1]), OK);
    let (psi, out) = step(&i);
    assert_eq!((out[0], out[1], out[2]), (psi, 0.001, 0.0));
}

fmi2_harness::fuzz_tests!(subject(), 100_000, 2);
