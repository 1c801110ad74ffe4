//! A live run (stepped one point at a time, with events added while it runs, as the studio
//! does) is the run of a scenario holding the same events, bit for bit, and its streamed CSV
//! is the one the recorder writes.

mod common;

use common::{ROOT, packed_fmus_exist, scratch};
use cosim::Simulation;
use cosim::execution::{CsvRecorder, ExecutionError};
use cosim::scenario::{Format, Scenario};

fn b6_1() -> Simulation {
    Simulation::load(format!("{ROOT}/experiments/b6-1"))
        .expect("B6-1 loads")
        .record_outputs()
        .expect("every output")
}

fn one_event(time: f64, model: &str, variable: &str, value: serde_json::Value) -> Scenario {
    let text = serde_json::json!({
        "events": [{"time": time, "model": model, "variable": variable,
                    "action": "override", "value": value}]
    })
    .to_string();
    Scenario::parse(&text, Format::Json, "live event").expect("a valid event")
}

#[test]
fn a_live_run_with_events_added_as_it_goes_is_the_run_of_their_scenario_bit_for_bit() {
    packed_fmus_exist();
    let dir = scratch("live", "b6-1");
    let live_csv = dir.join("live.csv");
    let mut simulation = b6_1();
    let probes: Vec<_> = simulation
        .output_paths()
        .iter()
        .map(|p| simulation.probe(p).unwrap())
        .collect();
    let file = std::fs::File::create(&live_csv).unwrap();
    let mut csv =
        CsvRecorder::new(probes, std::io::BufWriter::new(file), u64::MAX, "live.csv").unwrap();
    let mut live = simulation.start_live(&mut [&mut csv]).unwrap();
    // Events at the points the run has reached: f1 while it turns, f2 later, then C1, and
    // two events at the same point (the order in which they were added is kept).
    let mut added = Vec::new();
    let mut more = true;
    while more {
        let now = simulation.time();
        let event = match simulation.execution().steps_done() {
            203 => Some(("gear", "f1", serde_json::json!(0.3))),
            801 => Some(("gear", "f2", serde_json::json!(0.3))),
            1200 => Some(("rcs", "compensator_on", serde_json::json!(true))),
            _ => None,
        };
        if let Some((model, variable, value)) = event {
            simulation
                .add_live_events(&mut live, one_event(now, model, variable, value.clone()))
                .unwrap();
            added.push(
                serde_json::json!({"time": now, "model": model, "variable": variable,
                                          "action": "override", "value": value}),
            );
            if variable == "compensator_on" {
                simulation
                    .add_live_events(&mut live, one_event(now, "rcs", "compensator", 1.into()))
                    .unwrap();
                added.push(serde_json::json!({"time": now, "model": "rcs", "variable":
                    "compensator", "action": "override", "value": 1}));
            }
        }
        more = simulation.advance(&mut live, &mut [&mut csv]).unwrap();
    }
    csv.flush().unwrap();
    drop(csv);
    assert_eq!(live.fired().len(), 4, "{:?}", live.fired());
    assert!(matches!(
        simulation.advance(&mut live, &mut []),
        Err(ExecutionError::Finished(_))
    ));

    // The same events as a scenario file, run in one go, written by the recorder.
    let text = serde_json::json!({ "events": added }).to_string();
    let scenario = Scenario::parse(&text, Format::Json, "saved.json").unwrap();
    let mut replay = b6_1().with_scenario(scenario).unwrap();
    let run = replay.run(&mut []).unwrap();
    assert!(run.failure.is_none());
    let replay_csv = dir.join("replay.csv");
    run.recording.write(&replay_csv).unwrap();
    let (a, b) = (
        std::fs::read(&live_csv).unwrap(),
        std::fs::read(&replay_csv).unwrap(),
    );
    assert_eq!(run.recording.rows.len(), 3001);
    assert!(a == b, "the live CSV differs from the replay's");

    // And the faults did something: the run differs from the healthy one.
    let healthy = b6_1().run(&mut []).unwrap();
    assert_ne!(healthy.recording.rows, run.recording.rows);
}

#[test]
fn a_live_event_before_the_current_time_or_after_the_stop_is_refused() {
    packed_fmus_exist();
    let mut simulation = b6_1().stop(1.0);
    let mut live = simulation.start_live(&mut []).unwrap();
    for _ in 0..5 {
        simulation.advance(&mut live, &mut []).unwrap();
    }
    let early = simulation.add_live_events(&mut live, one_event(0.2, "gear", "f1", 0.5.into()));
    assert!(
        matches!(early, Err(ExecutionError::EventInThePast { .. })),
        "{early:?}"
    );
    let unknown = simulation.add_live_events(&mut live, one_event(0.5, "gear", "f9", 0.5.into()));
    let message = unknown.unwrap_err().to_string();
    assert!(
        message.contains("no such model, or the model no such variable"),
        "{message}"
    );
    while simulation.advance(&mut live, &mut []).unwrap() {}
    let late = simulation.add_live_events(&mut live, one_event(1.0, "gear", "f1", 0.5.into()));
    assert!(matches!(late, Err(ExecutionError::Finished(_))), "{late:?}");
}

#[test]
fn the_streamed_csv_stops_at_its_limit_and_the_run_goes_on() {
    packed_fmus_exist();
    let mut simulation = b6_1().stop(10.0);
    let probes = vec![simulation.probe("ship.psi").unwrap()];
    let mut bytes = Vec::new();
    let mut csv = CsvRecorder::new(probes, &mut bytes, 200, "memory").unwrap();
    let mut live = simulation.start_live(&mut [&mut csv]).unwrap();
    while simulation.advance(&mut live, &mut [&mut csv]).unwrap() {}
    let full_at = csv.full_at().expect("200 bytes hold a few rows only");
    assert!(full_at > 0.0 && full_at < 10.0);
    assert!(csv.written() <= 200);
    drop(csv);
    let text = String::from_utf8(bytes).unwrap();
    assert!(
        text.starts_with("\"time\",\"ship.psi\"\n0.0,0.0\n"),
        "{text}"
    );
    assert!(text.ends_with('\n'), "only whole rows");
    assert_eq!(simulation.time(), 10.0);
}
