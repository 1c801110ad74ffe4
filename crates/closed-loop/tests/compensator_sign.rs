//! The sign and timing of the residual and the compensation in the closed loop.

mod common;

use closed_loop::{Compensation, LoopScenario};
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use rcs::{ActuatorModel, CompensatorKind, RcsConfig, RcsController, RcsInputs};

fn compensated_config(kind: CompensatorKind) -> RcsConfig {
    let mut config = RcsConfig::default();
    config.compensator.on = true;
    config.compensator.selector = kind;
    config
}

/// The real actuator *is* the healthy model (the ANFIS itself): with the reference-model
/// scheme the two loops are then the same computation, so the residual and `c` must vanish. An off-by-one sample between the measured rudder and the estimate,
/// a wrong sign of `d`, or a reference ship that starts elsewhere would all show here.
#[test]
fn with_a_perfect_model_the_residual_and_c_vanish() {
    let fis = common::identifier();
    for kind in [CompensatorKind::C1, CompensatorKind::C2] {
        let config = compensated_config(kind);
        let hard_over = config.autopilot.hard_over_deg;
        let mut controller = RcsController::new(config, fis.clone()).unwrap();
        let mut actuator = ActuatorModel::at_rest(0.0);
        let mut ship = Mariner::new(
            HullParams::default(),
            RudderMode::Direct,
            InitialConditions::default(),
            DEFAULT_INTEGRATOR_STEP,
            0.0,
        )
        .unwrap();
        let mut largest_move = 0.0_f64;
        let (mut max_d, mut max_c) = (0.0_f64, 0.0_f64);
        for _ in 0..3000 {
            let rudder_deg = actuator.estimate_deg(&fis, hard_over);
            let out = controller.sample(RcsInputs {
                psi: ship.heading(),
                r: ship.yaw_rate(),
                delta_measured: rudder_deg.to_radians(),
                psi_d: 30.0_f64.to_radians(),
            });
            max_d = max_d.max(out.d.abs().to_degrees());
            max_c = max_c.max(out.c.abs().to_degrees());
            actuator.advance(rudder_deg, out.delta_c.to_degrees());
            ship.step(rudder_deg.to_radians(), controller.config().ts);
            largest_move = largest_move.max(rudder_deg.abs());
        }
        eprintln!("{kind:?}: max |d| {max_d} deg, max |c| {max_c} deg");
        // Not exactly zero: the controller aligns its identifier at rest at the first measured
        // rudder angle, F(0, 0, 0, 0) = -1.2e-4 deg, while the plant model starts from zeros.
        // A sample of misalignment would give tenths of a degree during the manoeuvre.
        assert!(max_d < 1e-3, "{kind:?}: max |d| = {max_d} deg");
        assert!(max_c < 1e-3, "{kind:?}: max |c| = {max_c} deg");
        // The loop really manoeuvred.
        assert!(largest_move > 20.0);
        assert!((ship.heading().to_degrees() - 30.0).abs() < 0.5);
    }
}

/// With the real healthy gear the residual is the identification error (the smooth ANFIS
/// cannot reproduce the relay's dead band and is a little fast in the 35 deg step), so `c` is
/// not zero, but it stays small and leaves the autopilot's performance intact.
#[test]
fn with_the_healthy_gear_c_stays_small() {
    for compensation in [Compensation::C1, Compensation::C2] {
        let scenario = LoopScenario::a1_1().with_compensation(compensation);
        let m = common::run(&scenario).metrics;
        eprintln!("{compensation:?} healthy: {m:?}");
        assert!(m.max_abs_c_deg < 2.5, "{compensation:?}: {m:?}");
        assert!(m.rms_c_deg < 0.6, "{compensation:?}: {m:?}");
        assert!(m.overshoot_deg <= 0.5, "{compensation:?}: {m:?}");
        assert!(m.steady_error_deg < 0.2, "{compensation:?}: {m:?}");
    }
}
