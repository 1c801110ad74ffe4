//! The master on an FMU it did not build: the C fixture Conditioner (tests/foreign-fmu, packed
//! by `cargo xtask package` as target/fixtures/Conditioner.fmu), which declares every variable
//! type, an Enumeration among them, and annotations our own FMUs never write; coupled to our
//! SteeringGear in tests/data/ssp/foreign. (tests/python/test_foreign_master.py checks the same
//! run against fmpy.)

mod common;

use common::{ROOT, packed_fmus_exist, scratch};
use cosim::Simulation;
use std::path::{Path, PathBuf};
use std::process::Command;

fn system() -> PathBuf {
    Path::new(ROOT).join("tests/data/ssp/foreign/SystemStructure.ssd")
}

fn fixture_exists() {
    packed_fmus_exist();
    assert!(
        Path::new(ROOT)
            .join("target/fixtures/Conditioner.fmu")
            .exists(),
        "run `cargo xtask package` first (it packs the fixture)"
    );
}

#[test]
fn enumerations_are_bound_and_switched_by_item_name() {
    fixture_exists();
    let mut simulation = Simulation::load(system())
        .unwrap()
        .scenario(system().with_file_name("scenario.json"))
        .unwrap()
        .record(&[
            "conditioner.response",
            "conditioner.mode",
            "conditioner.level",
            "conditioner.steps",
            "conditioner.y",
        ])
        .unwrap();
    let run = simulation.run(&mut []).unwrap();
    assert!(run.failure.is_none(), "{:?}", run.failure);
    assert_eq!(run.fired.len(), 4, "{:?}", run.fired);
    let rows = &run.recording.rows;
    assert_eq!(rows.len(), 1001);
    for row in rows {
        let (t, response, mode, level, steps) = (row[0], row[1], row[2], row[3], row[4]);
        // The SSV bound `response` as <ssv:Enumeration value="lag"/>: item 1.
        assert_eq!(response, 1.0, "t = {t}");
        let expected_mode = match t {
            t if t > 80.0 + 1e-9 => 1.0,
            t if t > 60.0 + 1e-9 => 3.0,
            t if t > 30.0 + 1e-9 => 2.0,
            _ => 1.0,
        };
        assert_eq!(mode, expected_mode, "t = {t}");
        assert!([-1.0, 0.0, 1.0].contains(&level), "t = {t}: level {level}");
        assert_eq!(steps, (t * 10.0).round(), "t = {t}");
    }
    let level_at = |t: f64| rows[(t * 10.0).round() as usize][3];
    assert_eq!(
        level_at(29.0),
        1.0,
        "the lag follows the 10 deg rudder above 0.1 rad"
    );
    assert_eq!(level_at(59.0), -1.0, "inverted");
}

#[test]
fn a_scenario_naming_no_item_is_refused_with_its_position() {
    fixture_exists();
    let dir = scratch("foreign", "bad-item");
    let scenario = dir.join("scenario.json");
    std::fs::write(
        &scenario,
        "{ \"events\": [\n  { \"time\": 1, \"model\": \"conditioner\", \"variable\": \"mode\",\n    \"action\": \"override\", \"value\": \"reverse\" } ] }\n",
    )
    .unwrap();
    let error = Simulation::load(system())
        .unwrap()
        .scenario(&scenario)
        .err()
        .expect("the scenario is refused");
    let message = error.to_string();
    assert!(
        message.contains("scenario.json, line 2, column 3"),
        "{message}"
    );
    assert!(
        message.contains("\"reverse\" is not an item of the enumeration (its items are pass = 1, invert = 2, hold = 3)"),
        "{message}"
    );
}

#[test]
fn inspect_shows_the_enumerations_of_a_foreign_fmu() {
    fixture_exists();
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["inspect", "target/fixtures/Conditioner.fmu"])
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(
        text.contains("enumeration Mode: pass = 1, invert = 2, hold = 3"),
        "{text}"
    );
    assert!(text.contains("Enumeration (Response)"), "{text}");
    assert!(text.contains("313.15 K (40 degC)"), "{text}");
}
