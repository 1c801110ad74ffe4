//! The paper's fault runs B6-1/2/3 (Figs. 13-15) against the healthy run A1-1 (Fig. 12), and
//! the compensator's anti-windup.
//!
//! Oscillation measure: the total variation of the gear command `delta_c` over the run
//! ([`closed_loop::Metrics::command_total_variation_deg`]). The number of reversals is not used for
//! it: the faulted loop swings slowly and widely, with fewer but far larger reversals.

mod common;

use closed_loop::{Compensation, LoopScenario, Metrics};
use rcs::CompensatorParams;
use steering_gear::Faults;

struct PaperRuns {
    a1_1: Metrics,
    b6_1: Metrics,
    b6_2: Metrics,
    b6_3: Metrics,
}

fn paper_runs() -> PaperRuns {
    let [a1_1, b6_1, b6_2, b6_3] = LoopScenario::paper_runs().map(|s| {
        let m = common::run(&s).metrics;
        eprintln!("{}: {m:?}", s.name);
        m
    });
    PaperRuns {
        a1_1,
        b6_1,
        b6_2,
        b6_3,
    }
}

#[test]
fn b6_1_the_faulted_gear_makes_the_command_oscillate() {
    let runs = paper_runs();
    let healthy = runs.a1_1.command_total_variation_deg;
    let faulted = runs.b6_1.command_total_variation_deg;
    assert!(
        faulted > 3.0 * healthy,
        "total variation {faulted} deg vs {healthy} deg healthy"
    );
    // The oscillation costs heading accuracy, too.
    assert!(runs.b6_1.heading_iae_deg_s > 1.5 * runs.a1_1.heading_iae_deg_s);
}

#[test]
fn b6_2_and_b6_3_compensators_halve_the_oscillation_and_restore_the_heading() {
    let runs = paper_runs();
    let faulted = runs.b6_1.command_total_variation_deg;
    let healthy_iae = runs.a1_1.heading_iae_deg_s;
    let faulted_gap = (runs.b6_1.heading_iae_deg_s - healthy_iae).abs();
    for (name, m) in [("B6-2 (C1)", &runs.b6_2), ("B6-3 (C2)", &runs.b6_3)] {
        let tv = m.command_total_variation_deg;
        assert!(
            tv <= 0.5 * faulted,
            "{name}: total variation {tv} deg vs {faulted} deg uncompensated"
        );
        let gap = (m.heading_iae_deg_s - healthy_iae).abs();
        assert!(
            gap < 0.25 * faulted_gap,
            "{name}: IAE {} vs healthy {healthy_iae} and uncompensated {}",
            m.heading_iae_deg_s,
            runs.b6_1.heading_iae_deg_s
        );
        // Back to course keeping at the end, as the healthy ship.
        assert!(m.steady_error_deg < 0.2, "{name}: {m:?}");
    }
}

#[test]
fn c1_reacts_more_strongly_to_the_fault_than_c2() {
    let runs = paper_runs();
    assert!(
        runs.b6_2.max_abs_c_deg > runs.b6_3.max_abs_c_deg,
        "max |c|: C1 {} deg, C2 {} deg",
        runs.b6_2.max_abs_c_deg,
        runs.b6_3.max_abs_c_deg
    );
    assert!(
        runs.b6_2.rms_c_deg > runs.b6_3.rms_c_deg,
        "rms c: C1 {} deg, C2 {} deg",
        runs.b6_2.rms_c_deg,
        runs.b6_3.rms_c_deg
    );
}

/// K1 down 70 % at 20 s: the telemotor then runs at 1.2 deg/s whatever the command, so the
/// rudder cannot follow the model during the swing and the residual cannot vanish.
fn k1_only(compensation: Compensation) -> LoopScenario {
    LoopScenario {
        name: "K1 -70 %".into(),
        faults: Faults {
            f1: 0.3,
            t1: 20.0,
            f2: 1.0,
            t2: 0.0,
        },
        ..LoopScenario::a1_1()
    }
    .with_compensation(compensation)
}

#[test]
fn anti_windup_keeps_c_within_its_bound_when_the_residual_cannot_vanish() {
    for compensation in [Compensation::C1, Compensation::C2] {
        let scenario = k1_only(compensation);
        let bound = scenario.config.compensator.bound_deg;
        let result = common::run(&scenario);
        let max_c = result.metrics.max_abs_c_deg;
        assert!(
            max_c <= bound,
            "{compensation:?}: max |c| {max_c} > {bound}"
        );
        assert!(max_c > 0.5, "{compensation:?}: the compensator never acted");
        assert!(
            result.metrics.steady_error_deg < 0.2,
            "{compensation:?}: {:?}",
            result.metrics
        );
    }
}

#[test]
fn without_anti_windup_the_paper_law_winds_up() {
    // The pure C1 of the paper: no leak, no freeze, no rate limit, a bound far out of reach.
    let mut scenario = k1_only(Compensation::C1);
    scenario.config.compensator = CompensatorParams {
        bound_deg: 1000.0,
        leak_time_s: None,
        gear_lag_limit_deg: None,
        rate_limit_deg_s: None,
        ..scenario.config.compensator
    };
    let wound_up = common::run(&scenario).metrics;
    let guarded = common::run(&k1_only(Compensation::C1)).metrics;
    eprintln!("pure law: {wound_up:?}\nwith anti-windup: {guarded:?}");
    assert!(
        wound_up.max_abs_c_deg > 2.0 * CompensatorParams::default().bound_deg,
        "{wound_up:?}"
    );
    assert!(wound_up.heading_iae_deg_s > guarded.heading_iae_deg_s);
}
