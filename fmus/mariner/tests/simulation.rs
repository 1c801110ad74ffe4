//! Behaviour of the `Mariner` simulation type.

use mariner::manoeuvres::straight_course_trim;
use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};

const DEG: f64 = std::f64::consts::PI / 180.0;
const U0: f64 = 7.7175;

fn ship(mode: RudderMode) -> Mariner {
    Mariner::new(
        HullParams::default(),
        mode,
        InitialConditions::default(),
        DEFAULT_INTEGRATOR_STEP,
        0.0,
    )
    .unwrap()
}

/// Holds `rudder` for `seconds` with a 0.1 s communication step.
fn hold(ship: &mut Mariner, rudder: f64, seconds: f64) {
    let n = (seconds / 0.1).round() as usize;
    for _ in 0..n {
        ship.step(rudder, 0.1);
    }
}

#[test]
fn twenty_degree_rudder_from_straight_course() {
    // The paper-relevant fact: +20 deg held from a straight course at U0.
    for mode in [RudderMode::Direct, RudderMode::InternalServo] {
        let mut s = ship(mode);
        hold(&mut s, 20.0 * DEG, 1500.0);
        let r = s.yaw_rate() / DEG;
        // Measured: 0.5941 deg/s and 6.359 m/s.
        assert!(
            (r - 0.594).abs() < 0.005,
            "{mode:?}: steady yaw rate {r} deg/s"
        );
        assert!(
            (s.speed() - 6.36).abs() < 0.05,
            "{mode:?}: steady speed {} m/s",
            s.speed()
        );
        assert!(
            s.heading() > 2.0 * std::f64::consts::TAU,
            "heading not wrapped"
        );
        assert!(s.surge_perturbation() < 0.0);
    }
}

#[test]
fn positive_rudder_turns_to_starboard() {
    let mut s = ship(RudderMode::Direct);
    hold(&mut s, 10.0 * DEG, 60.0);
    assert!(s.yaw_rate() > 0.0);
    assert!(s.heading() > 0.0);
    assert!(s.east() > 0.0, "turning to starboard from north goes east");
    let mut s = ship(RudderMode::Direct);
    hold(&mut s, -10.0 * DEG, 60.0);
    assert!(s.yaw_rate() < 0.0);
    assert!(s.heading() < 0.0);
    assert!(s.east() < 0.0);
}

#[test]
fn symmetric_turns_up_to_bias() {
    let mut stbd = ship(RudderMode::Direct);
    let mut port = ship(RudderMode::Direct);
    hold(&mut stbd, 20.0 * DEG, 1500.0);
    hold(&mut port, -20.0 * DEG, 1500.0);
    let (rs, rp) = (stbd.yaw_rate(), port.yaw_rate());
    assert!(rs > 0.0 && rp < 0.0, "opposite signs: {rs} {rp}");
    let ratio = rs.abs() / rp.abs();
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "magnitudes differ: ratio {ratio}"
    );
    // ... but not identical: the hull is biased (the trim rudder is negative, so a positive
    // rudder turns a little faster than a negative one).
    assert!(ratio > 1.0 + 1e-4, "bias missing: ratio {ratio}");
    approx::assert_relative_eq!(stbd.speed(), port.speed(), max_relative = 0.02);
}

#[test]
fn speed_drops_in_a_turn() {
    let mut s = ship(RudderMode::Direct);
    let mut last = s.speed();
    approx::assert_relative_eq!(last, U0, max_relative = 1e-12);
    // Monotone drop over the first minute, then well below U0.
    for _ in 0..60 {
        hold(&mut s, 35.0 * DEG, 1.0);
        assert!(s.speed() < last, "speed rose at t = {}", s.time());
        last = s.speed();
    }
    hold(&mut s, 35.0 * DEG, 600.0);
    assert!(s.speed() < 0.85 * U0, "speed {}", s.speed());
    // Straight ahead it recovers towards U0 again.
    hold(
        &mut s,
        straight_course_trim(&HullParams::default()).unwrap().rudder,
        2000.0,
    );
    assert!((s.speed() - U0).abs() < 0.05, "speed {}", s.speed());
}

#[test]
fn trim_rudder_keeps_a_straight_course() {
    let trim = straight_course_trim(&HullParams::default()).unwrap();
    // MSS sign (= positive-yaw API sign): about -1.108 deg; internal delta = +1.108 deg.
    assert!(
        (trim.rudder / DEG + 1.108).abs() < 0.01,
        "trim {} deg",
        trim.rudder / DEG
    );
    assert!(trim.sway > 0.0 && trim.sway < 0.05);
    assert!(trim.surge.abs() < 0.01);

    // Independent check by simulation: a secant search on the rudder for zero steady yaw
    // rate (1500 s from a straight course at U0).
    let steady_r = |rudder: f64| {
        let mut s = ship(RudderMode::Direct);
        hold(&mut s, rudder, 1500.0);
        s.yaw_rate()
    };
    let (mut a, mut b) = (0.0, -2.0 * DEG);
    let (mut fa, mut fb) = (steady_r(a), steady_r(b));
    // Zero rudder does not keep the course.
    assert!(fa.abs() > 1e-4, "zero rudder steady r = {fa}");
    for _ in 0..8 {
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = steady_r(b);
        if fb.abs() < 1e-10 {
            break;
        }
    }
    assert!(
        (b - trim.rudder).abs() < 1e-3 * DEG,
        "{} vs {}",
        b,
        trim.rudder
    );

    // And the trim state itself is an equilibrium.
    let init = InitialConditions {
        surge: trim.surge,
        sway: trim.sway,
        rudder: trim.rudder,
        ..Default::default()
    };
    let mut s = Mariner::new(HullParams::default(), RudderMode::Direct, init, 0.05, 0.0).unwrap();
    let d = s.state_derivative(trim.rudder);
    assert!(d[0].abs() < 1e-12 && d[1].abs() < 1e-12 && d[2].abs() < 1e-12);
    hold(&mut s, trim.rudder, 600.0);
    assert!(s.heading().abs() < 1e-8, "heading {}", s.heading());
}

/// Piecewise-constant rudder changing only at multiples of 0.1 s.
fn schedule(k: usize) -> f64 {
    let t = k as f64 * 0.1;
    let slow = 15.0 * DEG * (t / 40.0).sin();
    let steps = if (k / 350) % 2 == 0 { 5.0 } else { -8.0 };
    slow + steps * DEG
}

fn run_schedule(mode: RudderMode, comm: f64) -> Mariner {
    let mut s = ship(mode);
    let per = (0.1 / comm).round() as usize;
    for k in 0..6000 {
        for _ in 0..per {
            s.step(schedule(k), comm);
        }
    }
    s
}

#[test]
fn communication_step_independence() {
    for mode in [RudderMode::Direct, RudderMode::InternalServo] {
        let coarse = run_schedule(mode, 0.1);
        let fine = run_schedule(mode, 0.01);
        // Time is summed without drift.
        assert_eq!(coarse.time(), 600.0);
        assert_eq!(fine.time(), 600.0);
        let dpsi = (coarse.heading() - fine.heading()).abs();
        assert!(dpsi < 1e-6, "{mode:?}: heading differs by {dpsi} rad");
        assert!((coarse.north() - fine.north()).abs() < 1e-3);
        assert!((coarse.east() - fine.east()).abs() < 1e-3);
        // The schedule really turns the ship.
        assert!(coarse.heading().abs() > 0.5);
    }
}

#[test]
fn step_lands_on_communication_points() {
    let mut s = ship(RudderMode::Direct);
    s.step(0.1, 0.13); // 3 substeps of 0.04333 s
    assert_eq!(s.time(), 0.13);
    s.step(0.1, 0.0);
    s.step(0.1, -1.0);
    s.step(0.1, f64::NAN);
    assert_eq!(s.time(), 0.13, "non-positive dt is a no-op");
    let mut t = Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        InitialConditions::default(),
        0.05,
        12.5,
    )
    .unwrap();
    t.step(0.0, 1.0);
    assert_eq!(t.time(), 13.5);

    // Equal substeps: 0.15 s with h = 0.05 is 3 substeps (not 4 because of rounding), so it
    // equals three steps of 0.05.
    let mut a = ship(RudderMode::Direct);
    let mut b = ship(RudderMode::Direct);
    a.step(0.2, 0.15);
    for _ in 0..3 {
        b.step(0.2, 0.05);
    }
    for (x, y) in a.state().iter().zip(b.state()) {
        approx::assert_relative_eq!(*x, y, max_relative = 1e-13, epsilon = 1e-16);
    }
}

#[test]
fn rudder_modes() {
    // Direct: the rudder angle is the input at once, not saturated.
    let mut d = ship(RudderMode::Direct);
    d.step(60.0 * DEG, 0.1);
    assert_eq!(d.rudder_angle(), 60.0 * DEG);
    assert_eq!(d.state()[6], -60.0 * DEG);

    // Servo: 5 deg/s, then saturates at 40 deg.
    let mut s = ship(RudderMode::InternalServo);
    s.step(20.0 * DEG, 1.0);
    approx::assert_relative_eq!(s.rudder_angle(), 5.0 * DEG, max_relative = 1e-12);
    hold(&mut s, 60.0 * DEG, 20.0);
    approx::assert_relative_eq!(s.rudder_angle(), 40.0 * DEG, max_relative = 1e-6);
    assert!(s.rudder_angle() <= 40.0 * DEG + 1e-12);
    // Small commands: first order with unit gain.
    let mut s = ship(RudderMode::InternalServo);
    s.step(1.0 * DEG, 3.0);
    let expected = 1.0 * DEG * (1.0 - (-3.0_f64).exp());
    approx::assert_relative_eq!(s.rudder_angle(), expected, max_relative = 1e-6);
}

#[test]
fn accessors_follow_the_conventions() {
    let init = InitialConditions {
        heading: 0.3,
        north: 100.0,
        east: -50.0,
        surge: -0.5,
        sway: 0.2,
        yaw_rate: 0.01,
        rudder: 0.05,
    };
    let s = Mariner::new(
        HullParams::default(),
        RudderMode::InternalServo,
        init,
        0.05,
        2.0,
    )
    .unwrap();
    assert_eq!(s.time(), 2.0);
    assert_eq!(s.heading(), 0.3);
    assert_eq!(s.north(), 100.0);
    assert_eq!(s.east(), -50.0);
    assert_eq!(s.surge_perturbation(), -0.5);
    assert_eq!(s.sway(), 0.2);
    assert_eq!(s.yaw_rate(), 0.01);
    assert_eq!(s.rudder_angle(), 0.05);
    assert_eq!(s.state(), [-0.5, 0.2, 0.01, 100.0, -50.0, 0.3, -0.05]);
    approx::assert_relative_eq!(s.speed(), ((U0 - 0.5_f64).powi(2) + 0.04).sqrt());
    assert_eq!(s.mode(), RudderMode::InternalServo);
    assert_eq!(s.integrator_step(), 0.05);
    assert_eq!(*s.params(), HullParams::default());
}

#[test]
fn serde_round_trip_continues_bit_identically() {
    for mode in [RudderMode::Direct, RudderMode::InternalServo] {
        let mut a = ship(mode);
        for k in 0..3000 {
            a.step(schedule(k), 0.1);
        }
        let json = serde_json::to_string(&a).unwrap();
        let mut b: Mariner = serde_json::from_str(&json).unwrap();
        assert_eq!(a, b);
        for k in 3000..6000 {
            a.step(schedule(k), 0.1);
            b.step(schedule(k), 0.1);
        }
        for (x, y) in a.state().iter().zip(b.state()) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
        assert_eq!(a.time().to_bits(), b.time().to_bits());
        assert_eq!(a, b);
        // Clone is a snapshot too.
        let c = a.clone();
        a.step(0.1, 0.1);
        assert_ne!(a, c);
    }
}

#[test]
fn parameter_validation_names_the_parameter() {
    let good = HullParams::default();
    assert!(good.validate().is_ok());
    let bad = |p: HullParams| p.validate().unwrap_err().parameter();
    assert_eq!(
        bad(HullParams {
            length: 0.0,
            ..good
        }),
        "length"
    );
    assert_eq!(
        bad(HullParams {
            length: f64::NAN,
            ..good
        }),
        "length"
    );
    assert_eq!(
        bad(HullParams {
            design_speed_u0: -1.0,
            ..good
        }),
        "design_speed_u0"
    );
    assert_eq!(
        bad(HullParams {
            design_speed_u0: f64::INFINITY,
            ..good
        }),
        "design_speed_u0"
    );
    assert_eq!(
        bad(HullParams {
            rudder_limit: 0.0,
            ..good
        }),
        "rudder_limit"
    );
    assert_eq!(
        bad(HullParams {
            rudder_limit: 2.0,
            ..good
        }),
        "rudder_limit"
    );
    assert_eq!(
        bad(HullParams {
            rudder_rate_limit: -0.1,
            ..good
        }),
        "rudder_rate_limit"
    );
    let msg = HullParams {
        length: -3.0,
        ..good
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(msg.contains("length") && msg.contains("-3"), "{msg}");

    let new = |p: HullParams, init: InitialConditions, h: f64, t0: f64| {
        Mariner::new(p, RudderMode::Direct, init, h, t0).map(|_| ())
    };
    let ic = InitialConditions::default();
    assert!(new(good, ic, 0.05, 0.0).is_ok());
    for h in [0.0, -0.05, f64::NAN, f64::INFINITY] {
        assert_eq!(
            new(good, ic, h, 0.0).unwrap_err().parameter(),
            "integrator_step"
        );
    }
    assert_eq!(
        new(good, ic, 0.05, f64::NAN).unwrap_err().parameter(),
        "start_time"
    );
    assert_eq!(
        new(
            HullParams {
                rudder_rate_limit: 0.0,
                ..good
            },
            ic,
            0.05,
            0.0
        )
        .unwrap_err()
        .parameter(),
        "rudder_rate_limit"
    );
    let nan_heading = InitialConditions {
        heading: f64::NAN,
        ..ic
    };
    assert_eq!(
        new(good, nan_heading, 0.05, 0.0).unwrap_err().parameter(),
        "heading"
    );
    let inf_rudder = InitialConditions {
        rudder: f64::INFINITY,
        ..ic
    };
    assert_eq!(
        new(good, inf_rudder, 0.05, 0.0).unwrap_err().parameter(),
        "rudder"
    );
    let stopped = InitialConditions { surge: -U0, ..ic };
    assert_eq!(
        new(good, stopped, 0.05, 0.0).unwrap_err().parameter(),
        "surge"
    );
}
