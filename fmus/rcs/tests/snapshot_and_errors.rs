//! Typed errors for bad parameters, and snapshots with a broken identifier (the snapshot of a
//! controller running in the closed loop is tested in the closed-loop crate).

mod common;

use anfis::{Anfis, TrainingData};
use rcs::{AutopilotParams, CompensatorParams, ParameterError, RcsConfig, RcsController, RcsError};

#[test]
fn a_snapshot_with_a_broken_identifier_is_rejected() {
    let controller = RcsController::new(RcsConfig::default(), common::identifier()).unwrap();
    let mut value: serde_json::Value = serde_json::to_value(&controller).unwrap();
    value["fis"] = serde_json::Value::String("{\"format\": \"something else\"}".into());
    assert!(serde_json::from_value::<RcsController>(value).is_err());
}

#[test]
fn bad_autopilot_parameters_name_the_field() {
    let cases: [(AutopilotParams, &str); 6] = [
        (
            AutopilotParams {
                error_scale_deg: 0.0,
                ..AutopilotParams::default()
            },
            "error_scale_deg",
        ),
        (
            AutopilotParams {
                yaw_rate_scale_deg_s: f64::NAN,
                ..AutopilotParams::default()
            },
            "yaw_rate_scale_deg_s",
        ),
        (
            AutopilotParams {
                output_levels: [0.5, 0.4, 1.0],
                ..AutopilotParams::default()
            },
            "output_levels",
        ),
        (
            AutopilotParams {
                integral_gain_per_s: -0.1,
                ..AutopilotParams::default()
            },
            "integral_gain_per_s",
        ),
        (
            AutopilotParams {
                hard_over_deg: 120.0,
                ..AutopilotParams::default()
            },
            "hard_over_deg",
        ),
        (
            AutopilotParams {
                integral_band_deg: f64::INFINITY,
                ..AutopilotParams::default()
            },
            "integral_band_deg",
        ),
    ];
    for (params, field) in cases {
        let err = params.validate().unwrap_err();
        assert_eq!(err.parameter(), field, "{err}");
        let config = RcsConfig {
            autopilot: params,
            ..RcsConfig::default()
        };
        let err = RcsController::new(config, common::identifier()).unwrap_err();
        assert_eq!(err.parameter(), field, "{err}");
    }
    assert!(matches!(
        AutopilotParams {
            error_scale_deg: -1.0,
            ..AutopilotParams::default()
        }
        .validate(),
        Err(RcsError::Parameter(ParameterError::NotPositive {
            name: "error_scale_deg",
            ..
        }))
    ));
}

#[test]
fn bad_compensator_and_controller_settings_are_typed_errors() {
    let mut controller = RcsController::new(RcsConfig::default(), common::identifier()).unwrap();
    let bad = CompensatorParams {
        gain_c2: -1.0,
        ..CompensatorParams::default()
    };
    let err = controller.set_compensator(bad).unwrap_err();
    assert!(
        matches!(
            err,
            RcsError::Parameter(ParameterError::Negative {
                name: "gain_c2",
                ..
            })
        ),
        "{err}"
    );
    // The old settings are kept.
    assert_eq!(
        controller.config().compensator,
        CompensatorParams::default()
    );

    for (params, field) in [
        (
            CompensatorParams {
                bound_deg: 0.0,
                ..CompensatorParams::default()
            },
            "bound_deg",
        ),
        (
            CompensatorParams {
                gear_lag_limit_deg: Some(-2.0),
                ..CompensatorParams::default()
            },
            "gear_lag_limit_deg",
        ),
        (
            CompensatorParams {
                rate_limit_deg_s: Some(f64::NAN),
                ..CompensatorParams::default()
            },
            "rate_limit_deg_s",
        ),
    ] {
        assert_eq!(params.validate().unwrap_err().parameter(), field);
    }

    let config = RcsConfig {
        ts: 0.0,
        ..RcsConfig::default()
    };
    let err = RcsController::new(config, common::identifier()).unwrap_err();
    assert!(
        matches!(
            err,
            RcsError::Parameter(ParameterError::NotPositive { name: "ts", .. })
        ),
        "{err}"
    );
}

#[test]
fn a_fis_that_is_not_the_identifier_is_refused() {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..5 {
        for j in 0..5 {
            x.extend([f64::from(i), f64::from(j)]);
            y.push(f64::from(i + j));
        }
    }
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let two_inputs = Anfis::grid_init(&data, 2).unwrap();
    let err = RcsController::new(RcsConfig::default(), two_inputs).unwrap_err();
    assert!(matches!(err, RcsError::Identifier(_)), "{err}");
    assert_eq!(err.parameter(), "fis");
}
