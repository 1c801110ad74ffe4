//! The paper's experiments through the master: each is an SSP system and an OSP scenario under
//! `experiments/`, run with fixed-step co-simulation; results as CSV, the panels of the
//! paper's figures as PNG and SVG, the metrics, and an HTML report of all runs.

use crate::execution::{self, Execution, ExecutionError, Recorder, ScenarioManipulator};
use crate::plot::{self, Panel, Series};
use crate::results::TimeSeries;
use crate::scenario::Scenario;
use crate::ssp::SystemStructure;
use closed_loop::{LoopSample, MetricOptions, Metrics};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One experiment of the paper.
pub struct Experiment {
    pub id: &'static str,
    pub figure: &'static str,
    pub title: &'static str,
    /// The course change (deg) of the closed-loop runs; `None` for the actuator alone.
    pub course_change_deg: Option<f64>,
}

pub const EXPERIMENTS: [Experiment; 5] = [
    Experiment {
        id: "fig8",
        figure: "Fig. 8",
        title: "Steering gear alone: K1 and K2 reduced by 40 % and 70 % at t = 100 s and 200 s",
        course_change_deg: None,
    },
    Experiment {
        id: "a1-1",
        figure: "Fig. 12",
        title: "A1-1: course change 30 deg, healthy, without compensator",
        course_change_deg: Some(30.0),
    },
    Experiment {
        id: "b6-1",
        figure: "Fig. 13",
        title: "B6-1: course change 30 deg, K1 and K2 down 70 % at t = 20 s and 80 s, without compensator",
        course_change_deg: Some(30.0),
    },
    Experiment {
        id: "b6-2",
        figure: "Fig. 14",
        title: "B6-2: as B6-1, with compensator C1",
        course_change_deg: Some(30.0),
    },
    Experiment {
        id: "b6-3",
        figure: "Fig. 15",
        title: "B6-3: as B6-1, with compensator C2",
        course_change_deg: Some(30.0),
    },
];

/// The variables recorded for the closed-loop runs.
pub const CLOSED_LOOP_VARIABLES: [&str; 9] = [
    "ship.psi",
    "rcs.psi_d",
    "ship.r",
    "rcs.u",
    "rcs.c",
    "rcs.delta_c",
    "gear.delta",
    "rcs.delta_hat",
    "rcs.d",
];

/// The outcome of one experiment.
pub struct Outcome {
    pub series: TimeSeries,
    pub metrics: Option<Metrics>,
    pub seconds: f64,
}

/// Runs an SSP system with an optional scenario and records `variables` (all outputs if
/// empty). A failure mid-run returns the results up to it together with the error.
pub fn run_system(
    system: &Path,
    scenario: Option<&Path>,
    step: f64,
    algorithm: Option<execution::Algorithm>,
    variables: &[&str],
    stop: Option<f64>,
) -> Result<(TimeSeries, Option<ExecutionError>), ExecutionError> {
    let structure =
        SystemStructure::from_path(system).map_err(|e| ExecutionError::Invalid(e.to_string()))?;
    let (mut execution, parameters) = Execution::from_system(&structure, step)?;
    if let Some(algorithm) = algorithm {
        execution.set_algorithm(algorithm);
    }
    let mut manipulator = match scenario {
        Some(path) => {
            let scenario =
                Scenario::from_path(path).map_err(|e| ExecutionError::Scenario(e.to_string()))?;
            Some(ScenarioManipulator::new(scenario, &execution)?)
        }
        None => None,
    };
    let stop = stop
        .or(execution.stop_time())
        .ok_or_else(|| ExecutionError::Invalid(format!("{}: no stop time", system.display())))?;
    let probes = variables
        .iter()
        .map(|v| execution.probe(v))
        .collect::<Result<Vec<_>, _>>()?;
    execution.initialize(&parameters)?;
    let mut recorder = Recorder::new(probes);
    let outcome = execution::run(
        &mut execution,
        stop,
        manipulator
            .as_mut()
            .map(|m| m as &mut dyn execution::Manipulator),
        &mut [&mut recorder],
        |_| {},
    );
    Ok((recorder.series(), outcome.failure))
}

/// The closed-loop metrics of a recorded run (the definitions of [`rcs::Metrics`]).
pub fn metrics(series: &TimeSeries, course_change_deg: f64) -> Result<Metrics, ExecutionError> {
    let column = |name: &str| {
        series
            .column(name)
            .ok_or_else(|| ExecutionError::Invalid(format!("the results have no column {name}")))
    };
    let deg =
        |name: &str| column(name).map(|v| v.into_iter().map(f64::to_degrees).collect::<Vec<_>>());
    let (psi, psi_d, r, u, c, delta_c, delta, delta_hat, d) = (
        deg("ship.psi")?,
        deg("rcs.psi_d")?,
        deg("ship.r")?,
        deg("rcs.u")?,
        deg("rcs.c")?,
        deg("rcs.delta_c")?,
        deg("gear.delta")?,
        deg("rcs.delta_hat")?,
        deg("rcs.d")?,
    );
    let time = series.time();
    // Row 0 is the state before the controller's first sample (its outputs are 0 until the
    // first step takes it), so the metrics start at row 1.
    let samples: Vec<LoopSample> = (1..time.len())
        .map(|k| LoopSample {
            t: time[k],
            psi: psi[k],
            psi_d: psi_d[k],
            psi_ref: f64::NAN,
            u: u[k],
            c: c[k],
            delta_c: delta_c[k],
            delta: delta[k],
            delta_hat: delta_hat[k],
            d: d[k],
            r: r[k],
        })
        .collect();
    Ok(Metrics::of(
        &samples,
        course_change_deg,
        &MetricOptions::default(),
    ))
}

fn degrees(values: Vec<f64>) -> Vec<f64> {
    values.into_iter().map(f64::to_degrees).collect()
}

/// The panels of the paper's Figs. 12-15 (or Fig. 8) for a run, in `dir` as PNG and SVG.
pub fn draw(
    experiment: &Experiment,
    series: &TimeSeries,
    dir: &Path,
) -> Result<Vec<PathBuf>, plot::PlotError> {
    let paths: Vec<PathBuf> = ["png", "svg"]
        .iter()
        .map(|ext| dir.join(format!("{}.{ext}", experiment.id)))
        .collect();
    draw_to(experiment, series, &paths)?;
    Ok(paths)
}

/// The panels of a run into each of `paths` (the format follows the extension).
pub fn draw_to(
    experiment: &Experiment,
    series: &TimeSeries,
    paths: &[PathBuf],
) -> Result<(), plot::PlotError> {
    let t = series.time();
    let col = |name: &str| degrees(series.column(name).unwrap_or_default());
    let title = format!("{}: {}", experiment.figure, experiment.title);
    if experiment.course_change_deg.is_none() {
        let (command, telemotor, rudder, rate) = (
            col("gear.delta_c"),
            col("gear.delta_t"),
            col("gear.delta"),
            col("gear.delta_rate"),
        );
        let panels = [
            Panel {
                title: "command, telemotor and rudder angle",
                y_label: "angle (deg)",
                series: vec![
                    Series {
                        label: "delta_c",
                        x: &t,
                        y: &command,
                        dashed: true,
                    },
                    Series {
                        label: "delta_t",
                        x: &t,
                        y: &telemotor,
                        dashed: false,
                    },
                    Series {
                        label: "delta",
                        x: &t,
                        y: &rudder,
                        dashed: false,
                    },
                ],
            },
            Panel {
                title: "rudder rate",
                y_label: "rate (deg/s)",
                series: vec![Series {
                    label: "d delta / dt",
                    x: &t,
                    y: &rate,
                    dashed: false,
                }],
            },
        ];
        for path in paths {
            plot::stacked(path, &title, "time (s)", &panels)?;
        }
        return Ok(());
    }
    let (psi, psi_d, delta_c, delta, c, d, delta_hat) = (
        col("ship.psi"),
        col("rcs.psi_d"),
        col("rcs.delta_c"),
        col("gear.delta"),
        col("rcs.c"),
        col("rcs.d"),
        col("rcs.delta_hat"),
    );
    let panels = [
        Panel {
            title: "heading and desired heading",
            y_label: "heading (deg)",
            series: vec![
                Series {
                    label: "psi_d",
                    x: &t,
                    y: &psi_d,
                    dashed: true,
                },
                Series {
                    label: "psi",
                    x: &t,
                    y: &psi,
                    dashed: false,
                },
            ],
        },
        Panel {
            title: "command and actual rudder",
            y_label: "rudder (deg)",
            series: vec![
                Series {
                    label: "delta_c (command)",
                    x: &t,
                    y: &delta_c,
                    dashed: false,
                },
                Series {
                    label: "delta (actual)",
                    x: &t,
                    y: &delta,
                    dashed: false,
                },
                Series {
                    label: "delta_hat (ANFIS)",
                    x: &t,
                    y: &delta_hat,
                    dashed: true,
                },
            ],
        },
        Panel {
            title: "compensation signal c",
            y_label: "c (deg)",
            series: vec![Series {
                label: "c",
                x: &t,
                y: &c,
                dashed: false,
            }],
        },
        Panel {
            title: "residual d = delta - delta_hat",
            y_label: "d (deg)",
            series: vec![Series {
                label: "d",
                x: &t,
                y: &d,
                dashed: false,
            }],
        },
    ];
    for path in paths {
        plot::stacked(path, &title, "time (s)", &panels)?;
    }
    Ok(())
}

/// The metrics table (markdown) of the closed-loop runs.
pub fn metrics_table(rows: &[(&Experiment, &Metrics)]) -> String {
    let mut table = String::from(
        "| run | overshoot (deg) | t90 (s) | steady error (deg) | heading IAE (deg s) | command TV (deg) | command reversals | max \\|c\\| (deg) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (experiment, m) in rows {
        let t90 = m
            .t90_s
            .map_or("not reached".to_string(), |t| format!("{t:.1}"));
        let _ = writeln!(
            table,
            "| {} | {:.2} | {t90} | {:.3} | {:.0} | {:.1} | {} | {:.2} |",
            experiment.id.to_uppercase(),
            m.overshoot_deg,
            m.steady_error_deg,
            m.heading_iae_deg_s,
            m.command_total_variation_deg,
            m.command_reversals,
            m.max_abs_c_deg
        );
    }
    table
}

/// An HTML page with the plots and the metrics table of all runs.
pub fn report_html(runs: &[(&Experiment, &Outcome)], table: &str) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Reconfigurable ship steering: the paper's experiments</title>\n<style>body{font-family:sans-serif;max-width:70em;margin:2em auto;color:#222}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em}img{max-width:100%}</style></head><body>\n<h1>Reconfigurable control system for ship course-changing/keeping: the experiments</h1>\n<p>Omerdic, Roberts and Vukic (IFAC 2002), reproduced with the SteeringGear, Mariner and RcsController FMUs coupled by the ship-cosim master (Gauss-Seidel, h = 0.1 s).</p>\n<h2>Metrics</h2>\n<table>\n",
    );
    for (i, line) in table.lines().enumerate() {
        if i == 1 {
            continue;
        }
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let tag = if i == 0 { "th" } else { "td" };
        html.push_str("<tr>");
        for cell in cells {
            let _ = write!(html, "<{tag}>{}</{tag}>", cell.replace("\\|", "|"));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</table>\n<p>Overshoot beyond the set course; t90: first time at 90 % of the course change; steady error: largest |heading error| over the last 60 s; heading IAE: integral of |psi_d - psi|; command TV: total variation of delta_c (the oscillation measure); reversals: of delta_c by more than 0.1 deg.</p>\n");
    for (experiment, outcome) in runs {
        let _ = write!(
            html,
            "<h2>{} ({})</h2>\n<p>{} &middot; run in {:.2} s &middot; <a href=\"{id}.csv\">{id}.csv</a></p>\n<img src=\"{id}.png\" alt=\"{}\">\n",
            experiment.figure,
            experiment.id,
            experiment.title,
            outcome.seconds,
            experiment.title,
            id = experiment.id
        );
    }
    html.push_str("</body></html>\n");
    html
}
