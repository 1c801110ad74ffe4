//! The master's hot path with the real FMUs: one communication step of the coupled RCS
//! (course keeping) with each algorithm, and a whole 300 s run of B6-2 (reset, initialise,
//! 3000 steps with the scenario, the closed-loop variables recorded).
//!
//! Run with `cargo xtask package && cargo bench --bench master` (it loads target/fmu/*.fmu).

use cosim::execution::{self, Algorithm, Execution, Recorder, ScenarioEvents};
use cosim::scenario::Scenario;
use cosim::ssp::SystemStructure;
use criterion::{Criterion, criterion_group, criterion_main};
use ship_cosim::experiments::CLOSED_LOOP_VARIABLES;
use std::path::Path;

fn load(experiment: &str) -> (Execution, Vec<execution::Binding>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert!(
        root.join("target/fmu/RcsController.fmu").exists(),
        "run `cargo xtask package` first"
    );
    let ssd = root
        .join("experiments")
        .join(experiment)
        .join("SystemStructure.ssd");
    let structure = SystemStructure::from_path(&ssd).expect("the experiment's system");
    Execution::from_system(&structure, 0.1).expect("loads")
}

fn one_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("coupled RCS, one communication step of 0.1 s");
    for (name, algorithm) in [("Jacobi", Some(Algorithm::Jacobi)), ("Gauss-Seidel", None)] {
        let (mut execution, parameters) = load("a1-1");
        if let Some(algorithm) = algorithm {
            execution.set_algorithm(algorithm);
        }
        // No stop time: the benchmark steps as long as criterion wants.
        execution.set_stop_time(None);
        execution.initialize(&parameters).expect("initialises");
        group.bench_function(name, |b| b.iter(|| execution.step(None).expect("steps")));
    }
    group.finish();
}

fn b6_2_run(c: &mut Criterion) {
    let (mut execution, parameters) = load("b6-2");
    execution.set_algorithm(Algorithm::Jacobi);
    let scenario_file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/b6-2/scenario.json");
    let scenario = Scenario::from_path(&scenario_file).expect("the scenario");
    let probes: Vec<_> = CLOSED_LOOP_VARIABLES
        .iter()
        .map(|v| execution.probe(v).expect("probe"))
        .collect();
    let mut group = c.benchmark_group("coupled RCS, B6-2");
    group.sample_size(20);
    group.bench_function(
        "300 s run: reset, initialise, 3000 steps, 9 variables recorded",
        |b| {
            b.iter(|| {
                execution.reset().expect("resets");
                execution.set_stop_time(Some(300.0));
                execution.initialize(&parameters).expect("initialises");
                let mut manipulator =
                    ScenarioEvents::new(scenario.clone(), &execution).expect("fits");
                let mut recorder = Recorder::new(probes.clone());
                let outcome = execution::run(
                    &mut execution,
                    300.0,
                    Some(&mut manipulator),
                    &mut [&mut recorder],
                    |_| {},
                );
                assert!(outcome.failure.is_none());
                recorder.len()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, one_step, b6_2_run);
criterion_main!(benches);
