//! The master's FMU layer loads the packed FMUs with the `fmi` crate and drives them.

use cosim::slave::{LoadedFmu, SlaveError, Value};
use std::path::Path;

fn packed(name: &str) -> std::path::PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/fmu")
        .join(format!("{name}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask package` first",
        path.display()
    );
    path
}

#[test]
fn the_steering_gear_fmu_runs_through_the_fmi_crate() {
    let fmu = LoadedFmu::load(&packed("SteeringGear")).unwrap();
    let mut slave = fmu.instantiate("gear").unwrap();
    let command = slave.variable("delta_c").unwrap().clone();
    let rudder = slave.variable("delta").unwrap().clone();
    slave.setup_experiment(0.0, None).unwrap();
    slave.enter_initialization_mode().unwrap();
    slave.exit_initialization_mode().unwrap();
    slave
        .set(&command, &Value::Real(10f64.to_radians()))
        .unwrap();
    for _ in 0..100 {
        slave.do_step(0.1).unwrap();
    }
    let Value::Real(delta) = slave.get(&rudder).unwrap() else {
        panic!("a Real")
    };
    assert!(
        (delta.to_degrees() - 10.0).abs() < 0.2,
        "{}",
        delta.to_degrees()
    );
}

#[test]
fn errors_name_the_fmu_the_call_and_the_variable() {
    let fmu = LoadedFmu::load(&packed("SteeringGear")).unwrap();
    let mut slave = fmu.instantiate("gear").unwrap();
    assert!(matches!(
        slave.variable("nope"),
        Err(SlaveError::UnknownVariable { .. })
    ));
    let db = slave.variable("DB").unwrap().clone();
    let error = slave.set(&db, &Value::Integer(1)).unwrap_err().to_string();
    assert!(
        error.contains("\"gear\"") && error.contains("DB"),
        "{error}"
    );
    slave.setup_experiment(0.0, None).unwrap();
    let error = slave.do_step(0.1).unwrap_err().to_string();
    assert!(
        error.contains("fmi2DoStep") && error.contains("t = 0"),
        "{error}"
    );
    let missing = LoadedFmu::load(Path::new("no/such.fmu"))
        .err()
        .unwrap()
        .to_string();
    assert!(missing.contains("no/such.fmu"), "{missing}");
}
