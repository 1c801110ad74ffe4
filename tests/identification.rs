//! The ANFIS identification is reproducible from the checked-in files, and its errors are
//! bounded (paper Section 3).

use anfis::{Anfis, TrainOptions};
use cosim::timeseries::TimeSeries;
use ship_cosim::identification::{self, DEFAULT_SEED, SAMPLE_TIME, TRAINING_SAMPLES};
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn checked_in_fis() -> Anfis {
    let path = Path::new(ROOT).join("identification/steering_gear_anfis.json");
    Anfis::from_json(&std::fs::read_to_string(&path).expect("the trained FIS is checked in"))
        .expect("valid FIS")
}

#[test]
fn the_training_data_are_reproduced_by_the_generator() {
    let checked_in =
        TimeSeries::read(Path::new(ROOT).join("identification/training_data.csv")).unwrap();
    let fresh =
        identification::training_signals(DEFAULT_SEED, TRAINING_SAMPLES, SAMPLE_TIME).unwrap();
    assert_eq!(checked_in.rows.len(), 5921);
    assert_eq!(
        fresh, checked_in,
        "run `ship-cosim anfis data` and commit the result"
    );
}

#[test]
fn retraining_reproduces_the_checked_in_fis() {
    let (u, y) =
        identification::read_signals(&Path::new(ROOT).join("identification/training_data.csv"))
            .unwrap();
    let (_, result) =
        identification::train(&u, &y, &TrainOptions::default(), |_, _, _| {}).unwrap();
    let stored = checked_in_fis();
    let (fresh, stored_params) = (result.fis.premise_params(), stored.premise_params());
    for (a, b) in fresh
        .iter()
        .zip(&stored_params)
        .chain(result.fis.consequents().iter().zip(stored.consequents()))
    {
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1.0),
            "{a} != {b}: retrain with `ship-cosim anfis train`"
        );
    }
    assert_eq!(result.history.rmse.len(), 500);
    // The MATLAB .fis export is the same FIS.
    let fis_text =
        std::fs::read_to_string(Path::new(ROOT).join("identification/steering_gear_anfis.fis"))
            .unwrap();
    assert_eq!(fis_text, stored.to_fis_text("steering_gear_anfis").unwrap());
}

#[test]
fn one_step_and_free_run_errors_are_bounded() {
    let fis = checked_in_fis();
    let (u, y) =
        identification::read_signals(&Path::new(ROOT).join("identification/training_data.csv"))
            .unwrap();
    let (training, _, _) = identification::errors(&fis, &u, &y).unwrap();
    assert!(training.one_step_rmse < 0.02, "{training:?}");
    assert!(
        training.free_run_rmse < 1.0 && training.free_run_max < 5.0,
        "{training:?}"
    );
    let u_test = identification::sinusoid_test_input(3001, SAMPLE_TIME);
    let y_test = identification::simulate_gear(&u_test, SAMPLE_TIME).unwrap();
    let (test, _, _) = identification::errors(&fis, &u_test, &y_test).unwrap();
    assert!(test.one_step_rmse < 0.02, "{test:?}");
    assert!(
        test.free_run_rmse < 1.0 && test.free_run_max < 3.0,
        "{test:?}"
    );
}
