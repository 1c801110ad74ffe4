//! The closed-loop behaviour of the reconfigurable controller holds when the three FMUs are
//! coupled by the master (the paper's runs, Gauss-Seidel, h = 0.1 s).

use ship_cosim::experiments::{self, CLOSED_LOOP_VARIABLES};
use std::path::Path;

fn run(id: &str) -> closed_loop::Metrics {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments")
        .join(id);
    assert!(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("target/fmu/RcsController.fmu")
            .exists(),
        "run `cargo xtask package` first"
    );
    let (series, failure) = experiments::run_system(
        &dir.join("SystemStructure.ssd"),
        Some(&dir.join("scenario.json")),
        0.1,
        None,
        &CLOSED_LOOP_VARIABLES,
        None,
    )
    .unwrap();
    assert!(failure.is_none(), "{failure:?}");
    assert_eq!(series.rows.len(), 3001);
    experiments::metrics(&series, 30.0).unwrap()
}

#[test]
fn the_paper_runs_through_the_fmus() {
    let (a1, b1, b2, b3) = (run("a1-1"), run("b6-1"), run("b6-2"), run("b6-3"));
    // A1-1: the autopilot targets.
    assert!(a1.overshoot_deg <= 0.5, "{a1:?}");
    assert!(a1.t90_s.is_some_and(|t| t <= 90.0), "{a1:?}");
    assert!(a1.steady_error_deg < 0.2, "{a1:?}");
    // B6-1: the faults make the command oscillate.
    assert!(
        b1.command_total_variation_deg > 3.0 * a1.command_total_variation_deg,
        "{b1:?}"
    );
    // B6-2, B6-3: each compensator at least halves the oscillation and brings the heading
    // IAE back towards the healthy run; C1 reacts more strongly than C2.
    for (name, b) in [("B6-2", &b2), ("B6-3", &b3)] {
        assert!(
            b.command_total_variation_deg <= 0.5 * b1.command_total_variation_deg,
            "{name}: {b:?}"
        );
        let (gap, faulty_gap) = (
            b.heading_iae_deg_s - a1.heading_iae_deg_s,
            b1.heading_iae_deg_s - a1.heading_iae_deg_s,
        );
        assert!(
            gap.abs() < 0.25 * faulty_gap,
            "{name}: IAE {} against {} healthy",
            b.heading_iae_deg_s,
            a1.heading_iae_deg_s
        );
    }
    assert!(
        b2.max_abs_c_deg > b3.max_abs_c_deg && b2.rms_c_deg > b3.rms_c_deg,
        "{b2:?} {b3:?}"
    );
}

/// The rows of a 300 s run of `system` (a folder under experiments/) with `scenario`.
fn rows_of(system: &str, scenario: &str) -> Vec<Vec<f64>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let (series, failure) = experiments::run_system(
        &root.join(system).join("SystemStructure.ssd"),
        Some(&root.join(scenario)),
        0.1,
        None,
        &CLOSED_LOOP_VARIABLES,
        Some(300.0),
    )
    .unwrap();
    assert!(failure.is_none(), "{failure:?}");
    series.rows
}

#[test]
fn a_compensator_switched_on_by_a_scenario_at_the_start_is_that_of_the_system() {
    // B6-2 binds compensator_on (a Boolean of value reference 0) and compensator (an Integer
    // of value reference 0) in its SSD; the sea scenario b6-c1 sets them by events at t = 0 on
    // the B6-1 system, whose Real input psi also has value reference 0 and is connected. The
    // events must reach the two parameters, not the connected input, and from the first
    // sample on: the runs agree bit for bit.
    let bound = rows_of("b6-2", "b6-2/scenario.json");
    let evented = rows_of("b6-1", "sea-scenarios/b6-c1.json");
    assert_eq!(bound.len(), evented.len());
    for (a, b) in bound.iter().zip(&evented) {
        let bits = |row: &[f64]| row.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b), "at t = {}", a[0]);
    }
}

#[test]
fn the_runs_at_sea_go_through_and_keep_the_course() {
    use ship_cosim::experiments::sea::{self, SEA_VARIABLES, SeaRun};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let runs = SeaRun::all();
    assert_eq!(runs.len(), 24);
    for run in &runs {
        let (series, failure) = experiments::run_system(
            &run.system_path(&root),
            Some(&run.scenario_path(&root)),
            0.1,
            None,
            &SEA_VARIABLES,
            None,
        )
        .unwrap();
        let id = run.id();
        assert!(failure.is_none(), "{id}: {failure:?}");
        assert_eq!(series.rows.len(), 18001, "{id}: 1800 s");
        let m = sea::sea_metrics(&series).unwrap();
        // The controller steers on the measured heading, the true one plus the wave yaw.
        let column = |name: &str| series.require(name, &id).unwrap();
        let (psi, psi_m, wave) = (
            column("ship.psi"),
            column("sensors.psi_m"),
            column("sea.psi_wave"),
        );
        let inconsistent = (0..psi.len()).map(|k| (psi_m[k] - psi[k] - wave[k]).abs());
        assert!(inconsistent.fold(0.0, f64::max) < 1e-15, "{id}");
        // The rate gyro sees the wave yaw rate too.
        let (r, r_m, wave_rate) = (
            column("ship.r"),
            column("sensors.r_m"),
            column("sea.r_wave"),
        );
        let inconsistent = (0..r.len()).map(|k| (r_m[k] - r[k] - wave_rate[k]).abs());
        assert!(inconsistent.fold(0.0, f64::max) < 1e-15, "{id}");
        assert!(
            wave_rate.iter().any(|w| w.abs() > 1e-3),
            "{id}: no wave yaw rate"
        );
        assert!(wave.iter().any(|w| w.abs() > 1e-3), "{id}: no wave yaw");
        if run.configuration.compensator == "off" {
            assert_eq!(m.max_abs_c_deg, 0.0, "{id}");
        } else {
            assert!(m.max_abs_c_deg > 0.0, "{id}");
        }
        if run.system.course_change_deg == 0.0 && run.configuration.scenario == "healthy" {
            // The healthy ship holds its course in every sea state, if loosely: without a wave
            // filter the rate gyro's wave yaw rate drives the rudder (B7-3 measures the filter).
            assert!(m.rms_heading_error_deg < 1.2, "{id}: {m:?}");
            assert!(m.settled_max_abs_heading_error_deg < 3.0, "{id}: {m:?}");
        }
    }
}

/// The B7 runs: what the issue asks of each, measured.
#[test]
fn the_b7_runs_measure_what_the_residual_and_the_wave_filter_do() {
    use ship_cosim::experiments::b7::{B7_RUNS, B7Metrics, b7_metrics};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let mut results = std::collections::HashMap::new();
    for run in &B7_RUNS {
        let (series, failure) = experiments::run_system(
            &run.system_path(&root),
            Some(&run.scenario_path(&root)),
            0.1,
            None,
            &run.variables(),
            None,
        )
        .unwrap();
        assert!(failure.is_none(), "{}: {failure:?}", run.id);
        let metrics = b7_metrics(run, &series).unwrap();
        results.insert(run.id, (series, metrics));
    }
    let calm = |id: &str| match &results[id].1 {
        B7Metrics::Calm(m) => *m,
        B7Metrics::Sea(_) => panic!("{id} is scored at sea"),
    };
    let sea = |id: &str| match &results[id].1 {
        B7Metrics::Sea(m) => m.clone(),
        B7Metrics::Calm(_) => panic!("{id} is scored in calm water"),
    };
    // B7-1 under Noriega and Wang's residual with the paper's C1: the bias and the rudder
    // offset leave the same residual and the same compensation; only the sensor's error (which
    // the residual cannot see) tells them apart.
    let (bias, offset) = (calm("b7-1-nw-bias-c1"), calm("b7-1-nw-offset-c1"));
    assert!(
        (bias.late_mean_c_deg - offset.late_mean_c_deg).abs() < 0.3,
        "{bias:?} {offset:?}"
    );
    assert!(bias.late_mean_c_deg < -2.5, "{bias:?}");
    assert!((bias.late_mean_d_deg - offset.late_mean_d_deg).abs() < 0.1);
    assert!(
        (bias.late_rudder_sensor_error_deg - 3.0).abs() < 1e-9,
        "{bias:?}"
    );
    assert!(
        offset.late_rudder_sensor_error_deg.abs() < 1e-12,
        "{offset:?}"
    );
    // Without a compensator both residuals stand at about +3 deg.
    for id in ["b7-1-nw-bias", "b7-1-nw-offset"] {
        assert!((calm(id).late_mean_d_deg - 3.0).abs() < 0.2, "{id}");
    }
    // The rudder sensor check tells them apart: it blocks C1 on the bias (c leaks back to 0)
    // and leaves the compensation of the real offset.
    let (bias, offset) = (
        calm("b7-1-nw-bias-c1-check"),
        calm("b7-1-nw-offset-c1-check"),
    );
    assert!(bias.late_mean_c_deg.abs() < 0.05, "{bias:?}");
    assert!(offset.late_mean_c_deg < -2.0, "{offset:?}");
    // The paper's plain C1 on the reference-model residual winds up to its bound for a sensor
    // bias: it "compensates" a healthy gear.
    assert!((calm("b7-1-bias-c1-plain").late_mean_c_deg + 10.0).abs() < 1e-9);
    // B7-2: a frozen gyrocompass in the middle of the turn sends the ship round in circles;
    // the reference turn ends on its course.
    assert!((calm("b7-2-turn").final_heading_deg - 30.0).abs() < 0.1);
    let frozen = calm("b7-2-freeze");
    assert!(frozen.final_heading_deg > 180.0, "{frozen:?}");
    assert!(frozen.late_mean_yaw_rate_deg_s > 0.3, "{frozen:?}");
    // B7-3: each wave filter halves the rudder rate at least, and the heading is no worse.
    let off = sea("b7-3-off");
    for id in ["b7-3-passive", "b7-3-kalman"] {
        let m = sea(id);
        assert!(
            m.rms_rudder_rate_deg_s < 0.5 * off.rms_rudder_rate_deg_s,
            "{id}: {m:?}"
        );
        assert!(
            m.rms_heading_error_deg < 1.25 * off.rms_heading_error_deg,
            "{id}: {m:?}"
        );
    }
    // B7-4: at sea with a wave filter the B6 faults leave no limit cycle; without one they do.
    assert!(sea("b7-4-off").settled_rms_heading_error_deg > 3.0);
    for id in [
        "b7-4-passive",
        "b7-4-kalman",
        "b7-4-turn-passive",
        "b7-4-turn-kalman",
    ] {
        assert!(sea(id).settled_rms_heading_error_deg < 0.5, "{id}");
    }
    // ...while C1 false-alarms to its bound on a healthy gear at sea, filter or not.
    for id in ["b7-4-passive-healthy-c1", "b7-4-kalman-healthy-c1"] {
        assert!((sea(id).max_abs_c_deg - 10.0).abs() < 1e-9, "{id}");
    }
    // A scenario that sets wave_filter "off" (by its item name) changes no bit of the sea run.
    let (off_series, _) = &results["b7-3-off"];
    let off_run = B7_RUNS.iter().find(|r| r.id == "b7-3-off").unwrap();
    let (healthy, _) = experiments::run_system(
        &root.join("sea-ss5").join("SystemStructure.ssd"),
        Some(&root.join("sea-scenarios").join("healthy.json")),
        0.1,
        None,
        &off_run.variables(),
        None,
    )
    .unwrap();
    let bits = |rows: &[Vec<f64>]| -> Vec<Vec<u64>> {
        rows.iter()
            .map(|row| row.iter().map(|x| x.to_bits()).collect())
            .collect()
    };
    assert_eq!(bits(&off_series.rows), bits(&healthy.rows));
    // The calm system with the Sensors FMU at its defaults is the paper's loop bit for bit:
    // the B6 course change in b7-calm equals B6-1 over its 300 s.
    let (b6, _) = experiments::run_system(
        &root.join("b6-1").join("SystemStructure.ssd"),
        Some(&root.join("b6-1").join("scenario.json")),
        0.1,
        None,
        &["ship.psi", "gear.delta", "rcs.delta_c", "rcs.u"],
        None,
    )
    .unwrap();
    let (sensed, _) = &results["b7-4-calm-off"];
    for name in ["ship.psi", "gear.delta", "rcs.delta_c", "rcs.u"] {
        let (a, b) = (b6.column(name).unwrap(), sensed.column(name).unwrap());
        assert_eq!(a.len(), 3001);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b[..3001]), "{name}");
    }
}
