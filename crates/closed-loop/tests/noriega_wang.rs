//! The Noriega-Wang residual scheme (paper Fig. 9).

mod common;

use closed_loop::{Compensation, LoopSample, LoopScenario};
use rcs::{
    ActuatorModel, Compensator, CompensatorKind, CompensatorParams, CompensatorSample,
    ResidualScheme,
};
use steering_gear::{Faults, SteeringGear, SteeringGearParams};

/// Root mean square of `c` after the second fault (t >= 80 s), deg.
fn rms_c_after_faults(samples: &[LoopSample]) -> f64 {
    let tail: Vec<f64> = samples
        .iter()
        .filter(|s| s.t >= 80.0)
        .map(|s| s.c)
        .collect();
    (tail.iter().map(|c| c * c).sum::<f64>() / tail.len() as f64).sqrt()
}

#[test]
fn the_closed_loop_runs_and_the_compensation_stays_bounded() {
    // Healthy gear: the residual is the identification error only. It is largest in the
    // initial 35 deg step, where the free-running ANFIS overshoots the command by a few degrees,
    // and c keeps a few degrees from it for a while (the gear-lag freeze stops c from chasing
    // a rudder that is already ahead of its command; the leak removes it).
    let healthy = common::run(
        &LoopScenario::a1_1()
            .with_compensation(Compensation::C1)
            .with_scheme(ResidualScheme::NoriegaWang),
    );
    let m = healthy.metrics;
    eprintln!("NW healthy: {m:?}");
    assert!(m.max_abs_c_deg < 4.0, "{m:?}");
    assert!(m.overshoot_deg <= 0.5 && m.steady_error_deg < 0.2, "{m:?}");
    let healthy_activity = rms_c_after_faults(&healthy.samples);

    for compensation in [Compensation::C1, Compensation::C2] {
        let scenario = LoopScenario::b6_1()
            .with_compensation(compensation)
            .with_scheme(ResidualScheme::NoriegaWang);
        let bound = scenario.config.compensator.bound_deg;
        let result = common::run(&scenario);
        eprintln!("NW {compensation:?}: {:?}", result.metrics);
        assert!(
            result
                .samples
                .iter()
                .all(|s| { s.psi_ref == s.psi && s.c.abs() <= bound && s.delta_c.is_finite() }),
            "{compensation:?}"
        );
        // The compensator works on the fault: far more activity than with the healthy gear.
        let activity = rms_c_after_faults(&result.samples);
        eprintln!("rms c after 80 s: {activity} deg (healthy C1 {healthy_activity} deg)");
        assert!(activity > 2.0 * healthy_activity, "{compensation:?}");
    }
}

/// The residual of a slow ±5 deg sinusoidal command (period 60 s) through the gear with K2 down
/// 70 %, after 100 s, without and with the compensation in the Noriega-Wang arrangement (the
/// model is fed the uncompensated command, `c` goes to the real gear only), using the crate's
/// own identifier state and compensator.
fn actuator_residual_rms(params: &CompensatorParams) -> f64 {
    let fis = common::identifier();
    let mut gear = SteeringGear::new(
        SteeringGearParams::default(),
        Faults {
            f1: 1.0,
            t1: 0.0,
            f2: 0.3,
            t2: 0.0,
        },
        0.0,
        0.0,
        0.0,
    )
    .unwrap();
    let mut model = ActuatorModel::at_rest(0.0);
    let mut compensator = Compensator::new();
    let (ts, hard_over) = (0.1, 35.0);
    let mut previous_command = 0.0;
    let (mut sum, mut n) = (0.0, 0);
    for k in 0..6000 {
        let t = f64::from(k) * ts;
        let u = 5.0 * (2.0 * std::f64::consts::PI * t / 60.0).sin();
        let measured = gear.rudder_angle().to_degrees();
        let estimate = model.estimate_deg(&fis, hard_over);
        let d = measured - estimate;
        let c = compensator.update(
            params,
            CompensatorSample {
                residual_deg: d,
                autopilot_command_deg: u,
                gear_lag_deg: previous_command - measured,
            },
            ts,
            hard_over,
        );
        let command = (u + c).clamp(-hard_over, hard_over);
        previous_command = command;
        model.advance(estimate, u);
        gear.step(command.to_radians(), ts);
        if t >= 100.0 {
            sum += d * d;
            n += 1;
        }
    }
    (sum / f64::from(n)).sqrt()
}

/// In the Noriega-Wang arrangement C1 makes the faulty gear respond to the command as the
/// healthy one does (the residual more than halves). The gear-lag freeze must then admit the
/// telemotor lead that the weak rudder loop needs (here 4 deg rather than the 2 deg tuned for
/// the reference-model scheme).
#[test]
fn c1_makes_the_faulty_gear_follow_the_healthy_model() {
    let off = actuator_residual_rms(&CompensatorParams::default());
    let on = actuator_residual_rms(&CompensatorParams {
        on: true,
        selector: CompensatorKind::C1,
        gear_lag_limit_deg: Some(4.0),
        ..CompensatorParams::default()
    });
    eprintln!("actuator residual rms: off {off} deg, C1 {on} deg");
    assert!(on < 0.5 * off, "off {off}, on {on}");
}
