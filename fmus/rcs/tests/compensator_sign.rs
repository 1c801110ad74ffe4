//! The sign of the residual and the compensation in the controller alone (the closed-loop
//! checks are in the closed-loop crate).

mod common;

use rcs::{CompensatorKind, RcsConfig, RcsController, RcsInputs, ResidualScheme};

fn compensated_config(kind: CompensatorKind) -> RcsConfig {
    let mut config = RcsConfig::default();
    config.compensator.on = true;
    config.compensator.selector = kind;
    config
}

/// A gear that reaches only 70 % of what the healthy model does: the rudder lags the estimate
/// (`d < 0`), so both laws must raise the command above the autopilot's. (Noriega-Wang feed,
/// so that the model follows the autopilot command of this open-loop test rather than a
/// reference ship that turns on its own.)
#[test]
fn a_lagging_rudder_makes_the_controller_raise_the_command() {
    let fis = common::identifier();
    for kind in [CompensatorKind::C1, CompensatorKind::C2] {
        let config = RcsConfig {
            scheme: ResidualScheme::NoriegaWang,
            ..compensated_config(kind)
        };
        let mut controller = RcsController::new(config, fis.clone()).unwrap();
        let mut estimate = 0.0_f64;
        let mut out = Default::default();
        for _ in 0..200 {
            out = controller.sample(RcsInputs {
                psi: 0.0,
                r: 0.0,
                delta_measured: 0.7 * estimate,
                psi_d: 0.5_f64.to_radians(),
            });
            estimate = out.delta_hat;
        }
        assert!(out.d < 0.0, "{kind:?}: d = {}", out.d);
        assert!(out.c > 0.0, "{kind:?}: c = {}", out.c);
        assert!(out.delta_c > out.u, "{kind:?}: {out:?}");
    }
}
