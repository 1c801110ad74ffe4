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
