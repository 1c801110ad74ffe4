//! Parameter sweeps: the same numbers on any number of threads and in any order (the FMUs are
//! reset between scenarios), the same metrics as a single run of the same configuration, and
//! bad sweep files or failing scenarios reported clearly.

use ship_cosim::experiments::{self, CLOSED_LOOP_VARIABLES};
use ship_cosim::sweep::{self, Row, Sweep};
mod common;

use common::{ROOT, packed_fmus_exist};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    common::scratch("sweep", name)
}

fn experiment(id: &str, file: &str) -> String {
    Path::new(ROOT)
        .join("experiments")
        .join(id)
        .join(file)
        .display()
        .to_string()
}

fn write_sweep(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn metrics_bits(row: &Row) -> Vec<u64> {
    let metrics = &row.outcome.as_ref().expect("the scenario ran").calm;
    sweep::METRICS
        .iter()
        .map(|(_, f)| f(metrics).to_bits())
        .collect()
}

/// A small grid that mixes every kind of axis: 3 x 2 x 2 = 12 scenarios of 120 s.
fn small_grid(dir: &Path) -> Sweep {
    let text = format!(
        "system: {}\nstop: 120\nset: {{rcs.compensator_on: true, gear.t2: 60}}\naxes:\n\
         \x20 - {{name: f1, parameter: gear.f1, values: [0.3, 0.6, 1.0]}}\n\
         \x20 - {{name: course, parameter: rcs.psi_d, unit: deg, values: [20, -30]}}\n\
         \x20 - name: compensator\n\
         \x20   levels:\n\
         \x20     - {{label: C1, set: {{rcs.compensator: 1, gear.t1: 10, gear.f2: 0.4}}}}\n\
         \x20     - {{label: C2, set: {{rcs.compensator: 2, gear.t1: 30, gear.f2: 0.7}}}}\n\
         heatmap: {{x: f1, y: compensator, metric: overshoot_deg, reduce: max}}\n",
        experiment("a1-1", "SystemStructure.ssd")
    );
    Sweep::from_path(write_sweep(dir, "grid.yaml", &text)).unwrap()
}

#[test]
fn one_or_two_threads_and_fresh_or_reused_fmus_give_the_same_bits() {
    packed_fmus_exist();
    let dir = scratch("threads");
    let grid = small_grid(&dir);
    assert_eq!(grid.len(), 12);
    let one = sweep::run(&grid, 1, |_| {}).unwrap();
    let two = sweep::run(&grid, 2, |_| {}).unwrap();
    assert_eq!(one.len(), 12);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.levels, b.levels);
        assert_eq!(metrics_bits(a), metrics_bits(b), "scenario {}", a.index);
    }
    // The scenarios really differ (a sweep that ignored its axes would pass the test above).
    let distinct: std::collections::BTreeSet<Vec<u64>> = one.iter().map(metrics_bits).collect();
    assert_eq!(distinct.len(), 12);
    // The last scenario alone, on freshly loaded FMUs, as the 12th after 11 resets.
    let last = grid.len() - 1;
    let levels = grid.levels_of(last);
    let mut alone = grid.clone();
    for (axis, level) in alone.axes.iter_mut().zip(&levels) {
        axis.levels = vec![axis.levels[*level].clone()];
    }
    let fresh = sweep::run(&alone, 1, |_| {}).unwrap();
    assert_eq!(metrics_bits(&fresh[0]), metrics_bits(&one[last]));
    // The heat map: f1 x compensator, the max over the two course changes.
    let spec = grid.heat_maps[0].clone();
    let table = sweep::heat_map_table(&grid, &spec, &one).unwrap();
    let cells = &table.values;
    assert_eq!((cells.len(), cells[0].len()), (2, 3));
    let overshoot = |row: &Row| row.outcome.as_ref().unwrap().calm.overshoot_deg;
    for (compensator, line) in cells.iter().enumerate() {
        for (f1, &cell) in line.iter().enumerate() {
            let expected = one
                .iter()
                .filter(|r| r.levels[0] == f1 && r.levels[2] == compensator)
                .map(overshoot)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(cell, expected);
        }
    }
    for name in ["map.png", "map.svg"] {
        table.draw(&dir.join(name)).unwrap();
        assert!(std::fs::metadata(dir.join(name)).unwrap().len() > 1000);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_scenario_scores_as_the_experiment_it_repeats() {
    packed_fmus_exist();
    let dir = scratch("experiment");
    // B6-2's system and scenario, with one level that sets what its SSD binds anyway.
    let text = format!(
        "system: {}\nscenario: {}\nstop: 300\naxes:\n\
         \x20 - {{name: compensator, levels: [{{label: C1, set: {{rcs.compensator: 1}}}}]}}\n",
        experiment("b6-2", "SystemStructure.ssd"),
        experiment("b6-2", "scenario.json"),
    );
    let grid = Sweep::from_path(write_sweep(&dir, "b6-2.yaml", &text)).unwrap();
    let rows = sweep::run(&grid, 1, |_| {}).unwrap();
    let (series, failure) = experiments::run_system(
        Path::new(&experiment("b6-2", "SystemStructure.ssd")),
        Some(Path::new(&experiment("b6-2", "scenario.json"))),
        0.1,
        None,
        &CLOSED_LOOP_VARIABLES,
        None,
    )
    .unwrap();
    assert!(failure.is_none());
    let reference = experiments::metrics(&series, 30.0).unwrap();
    assert_eq!(rows[0].outcome.as_ref().unwrap().calm, reference);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_sweep_files_name_the_file_and_the_problem() {
    let dir = scratch("bad");
    let system = experiment("a1-1", "SystemStructure.ssd");
    let two_axes = format!(
        "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: gear.f1, values: [1]}}\n  - {{name: b, parameter: gear.f2, values: [1]}}\n"
    );
    let three_axes = format!(
        "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: gear.f1, values: [1]}}\n  - {{name: b, parameter: gear.f2, values: [0.5, 1]}}\n  - {{name: c, levels: [{{label: C1, set: {{rcs.compensator: 1}}}}, {{label: C2, set: {{rcs.compensator: 2}}}}]}}\n"
    );
    let cases = [
        ("syntax.yaml", "system: [\n".to_string(), "syntax.yaml"),
        (
            "metric-set.yaml",
            format!(
                "system: {system}\nstop: 10\nmetrics: stormy\naxes:\n  - {{name: a, parameter: gear.f1, values: [1]}}\n"
            ),
            "metrics \"stormy\": expected calm, sea or detection",
        ),
        (
            "sea-metric-in-calm.yaml",
            format!(
                "{two_axes}heatmap: {{x: a, y: b, metric: rms_heading_error_deg}}\n"
            ),
            "no metric \"rms_heading_error_deg\"",
        ),
        (
            "unknown.yaml",
            format!("system: {system}\nstop: 10\naxes: []\ncolour: red\n"),
            "unknown field `colour`",
        ),
        (
            "no-axes.yaml",
            format!("system: {system}\nstop: 10\naxes: []\n"),
            "at least one axis",
        ),
        (
            "stop.json",
            format!(
                "{{\"system\": \"{system}\", \"stop\": -1, \"axes\": [{{\"name\": \"a\", \"parameter\": \"gear.f1\", \"values\": [1]}}]}}"
            ),
            "stop must be a positive",
        ),
        (
            "json-syntax.json",
            "{\"system\": \n\n  \"x\",, }".to_string(),
            "line 3",
        ),
        (
            "unit.yaml",
            format!(
                "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: rcs.psi_d, unit: grad, values: [1]}}\n"
            ),
            "axis \"a\": unit \"grad\"",
        ),
        (
            "both.yaml",
            format!(
                "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: gear.f1, values: [1], levels: []}}\n"
            ),
            "either `parameter` with `values`, or `levels`",
        ),
        (
            "heatmap.yaml",
            format!(
                "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: gear.f1, values: [1]}}\n  - {{name: b, parameter: gear.f2, values: [1]}}\nheatmap: {{x: a, y: c}}\n"
            ),
            "no axis named \"c\"",
        ),
        (
            "metric.yaml",
            format!(
                "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: gear.f1, values: [1]}}\n  - {{name: b, parameter: gear.f2, values: [1]}}\nheatmap: {{x: a, y: b, metric: speed}}\n"
            ),
            "no metric \"speed\"",
        ),
        (
            "reduce.yaml",
            format!("{two_axes}heatmap: {{x: a, y: b, reduce: average}}\n"),
            "heatmap: reduce \"average\": expected mean, min, max, median or a percentile",
        ),
        (
            "percentile.yaml",
            format!("{two_axes}heatmap: [{{x: a, y: b}}, {{x: a, y: b, reduce: [mean, p101]}}]\n"),
            "heatmap[1]: reduce \"p101\": a percentile is p0 to p100",
        ),
        (
            "list-metric.yaml",
            format!("{two_axes}heatmap: [{{x: a, y: b, metric: [max_abs_c_deg, speed]}}]\n"),
            "heatmap[0]: no metric \"speed\"",
        ),
        (
            "where-axis.yaml",
            format!("{three_axes}heatmap: {{x: a, y: b, where: {{health: faulted}}}}\n"),
            "heatmap: where: no axis named \"health\"",
        ),
        (
            "where-level.yaml",
            format!("{three_axes}heatmap: {{x: a, y: b, where: {{c: C3}}}}\n"),
            "heatmap: where: axis \"c\" has no level \"C3\" (its levels are \"C1\", \"C2\")",
        ),
        (
            "where-value.yaml",
            format!("{three_axes}heatmap: {{x: a, y: c, where: {{b: 0.7}}}}\n"),
            "axis \"b\" has no level \"0.7\"",
        ),
        (
            "where-on-map.yaml",
            format!("{three_axes}heatmap: {{x: a, y: c, where: {{c: C1}}}}\n"),
            "where: \"c\" is on the map",
        ),
        (
            "over-missing.yaml",
            format!("{three_axes}heatmap: {{x: a, y: b, over: []}}\n"),
            "axis \"c\" is neither on the map, held by `where` nor listed in `over`",
        ),
        (
            "over-unknown.yaml",
            format!("{three_axes}heatmap: {{x: a, y: b, over: [c, seed]}}\n"),
            "over: no axis named \"seed\"",
        ),
        (
            "over-held.yaml",
            format!("{three_axes}heatmap: {{x: a, y: b, where: {{c: C1}}, over: [c]}}\n"),
            "over: \"c\" is on the map or held by `where`",
        ),
        (
            "list-field.yaml",
            format!("{two_axes}heatmap:\n  - {{x: a, y: b}}\n  - {{x: a, y: b, colour: red}}\n"),
            "unknown field `colour`",
        ),
        (
            "list-empty.yaml",
            format!("{two_axes}heatmap: []\n"),
            "heatmap: an empty list",
        ),
        (
            "transpose.yaml",
            format!("{two_axes}heatmap: [{{x: a, y: b}}, {{x: b, y: a}}]\n"),
            "two maps would write heatmap-command_total_variation_deg-mean.png",
        ),
        (
            "reduce-type.json",
            format!(
                "{{\"system\": \"{system}\", \"stop\": 10, \"axes\": [{{\"name\": \"a\", \"parameter\": \"gear.f1\", \"values\": [1]}}, {{\"name\": \"b\", \"parameter\": \"gear.f2\", \"values\": [1]}}],\n \"heatmap\": {{\"x\": \"a\", \"y\": \"b\", \"reduce\": 95}}}}"
            ),
            "line 2",
        ),
        (
            "huge.yaml",
            format!(
                "system: {system}\nstop: 10\naxes:\n{}",
                (0..8)
                    .map(|i| format!(
                        "  - {{name: a{i}, parameter: gear.f1, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}}\n"
                    ))
                    .collect::<String>()
            ),
            "more than 10 million",
        ),
        ("extension.txt", String::new(), ".yaml, .yml or .json"),
    ];
    for (name, text, expected) in cases {
        let path = write_sweep(&dir, name, &text);
        let error = Sweep::from_path(&path).unwrap_err().to_string();
        assert!(error.contains(name), "{name}: {error}");
        assert!(error.contains(expected), "{name}: {error}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn names_the_system_does_not_have_are_refused_before_anything_runs() {
    packed_fmus_exist();
    let dir = scratch("names");
    let system = experiment("a1-1", "SystemStructure.ssd");
    let cases = [
        ("gear.f9", "[1]", "no variable named \"f9\""),
        ("rudder.f1", "[1]", "no component named \"rudder\""),
        ("ship.psi", "[1]", "not a parameter or an input"),
        (
            "rcs.compensator_on",
            "[1]",
            "does not fit the Boolean variable",
        ),
        (
            "rcs.compensator",
            "[1.5]",
            "1.5 is not a whole number within the 32 bits of an Integer variable",
        ),
    ];
    for (variable, values, expected) in cases {
        let text = format!(
            "system: {system}\nstop: 10\naxes:\n  - {{name: a, parameter: {variable}, values: {values}}}\n"
        );
        let grid = Sweep::from_path(write_sweep(&dir, "names.yaml", &text)).unwrap();
        let error = sweep::run(&grid, 1, |_| panic!("nothing may run")).unwrap_err();
        let message = error.to_string();
        assert!(message.contains("names.yaml"), "{message}");
        assert!(message.contains(expected), "{variable}: {message}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_scenario_is_reported_and_the_others_are_kept() {
    packed_fmus_exist();
    cosim::slave::install_logger(false);
    let dir = scratch("failing");
    // f1 = -0.5 is below the gear's min of 0: that scenario fails at initialisation.
    let text = format!(
        "system: {}\nstop: 30\naxes:\n  - {{name: f1, parameter: gear.f1, values: [0.5, -0.5, 1.0]}}\n",
        experiment("a1-1", "SystemStructure.ssd")
    );
    let spec = write_sweep(&dir, "failing.yaml", &text);
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["sweep", spec.to_str().unwrap(), "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(stderr.contains("1 of 3 scenarios failed"), "{stderr}");
    assert!(stderr.contains("scenario 1"), "{stderr}");
    assert!(stderr.contains("gear"), "{stderr}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(
        lines[1].starts_with("0,0.5,") && lines[1].ends_with(','),
        "{csv}"
    );
    assert!(
        lines[2].starts_with("1,-0.5,") && lines[2].contains("below its min"),
        "{csv}"
    );
    assert!(
        lines[3].starts_with("2,1,") && lines[3].ends_with(','),
        "{csv}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `p`th percentile of `values` by linear interpolation between closest ranks, written out
/// here again so that the test does not check the library against itself.
fn percentile_by_hand(values: &[f64], p: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let rank = p / 100.0 * (sorted.len() - 1) as f64;
    let (below, above) = (rank.floor() as usize, rank.ceil() as usize);
    sorted[below] + (rank - below as f64) * (sorted[above] - sorted[below])
}

#[test]
fn a_list_of_heat_maps_with_percentiles_and_held_axes() {
    packed_fmus_exist();
    let dir = scratch("maps");
    // 3 x 2 x 2 x 2 = 24 scenarios of 60 s.
    let text = format!(
        "system: {}\nstop: 60\nset: {{rcs.compensator_on: true, gear.t2: 30}}\naxes:\n\
         \x20 - {{name: f1, parameter: gear.f1, values: [0.3, 0.6, 1.0]}}\n\
         \x20 - {{name: course, parameter: rcs.psi_d, unit: deg, values: [20, -30]}}\n\
         \x20 - {{name: fault time (s), parameter: gear.t1, values: [5, 15]}}\n\
         \x20 - name: compensator\n\
         \x20   levels:\n\
         \x20     - {{label: C1, set: {{rcs.compensator: 1, gear.f2: 0.4}}}}\n\
         \x20     - {{label: C2, set: {{rcs.compensator: 2, gear.f2: 0.7}}}}\n\
         heatmap:\n\
         \x20 - {{x: f1, y: course, metric: [overshoot_deg, max_abs_c_deg], reduce: [mean, p95]}}\n\
         \x20 - {{x: f1, y: fault time (s), metric: command_total_variation_deg, reduce: p95,\n\
         \x20    where: {{compensator: C2}}, over: [course]}}\n",
        experiment("a1-1", "SystemStructure.ssd")
    );
    let spec = write_sweep(&dir, "maps.yaml", &text);
    let grid = Sweep::from_path(&spec).unwrap();
    let stems: Vec<String> = grid
        .heat_maps
        .iter()
        .map(|m| grid.heat_map_stem(m))
        .collect();
    let over = "over-fault_time_s+compensator";
    assert_eq!(
        stems,
        [
            format!("heatmap-overshoot_deg-mean-{over}"),
            format!("heatmap-overshoot_deg-p95-{over}"),
            format!("heatmap-max_abs_c_deg-mean-{over}"),
            format!("heatmap-max_abs_c_deg-p95-{over}"),
            "heatmap-command_total_variation_deg-p95-compensator=C2-over-course".to_string(),
        ]
    );
    let rows = sweep::run(&grid, 2, |_| {}).unwrap();
    assert!(rows.iter().all(|r| r.outcome.is_ok()));
    let metrics = |r: &Row| r.outcome.as_ref().unwrap().calm;
    // The p95 of max |c| over the 4 fault-time x compensator runs of each cell.
    let p95 = sweep::heat_map_table(&grid, &grid.heat_maps[3], &rows).unwrap();
    for (course, line) in p95.values.iter().enumerate() {
        for (f1, &cell) in line.iter().enumerate() {
            let values: Vec<f64> = rows
                .iter()
                .filter(|r| r.levels[0] == f1 && r.levels[1] == course)
                .map(|r| metrics(r).max_abs_c_deg)
                .collect();
            assert_eq!(values.len(), 4);
            let expected = percentile_by_hand(&values, 95.0);
            assert!(
                (cell - expected).abs() <= 1e-12 * expected.abs(),
                "{cell} {expected}"
            );
            // With 4 values the p95 lies between the two largest, 85 % of the way up.
            let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!(cell <= max);
        }
    }
    // The held map: compensator C2 only, the p95 over the two course changes.
    let held = sweep::heat_map_table(&grid, &grid.heat_maps[4], &rows).unwrap();
    assert_eq!(held.y_levels, ["5", "15"]);
    for (time, line) in held.values.iter().enumerate() {
        for (f1, &cell) in line.iter().enumerate() {
            let values: Vec<f64> = rows
                .iter()
                .filter(|r| r.levels[0] == f1 && r.levels[2] == time && r.levels[3] == 1)
                .map(|r| metrics(r).command_total_variation_deg)
                .collect();
            assert_eq!(values.len(), 2);
            let expected = percentile_by_hand(&values, 95.0);
            assert!(
                (cell - expected).abs() <= 1e-12 * expected.abs(),
                "{cell} {expected}"
            );
        }
    }
    // Through the command line, with two reductions instead of the file's: every map twice,
    // its files under its full name, and the tables printed.
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["sweep", spec.to_str().unwrap(), "--jobs", "2"])
        .args(["--reduce", "median,p95", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut drawn = 0;
    for metric in ["overshoot_deg", "max_abs_c_deg"] {
        for reduce in ["median", "p95"] {
            let stem = format!("heatmap-{metric}-{reduce}-{over}");
            for extension in ["png", "svg"] {
                let path = out.join(format!("{stem}.{extension}"));
                assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{stem}");
            }
            let summary = std::fs::read_to_string(out.join(format!("{stem}.md"))).unwrap();
            assert!(stdout.contains(&summary), "{stem} not printed:\n{stdout}");
            assert!(
                summary.contains("| course \\ f1 | 0.3 | 0.6 | 1 |"),
                "{summary}"
            );
            assert!(summary.contains("failed scenarios (0 here)"), "{summary}");
            drawn += 1;
        }
    }
    assert_eq!(drawn, 4);
    let summary = std::fs::read_to_string(out.join(format!("{}.md", stems[3]))).unwrap();
    // The printed p95 of max |c| at (course 20, f1 0.3), to four significant digits.
    let first = summary
        .lines()
        .find(|l| l.starts_with("| 20 |"))
        .expect("the row of course 20");
    let printed: f64 = first.split('|').nth(2).unwrap().trim().parse().unwrap();
    assert!(
        (printed - p95.values[0][0]).abs() <= 5e-4 * p95.values[0][0].abs(),
        "{printed} {}",
        p95.values[0][0]
    );
    assert!(
        out.join("heatmap-command_total_variation_deg-median-compensator=C2-over-course.md")
            .exists()
    );
    // No map of a list keeps a short name, and the file's own reductions are not drawn.
    assert!(!out.join("heatmap-overshoot_deg.png").exists());
    assert!(!out.join(format!("{}.png", stems[0])).exists());
    // A reduction the command line does not know is refused before anything runs.
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["sweep", spec.to_str().unwrap(), "--reduce", "mean,p101"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("p101") && stderr.contains("p0 to p100"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_heat_map_stops_the_command_with_the_file_named() {
    let dir = scratch("bad-map");
    let text = format!(
        "system: {}\nstop: 10\naxes:\n  - {{name: f1, parameter: gear.f1, values: [0.5, 1]}}\n\
         \x20 - {{name: f2, parameter: gear.f2, values: [0.5, 1]}}\n\
         heatmap: [{{x: f1, y: f2, where: {{health: faulted}}}}]\n",
        experiment("a1-1", "SystemStructure.ssd")
    );
    let spec = write_sweep(&dir, "bad-map.yaml", &text);
    let output = Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["sweep", spec.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("bad-map.yaml"), "{stderr}");
    assert!(
        stderr.contains("heatmap[0]: where: no axis named \"health\""),
        "{stderr}"
    );
    assert!(!dir.join("out").join("sweep.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sea_sweep_scores_the_runs_at_sea_and_calm_water_has_no_drift() {
    packed_fmus_exist();
    let dir = scratch("sea");
    // Sea state 5 against a calm sea on the same system, the compensator off and C2.
    let text = format!(
        "system: {}\nstop: 300\nmetrics: sea\naxes:\n\
         \x20 - name: sea\n\
         \x20   levels:\n\
         \x20     - {{label: calm, set: {{sea.Hs: 0, sea.wind_speed: 0, sea.current_speed: 0}}}}\n\
         \x20     - {{label: SS5, set: {{}}}}\n\
         \x20 - name: compensator\n\
         \x20   levels:\n\
         \x20     - {{label: \"off\", set: {{rcs.compensator_on: false}}}}\n\
         \x20     - {{label: C2, set: {{rcs.compensator_on: true, rcs.compensator: 2}}}}\n\
         heatmap: {{x: sea, y: compensator, metric: rms_heading_error_deg, reduce: p95}}\n",
        experiment("sea-ss5", "SystemStructure.ssd")
    );
    let grid = Sweep::from_path(write_sweep(&dir, "sea.yaml", &text)).unwrap();
    let rows = sweep::run(&grid, 2, |_| {}).unwrap();
    let sea = |row: &Row| row.outcome.as_ref().unwrap().sea.clone().unwrap();
    let (calm, calm_c2, rough, rough_c2) =
        (sea(&rows[0]), sea(&rows[1]), sea(&rows[2]), sea(&rows[3]));
    // Calm: the heading stays within the trim transient and the ship makes no way across.
    assert!(calm.rms_heading_error_deg < 0.1, "{calm:?}");
    assert!(calm.cross_track_m.abs() < 5.0, "{calm:?}");
    assert_eq!(calm.max_abs_c_deg, 0.0);
    // At sea the rudder works harder, the heading wanders and the ship is set across.
    assert!(
        rough.rms_rudder_rate_deg_s > 10.0 * calm.rms_rudder_rate_deg_s,
        "{rough:?}"
    );
    assert!(
        rough.rms_heading_error_deg > calm.rms_heading_error_deg,
        "{rough:?}"
    );
    assert!(rough.max_abs_cross_track_m > 10.0, "{rough:?}");
    // The compensator acts more at sea than in calm water (its false alarm).
    assert!(
        rough_c2.rms_c_deg > calm_c2.rms_c_deg,
        "{rough_c2:?} vs {calm_c2:?}"
    );
    // The CSV has the sea columns after the calm ones.
    let csv = dir.join("sweep.csv");
    sweep::write_csv(&grid, &rows, &csv).unwrap();
    let header = std::fs::read_to_string(&csv).unwrap();
    let header = header.lines().next().unwrap();
    assert!(
        header.contains("steady_mean_error_deg,rms_heading_error_deg,max_abs_heading_error_deg"),
        "{header}"
    );
    let table = sweep::heat_map_table(&grid, &grid.heat_maps[0], &rows).unwrap();
    assert_eq!(table.values[0][1], rough.rms_heading_error_deg);
}

#[test]
fn a_detection_sweep_adds_the_rudder_sensor_check_and_keeps_the_sea_columns_bit_for_bit() {
    packed_fmus_exist();
    let dir = scratch("detection");
    // The sea-ss5 system with the sea calmed: a rudder sensor bias and a rudder offset of
    // +3 deg at 100 s, the check armed at 60 s.
    let grid = |metrics: &str, name: &str| {
        let text = format!(
            "system: {}\nstop: 300\nmetrics: {metrics}\n\
             set: {{sea.Hs: 0, sea.wind_speed: 0, sea.current_speed: 0, rcs.sensor_check: true, \
             rcs.arming_time: 60}}\naxes:\n\
             \x20 - name: case\n\
             \x20   levels:\n\
             \x20     - {{label: bias, set: {{sensors.delta_bias_step: 0.05235987755982989, sensors.delta_bias_step_t: 100}}}}\n\
             \x20     - {{label: offset, set: {{gear.rudder_offset: 0.05235987755982989, gear.t_offset: 100}}}}\n",
            experiment("sea-ss5", "SystemStructure.ssd")
        );
        Sweep::from_path(write_sweep(&dir, name, &text)).unwrap()
    };
    let detection = grid("detection", "detection.yaml");
    let rows = sweep::run(&detection, 2, |_| {}).unwrap();
    let scores = |row: &Row| row.outcome.as_ref().unwrap().clone();
    let (bias, offset) = (scores(&rows[0]), scores(&rows[1]));
    let flagged = bias.detection.clone().unwrap();
    assert_eq!(flagged.detected, 1.0);
    let time = flagged.detection_time_s.unwrap();
    assert!((150.0..260.0).contains(&time), "{time}");
    assert!(flagged.max_consistency_sum_deg > 5.0, "{flagged:?}");
    let kept = offset.detection.clone().unwrap();
    assert_eq!((kept.detected, kept.detection_time_s), (0.0, None));
    assert!(kept.max_consistency_sum_deg < 5.0, "{kept:?}");
    assert_eq!(
        bias.value("sensor_fault_time_s").map(f64::to_bits),
        Some(time.to_bits())
    );
    assert!(offset.value("sensor_fault_time_s").unwrap().is_nan());

    // The same runs scored with metrics: sea have the same calm and sea metrics, bit for bit,
    // and no detection columns.
    let sea = grid("sea", "sea.yaml");
    let sea_rows = sweep::run(&sea, 1, |_| {}).unwrap();
    for (with, without) in rows.iter().zip(&sea_rows) {
        let (with, without) = (scores(with), scores(without));
        for name in sea.metrics.names() {
            assert_eq!(
                with.value(name).map(f64::to_bits),
                without.value(name).map(f64::to_bits),
                "{name}"
            );
        }
        assert_eq!(without.detection, None);
        assert_eq!(without.value("sensor_fault_detected"), None);
    }
    // The CSV has the detection columns after the sea ones.
    let csv = dir.join("sweep.csv");
    sweep::write_csv(&detection, &rows, &csv).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.lines().next().unwrap().contains(
            "max_abs_cross_track_m,sensor_fault_detected,sensor_fault_time_s,max_consistency_sum_deg,run_seconds"
        ),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
