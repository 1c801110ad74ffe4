//! The command line on bad input and on failures mid-run: a clear message naming the file,
//! line, FMU or time, a non-zero exit, and the results so far kept.

mod common;

use common::{ROOT, packed_fmus_exist};
use std::path::{Path, PathBuf};
use std::process::Command;

fn ship_cosim(args: &[&str]) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("runs");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

#[test]
fn a_malformed_system_names_the_file_and_line() {
    let dir = scratch("malformed");
    let ssd = dir.join("SystemStructure.ssd");
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("experiments/a1-1/SystemStructure.ssd"))
            .unwrap();
    std::fs::write(
        &ssd,
        text.replace("startConnector=\"psi\"", "startConnector=\"heading\""),
    )
    .unwrap();
    let (ok, stderr) = ship_cosim(&["run", ssd.to_str().unwrap(), "--stop", "1"]);
    assert!(!ok);
    assert!(
        stderr.contains("SystemStructure.ssd")
            && stderr.contains("line")
            && stderr.contains("heading"),
        "{stderr}"
    );
    std::fs::write(&ssd, &text[..text.len() / 2]).unwrap();
    let (ok, stderr) = ship_cosim(&["run", ssd.to_str().unwrap(), "--stop", "1"]);
    assert!(!ok);
    assert!(stderr.contains("SystemStructure.ssd"), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_scenario_with_an_unknown_variable_names_it() {
    packed_fmus_exist();
    let dir = scratch("scenario");
    let scenario = dir.join("bad.json");
    std::fs::write(&scenario, r#"{"events": [{"time": 1, "model": "gear", "variable": "f9", "action": "override", "value": 0.5}]}"#).unwrap();
    let (ok, stderr) = ship_cosim(&[
        "run",
        "experiments/a1-1/SystemStructure.ssd",
        "--scenario",
        scenario.to_str().unwrap(),
        "--stop",
        "2",
        "--output",
        dir.join("out.csv").to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("bad.json") && stderr.contains("f9"),
        "{stderr}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_fmu_failing_mid_run_keeps_the_results_and_names_fmu_and_time() {
    packed_fmus_exist();
    let dir = scratch("midrun");
    let scenario = dir.join("scenario.json");
    // A rudder angle far outside the hull model's range: the Mariner FMU ends the run.
    std::fs::write(&scenario, r#"{"events": [{"time": 5.0, "model": "ship", "variable": "delta", "action": "override", "value": 50.0}]}"#).unwrap();
    let out = dir.join("out.csv");
    let (ok, stderr) = ship_cosim(&[
        "run",
        "experiments/a1-1/SystemStructure.ssd",
        "--scenario",
        scenario.to_str().unwrap(),
        "--stop",
        "60",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("\"ship\"") && stderr.contains("t = 5.1"),
        "{stderr}"
    );
    let rows = std::fs::read_to_string(&out).unwrap().lines().count();
    assert_eq!(rows, 1 + 51, "header and the points 0 to 5 s");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn inspect_shows_units_and_connections() {
    packed_fmus_exist();
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["inspect", "target/fmu/SteeringGear.fmu"])
        .current_dir(ROOT)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success());
    assert!(
        text.contains("delta_c") && text.contains("rad") && text.contains("deg/s"),
        "{text}"
    );
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["inspect", "experiments/b6-2/SystemStructure.ssd"])
        .current_dir(ROOT)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("rcs.delta_c -> gear.delta_c")
            && text.contains("Gauss-Seidel order: rcs, gear, ship"),
        "{text}"
    );
}

#[test]
fn a_stop_time_beyond_the_default_experiment_is_given_to_the_fmus() {
    packed_fmus_exist();
    let dir = scratch("stop");
    let out = dir.join("out.csv");
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args([
            "run",
            "experiments/a1-1/SystemStructure.ssd",
            "--stop",
            "400",
            "--variables",
            "ship.psi",
            "--output",
        ])
        .arg(&out)
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count(),
        1 + 4001
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    packed_fmus_exist();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args([
            "run",
            "experiments/a1-1/SystemStructure.ssd",
            "--stop",
            "20",
            "--timing",
            "--output",
        ])
        .arg(std::env::temp_dir().join(format!("cli-pipe-{}.csv", std::process::id())))
        .current_dir(ROOT)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Like `ship-cosim ... | head -0`: the reader is gone before anything is printed.
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(0), "{stderr}");
}

#[test]
fn a_studio_with_no_sessions_is_refused_before_it_serves() {
    let (ok, output) = ship_cosim(&[
        "studio",
        "experiments",
        "--port",
        "0",
        "--max-sessions",
        "0",
    ]);
    assert!(!ok, "{output}");
    assert!(output.contains("--max-sessions"), "{output}");
}
