//! Serde snapshots of a running controller, and typed errors for bad parameters.

mod common;

use anfis::{Anfis, TrainingData};
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use rcs::{
    AutopilotParams, CompensatorParams, ParameterError, RcsConfig, RcsController, RcsError,
    RcsInputs, ResidualScheme, Scenario,
};
use steering_gear::{SteeringGear, SteeringGearParams};

/// Drives the real gear and ship with `controller` for `samples` samples; returns the inputs
/// the controller saw, so that a copy can be fed the same ones.
struct Plant {
    gear: SteeringGear,
    ship: Mariner,
}

impl Plant {
    fn new() -> Self {
        Self {
            gear: SteeringGear::new(
                SteeringGearParams::default(),
                rcs::closed_loop::B6_FAULTS,
                0.0,
                0.0,
                0.0,
            )
            .unwrap(),
            ship: Mariner::new(
                HullParams::default(),
                RudderMode::Direct,
                InitialConditions::default(),
                DEFAULT_INTEGRATOR_STEP,
                0.0,
            )
            .unwrap(),
        }
    }

    fn inputs(&self) -> RcsInputs {
        RcsInputs {
            psi: self.ship.heading(),
            r: self.ship.yaw_rate(),
            delta_measured: self.gear.rudder_angle(),
            psi_d: 30.0_f64.to_radians(),
        }
    }

    fn step(&mut self, command: f64, ts: f64) {
        let rudder = self.gear.rudder_angle();
        self.gear.step(command, ts);
        self.ship.step(rudder, ts);
    }
}

#[test]
fn a_mid_run_snapshot_continues_bit_identically() {
    for scheme in [ResidualScheme::ReferenceModel, ResidualScheme::NoriegaWang] {
        let mut config = RcsConfig {
            scheme,
            ..RcsConfig::default()
        };
        config.compensator.on = true;
        let ts = config.ts;
        let mut controller = RcsController::new(config, common::identifier()).unwrap();
        let mut plant = Plant::new();
        // Past both fault instants, in the middle of the compensated transient.
        for _ in 0..900 {
            let out = controller.sample(plant.inputs());
            plant.step(out.delta_c, ts);
        }
        let json = serde_json::to_string(&controller).unwrap();
        let mut restored: RcsController = serde_json::from_str(&json).unwrap();
        assert_eq!(restored, controller);
        let mut cloned = controller.clone();
        for _ in 0..1500 {
            let inputs = plant.inputs();
            let out = controller.sample(inputs);
            let out_restored = restored.sample(inputs);
            let out_cloned = cloned.sample(inputs);
            // Bitwise, not approximately.
            assert_eq!(out.delta_c.to_bits(), out_restored.delta_c.to_bits());
            assert_eq!(out, out_restored);
            assert_eq!(out, out_cloned);
            plant.step(out.delta_c, ts);
        }
        assert_eq!(restored, controller);
    }
}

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

#[test]
fn bad_scenarios_are_typed_errors() {
    let fis = common::identifier();
    let scenario = Scenario {
        duration_s: -1.0,
        ..Scenario::a1_1()
    };
    let err = rcs::run(&scenario, &fis).unwrap_err();
    assert_eq!(err.parameter(), "duration_s");

    let scenario = Scenario {
        plant_substeps: 0,
        ..Scenario::a1_1()
    };
    assert_eq!(
        rcs::run(&scenario, &fis).unwrap_err().parameter(),
        "plant_substeps"
    );

    let mut scenario = Scenario::b6_1();
    scenario.faults.f1 = -0.3;
    let err = rcs::run(&scenario, &fis).unwrap_err();
    assert!(matches!(err, RcsError::Gear(_)), "{err}");
}
