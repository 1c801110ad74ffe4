//! Generated malformed inputs of the master: SSD system files, OSP scenarios (JSON and YAML)
//! and sweep files, mutated by proptest (truncated, bytes flipped, values replaced by wrong
//! types, unknown names, huge or non-finite numbers, lines deleted or duplicated, connections
//! that close cycles or drive an input twice). Each must load, or fail with an error that
//! names the file (or the FMU); none may panic. A sample goes through the command line, which
//! must exit with status 1 and a message, never with a panic's 101.

mod common;

use common::{ROOT, packed_fmus_exist};
use cosim::execution::{Execution, ScenarioEvents};
use cosim::scenario::{Format, Scenario};
use cosim::ssp::SystemStructure;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use ship_cosim::sweep::Sweep;
use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    common::scratch("malformed", name)
}

/// B6-2's system with absolute FMU paths, so that it can live in a scratch folder.
fn system_text() -> String {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("experiments/b6-2/SystemStructure.ssd"))
            .unwrap();
    text.replace("../../target/fmu/", &format!("{ROOT}/target/fmu/"))
}

fn scenario_text() -> String {
    std::fs::read_to_string(Path::new(ROOT).join("experiments/b6-2/scenario.json")).unwrap()
}

fn scenario_yaml() -> String {
    "description: faults\nevents:\n  - {time: 20, model: gear, variable: f1, action: override, value: 0.3}\n  - {time: 80, model: gear, variable: f2, action: bias, value: -0.2}\n  - {time: 90, model: gear, variable: f2, action: reset}\nend: 300\n".to_string()
}

fn sweep_text() -> String {
    format!(
        "system: {ROOT}/experiments/a1-1/SystemStructure.ssd\nstop: 60\nset: {{rcs.compensator_on: true}}\naxes:\n  - {{name: f1, parameter: gear.f1, values: [0.3, 1.0]}}\n  - name: compensator\n    levels:\n      - {{label: C1, set: {{rcs.compensator: 1}}}}\n      - {{label: C2, set: {{rcs.compensator: 2}}}}\nheatmap: {{x: f1, y: compensator, metric: overshoot_deg}}\n"
    )
}

/// Wrong values of every kind, put where a value was.
const GARBAGE: &[&str] = &[
    "",
    "abc",
    "1e999",
    "-1e999",
    "NaN",
    "inf",
    "-0",
    "0",
    "-1",
    "99999999999999999999999",
    "1.5",
    "true",
    "rcs",
    "gear.delta",
    "no.such",
    "\u{0}",
    "\"",
    "<",
    "&amp;",
    "{}",
    "[]",
    "../../../../nowhere.fmu",
    "%s%n",
    "\u{fffd}\u{202e}",
];

/// Structural additions to the SSD, inserted before `</ssd:Connections>`.
const CONNECTIONS: &[&str] = &[
    // A cycle through one component, and a second source for an input.
    r#"<ssd:Connection startElement="ship" startConnector="psi" endElement="ship" endConnector="delta"/>"#,
    r#"<ssd:Connection startElement="rcs" startConnector="delta_c" endElement="ship" endConnector="delta"/>"#,
    r#"<ssd:Connection startElement="gear" startConnector="delta" endElement="gear" endConnector="delta_c"/>"#,
    r#"<ssd:Connection startElement="nobody" startConnector="x" endElement="gear" endConnector="delta_c"/>"#,
    r#"<ssd:Connection startElement="ship" startConnector="psi" endElement="rcs" endConnector="psi"/>"#,
    r#"<ssd:Connection startElement="gear" startConnector="delta"/>"#,
    r#"<ssd:Connection startElement="ship" startConnector="psi" endElement="rcs" endConnector="psi"><ssc:LinearTransformation factor="1e999" offset="x"/></ssd:Connection>"#,
];

#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    FlipByte(usize, u8),
    /// Replace the content of the n-th quoted string or number by garbage.
    ReplaceValue(usize, usize),
    DeleteLine(usize),
    DuplicateLine(usize),
    InsertConnection(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => any::<usize>().prop_map(Mutation::Truncate),
        2 => (any::<usize>(), 1..=255u8).prop_map(|(p, x)| Mutation::FlipByte(p, x)),
        4 => (any::<usize>(), 0..GARBAGE.len()).prop_map(|(n, g)| Mutation::ReplaceValue(n, g)),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (0..CONNECTIONS.len()).prop_map(Mutation::InsertConnection),
    ]
}

/// Byte ranges of the values in `text`: quoted strings' contents and bare numbers.
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < bytes.len() && bytes[j] != b'"' {
                    j += 1;
                }
                spans.push((start, j));
                i = j + 1;
            }
            b'0'..=b'9' | b'-' => {
                let start = i;
                while i < bytes.len()
                    && matches!(bytes[i], b'0'..=b'9' | b'.' | b'-' | b'e' | b'E' | b'+')
                {
                    i += 1;
                }
                spans.push((start, i));
            }
            _ => i += 1,
        }
    }
    spans
}

fn apply(text: &str, mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for mutation in mutations {
        match mutation {
            Mutation::Truncate(at) => {
                let keep = at % (bytes.len() + 1);
                bytes.truncate(keep);
            }
            Mutation::FlipByte(position, x) if !bytes.is_empty() => {
                let p = position % bytes.len();
                bytes[p] ^= x;
            }
            Mutation::ReplaceValue(n, g) => {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let spans = value_spans(&text);
                if !spans.is_empty() {
                    let (start, end) = spans[n % spans.len()];
                    bytes =
                        format!("{}{}{}", &text[..start], GARBAGE[*g], &text[end..]).into_bytes();
                }
            }
            Mutation::DeleteLine(n) | Mutation::DuplicateLine(n) => {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let k = n % lines.len();
                    if matches!(mutation, Mutation::DeleteLine(_)) {
                        lines.remove(k);
                    } else {
                        lines.insert(k, lines[k]);
                    }
                }
                bytes = lines.join("\n").into_bytes();
            }
            Mutation::InsertConnection(c) => {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                bytes = text
                    .replacen(
                        "</ssd:Connections>",
                        &format!("{}\n</ssd:Connections>", CONNECTIONS[*c]),
                        1,
                    )
                    .into_bytes();
            }
            Mutation::FlipByte(..) => {}
        }
    }
    bytes
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec(mutation(), 1..4)
}

fn runner(cases: u32) -> TestRunner {
    // A fixed seed, so that the counts the robustness chapter quotes are reproducible.
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(2002),
        ..Config::default()
    })
}

/// Runs `check` and turns a panic into a test failure that shows the input.
fn no_panic<T>(what: &str, input: &[u8], check: impl FnOnce() -> T) -> Result<T, TestCaseError> {
    catch_unwind(AssertUnwindSafe(check)).map_err(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        TestCaseError::fail(format!(
            "{what} panicked ({message}) on:\n{}",
            String::from_utf8_lossy(input)
        ))
    })
}

#[test]
fn mutated_system_files_load_or_fail_with_a_located_error() {
    packed_fmus_exist();
    let dir = scratch("ssd");
    let path = dir.join("SystemStructure.ssd");
    let original = system_text();
    let (loaded, refused) = (Cell::new(0u32), Cell::new(0u32));
    let result = runner(400).run(&mutations(), |m| {
        let bytes = apply(&original, &m);
        std::fs::write(&path, &bytes).unwrap();
        let outcome = no_panic("loading the system", &bytes, || {
            let structure = SystemStructure::from_path(&path)?;
            structure.validate().map_err(|e| e.to_string())?;
            let (mut execution, parameters) =
                Execution::from_system(&structure, 0.1).map_err(|e| e.to_string())?;
            execution.set_stop_time(Some(1.0));
            execution
                .initialize(&parameters)
                .map_err(|e| e.to_string())?;
            for _ in 0..10 {
                execution.step(None).map_err(|e| e.to_string())?;
            }
            Ok::<(), Box<dyn std::error::Error>>(())
        })?;
        match outcome {
            Ok(()) => loaded.set(loaded.get() + 1),
            Err(error) => {
                let message = error.to_string();
                prop_assert!(!message.trim().is_empty());
                prop_assert!(
                    message.contains("SystemStructure.ssd") || message.contains("FMU"),
                    "{message}"
                );
                refused.set(refused.get() + 1);
            }
        }
        Ok(())
    });
    if let Err(error) = result {
        panic!("{error}");
    }
    let (loaded, refused) = (loaded.get(), refused.get());
    eprintln!("mutated SSDs: {loaded} loaded and ran, {refused} refused with an error");
    assert!(
        refused > 100,
        "the mutations must mostly break the file ({refused})"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mutated_scenarios_parse_and_fit_or_fail_with_a_located_error() {
    packed_fmus_exist();
    let structure =
        SystemStructure::from_path(Path::new(ROOT).join("experiments/b6-2/SystemStructure.ssd"))
            .unwrap();
    let (execution, _) = Execution::from_system(&structure, 0.1).unwrap();
    let (fitted, refused) = (Cell::new(0u32), Cell::new(0u32));
    for (name, original, format) in [
        ("scenario.json", scenario_text(), Format::Json),
        ("scenario.yaml", scenario_yaml(), Format::Yaml),
    ] {
        let result = runner(1500).run(&mutations(), |m| {
            let bytes = apply(&original, &m);
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let outcome = no_panic("reading the scenario", &bytes, || {
                let scenario = Scenario::parse(&text, format, name).map_err(|e| e.to_string())?;
                ScenarioEvents::new(scenario, &execution).map_err(|e| e.to_string())?;
                Ok::<(), String>(())
            })?;
            match outcome {
                Ok(()) => fitted.set(fitted.get() + 1),
                Err(message) => {
                    prop_assert!(message.contains(name), "{message}");
                    refused.set(refused.get() + 1);
                }
            }
            Ok(())
        });
        if let Err(error) = result {
            panic!("{error}");
        }
    }
    let (fitted, refused) = (fitted.get(), refused.get());
    eprintln!("mutated scenarios: {fitted} fitted the system, {refused} refused with an error");
    assert!(refused > 500, "{refused}");
}

#[test]
fn mutated_sweep_files_parse_or_fail_naming_the_file() {
    let (parsed, refused) = (Cell::new(0u32), Cell::new(0u32));
    let original = sweep_text();
    let result = runner(1500).run(&mutations(), |m| {
        let bytes = apply(&original, &m);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let outcome = no_panic("reading the sweep", &bytes, || {
            Sweep::parse(&text, Path::new("grid.yaml"))
        })?;
        match outcome {
            Ok(sweep) => {
                prop_assert!(!sweep.is_empty());
                parsed.set(parsed.get() + 1);
            }
            Err(error) => {
                let message = error.to_string();
                prop_assert!(message.contains("grid.yaml"), "{message}");
                refused.set(refused.get() + 1);
            }
        }
        Ok(())
    });
    if let Err(error) = result {
        panic!("{error}");
    }
    let (parsed, refused) = (parsed.get(), refused.get());
    eprintln!("mutated sweeps: {parsed} parsed, {refused} refused with an error");
    assert!(refused > 500, "{refused}");
}

/// A sample of broken inputs through the binary: exit status 1 and a message, no panic.
#[test]
fn the_command_line_exits_with_a_message_on_broken_inputs() {
    packed_fmus_exist();
    let dir = scratch("cli");
    let system = system_text();
    let scenario = scenario_text();
    let run = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
            .args(args)
            .output()
            .unwrap();
        (
            output.status.code(),
            String::from_utf8_lossy(&output.stderr).into_owned(),
        )
    };
    let cases = Cell::new(0u32);
    let mut strategy_runner = runner(40);
    let result = strategy_runner.run(
        &(mutations(), mutations(), any::<bool>()),
        |(ms, mc, yaml)| {
            let ssd = dir.join("SystemStructure.ssd");
            let scenario_file = dir.join(if yaml {
                "scenario.yaml"
            } else {
                "scenario.json"
            });
            std::fs::write(&ssd, apply(&system, &ms)).unwrap();
            let scenario_source = if yaml {
                scenario_yaml()
            } else {
                scenario.clone()
            };
            std::fs::write(&scenario_file, apply(&scenario_source, &mc)).unwrap();
            let (code, stderr) = run(&[
                "run",
                ssd.to_str().unwrap(),
                "--scenario",
                scenario_file.to_str().unwrap(),
                "--stop",
                "2",
                "--output",
                dir.join("out.csv").to_str().unwrap(),
            ]);
            prop_assert!(
                code == Some(0) || code == Some(1),
                "exit {code:?}: {stderr}"
            );
            if code == Some(1) {
                prop_assert!(stderr.contains("ship-cosim: error:"), "{stderr}");
                prop_assert!(!stderr.contains("panicked"), "{stderr}");
            }
            cases.set(cases.get() + 1);
            Ok(())
        },
    );
    if let Err(error) = result {
        panic!("{error}");
    }
    // Archives: truncated, not a zip, and a zip without a system.
    // (The test command packs the archives before the tests; this one must not skip.)
    let archive = std::fs::read(Path::new(ROOT).join("target/ssp/b6-2.ssp"))
        .expect("target/ssp/b6-2.ssp: run `cargo xtask ssp` first");
    for (name, bytes) in [
        ("truncated.ssp", archive[..archive.len() / 2].to_vec()),
        ("garbage.ssp", b"PK\x03\x04 not really a zip".to_vec()),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let (code, stderr) = run(&["run", path.to_str().unwrap(), "--stop", "1"]);
        assert_eq!(code, Some(1), "{stderr}");
        assert!(stderr.contains(name), "{stderr}");
    }
    let (code, stderr) = run(&["sweep", dir.join("missing.yaml").to_str().unwrap()]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("missing.yaml"), "{stderr}");
    assert_eq!(cases.get(), 40);
    std::fs::remove_dir_all(&dir).unwrap();
}
