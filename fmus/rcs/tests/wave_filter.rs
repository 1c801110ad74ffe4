//! The wave filter inside the controller: what FC1 steers on, snapshots mid-run, switching and
//! bad measurements.

mod common;

use rcs::{RcsConfig, RcsController, RcsInputs, RcsOutputs, WaveFilterKind, WaveFilterParams};

fn controller(kind: WaveFilterKind) -> RcsController {
    let config = RcsConfig {
        wave_filter: WaveFilterParams {
            kind,
            ..WaveFilterParams::default()
        },
        ..RcsConfig::default()
    };
    RcsController::new(config, common::identifier()).unwrap()
}

/// A slow yaw with 1 deg of wave yaw at 0.88 rad/s on the measured heading.
fn inputs(k: usize) -> RcsInputs {
    let t = k as f64 * 0.1;
    RcsInputs {
        psi: 0.5f64.to_radians() * (0.02 * t).sin() + 1f64.to_radians() * (0.88 * t).sin(),
        r: 0.01f64.to_radians() * (0.02 * t).cos(),
        delta_measured: 0.0,
        psi_d: 0.0,
    }
}

fn bits(o: &RcsOutputs) -> [u64; 9] {
    [
        o.delta_c,
        o.u,
        o.c,
        o.d,
        o.delta_hat,
        o.psi_ref,
        o.psi_lf,
        o.r_lf,
        o.psi_wave_hat,
    ]
    .map(f64::to_bits)
}

#[test]
fn a_snapshot_mid_run_continues_bit_for_bit() {
    for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
        let mut running = controller(kind);
        for k in 0..800 {
            running.sample(inputs(k));
        }
        assert!(running.wave_filter().is_running());
        let text = serde_json::to_string(&running).unwrap();
        let mut restored: RcsController = serde_json::from_str(&text).unwrap();
        assert_eq!(restored, running);
        for k in 800..1600 {
            let (a, b) = (running.sample(inputs(k)), restored.sample(inputs(k)));
            assert_eq!(bits(&a), bits(&b), "{kind:?} at sample {k}");
        }
    }
}

#[test]
fn fc1_steers_on_the_estimates_and_the_rudder_moves_less() {
    let command_variation = |kind| {
        let mut c = controller(kind);
        let outputs: Vec<RcsOutputs> = (0..3000).map(|k| c.sample(inputs(k))).collect();
        let settled = &outputs[1000..];
        if kind == WaveFilterKind::Off {
            for (k, o) in settled.iter().enumerate() {
                assert_eq!(
                    (o.psi_lf, o.r_lf, o.psi_wave_hat),
                    (inputs(k + 1000).psi, inputs(k + 1000).r, 0.0)
                );
            }
        } else {
            // The wave yaw is estimated, and what FC1 sees is within 0.2 deg of the slow yaw.
            for (k, o) in settled.iter().enumerate() {
                let t = (k + 1000) as f64 * 0.1;
                let slow = 0.5f64.to_radians() * (0.02 * t).sin();
                assert!(
                    (o.psi_lf - slow).abs() < 0.2f64.to_radians(),
                    "{kind:?} at {t}"
                );
            }
        }
        settled
            .windows(2)
            .map(|w| (w[1].delta_c - w[0].delta_c).abs())
            .sum::<f64>()
    };
    let off = command_variation(WaveFilterKind::Off);
    for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
        let filtered = command_variation(kind);
        assert!(filtered < 0.2 * off, "{kind:?}: {filtered} against {off}");
    }
}

#[test]
fn switching_starts_the_new_filter_on_the_measured_heading() {
    let mut c = controller(WaveFilterKind::Off);
    for k in 0..500 {
        c.sample(inputs(k));
    }
    let mut params = c.config().wave_filter;
    params.kind = WaveFilterKind::Kalman;
    c.set_wave_filter(params).unwrap();
    let first = c.sample(inputs(500));
    assert_eq!(first.psi_lf, inputs(500).psi);
    // As on a steady course: the rate gyro, which at sea carries the wave yaw rate, is not
    // trusted at the start.
    assert_ne!(inputs(500).r, 0.0);
    assert_eq!(first.r_lf, 0.0);
    let next = c.sample(inputs(501));
    assert_ne!(next.psi_lf, inputs(501).psi);
    // A bad setting is refused and the old ones are kept.
    params.wave_frequency = f64::NAN;
    assert_eq!(
        c.set_wave_filter(params).unwrap_err().parameter(),
        "wave_frequency"
    );
    assert_eq!(c.config().wave_filter.wave_frequency, 0.88);
    // Reset forgets the filter: it starts again on the measurements.
    c.reset();
    assert!(!c.wave_filter().is_running());
    let again = c.sample(inputs(502));
    assert_eq!(again.psi_lf, inputs(502).psi);
}

#[test]
fn non_finite_measurements_do_not_poison_the_filter() {
    for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
        let mut c = controller(kind);
        for k in 0..600 {
            let mut input = inputs(k);
            if k % 50 == 10 {
                input.psi = f64::NAN;
                input.delta_measured = f64::INFINITY;
            }
            let o = c.sample(input);
            assert!(o.delta_c.is_finite() && o.psi_lf.is_finite() && o.r_lf.is_finite());
        }
        let o = c.sample(inputs(600));
        assert!(o.psi_wave_hat.is_finite());
    }
}
