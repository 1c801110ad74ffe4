//! C2's sign, in the fault case where C2 matters: run B6-3 (paper Fig. 15; K1 and K2 down 70 %
//! at 20 s and 80 s). Without compensation (B6-1) the loop falls into a wide limit cycle once
//! K2 is down; with C2 it keeps the course.
//!
//! The limit-cycle checks of `faults.rs` (total variation of the command, heading IAE) also
//! pass with C2's sign reversed: the anti-windup (leak, bound, gear-lag freeze) damps the loop
//! whichever way `c` moves. This test compares the correct law with the reversed one directly.
//! The reversed law is the shipped compensator fed with the negated residual:
//! `-k2 sgn(-d) (-d + d_prev)^2 = +k2 sgn(d) (d - d_prev)^2`, the clamps being symmetric. It
//! runs outside the controller (whose own compensator is off) in a copy of the closed loop that
//! is checked to reproduce `closed_loop::run` bit for bit with the residual not negated.

mod common;

use closed_loop::{LoopSample, LoopScenario, Metrics};
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use rcs::{ActuatorModel, Compensator, CompensatorSample, RcsController, RcsInputs};
use steering_gear::SteeringGear;

/// Course keeping after the course change and the K2 fault at 80 s, up to the end of the run.
const WINDOW_START_S: f64 = 100.0;

/// RMS of the heading error over `[WINDOW_START_S, end]`, deg.
fn heading_error_rms(samples: &[LoopSample]) -> f64 {
    let errors: Vec<f64> = samples
        .iter()
        .filter(|s| s.t >= WINDOW_START_S)
        .map(|s| s.psi_d - s.psi)
        .collect();
    (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt()
}

/// Largest |heading error| over the same window: the amplitude of a limit cycle, deg.
fn heading_error_amplitude(samples: &[LoopSample]) -> f64 {
    samples
        .iter()
        .filter(|s| s.t >= WINDOW_START_S)
        .map(|s| (s.psi_d - s.psi).abs())
        .fold(0.0, f64::max)
}

/// `closed_loop::run` of `scenario` (one plant step per sample) with the compensator taken out
/// of the controller and run here on `residual_sign * d`. The controller's own compensator is
/// off; what it computes of `u` and `d` is recomputed here from its state before each sample
/// (FC1's clone, the identifier's estimate), bit for bit, and checked against its outputs.
fn run_with_outside_compensator(scenario: &LoopScenario, residual_sign: f64) -> Vec<LoopSample> {
    assert_eq!(scenario.plant_substeps, 1);
    let fis = common::identifier();
    let params = scenario.config.compensator;
    assert!(params.on);
    let mut config = scenario.config;
    config.compensator.on = false;
    let (ts, hard_over) = (config.ts, config.autopilot.hard_over_deg);
    let mut controller = RcsController::new(config, fis.clone()).unwrap();
    let mut gear = SteeringGear::new(scenario.gear, scenario.faults, 0.0, 0.0, 0.0).unwrap();
    let mut ship = Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        InitialConditions::default(),
        DEFAULT_INTEGRATOR_STEP,
        0.0,
    )
    .unwrap();
    let mut compensator = Compensator::new();
    let mut previous_command_deg: Option<f64> = None;
    let psi_d = scenario.course_change_deg.to_radians();
    let n_samples = (scenario.duration_s / ts - 1e-9).ceil() as usize;
    let mut samples = Vec::with_capacity(n_samples);
    for k in 0..n_samples {
        let delta = gear.rudder_angle();
        let inputs = RcsInputs {
            psi: ship.heading(),
            r: ship.yaw_rate(),
            delta_measured: delta,
            psi_d,
        };
        let measured_deg = delta.to_degrees();
        let delta_hat_deg = controller
            .identifier_state()
            .cloned()
            .unwrap_or_else(|| ActuatorModel::at_rest(measured_deg))
            .estimate_deg(&fis, hard_over);
        let d = measured_deg - delta_hat_deg;
        let u = controller.fc1().clone().command_deg(
            inputs.psi_d.to_degrees() - inputs.psi.to_degrees(),
            inputs.r.to_degrees(),
        );
        let out = controller.sample(inputs);
        assert_eq!(out.u.to_bits(), u.to_radians().to_bits(), "u at sample {k}");
        assert_eq!(out.d.to_bits(), d.to_radians().to_bits(), "d at sample {k}");
        let c = compensator.update(
            &params,
            CompensatorSample {
                residual_deg: residual_sign * d,
                autopilot_command_deg: u,
                gear_lag_deg: previous_command_deg.map_or(0.0, |command| command - measured_deg),
            },
            ts,
            hard_over,
        );
        let delta_c = (u + c).clamp(-hard_over, hard_over);
        previous_command_deg = Some(delta_c);
        let delta_c = delta_c.to_radians();
        // Recorded as `closed_loop::run` records the controller's (SI) outputs.
        samples.push(LoopSample {
            t: k as f64 * ts,
            psi: ship.heading().to_degrees(),
            psi_d: scenario.course_change_deg,
            psi_ref: out.psi_ref.to_degrees(),
            u: out.u.to_degrees(),
            c: c.to_radians().to_degrees(),
            delta_c: delta_c.to_degrees(),
            delta: measured_deg,
            delta_hat: out.delta_hat.to_degrees(),
            d: (residual_sign * d).to_radians().to_degrees(),
            r: ship.yaw_rate().to_degrees(),
        });
        let rudder = gear.rudder_angle();
        gear.step(delta_c, ts);
        ship.step(rudder, ts);
    }
    samples
}

#[test]
fn in_b6_3_the_correct_c2_keeps_the_course_better_than_none_and_the_reversed_sign() {
    let scenario = LoopScenario::b6_3();
    let correct = common::run(&scenario);
    let none = common::run(&LoopScenario::b6_1());

    // The copy of the loop is the loop: with the residual as it is, the same bits.
    let copy = run_with_outside_compensator(&scenario, 1.0);
    assert_eq!(copy.len(), correct.samples.len());
    let drift = copy.iter().zip(&correct.samples).position(|(a, b)| a != b);
    assert_eq!(
        drift, None,
        "the copy of the closed loop differs from that sample on"
    );
    let reversed = run_with_outside_compensator(&scenario, -1.0);

    let options = scenario.metrics;
    let reversed_metrics = Metrics::of(&reversed, scenario.course_change_deg, &options);
    let (rms, amplitude) = (heading_error_rms, heading_error_amplitude);
    let runs = [
        ("C2", &correct.samples, &correct.metrics),
        ("none", &none.samples, &none.metrics),
        ("C2 reversed", &reversed, &reversed_metrics),
    ];
    for (name, samples, m) in runs {
        eprintln!(
            "B6-3 {name}: heading error from {WINDOW_START_S} s: rms {} deg, max {} deg; \
             overshoot {} deg, max |c| {} deg, command TV {} deg",
            rms(samples),
            amplitude(samples),
            m.overshoot_deg,
            m.max_abs_c_deg,
            m.command_total_variation_deg
        );
    }
    // Measured: rms 0.0746 (C2), 6.567 (none), 0.1531 (reversed) deg; max 0.257, 11.91 and
    // 0.533 deg. The reversed law (the same bits as the loop with the sign flipped in the
    // compensator) also damps the limit cycle, but keeps the course half as well and runs into
    // its bound (max |c| = 10 deg against 5.8). The bounds sit between the measured ratios and
    // 1: 0.011 and 0.49 for the rms, 0.022 and 0.48 for the amplitude.
    let (c2, off, wrong) = (&correct.samples, &none.samples, &reversed);
    assert!(rms(c2) < 0.05 * rms(off), "rms {} vs {}", rms(c2), rms(off));
    assert!(
        rms(c2) < 0.7 * rms(wrong),
        "rms {} vs {} reversed",
        rms(c2),
        rms(wrong)
    );
    assert!(amplitude(c2) < 0.05 * amplitude(off));
    assert!(
        amplitude(c2) < 0.7 * amplitude(wrong),
        "max {} vs {} reversed",
        amplitude(c2),
        amplitude(wrong)
    );
}
