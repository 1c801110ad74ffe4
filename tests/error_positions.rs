//! A user error in a system structure or a scenario names its file, line and column through
//! every front end: the library's builder, `ship-cosim run` and `ship-cosim sweep`.

mod common;

use common::{ROOT, packed_fmus_exist, scratch};
use cosim::Simulation;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A1-1's system with a connection to a connector the gear does not have, on line `line`.
fn broken_system(dir: &Path) -> (PathBuf, usize) {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("experiments/a1-1/SystemStructure.ssd"))
            .unwrap()
            .replace("../../target/fmu/", &format!("{ROOT}/target/fmu/"))
            .replace(
                r#"endElement="gear" endConnector="delta_c""#,
                r#"endElement="gear" endConnector="delta_cmd""#,
            );
    let line = 1 + text
        .lines()
        .position(|l| l.contains("delta_cmd"))
        .expect("the edit took");
    let path = dir.join("SystemStructure.ssd");
    std::fs::write(&path, text).unwrap();
    (path, line)
}

fn ship_cosim(args: &[&str]) -> (Option<i32>, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .unwrap();
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn an_ssp_error_names_file_line_and_column_everywhere() {
    packed_fmus_exist();
    let dir = scratch("positions", "ssp");
    let (ssd, line) = broken_system(&dir);
    let at = format!("{}, line {line}, column 7", ssd.display());

    let error = Simulation::load(&ssd).err().expect("refused").to_string();
    assert!(error.contains(&at), "library: {error}");
    assert!(error.contains("delta_cmd"), "library: {error}");

    let (code, stderr) = ship_cosim(&["run", ssd.to_str().unwrap(), "--stop", "1"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains(&at), "run: {stderr}");

    let sweep = dir.join("grid.yaml");
    std::fs::write(
        &sweep,
        "system: SystemStructure.ssd\nstop: 10\naxes:\n  - {name: f1, parameter: gear.f1, values: [0.5]}\n",
    )
    .unwrap();
    let (code, stderr) = ship_cosim(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains(&at), "sweep: {stderr}");
    assert!(stderr.contains("grid.yaml"), "sweep: {stderr}");
}

#[test]
fn an_unknown_scenario_variable_names_file_line_and_column() {
    packed_fmus_exist();
    let dir = scratch("positions", "scenario");
    let scenario = dir.join("scenario.json");
    std::fs::write(
        &scenario,
        "{\n  \"events\": [\n    { \"time\": 5, \"model\": \"gear\", \"variable\": \"f7\",\n      \"action\": \"override\", \"value\": 0.5 } ]\n}\n",
    )
    .unwrap();
    let system = Path::new(ROOT).join("experiments/a1-1/SystemStructure.ssd");
    let (code, stderr) = ship_cosim(&[
        "run",
        system.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--stop",
        "1",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    let at = format!("{}, line 3, column 5", scenario.display());
    assert!(stderr.contains(&at), "{stderr}");
    assert!(stderr.contains("gear.f7"), "{stderr}");
}
