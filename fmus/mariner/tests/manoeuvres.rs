//! IMO standard manoeuvres on the Mariner model.

use mariner::manoeuvres::{TrialConfig, TrialError, turning_circle, zigzag};
use mariner::{HullParams, RudderMode};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn config(mode: RudderMode) -> TrialConfig {
    TrialConfig {
        mode,
        ..TrialConfig::default()
    }
}

#[test]
fn turning_circle_35_deg() {
    let tc = turning_circle(35.0 * DEG, &config(RudderMode::Direct)).unwrap();
    // Measured: advance 547.5 m, transfer 420.9 m, tactical diameter 1030.1 m, steady radius
    // 555.7 m, steady r 0.6195 deg/s, U 6.009 m/s.
    assert!(
        (tc.advance_90 - 547.5).abs() < 5.0,
        "advance {}",
        tc.advance_90
    );
    assert!(
        (tc.transfer_90 - 420.9).abs() < 5.0,
        "transfer {}",
        tc.transfer_90
    );
    assert!(
        (tc.tactical_diameter_180 - 1030.1).abs() < 10.0,
        "tactical diameter {}",
        tc.tactical_diameter_180
    );
    assert!(
        (tc.steady_turning_radius - 555.7).abs() < 5.0,
        "radius {}",
        tc.steady_turning_radius
    );
    assert!(tc.steady_yaw_rate > 0.0);
    // Geometry a turning circle must have, independent of the exact numbers.
    assert!(tc.advance_90 > tc.transfer_90);
    assert!(tc.tactical_diameter_180 > 2.0 * tc.transfer_90);
    assert!(tc.tactical_diameter_180 > 1.5 * tc.steady_turning_radius);
    assert!(tc.tactical_diameter_180 < 2.5 * tc.steady_turning_radius);
    assert!(tc.steady_speed < 7.7175 && tc.steady_speed > 5.0);
    assert!(tc.time_90 > 0.0 && tc.time_180 > tc.time_90);
    approx::assert_relative_eq!(
        tc.steady_turning_radius,
        tc.steady_speed / tc.steady_yaw_rate,
        max_relative = 1e-12
    );

    // The track starts at the origin heading north and ends after the steady window.
    let first = tc.track[0];
    assert_eq!(
        (first.t, first.north, first.east, first.heading),
        (0.0, 0.0, 0.0, 0.0)
    );
    let last = tc.track.last().unwrap();
    assert!(last.heading >= 1000.0 * DEG);

    // Steady state: two points 180 deg apart in heading are a diameter apart.
    let at = |h: f64| {
        *tc.track
            .iter()
            .min_by(|a, b| (a.heading - h).abs().total_cmp(&(b.heading - h).abs()))
            .unwrap()
    };
    let (p, q) = (at(810.0 * DEG), at(990.0 * DEG));
    let diameter = (p.north - q.north).hypot(p.east - q.east);
    approx::assert_relative_eq!(
        diameter,
        2.0 * tc.steady_turning_radius,
        max_relative = 0.005
    );

    // The interpolated advance lies between the recorded samples around 90 deg.
    let i = tc
        .track
        .iter()
        .position(|p| p.heading >= 90.0 * DEG)
        .unwrap();
    let (a, b) = (tc.track[i - 1], tc.track[i]);
    let (lo, hi) = (a.north.min(b.north), a.north.max(b.north));
    assert!(lo - 1e-9 <= tc.advance_90 && tc.advance_90 <= hi + 1e-9);
    assert!(lo - 1e-9 <= tc.advance_90 && hi - lo < 1.0);
    assert!(tc.time_90 >= a.t && tc.time_90 <= b.t);
}

#[test]
fn turning_circle_port_mirrors_starboard() {
    let stbd = turning_circle(35.0 * DEG, &config(RudderMode::Direct)).unwrap();
    let port = turning_circle(-35.0 * DEG, &config(RudderMode::Direct)).unwrap();
    assert!(port.steady_yaw_rate < 0.0);
    // Distances are reported towards the turn, so they compare directly.
    for (s, p) in [
        (stbd.advance_90, port.advance_90),
        (stbd.transfer_90, port.transfer_90),
        (stbd.tactical_diameter_180, port.tactical_diameter_180),
        (stbd.steady_turning_radius, port.steady_turning_radius),
    ] {
        assert!(p > 0.0);
        approx::assert_relative_eq!(s, p, max_relative = 0.06);
    }
    // The bias favours starboard turns.
    assert!(port.tactical_diameter_180 > stbd.tactical_diameter_180);
    // The port track really goes west.
    assert!(port.track.iter().any(|p| p.east < -500.0));
}

#[test]
fn servo_turning_circle_counts_from_the_execute() {
    let direct = turning_circle(35.0 * DEG, &config(RudderMode::Direct)).unwrap();
    let servo = turning_circle(35.0 * DEG, &config(RudderMode::InternalServo)).unwrap();
    // The rudder needs 7 s to reach 35 deg at 5 deg/s: more advance, later 90 deg.
    assert!(servo.advance_90 > direct.advance_90 + 10.0);
    assert!(servo.time_90 > direct.time_90);
    let at_3s = servo.track.iter().find(|p| p.t >= 3.0 - 1e-9).unwrap();
    approx::assert_relative_eq!(at_3s.rudder, 15.0 * DEG, max_relative = 1e-9);
    // Same steady turn once the rudder is over.
    approx::assert_relative_eq!(
        servo.steady_turning_radius,
        direct.steady_turning_radius,
        max_relative = 1e-3
    );
}

#[test]
fn smaller_rudder_gives_larger_circle() {
    let c = config(RudderMode::Direct);
    let r20 = turning_circle(20.0 * DEG, &c).unwrap();
    let r35 = turning_circle(35.0 * DEG, &c).unwrap();
    assert!(r20.tactical_diameter_180 > r35.tactical_diameter_180);
    assert!(r20.steady_turning_radius > r35.steady_turning_radius);
    assert!(
        r20.steady_speed > r35.steady_speed,
        "harder turn, more speed loss"
    );
    // Measured: 0.5941 deg/s at 6.359 m/s.
    assert!((r20.steady_yaw_rate / DEG - 0.594).abs() < 0.005);
    assert!((r20.steady_speed - 6.36).abs() < 0.05);
}

#[test]
fn zigzag_20_20() {
    let zz = zigzag(20.0 * DEG, 20.0 * DEG, &config(RudderMode::Direct)).unwrap();
    // Measured: first 4.40 deg, second 3.68 deg.
    let (o1, o2) = (zz.first_overshoot / DEG, zz.second_overshoot / DEG);
    assert!((o1 - 4.40).abs() < 0.1, "first overshoot {o1} deg");
    assert!((o2 - 3.68).abs() < 0.1, "second overshoot {o2} deg");
    assert_eq!(zz.overshoots.len(), 4);
    assert_eq!(zz.reversal_times.len(), 5);
    assert_eq!(zz.peak_times.len(), 4);
    assert_eq!(zz.initial_turning_time, zz.reversal_times[0]);
    assert!(zz.overshoots.iter().all(|o| *o > 0.0 && *o < 15.0 * DEG));
    for k in 0..4 {
        assert!(zz.reversal_times[k] < zz.peak_times[k]);
        assert!(zz.peak_times[k] < zz.reversal_times[k + 1]);
    }

    // Check the figures against the track itself.
    let tr = &zz.track;
    let max_psi = tr
        .iter()
        .filter(|p| p.t < zz.reversal_times[1])
        .map(|p| p.heading)
        .fold(f64::MIN, f64::max);
    approx::assert_relative_eq!(
        max_psi - 20.0 * DEG,
        zz.first_overshoot,
        max_relative = 1e-12
    );
    let min_psi = tr
        .iter()
        .filter(|p| p.t < zz.reversal_times[2])
        .map(|p| p.heading)
        .fold(f64::MAX, f64::min);
    approx::assert_relative_eq!(
        -20.0 * DEG - min_psi,
        zz.second_overshoot,
        max_relative = 1e-12
    );
    // Rudder starts at +20 (starboard first), reversed after the first switch.
    assert_eq!(tr[1].rudder, 20.0 * DEG);
    let after = tr
        .iter()
        .find(|p| p.t > zz.reversal_times[0] + 0.1)
        .unwrap();
    assert_eq!(after.rudder, -20.0 * DEG);
    // Reversals happen within one sample of the switch heading.
    for (k, t) in zz.reversal_times.iter().enumerate() {
        let p = tr.iter().find(|p| p.t >= *t - 1e-9).unwrap();
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert!((sign * p.heading - 20.0 * DEG).abs() < 0.05 * DEG);
    }
}

#[test]
fn zigzag_port_first_and_servo() {
    let direct = config(RudderMode::Direct);
    let stbd = zigzag(20.0 * DEG, 20.0 * DEG, &direct).unwrap();
    let port = zigzag(-20.0 * DEG, 20.0 * DEG, &direct).unwrap();
    // Port first: heading goes negative first, overshoots similar up to the bias.
    let first_turn = port.track.iter().find(|p| p.t >= 10.0).unwrap();
    assert!(first_turn.heading < 0.0);
    approx::assert_relative_eq!(
        port.first_overshoot,
        stbd.first_overshoot,
        max_relative = 0.25
    );
    // With a 5 deg/s rudder the reversal takes 8 s: much larger overshoots.
    let servo = zigzag(20.0 * DEG, 20.0 * DEG, &config(RudderMode::InternalServo)).unwrap();
    assert!(servo.first_overshoot > stbd.first_overshoot + 1.0 * DEG);
    assert!(servo.second_overshoot > stbd.second_overshoot + 1.0 * DEG);
    // Measured: 7.78 and 6.32 deg.
    assert!((servo.first_overshoot / DEG - 7.78).abs() < 0.15);
    assert!((servo.second_overshoot / DEG - 6.32).abs() < 0.15);
}

#[test]
fn trial_errors() {
    let c = TrialConfig::default();
    let name = |e: TrialError| match e {
        TrialError::Param(p) => p.parameter(),
        other => panic!("unexpected {other:?}"),
    };
    assert_eq!(name(turning_circle(0.0, &c).unwrap_err()), "rudder");
    assert_eq!(name(turning_circle(f64::NAN, &c).unwrap_err()), "rudder");
    assert_eq!(name(zigzag(0.1, 0.0, &c).unwrap_err()), "heading_switch");
    let bad = TrialConfig {
        sample_step: 0.0,
        ..c
    };
    assert_eq!(name(zigzag(0.1, 0.1, &bad).unwrap_err()), "sample_step");
    let bad = TrialConfig {
        params: HullParams {
            length: -1.0,
            ..HullParams::default()
        },
        ..c
    };
    assert_eq!(name(turning_circle(0.1, &bad).unwrap_err()), "length");
    let short = TrialConfig {
        max_time: 50.0,
        ..c
    };
    assert!(matches!(
        turning_circle(0.5, &short),
        Err(TrialError::NotReached { max_time: 50.0, .. })
    ));
    // A 1 deg rudder against a 20 deg switch heading never gets there in 10 minutes... the
    // hull's bias turns it to starboard, so a port-first trial cannot reach -20 deg.
    let ten_min = TrialConfig {
        max_time: 600.0,
        ..c
    };
    assert!(matches!(
        zigzag(-DEG, 20.0 * DEG, &ten_min),
        Err(TrialError::NotReached { .. })
    ));
}
