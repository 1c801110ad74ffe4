//! The sensors' errors and faults as the issue measures them: the noise's sigma and the
//! drift's increments over an hour, the onset of each fault to the sample, holds bit for bit,
//! and samples that do not depend on the communication step.

use sensors::{
    ChannelFaults, ParameterError, SensorError, SensorFaults, SensorSpec, Sensors, SensorsConfig,
    TrueMotion,
};

const RATE: f64 = 10.0;

fn sampled(spec: SensorSpec) -> SensorSpec {
    SensorSpec {
        sample_rate: RATE,
        ..spec
    }
}

fn all(spec: SensorSpec, seed: u64) -> SensorsConfig {
    SensorsConfig {
        heading: spec,
        yaw_rate: spec,
        rudder: spec,
        seed,
    }
}

/// A ship's motion that moves every input: a slow turn with a wave yaw.
fn motion(t: f64) -> TrueMotion {
    TrueMotion {
        heading: 0.3 + 0.002 * t + 0.01 * (0.7 * t).sin(),
        yaw_rate: 0.002 + 0.007 * (0.7 * t).cos(),
        rudder: 0.05 * (0.13 * t).sin(),
        wave_yaw: 0.004 * (1.3 * t + 0.2).sin(),
        wave_yaw_rate: 0.004 * 1.3 * (1.3 * t + 0.2).cos(),
    }
}

fn bits(m: sensors::Measurements) -> [u64; 3] {
    [m.heading, m.yaw_rate, m.rudder].map(f64::to_bits)
}

/// The measurements at every communication point of a run with step `h` for `duration` s,
/// the inputs set at each point from `motion`.
fn run(sensors: &mut Sensors, h: f64, duration: f64) -> Vec<(f64, sensors::Measurements)> {
    let steps = (duration / h).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    for n in 0..=steps {
        let t = n as f64 * h;
        let truth = motion(t);
        rows.push((t, sensors.measure(&truth)));
        if n < steps {
            sensors.step(&truth, h).unwrap();
        }
    }
    rows
}

fn standard_deviation(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

#[test]
fn over_an_hour_at_10_hz_the_noise_has_its_sigma_within_3_percent() {
    let sigma = [
        0.1f64.to_radians(),
        0.01f64.to_radians(),
        0.2f64.to_radians(),
    ];
    for seed in [0, 1, 2024] {
        let config = SensorsConfig {
            heading: sampled(SensorSpec {
                noise_sigma: sigma[0],
                ..SensorSpec::IDEAL
            }),
            yaw_rate: sampled(SensorSpec {
                noise_sigma: sigma[1],
                ..SensorSpec::IDEAL
            }),
            rudder: sampled(SensorSpec {
                noise_sigma: sigma[2],
                ..SensorSpec::IDEAL
            }),
            seed,
        };
        let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
        let rows = run(&mut sensors, 0.1, 3600.0);
        assert_eq!(rows.len(), 36_001);
        let errors = |f: fn(&TrueMotion, &sensors::Measurements) -> f64| -> Vec<f64> {
            rows.iter().map(|(t, m)| f(&motion(*t), m)).collect()
        };
        let measured = [
            standard_deviation(&errors(|x, m| m.heading - (x.heading + x.wave_yaw))),
            standard_deviation(&errors(|x, m| m.yaw_rate - (x.yaw_rate + x.wave_yaw_rate))),
            standard_deviation(&errors(|x, m| m.rudder - x.rudder)),
        ];
        for (name, (s, set)) in ["psi", "r", "delta"].iter().zip(measured.iter().zip(sigma)) {
            let ratio = s / set;
            eprintln!("seed {seed}: {name} noise sigma / set = {ratio:.4}");
            assert!((ratio - 1.0).abs() < 0.03, "seed {seed}, {name}: {ratio}");
        }
        // The three sensors draw distinct streams: their noises are uncorrelated.
        let (a, b) = (
            errors(|x, m| m.heading - (x.heading + x.wave_yaw)),
            errors(|x, m| m.rudder - x.rudder),
        );
        let correlation = a.iter().zip(&b).map(|(a, b)| a * b).sum::<f64>()
            / (a.len() as f64 * sigma[0] * sigma[2]);
        assert!(correlation.abs() < 0.03, "{correlation}");
    }
}

#[test]
fn over_an_hour_at_10_hz_the_drift_increments_have_their_variance_within_5_percent() {
    let drift = 0.002f64.to_radians(); // rad per sqrt(s)
    for seed in [0, 7, 99] {
        let config = all(
            sampled(SensorSpec {
                drift_sigma: drift,
                ..SensorSpec::IDEAL
            }),
            seed,
        );
        let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
        let rows = run(&mut sensors, 0.1, 3600.0);
        // The first sample has no drift yet.
        assert_eq!(rows[0].1.rudder, motion(0.0).rudder);
        let walk: Vec<f64> = rows
            .iter()
            .map(|(t, m)| m.rudder - motion(*t).rudder)
            .collect();
        let increments: Vec<f64> = walk.windows(2).map(|w| w[1] - w[0]).collect();
        assert_eq!(increments.len(), 36_000);
        let variance = increments.iter().map(|d| d * d).sum::<f64>() / increments.len() as f64;
        let ratio = variance / (drift * drift / RATE);
        eprintln!("seed {seed}: drift increment variance / set = {ratio:.4}");
        assert!((ratio - 1.0).abs() < 0.05, "seed {seed}: {ratio}");
        // It is a walk: after an hour it has wandered about sigma sqrt(3600 s).
        let end = walk.last().unwrap().abs();
        assert!(end > 0.0 && end < 5.0 * drift * 60.0, "{end}");
    }
}

fn noisy(seed: u64) -> SensorsConfig {
    SensorsConfig {
        heading: SensorSpec {
            sample_rate: 10.0,
            quantum: 0.01f64.to_radians(),
            noise_sigma: 0.05f64.to_radians(),
            bias: 0.5f64.to_radians(),
            drift_sigma: 0.001f64.to_radians(),
        },
        yaw_rate: SensorSpec {
            sample_rate: 20.0,
            quantum: 0.0,
            noise_sigma: 0.01f64.to_radians(),
            bias: 0.0,
            drift_sigma: 0.0001f64.to_radians(),
        },
        rudder: SensorSpec {
            sample_rate: 5.0,
            quantum: 0.1f64.to_radians(),
            noise_sigma: 0.05f64.to_radians(),
            bias: -0.2f64.to_radians(),
            drift_sigma: 0.0,
        },
        seed,
    }
}

fn faulty() -> SensorFaults {
    SensorFaults {
        heading: ChannelFaults {
            hold: Some(250.0),
            ramp_rate: 0.5f64.to_radians() / 60.0,
            ramp_onset: 100.0,
            ..ChannelFaults::NONE
        },
        yaw_rate: ChannelFaults::NONE,
        rudder: ChannelFaults {
            hold: Some(200.0),
            step_size: 3f64.to_radians(),
            step_onset: 120.0,
            ..ChannelFaults::NONE
        },
    }
}

/// The measurements on the 0.1 s grid of a run with step `h`, the inputs set on the 0.1 s
/// grid only (held between), as a master with a finer step but the same input table does.
fn on_the_tenth_grid(config: SensorsConfig, faults: SensorFaults, h: f64) -> Vec<[u64; 3]> {
    let mut sensors = Sensors::new(config, faults, 0.0).unwrap();
    let per_tenth = (0.1 / h).round() as usize;
    let mut rows = Vec::new();
    for k in 0..3000 {
        let truth = motion(k as f64 * 0.1);
        rows.push(bits(sensors.measure(&truth)));
        for _ in 0..per_tenth {
            sensors.step(&truth, h).unwrap();
        }
    }
    rows
}

#[test]
fn h_0_1_and_h_0_02_give_identical_samples_with_noise_drift_and_faults() {
    for seed in [0, 5] {
        let coarse = on_the_tenth_grid(noisy(seed), faulty(), 0.1);
        assert_eq!(coarse, on_the_tenth_grid(noisy(seed), faulty(), 0.02));
        assert_eq!(coarse, on_the_tenth_grid(noisy(seed), faulty(), 0.025));
        assert_ne!(
            coarse,
            on_the_tenth_grid(noisy(seed + 1), faulty(), 0.1),
            "the seed matters"
        );
    }
}

#[test]
fn inputs_that_change_every_step_are_sampled_at_the_grid_instants() {
    // With the inputs set at every point of a 0.02 s run, a 10 Hz sensor reads the inputs of
    // t_k and holds them: the same samples as a 0.1 s run, and between them the held value.
    let config = noisy(3);
    let mut fine = Sensors::new(config, faulty(), 0.0).unwrap();
    let mut coarse = Sensors::new(config, faulty(), 0.0).unwrap();
    let fine = run(&mut fine, 0.02, 300.0);
    let coarse = run(&mut coarse, 0.1, 300.0);
    for (k, (t, m)) in coarse.iter().enumerate() {
        let (t_fine, m_fine) = fine[5 * k];
        assert!((t - t_fine).abs() < 1e-9);
        assert_eq!(
            m.heading.to_bits(),
            m_fine.heading.to_bits(),
            "psi_m at {t}"
        );
        // The 10 Hz gyrocompass holds over the four points after t_k...
        for j in 1..5 {
            if let Some((_, held)) = fine.get(5 * k + j) {
                assert_eq!(held.heading.to_bits(), m_fine.heading.to_bits());
            }
        }
        // ...and the 5 Hz rudder indicator over the whole 0.2 s.
        if k % 2 == 1 {
            assert_eq!(m.rudder.to_bits(), coarse[k - 1].1.rudder.to_bits());
        }
    }
}

#[test]
fn error_free_sampled_sensors_give_the_inputs_sampled_bit_for_bit() {
    let config = all(sampled(SensorSpec::IDEAL), 17);
    let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
    let rows = run(&mut sensors, 0.02, 60.0);
    for (n, (t, m)) in rows.iter().enumerate() {
        let sampled_at = (n / 5) as f64 * 0.1;
        let x = motion((n / 5 * 5) as f64 * 0.02);
        assert!((sampled_at - (n / 5 * 5) as f64 * 0.02).abs() < 1e-9);
        let expected = [
            x.heading + x.wave_yaw,
            x.yaw_rate + x.wave_yaw_rate,
            x.rudder,
        ];
        assert_eq!(bits(*m), expected.map(f64::to_bits), "t = {t}");
    }
    // And the default (10 Hz, no errors) gives the inputs themselves at h = 0.1 s, the sign of
    // a zero included: a loop stepped at the controller's rate sees every sample as taken.
    let mut ideal = Sensors::new(SensorsConfig::IDEAL, SensorFaults::NONE, 0.0).unwrap();
    for n in 1..=100 {
        let x = TrueMotion {
            heading: if n % 2 == 0 {
                -0.0
            } else {
                motion(f64::from(n)).heading
            },
            yaw_rate: -0.0,
            rudder: motion(0.1 * f64::from(n)).rudder,
            wave_yaw: 0.0,
            wave_yaw_rate: -0.0,
        };
        ideal.step(&x, 0.1).unwrap();
        let expected = [x.heading, x.yaw_rate, x.rudder].map(f64::to_bits);
        assert_eq!(bits(ideal.measure(&x)), expected, "step {n}");
    }
}

/// The error-free 10 Hz sensors with `faults`, sampled on their grid for `duration` s with
/// h = 0.1 s: each row is (t_k, the truth at t_k, the measurement).
fn faulted_run(
    faults: SensorFaults,
    duration: f64,
) -> Vec<(f64, TrueMotion, sensors::Measurements)> {
    let config = all(sampled(SensorSpec::IDEAL), 0);
    let mut sensors = Sensors::new(config, faults, 0.0).unwrap();
    run(&mut sensors, 0.1, duration)
        .into_iter()
        .map(|(t, m)| (t, motion(t), m))
        .collect()
}

#[test]
fn the_gyro_freeze_starts_at_its_onset_to_the_sample_and_holds_bit_for_bit() {
    let onset = 100.05; // between t = 100.0 and t = 100.1
    let faults = SensorFaults {
        heading: ChannelFaults {
            hold: Some(onset),
            ..ChannelFaults::NONE
        },
        ..SensorFaults::NONE
    };
    let rows = faulted_run(faults, 200.0);
    let last_free = rows.iter().position(|(t, ..)| *t > 100.0 - 1e-9).unwrap();
    assert!((rows[last_free].0 - 100.0).abs() < 1e-9);
    for (t, x, m) in &rows[..=last_free] {
        assert_eq!(m.heading, x.heading + x.wave_yaw, "free at {t}");
    }
    let frozen = rows[last_free].2.heading.to_bits();
    for (t, x, m) in &rows[last_free + 1..] {
        assert_eq!(m.heading.to_bits(), frozen, "frozen at {t}");
        assert_ne!(m.heading, x.heading + x.wave_yaw);
        // The other sensors go on.
        assert_eq!(m.rudder, x.rudder);
    }
}

#[test]
fn the_rudder_sensor_sticks_at_its_onset_to_the_sample_and_holds_bit_for_bit() {
    let faults = SensorFaults {
        rudder: ChannelFaults {
            hold: Some(150.0),
            ..ChannelFaults::NONE
        },
        ..SensorFaults::NONE
    };
    let rows = faulted_run(faults, 300.0);
    // The sample at 150.0 is the first one not taken: the output keeps that of 149.9.
    let stuck = rows.iter().position(|(t, ..)| *t > 150.0 - 1e-9).unwrap();
    assert_eq!(rows[stuck - 1].2.rudder, rows[stuck - 1].1.rudder);
    for (t, _, m) in &rows[stuck..] {
        assert_eq!(
            m.rudder.to_bits(),
            rows[stuck - 1].2.rudder.to_bits(),
            "stuck at {t}"
        );
    }
}

#[test]
fn the_drift_fault_and_the_bias_step_start_at_their_onsets_to_the_sample() {
    let rate = 0.5f64.to_radians() / 60.0; // 0.5 deg/min
    let size = 3f64.to_radians();
    let faults = SensorFaults {
        heading: ChannelFaults {
            ramp_rate: rate,
            ramp_onset: 100.0,
            ..ChannelFaults::NONE
        },
        rudder: ChannelFaults {
            step_size: size,
            step_onset: 120.0,
            ..ChannelFaults::NONE
        },
        ..SensorFaults::NONE
    };
    for (t, x, m) in faulted_run(faults, 200.0) {
        let k = (t * 10.0).round();
        let t_k = k / 10.0;
        let ramp = if k >= 1000.0 {
            rate * (t_k - 100.0)
        } else {
            0.0
        };
        let heading = x.heading + x.wave_yaw;
        let expected = if ramp == 0.0 { heading } else { heading + ramp };
        assert_eq!(m.heading, expected, "psi_m at {t}");
        let step = if k >= 1200.0 {
            x.rudder + size
        } else {
            x.rudder
        };
        assert_eq!(m.rudder, step, "delta_m at {t}");
    }
}

#[test]
fn a_hold_from_the_start_keeps_the_first_sample() {
    for rate in [2.0, 10.0] {
        let spec = SensorSpec {
            sample_rate: rate,
            ..SensorSpec::IDEAL
        };
        let faults = SensorFaults {
            heading: ChannelFaults {
                hold: Some(0.0),
                ..ChannelFaults::NONE
            },
            ..SensorFaults::NONE
        };
        let mut sensors = Sensors::new(all(spec, 0), faults, 0.0).unwrap();
        let rows = run(&mut sensors, 0.1, 20.0);
        let first = motion(0.0);
        for (t, m) in rows {
            assert_eq!(
                m.heading,
                first.heading + first.wave_yaw,
                "rate {rate}, t = {t}"
            );
        }
    }
}

#[test]
fn faults_set_while_running_act_from_the_next_sample() {
    let config = all(
        sampled(SensorSpec {
            noise_sigma: 1e-3,
            ..SensorSpec::IDEAL
        }),
        1,
    );
    let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
    let truth = motion(0.0);
    for _ in 0..49 {
        sensors.step(&truth, 0.1).unwrap();
    }
    let before = sensors.measure(&truth);
    sensors.step(&truth, 0.1).unwrap();
    // A freeze with a past onset, set at t = 5.0: the sample of t = 5.0 is taken by the step
    // from it, and the hold stops that, so the last sample is the one of t = 4.9.
    let mut faults = SensorFaults::NONE;
    faults.heading.hold = Some(1.0);
    sensors.set_faults(faults).unwrap();
    assert_eq!(sensors.faults(), faults);
    for _ in 0..20 {
        sensors.step(&truth, 0.1).unwrap();
        let m = sensors.measure(&truth);
        assert_eq!(m.heading.to_bits(), before.heading.to_bits());
        assert_ne!(m.rudder, before.rudder, "the noisy indicator goes on");
    }
    // Released, it samples again.
    sensors.set_faults(SensorFaults::NONE).unwrap();
    sensors.step(&truth, 0.1).unwrap();
    assert_ne!(sensors.measure(&truth).heading, before.heading);
    // A bad fault value is refused and changes nothing.
    let mut bad = SensorFaults::NONE;
    bad.rudder.step_onset = f64::NAN;
    let error = sensors.set_faults(bad).unwrap_err();
    assert_eq!(error.parameter(), "rudder_step_onset");
    assert_eq!(sensors.faults(), SensorFaults::NONE);
}

fn refused(config: SensorsConfig) -> ParameterError {
    match Sensors::new(config, SensorFaults::NONE, 0.0) {
        Err(SensorError::Parameter(error)) => error,
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_parameters_are_refused_with_their_names_and_reasons() {
    let with = |spec: SensorSpec| SensorsConfig {
        rudder: spec,
        ..SensorsConfig::IDEAL
    };
    let cases = [
        (
            SensorSpec {
                noise_sigma: -1e-3,
                sample_rate: 10.0,
                ..SensorSpec::IDEAL
            },
            "rudder_noise_sigma",
            ">= 0",
        ),
        (
            SensorSpec {
                drift_sigma: -1e-3,
                sample_rate: 10.0,
                ..SensorSpec::IDEAL
            },
            "rudder_drift_sigma",
            ">= 0",
        ),
        (
            SensorSpec {
                sample_rate: -10.0,
                ..SensorSpec::IDEAL
            },
            "rudder_sample_rate",
            "> 0",
        ),
        (
            SensorSpec {
                sample_rate: 0.0,
                ..SensorSpec::IDEAL
            },
            "rudder_sample_rate",
            "> 0",
        ),
        (
            SensorSpec {
                sample_rate: f64::NAN,
                ..SensorSpec::IDEAL
            },
            "rudder_sample_rate",
            "finite",
        ),
        (
            SensorSpec {
                sample_rate: 1e6,
                ..SensorSpec::IDEAL
            },
            "rudder_sample_rate",
            "1000 Hz",
        ),
        (
            SensorSpec {
                quantum: -0.1,
                ..SensorSpec::IDEAL
            },
            "rudder_quantum",
            ">= 0",
        ),
        (
            SensorSpec {
                quantum: f64::NAN,
                ..SensorSpec::IDEAL
            },
            "rudder_quantum",
            "finite",
        ),
        (
            SensorSpec {
                noise_sigma: f64::NAN,
                ..SensorSpec::IDEAL
            },
            "rudder_noise_sigma",
            "finite",
        ),
    ];
    for (spec, name, reason) in cases {
        let error = refused(with(spec));
        assert_eq!(error.parameter(), name, "{error}");
        assert!(error.to_string().contains(reason), "{error}");
    }
    let mut faults = SensorFaults::NONE;
    faults.heading.hold = Some(f64::NAN);
    let error = Sensors::new(SensorsConfig::IDEAL, faults, 0.0).unwrap_err();
    assert!(error.to_string().contains("heading_hold_onset"), "{error}");
    // Times: a start off every grid, a step that is not positive.
    let config = all(sampled(SensorSpec::IDEAL), 0);
    let error = Sensors::new(config, SensorFaults::NONE, 1e300).unwrap_err();
    assert!(
        error.to_string().contains("beyond the sample grid"),
        "{error}"
    );
    let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
    for h in [0.0, -0.1, f64::NAN] {
        let error = sensors.step(&motion(0.0), h).unwrap_err();
        assert!(
            error
                .to_string()
                .contains("the step must be finite and > 0"),
            "{error}"
        );
    }
}
