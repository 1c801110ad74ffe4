//! Serde snapshots of a controller running in the closed loop, and typed errors for bad runs.

mod common;

use closed_loop::{B6_FAULTS, ClosedLoopError, LoopScenario};
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use rcs::{RcsConfig, RcsController, RcsInputs, ResidualScheme};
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
            gear: SteeringGear::new(SteeringGearParams::default(), B6_FAULTS, 0.0, 0.0, 0.0)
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
fn bad_scenarios_are_typed_errors() {
    let fis = common::identifier();
    let scenario = LoopScenario {
        duration_s: -1.0,
        ..LoopScenario::a1_1()
    };
    let err = closed_loop::run(&scenario, &fis).unwrap_err();
    assert_eq!(err.parameter(), "duration_s");
    assert_eq!(err.to_string(), "`duration_s` must be > 0, got -1");

    let scenario = LoopScenario {
        plant_substeps: 0,
        ..LoopScenario::a1_1()
    };
    assert_eq!(
        closed_loop::run(&scenario, &fis).unwrap_err().parameter(),
        "plant_substeps"
    );

    let mut scenario = LoopScenario::b6_1();
    scenario.faults.f1 = -0.3;
    let err = closed_loop::run(&scenario, &fis).unwrap_err();
    assert!(matches!(err, ClosedLoopError::Gear(_)), "{err}");
    assert_eq!(err.parameter(), "steering_gear");
    assert_eq!(
        err.to_string(),
        "steering gear: `f1` must be >= 0, got -0.3"
    );

    // The controller's own errors keep its field names.
    let mut scenario = LoopScenario::b6_3();
    scenario.config.compensator.gain_c2 = f64::NAN;
    let err = closed_loop::run(&scenario, &fis).unwrap_err();
    assert!(matches!(err, ClosedLoopError::Controller(_)), "{err}");
    assert_eq!(err.parameter(), "gain_c2");
    assert_eq!(err.to_string(), "`gain_c2` must be finite, got NaN");
}
