//! The fuzzy autopilot on the Mariner with the healthy steering gear (run A1-1).

mod common;

use closed_loop::LoopScenario;

#[test]
fn a1_1_meets_the_autopilot_targets() {
    let result = common::run(&LoopScenario::a1_1());
    let m = result.metrics;
    eprintln!("A1-1: {m:?}");
    // No overshoot to speak of, although the hull's bias pushes the ship past the new course.
    assert!(m.overshoot_deg <= 0.5, "overshoot {} deg", m.overshoot_deg);
    // 27 deg of the 30 deg change within 90 s.
    let t90 = m.t90_s.expect("never reached 90 % of the change");
    assert!(t90 <= 90.0, "t90 {t90} s");
    // Course keeping over the last 60 s of 300 s, including the dead-band limit cycle.
    assert!(
        m.steady_error_deg < 0.2,
        "steady error {} deg",
        m.steady_error_deg
    );
    // A helmsman's command: few, well separated reversals and little movement beyond the
    // manoeuvre itself (35 deg out, back through zero to the counter rudder, then the trim).
    assert!(
        m.command_reversals <= 25,
        "{} reversals",
        m.command_reversals
    );
    let shortest = m.shortest_reversal_interval_s.expect("no reversals at all");
    assert!(shortest >= 5.0, "reversals {shortest} s apart: chattering");
    assert!(
        m.command_total_variation_deg <= 100.0,
        "total variation {} deg",
        m.command_total_variation_deg
    );
    // Without a compensator the gear gets exactly the autopilot command.
    assert!(
        result
            .samples
            .iter()
            .all(|s| s.c == 0.0 && s.delta_c == s.u)
    );
}

#[test]
fn the_trim_is_learnt_and_held_on_a_long_run() {
    let scenario = LoopScenario {
        duration_s: 600.0,
        ..LoopScenario::a1_1()
    };
    let result = common::run(&scenario);
    let m = result.metrics;
    assert!(m.steady_error_deg < 0.2, "{m:?}");
    // The mean rudder over the final window is the straight-course trim of the hull
    // (about -1.1 deg; the dead band makes the rudder alternate around it).
    let tail: Vec<f64> = result
        .samples
        .iter()
        .filter(|s| s.t >= 400.0)
        .map(|s| s.delta)
        .collect();
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    assert!((mean + 1.108).abs() < 0.3, "mean rudder {mean} deg");
}

#[test]
fn a_port_course_change_is_as_good() {
    let scenario = LoopScenario {
        name: "A1-1 port".into(),
        course_change_deg: -30.0,
        ..LoopScenario::a1_1()
    };
    let m = common::run(&scenario).metrics;
    assert!(m.overshoot_deg <= 0.5, "{m:?}");
    assert!(m.t90_s.is_some_and(|t| t <= 90.0), "{m:?}");
    assert!(m.steady_error_deg < 0.2, "{m:?}");
}
