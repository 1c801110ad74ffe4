//! Scenario events on the coupled system: overrides and biases on connected and unconnected
//! variables, and their release, through the real FMUs.

mod common;

use cosim::execution::{self, Execution, Recorder, ScenarioEvents, TimedEvent};
use cosim::scenario::Action;
use cosim::ssp::Value;

#[test]
fn biases_add_to_the_value_once_and_releases_restore_it() {
    let (mut execution, parameters) = common::load_experiment("a1-1");
    let probe = |e: &Execution, path: &str| e.probe(path).unwrap();
    let (psi_d, gear_delta, ship_delta, gear_command, rcs_command) = (
        probe(&execution, "rcs.psi_d"),
        probe(&execution, "gear.delta"),
        probe(&execution, "ship.delta"),
        probe(&execution, "gear.delta_c"),
        probe(&execution, "rcs.delta_c"),
    );
    let event = |time: f64, p: &execution::Probe, action: Action| TimedEvent {
        time,
        slave: p.slave,
        variable: p.variable.clone(),
        action,
    };
    let mut manipulator = ScenarioEvents::from_events(vec![
        // psi_d: unconnected (a bound start value); ship.delta: fed by gear.delta.
        event(1.0, &psi_d, Action::Bias(0.1)),
        event(1.0, &ship_delta, Action::Bias(0.01)),
        event(2.0, &gear_command, Action::Override(Value::Real(0.05))),
        event(3.0, &psi_d, Action::Reset),
        event(3.0, &ship_delta, Action::Reset),
        event(4.0, &gear_command, Action::Reset),
    ]);
    execution.set_stop_time(Some(6.0));
    execution.initialize(&parameters).unwrap();
    let mut recorder = Recorder::new(vec![
        psi_d.clone(),
        gear_delta,
        ship_delta,
        gear_command,
        rcs_command,
    ]);
    let outcome = execution::run(
        &mut execution,
        6.0,
        Some(&mut manipulator),
        &mut [&mut recorder],
        |_| {},
    );
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let course = 30f64.to_radians();
    let mut saw = [0; 3];
    for row in recorder.rows() {
        let (t, psi_d, gear_delta, ship_delta, gear_command, rcs_command) =
            (row[0], row[1], row[2], row[3], row[4], row[5]);
        // Events fire before the step from their time: the first row that shows an event is
        // the one after its time.
        if t > 1.0 && t <= 3.0 {
            // The bias holds, and does not grow with the steps.
            assert_eq!(psi_d, course + 0.1, "t = {t}");
            assert_eq!(ship_delta, gear_delta + 0.01, "t = {t}");
            saw[0] += 1;
        } else {
            assert_eq!(psi_d, course, "t = {t}");
            assert_eq!(ship_delta, gear_delta, "t = {t}");
        }
        if t > 2.0 && t <= 4.0 {
            assert_eq!(gear_command, 0.05, "t = {t}");
            saw[1] += 1;
        } else if t > 0.0 {
            assert_eq!(gear_command, rcs_command, "t = {t}");
            saw[2] += 1;
        }
    }
    assert_eq!(saw, [20, 20, 40]);
}

/// Runs A1-1 for `stop` s with `events`, recording `paths`.
fn run_with(
    algorithm: Option<execution::Algorithm>,
    events: impl Fn(&Execution) -> Vec<TimedEvent>,
    paths: &[&str],
    stop: f64,
) -> Vec<Vec<f64>> {
    let (mut execution, parameters) = common::load_experiment("a1-1");
    if let Some(algorithm) = algorithm {
        execution.set_algorithm(algorithm);
    }
    let mut manipulator = ScenarioEvents::from_events(events(&execution));
    execution.set_stop_time(Some(stop));
    execution.initialize(&parameters).unwrap();
    let probes = paths.iter().map(|p| execution.probe(p).unwrap()).collect();
    let mut recorder = Recorder::new(probes);
    let outcome = execution::run(
        &mut execution,
        stop,
        Some(&mut manipulator),
        &mut [&mut recorder],
        |_| {},
    );
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    recorder.rows().map(<[f64]>::to_vec).collect()
}

fn at(execution: &Execution, time: f64, path: &str, action: Action) -> TimedEvent {
    let probe = execution.probe(path).unwrap();
    TimedEvent {
        time,
        slave: probe.slave,
        variable: probe.variable,
        action,
    }
}

#[test]
fn events_on_several_unconnected_variables_of_one_component_keep_their_own_values() {
    // gear.f1 (start 1) and gear.t1 (start 0) are parameters no connection writes.
    let rows = run_with(
        None,
        |e| {
            vec![
                at(e, 1.0, "gear.f1", Action::Bias(-0.3)),
                at(e, 1.0, "gear.t1", Action::Override(Value::Real(50.0))),
                at(e, 3.0, "gear.t1", Action::Reset),
                // Biased again: from the value before the first event, not the biased one.
                at(e, 4.0, "gear.f1", Action::Bias(-0.5)),
            ]
        },
        &["gear.f1", "gear.t1"],
        6.0,
    );
    assert_eq!(rows.len(), 61);
    for row in &rows {
        let (t, f1, t1) = (row[0], row[1], row[2]);
        let (expected_f1, expected_t1) = match t {
            t if t > 4.0 + 1e-9 => (0.5, 0.0),
            t if t > 3.0 + 1e-9 => (0.7, 0.0),
            t if t > 1.0 + 1e-9 => (0.7, 50.0),
            _ => (1.0, 0.0),
        };
        assert_eq!((f1, t1), (expected_f1, expected_t1), "t = {t}");
    }
}

/// A1-1 with the Jacobi algorithm stepped by hand: every value transferred after the steps,
/// ship.delta biased by `bias` from the step at `from` s on, as the scenario's modifier does.
fn jacobi_by_hand(bias: f64, from: f64, stop: f64) -> Vec<f64> {
    let (mut execution, parameters) = common::load_experiment("a1-1");
    execution.set_algorithm(execution::Algorithm::Jacobi);
    execution.set_stop_time(Some(stop));
    execution.initialize(&parameters).unwrap();
    let (gear_delta, ship_delta, psi) = (
        execution.probe("gear.delta").unwrap(),
        execution.probe("ship.delta").unwrap(),
        execution.probe("ship.psi").unwrap(),
    );
    let mut heading = vec![execution.get(&psi).unwrap().as_f64()];
    let steps = (stop * 10.0).round() as u64;
    // What the connection brought, gear.delta, with the bias added.
    let biased = |execution: &mut Execution| {
        let delta = execution.get(&gear_delta).unwrap().as_f64();
        let value = Value::Real(delta + bias);
        execution
            .set(ship_delta.slave, &ship_delta.variable, &value)
            .unwrap();
    };
    for n in 0..steps {
        let biasing = n as f64 / 10.0 >= from - 1e-9;
        if biasing {
            // The modifier writes the biased value as its event fires, before the step.
            biased(&mut execution);
        }
        execution.step(None).unwrap();
        if biasing {
            // And the transfer after the step goes through it.
            biased(&mut execution);
        }
        heading.push(execution.get(&psi).unwrap().as_f64());
    }
    heading
}

#[test]
fn a_bias_holds_from_its_event_under_jacobi_too() {
    let (bias, from, stop) = (0.02, 1.0, 10.0);
    let rows = run_with(
        Some(execution::Algorithm::Jacobi),
        |e| vec![at(e, from, "ship.delta", Action::Bias(bias))],
        &["ship.psi", "gear.delta", "ship.delta"],
        stop,
    );
    let by_hand = jacobi_by_hand(bias, from, stop);
    assert_eq!(rows.len(), by_hand.len());
    for (row, expected) in rows.iter().zip(&by_hand) {
        assert_eq!(row[1].to_bits(), expected.to_bits(), "t = {}", row[0]);
        if row[0] > from {
            assert_eq!(row[3], row[2] + bias, "t = {}", row[0]);
        }
    }
    // Without the bias the heading is another.
    let unbiased = jacobi_by_hand(0.0, from, stop);
    assert_ne!(by_hand.last(), unbiased.last());
}

#[test]
fn a_reset_system_runs_a_scenario_again_bit_for_bit() {
    let (mut execution, parameters) = common::load_experiment("a1-1");
    let events = |e: &Execution| {
        vec![
            at(e, 2.0, "ship.delta", Action::Bias(0.05)),
            at(e, 2.0, "gear.delta_c", Action::Override(Value::Real(-0.1))),
            at(e, 4.0, "rcs.psi_d", Action::Bias(0.2)),
        ]
    };
    let probes: Vec<_> = ["ship.psi", "ship.delta", "gear.delta_c", "rcs.psi_d"]
        .iter()
        .map(|p| execution.probe(p).unwrap())
        .collect();
    let mut runs = Vec::new();
    for _ in 0..2 {
        let mut manipulator = ScenarioEvents::from_events(events(&execution));
        execution.set_stop_time(Some(6.0));
        execution.initialize(&parameters).unwrap();
        let mut recorder = Recorder::new(probes.clone());
        let outcome = execution::run(
            &mut execution,
            6.0,
            Some(&mut manipulator),
            &mut [&mut recorder],
            |_| {},
        );
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        runs.push(recorder.rows().map(<[f64]>::to_vec).collect::<Vec<_>>());
        execution.reset().unwrap();
    }
    assert_eq!(runs[0].len(), 61);
    for (first, second) in runs[0].iter().zip(&runs[1]) {
        let bits = |row: &[f64]| row.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(first), bits(second), "t = {}", first[0]);
    }
}

#[test]
fn a_step_that_is_not_a_positive_number_of_seconds_is_refused() {
    common::packed_fmus_exist();
    let system = std::path::Path::new(common::ROOT).join("experiments/a1-1/SystemStructure.ssd");
    for step in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let error = cosim::Simulation::load(&system)
            .unwrap()
            .step(step)
            .err()
            .expect("refused");
        assert!(
            matches!(error, cosim::execution::ExecutionError::InvalidStep(s) if s.to_bits() == step.to_bits()),
            "{step}: {error}"
        );
    }
    assert!(cosim::Simulation::load(&system).unwrap().step(0.05).is_ok());
}
