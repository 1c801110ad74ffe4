//! The sea state as a whole: step independence, statistics of the realization, the loads'
//! signs and sizes, calm water, snapshots.

use sea_state::sea::WATER_DENSITY;
use sea_state::spectrum::GRAVITY;
use sea_state::{
    SeaState, SeaStateParams, ShipMotion, SpectrumKind, SpectrumParams, reflection_coefficient,
};
use std::f64::consts::PI;

const SERVICE_SPEED: f64 = 7.7175;

fn sea_state_5(kind: SpectrumKind, t0: f64) -> SeaStateParams {
    SeaStateParams {
        spectrum: SpectrumParams {
            kind,
            significant_height: 3.25,
            peak_period: t0,
            gamma: 3.3,
        },
        wave_direction: 0.0,
        ..SeaStateParams::default()
    }
}

fn stormy() -> SeaStateParams {
    SeaStateParams {
        wave_direction: 0.6,
        wind_speed: 20.0,
        wind_direction: 0.9,
        gusts: true,
        current_speed: 0.5,
        current_direction: 2.0,
        ..sea_state_5(SpectrumKind::Jonswap, 8.0)
    }
}

/// Every output of the sea state for the ship moving as `motion`.
fn outputs(sea: &SeaState, motion: &ShipMotion) -> [f64; 12] {
    let w = sea.waves();
    let l = sea.loads(motion);
    [
        w.elevation,
        w.yaw,
        l.x(),
        l.y(),
        l.n(),
        l.current_u,
        l.current_v,
        l.x_wind,
        l.wind_speed_relative,
        l.wind_angle_relative,
        sea.gust_speed(),
        l.n_drift,
    ]
}

/// Runs `stop` s with step `h`; `motion_at(t)` gives the inputs held over the step from `t`.
/// Returns the outputs every `every` s.
fn run(
    params: SeaStateParams,
    h: f64,
    stop: f64,
    every: f64,
    motion_at: impl Fn(f64) -> ShipMotion,
) -> Vec<[f64; 12]> {
    let mut sea = SeaState::new(params, 0.0, motion_at(0.0)).unwrap();
    let steps = (stop / h).round() as usize;
    let per_sample = (every / h).round() as usize;
    let mut rows = vec![outputs(&sea, &motion_at(0.0))];
    for n in 0..steps {
        let t = n as f64 * h;
        let motion = motion_at(t);
        sea.step(t, h, motion).unwrap();
        if (n + 1) % per_sample == 0 {
            rows.push(outputs(&sea, &motion_at((n + 1) as f64 * h)));
        }
    }
    rows
}

/// The largest difference relative to each output's largest magnitude (at least 1).
fn largest_relative_difference(a: &[[f64; 12]], b: &[[f64; 12]]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0f64;
    for k in 0..12 {
        let scale = a.iter().map(|r| r[k].abs()).fold(1.0f64, f64::max);
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x[k] - y[k]).abs() / scale);
        }
    }
    worst
}

#[test]
fn constant_inputs_give_the_same_outputs_for_any_step() {
    let motion = |_| ShipMotion {
        heading: 0.3,
        speed: SERVICE_SPEED,
        sway: 0.2,
    };
    let coarse = run(stormy(), 0.1, 1800.0, 1.0, motion);
    let fine = run(stormy(), 0.01, 1800.0, 1.0, motion);
    let worst = largest_relative_difference(&coarse, &fine);
    assert!(worst < 1e-9, "largest relative difference {worst}");
    assert!(coarse.iter().any(|r| r[0].abs() > 1.0), "a real sea");
}

#[test]
fn inputs_held_on_a_coarse_grid_give_the_same_outputs_for_finer_steps() {
    // Heading and speed change every second (a zig-zag and a speed loss): what the sea sees
    // is the inputs held over each step, so a step that lands on the same grid points sees
    // the same inputs, and the phase integral is exact in time.
    let motion = |t: f64| {
        let second = (t + 1e-9).floor();
        ShipMotion {
            heading: 0.4 * (second / 40.0).sin(),
            speed: SERVICE_SPEED * (1.0 - 0.2 * (second / 300.0).sin().abs()),
            sway: 0.3 * (second / 25.0).cos(),
        }
    };
    let coarse = run(stormy(), 0.5, 1800.0, 1.0, motion);
    let fine = run(stormy(), 0.01, 1800.0, 1.0, motion);
    let worst = largest_relative_difference(&coarse, &fine);
    assert!(worst < 1e-9, "largest relative difference {worst}");
}

#[test]
fn one_component_runs_at_the_encounter_frequency() {
    // Head seas at U: w_e = w + w^2/g U, faster than the wave frequency; following seas slower.
    let mut params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
    params.components = 1;
    params.cutoff_frequency = 1.4;
    for (heading, sign) in [(0.0, 1.0), (PI, -1.0)] {
        let motion = ShipMotion {
            heading,
            speed: SERVICE_SPEED,
            sway: 0.0,
        };
        let mut sea = SeaState::new(params, 0.0, motion).unwrap();
        let c = sea.components().clone();
        let (a, w, phase) = (c.amplitude[0], c.frequency[0], c.phase[0]);
        let we = w + sign * w * w / GRAVITY * SERVICE_SPEED;
        assert!((sea.encounter_frequency(w) - we).abs() < 1e-12);
        for n in 0..600 {
            let t = n as f64 * 0.5;
            sea.step(t, 0.5, motion).unwrap();
            let expected = a * (phase + we * (t + 0.5)).cos();
            assert!((sea.waves().elevation - expected).abs() < 1e-9 * a.max(1.0));
        }
    }
}

/// Samples of the elevation and the yaw every `dt` for `stop` s.
fn series(params: SeaStateParams, motion: ShipMotion, dt: f64, stop: f64) -> Vec<(f64, f64)> {
    let mut sea = SeaState::new(params, 0.0, motion).unwrap();
    let steps = (stop / dt).round() as usize;
    (0..steps)
        .map(|n| {
            sea.step(n as f64 * dt, dt, motion).unwrap();
            (sea.waves().elevation, sea.waves().yaw)
        })
        .collect()
}

fn variance(x: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = x.clone().count() as f64;
    let mean = x.clone().sum::<f64>() / n;
    x.map(|v| (v - mean).powi(2)).sum::<f64>() / n
}

#[test]
fn three_hours_of_elevation_carry_the_energy_of_hs() {
    let target = (3.25f64 / 4.0).powi(2);
    for (kind, t0) in [
        (SpectrumKind::IttcPiersonMoskowitz, 9.7),
        (SpectrumKind::Jonswap, 8.0),
        (SpectrumKind::Torsethaugen, 12.0),
    ] {
        let motion = ShipMotion {
            heading: 0.0,
            speed: SERVICE_SPEED,
            sway: 0.0,
        };
        let samples = series(sea_state_5(kind, t0), motion, 0.5, 3.0 * 3600.0);
        let ratio = variance(samples.iter().map(|s| s.0)) / target;
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "{kind:?}: var / (Hs/4)^2 = {ratio}"
        );
    }
}

#[test]
fn sea_state_5_gives_about_one_degree_of_yaw() {
    let motion = ShipMotion {
        heading: 0.0,
        speed: SERVICE_SPEED,
        sway: 0.0,
    };
    let params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
    let samples = series(params, motion, 0.5, 3.0 * 3600.0);
    let significant = 2.0 * variance(samples.iter().map(|s| s.1)).sqrt();
    let degrees = significant.to_degrees();
    assert!(
        (0.8..1.25).contains(&degrees),
        "significant yaw amplitude {degrees} deg"
    );
}

#[test]
fn the_mean_drift_grows_with_hs_squared_along_the_waves() {
    // Head seas: the mean surge drift is 1/2 rho g B C_X sum (R_k a_k)^2 astern, the mean of
    // the reflected waves' squared envelope (for a fully reflecting hull, R = 1, that sum is
    // Hs^2/8).
    let motion = ShipMotion {
        heading: 0.0,
        speed: SERVICE_SPEED,
        sway: 0.0,
    };
    for hs in [1.0, 3.25] {
        let mut params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
        params.spectrum.significant_height = hs;
        let mut sea = SeaState::new(params, 0.0, motion).unwrap();
        let steps = 21_600;
        let mut sum = [0.0; 3];
        for n in 0..steps {
            sea.step(n as f64 * 0.5, 0.5, motion).unwrap();
            let l = sea.loads(&motion);
            sum[0] += l.x_drift;
            sum[1] += l.y_drift;
            sum[2] += l.n_drift;
        }
        let components = sea.components();
        let reflected: f64 = components
            .amplitude
            .iter()
            .zip(&components.wavenumber)
            .map(|(a, k)| (a * reflection_coefficient(*k, params.draught)).powi(2))
            .sum();
        let all: f64 = components.amplitude.iter().map(|a| a * a).sum();
        assert!((all / (hs * hs / 8.0) - 1.0).abs() < 0.05, "{all}");
        // The Mariner (T = 9 m) reflects a part of this sea (T0 = 9.7 s, waves of 150 m at the
        // peak): 37 % of its energy, most of it from the short waves of the spectrum's tail.
        assert!(
            reflected < 0.5 * all && reflected > 0.1 * all,
            "{reflected} of {all}"
        );
        let expected = -0.5
            * WATER_DENSITY
            * GRAVITY
            * reflected
            * params.geometry.beam
            * params.drift_coefficient_x;
        let mean_x = sum[0] / steps as f64;
        assert!(
            (mean_x / expected - 1.0).abs() < 0.05,
            "Hs {hs}: mean {mean_x} N, expected {expected} N"
        );
        // Head seas: no sway force, no moment (sin(pi) is not exactly 0: tiny).
        assert!(sum[1].abs() / (steps as f64) < 1e-9 * expected.abs());
        assert!(sum[2].abs() / (steps as f64) < 1e-9 * expected.abs() * 160.93);
    }
    // Waves from port (travelling to starboard): pushed to starboard.
    let mut params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
    params.wave_direction = -PI / 2.0;
    let mut sea = SeaState::new(params, 0.0, motion).unwrap();
    sea.step(0.0, 10.0, motion).unwrap();
    assert!(sea.loads(&motion).y_drift > 0.0);
}

#[test]
fn wind_and_current_take_their_directions_as_documented() {
    let ahead = ShipMotion {
        heading: 0.0,
        speed: SERVICE_SPEED,
        sway: 0.0,
    };
    // A wind from the north on a ship heading north: a head wind, pushing astern.
    let mut params = SeaStateParams {
        wind_speed: 20.0,
        ..SeaStateParams::default()
    };
    let sea = SeaState::new(params, 0.0, ahead).unwrap();
    let l = sea.loads(&ahead);
    assert!(
        l.x_wind < 0.0 && l.y_wind == 0.0 && l.n_wind == 0.0,
        "{l:?}"
    );
    assert!((l.wind_speed_relative - (20.0 + SERVICE_SPEED)).abs() < 1e-12);
    // From the east (starboard beam): pushed to port, relative angle negative.
    params.wind_direction = PI / 2.0;
    let l = SeaState::new(params, 0.0, ahead).unwrap().loads(&ahead);
    assert!(l.y_wind < 0.0 && l.wind_angle_relative < 0.0, "{l:?}");
    // A current setting east, seen from a ship heading north: to starboard.
    let params = SeaStateParams {
        current_speed: 1.0,
        current_direction: PI / 2.0,
        ..SeaStateParams::default()
    };
    let l = SeaState::new(params, 0.0, ahead).unwrap().loads(&ahead);
    assert!(l.current_u.abs() < 1e-15 && (l.current_v - 1.0).abs() < 1e-15);
    // Heading east, the same current is from astern: along the ship.
    let east = ShipMotion {
        heading: PI / 2.0,
        ..ahead
    };
    let l = SeaState::new(params, 0.0, east).unwrap().loads(&east);
    assert!((l.current_u - 1.0).abs() < 1e-15 && l.current_v.abs() < 1e-15);
}

#[test]
fn a_calm_sea_without_wind_and_current_gives_exact_zeros() {
    let motion = ShipMotion {
        heading: 2.0,
        speed: SERVICE_SPEED,
        sway: -0.4,
    };
    let rows = run(SeaStateParams::default(), 0.1, 60.0, 0.1, |_| motion);
    for row in rows {
        for value in row {
            assert_eq!(value.to_bits(), 0.0f64.to_bits(), "{row:?}");
        }
    }
}

#[test]
fn wind_and_current_change_cleanly_in_the_middle_of_a_run() {
    let motion = ShipMotion {
        heading: 0.2,
        speed: SERVICE_SPEED,
        sway: 0.0,
    };
    let mut sea = SeaState::new(stormy(), 0.0, motion).unwrap();
    for n in 0..100 {
        sea.step(n as f64 * 0.1, 0.1, motion).unwrap();
    }
    let gust_before = sea.gust_speed();
    sea.set_wind(25.0, 1.0).unwrap();
    sea.set_current(0.0, 0.0).unwrap();
    let l = sea.loads(&motion);
    assert_eq!((l.current_u, l.current_v), (0.0, 0.0));
    // The gust clock keeps its value: the first step after the change moves it a little.
    sea.step(10.0, 0.1, motion).unwrap();
    let change = (sea.gust_speed() - gust_before * (25.0f64 / 20.0).powf(11.0 / 8.0)).abs();
    assert!(change < 0.2, "the gusts jumped by {change} m/s");
    let error = sea.set_wind(-1.0, 0.0).unwrap_err();
    assert_eq!(error.parameter(), "wind_speed");
    assert_eq!(
        sea.params().wind_speed,
        25.0,
        "refused changes change nothing"
    );
    assert_eq!(
        sea.set_current(f64::NAN, 0.0).unwrap_err().parameter(),
        "current_speed"
    );
}

#[test]
fn a_snapshot_continues_bit_for_bit() {
    let motion = ShipMotion {
        heading: 0.1,
        speed: SERVICE_SPEED,
        sway: 0.05,
    };
    let mut sea = SeaState::new(stormy(), 0.0, motion).unwrap();
    for n in 0..50 {
        sea.step(n as f64 * 0.1, 0.1, motion).unwrap();
    }
    let json = serde_json::to_string(&sea).unwrap();
    let mut copy: SeaState = serde_json::from_str(&json).unwrap();
    assert_eq!(copy, sea);
    for n in 50..100 {
        sea.step(n as f64 * 0.1, 0.1, motion).unwrap();
        copy.step(n as f64 * 0.1, 0.1, motion).unwrap();
        assert_eq!(outputs(&sea, &motion), outputs(&copy, &motion));
    }
}

#[test]
fn bad_parameters_and_inputs_are_refused_by_name() {
    let motion = ShipMotion::default();
    type Change = fn(&mut SeaStateParams);
    let cases: [(Change, &str); 9] = [
        (
            |p| p.spectrum.significant_height = -1.0,
            "significant_height",
        ),
        (|p| p.components = 0, "components"),
        (|p| p.wind_speed = f64::NAN, "wind_speed"),
        (|p| p.current_speed = -0.1, "current_speed"),
        (|p| p.wave_direction = f64::INFINITY, "wave_direction"),
        (|p| p.geometry.lateral_area = 0.0, "lateral_area"),
        (|p| p.wave_yaw_damping = 0.0, "wave_yaw_damping"),
        (
            |p| {
                p.spectrum.significant_height = 2.0;
                p.cutoff_frequency = 0.5;
            },
            "cutoff_frequency",
        ),
        (
            |p| {
                p.spectrum.kind = SpectrumKind::Jonswap;
                p.spectrum.significant_height = 2.0;
                p.spectrum.peak_period = 20.0;
            },
            "peak_period",
        ),
    ];
    for (change, name) in cases {
        let mut params = SeaStateParams::default();
        change(&mut params);
        let error = SeaState::new(params, 0.0, motion).unwrap_err();
        assert_eq!(error.parameter(), name, "{error}");
    }
    let mut sea = SeaState::new(SeaStateParams::default(), 0.0, motion).unwrap();
    let bad = ShipMotion {
        speed: -1.0,
        ..motion
    };
    assert_eq!(sea.step(0.0, 0.1, bad).unwrap_err().parameter(), "U");
}

#[test]
fn the_hull_reflects_short_waves_and_lets_long_ones_pass() {
    // Ursell's barrier: R(kT) from pi I1 / sqrt((pi I1)^2 + K1^2), checked against values of
    // I1 and K1 from tables (Abramowitz and Stegun, table 9.8): at x = 1, I1 = 0.565159104,
    // K1 = 0.601907230; at x = 2, I1 = 1.590636855, K1 = 0.139865882.
    let expected = |i1: f64, k1: f64| PI * i1 / (PI * i1).hypot(k1);
    let r1 = reflection_coefficient(1.0 / 9.0, 9.0);
    let r2 = reflection_coefficient(2.0 / 9.0, 9.0);
    assert!(
        (r1 - expected(0.565159104, 0.601907230)).abs() < 1e-8,
        "{r1}"
    );
    assert!(
        (r2 - expected(1.590636855, 0.139865882)).abs() < 1e-8,
        "{r2}"
    );
    // The limits: all of a short wave, none of a long one, and monotone between.
    assert!(reflection_coefficient(10.0, 9.0) > 0.999_999);
    assert!(reflection_coefficient(1e-4, 9.0) < 1e-3);
    let mut last = 0.0;
    for n in 1..200 {
        let r = reflection_coefficient(n as f64 * 0.01, 9.0);
        assert!(r >= last, "not monotone at k = {}", n as f64 * 0.01);
        last = r;
    }
    assert_eq!(reflection_coefficient(0.0, 9.0), 0.0);
}

#[test]
fn the_wave_yaw_rate_is_the_derivative_of_the_wave_yaw() {
    // Central differences of psi_wave over 1 ms against the analytic r_wave, for a ship in
    // head-on, beam and following seas (three encounter frequencies).
    for heading in [0.0, 1.2, 3.5] {
        let motion = ShipMotion {
            heading,
            speed: SERVICE_SPEED,
            sway: 0.3,
        };
        let params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
        let mut sea = SeaState::new(params, 0.0, motion).unwrap();
        let dt = 1e-3;
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        let mut previous = sea.waves().yaw;
        let mut previous_rate = sea.waves().yaw_rate;
        for n in 0..60_000 {
            sea.step(f64::from(n) * dt, dt, motion).unwrap();
            let now = sea.waves();
            if n % 2 == 1 {
                // previous_rate is the rate at the midpoint of [now - 2 dt, now].
                let difference = (now.yaw - previous) / (2.0 * dt);
                worst = worst.max((difference - previous_rate).abs());
                largest = largest.max(previous_rate.abs());
                previous = now.yaw;
            } else {
                previous_rate = now.yaw_rate;
            }
        }
        assert!(
            largest > 1e-3,
            "heading {heading}: r_wave up to {largest} rad/s"
        );
        assert!(
            worst < 1e-5 * largest,
            "heading {heading}: |difference - r_wave| up to {worst:e} of {largest:e} rad/s"
        );
    }
}

#[test]
fn calm_water_has_no_wave_yaw_rate() {
    let motion = ShipMotion {
        heading: 0.4,
        speed: SERVICE_SPEED,
        sway: 0.0,
    };
    let mut params = sea_state_5(SpectrumKind::IttcPiersonMoskowitz, 9.7);
    params.spectrum.significant_height = 0.0;
    let mut sea = SeaState::new(params, 0.0, motion).unwrap();
    for n in 0..10 {
        sea.step(f64::from(n) * 0.1, 0.1, motion).unwrap();
        assert_eq!(sea.waves().yaw_rate.to_bits(), 0.0f64.to_bits());
    }
}
