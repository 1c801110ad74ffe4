//! The paper's experiments through the master: each is an SSP system and an OSP scenario under
//! `experiments/`, run with fixed-step co-simulation; results as CSV, the panels of the
//! paper's figures as PNG and SVG, the metrics, and an HTML report of all runs.

use crate::plot::{self, Panel, Series};
use closed_loop::{LoopSample, MetricOptions, Metrics};
use cosim::Simulation;
use cosim::execution::{Algorithm, ExecutionError};
use cosim::timeseries::{ResultsError, TimeSeries};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub mod b7;
pub mod sea;

/// One experiment of the paper.
pub struct PaperExperiment {
    pub id: &'static str,
    pub figure: &'static str,
    pub title: &'static str,
    /// The course change (deg) of the closed-loop runs; `None` for the actuator alone.
    pub course_change_deg: Option<f64>,
}

pub const EXPERIMENTS: [PaperExperiment; 5] = [
    PaperExperiment {
        id: "fig8",
        figure: "Fig. 8",
        title: "Steering gear alone: K1 and K2 reduced by 40 % and 70 % at t = 100 s and 200 s",
        course_change_deg: None,
    },
    PaperExperiment {
        id: "a1-1",
        figure: "Fig. 12",
        title: "A1-1: course change 30 deg, healthy, without compensator",
        course_change_deg: Some(30.0),
    },
    PaperExperiment {
        id: "b6-1",
        figure: "Fig. 13",
        title: "B6-1: course change 30 deg, K1 and K2 down 70 % at t = 20 s and 80 s, without compensator",
        course_change_deg: Some(30.0),
    },
    PaperExperiment {
        id: "b6-2",
        figure: "Fig. 14",
        title: "B6-2: as B6-1, with compensator C1",
        course_change_deg: Some(30.0),
    },
    PaperExperiment {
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

/// Runs an SSP system with an optional scenario and records `variables`, through the engine's
/// builder. A failure mid-run returns the results up to it together with the error.
pub fn run_system(
    system: &Path,
    scenario: Option<&Path>,
    step: f64,
    algorithm: Option<Algorithm>,
    variables: &[&str],
    stop: Option<f64>,
) -> Result<(TimeSeries, Option<ExecutionError>), ExecutionError> {
    let mut simulation = Simulation::load(system)?.step(step)?.record(variables)?;
    if let Some(algorithm) = algorithm {
        simulation = simulation.algorithm(algorithm);
    }
    if let Some(path) = scenario {
        simulation = simulation.scenario(path)?;
    }
    if let Some(stop) = stop {
        simulation = simulation.stop(stop);
    }
    let run = simulation.run(&mut [])?;
    Ok((run.recording, run.failure))
}

/// The closed-loop samples of a recorded run, in degrees, from the first point after the start
/// (row 0 is the state before the controller's first sample: its outputs are 0 until the
/// first step takes it).
fn loop_samples(series: &TimeSeries) -> Result<Vec<LoopSample>, ResultsError> {
    let column = |name: &str| series.require(name, "the results");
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
    Ok((1..time.len())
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
        .collect())
}

/// The closed-loop metrics of a recorded run (the definitions of [`closed_loop::Metrics`]).
pub fn metrics(series: &TimeSeries, course_change_deg: f64) -> Result<Metrics, ResultsError> {
    Ok(Metrics::of(
        &loop_samples(series)?,
        course_change_deg,
        &MetricOptions::default(),
    ))
}

fn degrees(values: Vec<f64>) -> Vec<f64> {
    values.into_iter().map(f64::to_degrees).collect()
}

/// A column of `series` in degrees (empty if the run did not record it).
pub(crate) fn column_deg(series: &TimeSeries, name: &str) -> Vec<f64> {
    degrees(series.column(name).unwrap_or_default())
}

/// `<dir>/<id>.png` and `<dir>/<id>.svg`: where a run's figure goes.
pub(crate) fn figure_paths(dir: &Path, id: &str) -> Vec<PathBuf> {
    ["png", "svg"]
        .iter()
        .map(|ext| dir.join(format!("{id}.{ext}")))
        .collect()
}

/// Stacked `panels` under `title` in `dir` as `<id>.png` and `<id>.svg`.
pub(crate) fn save_stacked(
    dir: &Path,
    id: &str,
    title: &str,
    panels: &[Panel<'_>],
) -> Result<Vec<PathBuf>, plot::PlotError> {
    let paths = figure_paths(dir, id);
    for path in &paths {
        plot::stacked(path, title, "time (s)", panels)?;
    }
    Ok(paths)
}

/// The panel of the compensation `c` and the residual `d` (deg) over `t`.
pub(crate) fn compensation_panel<'a>(t: &'a [f64], c: &'a [f64], d: &'a [f64]) -> Panel<'a> {
    Panel {
        title: "compensation c and residual d",
        y_label: "angle (deg)",
        series: vec![Series::line("d", t, d), Series::line("c", t, c)],
    }
}

/// The panels of the paper's Figs. 12-15 (or Fig. 8) for a run, in `dir` as PNG and SVG.
pub fn draw(
    experiment: &PaperExperiment,
    series: &TimeSeries,
    dir: &Path,
) -> Result<Vec<PathBuf>, plot::PlotError> {
    let paths = figure_paths(dir, experiment.id);
    draw_to(experiment, series, &paths)?;
    Ok(paths)
}

/// The panels of a run into each of `paths` (the format follows the extension).
pub fn draw_to(
    experiment: &PaperExperiment,
    series: &TimeSeries,
    paths: &[PathBuf],
) -> Result<(), plot::PlotError> {
    let t = series.time();
    let col = |name: &str| column_deg(series, name);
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
                    Series::dashed("delta_c", &t, &command),
                    Series::line("delta_t", &t, &telemotor),
                    Series::line("delta", &t, &rudder),
                ],
            },
            Panel {
                title: "rudder rate",
                y_label: "rate (deg/s)",
                series: vec![Series::line("d delta / dt", &t, &rate)],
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
                Series::dashed("psi_d", &t, &psi_d),
                Series::line("psi", &t, &psi),
            ],
        },
        Panel {
            title: "command and actual rudder",
            y_label: "rudder (deg)",
            series: vec![
                Series::line("delta_c (command)", &t, &delta_c),
                Series::line("delta (actual)", &t, &delta),
                Series::dashed("delta_hat (ANFIS)", &t, &delta_hat),
            ],
        },
        Panel {
            title: "compensation signal c",
            y_label: "c (deg)",
            series: vec![Series::line("c", &t, &c)],
        },
        Panel {
            title: "residual d = delta - delta_hat",
            y_label: "d (deg)",
            series: vec![Series::line("d", &t, &d)],
        },
    ];
    for path in paths {
        plot::stacked(path, &title, "time (s)", &panels)?;
    }
    Ok(())
}

/// The columns of the metrics table.
pub const METRIC_COLUMNS: [&str; 8] = [
    "run",
    "overshoot (deg)",
    "t90 (s)",
    "steady error (deg)",
    "heading IAE (deg s)",
    "command TV (deg)",
    "command reversals",
    "max |c| (deg)",
];

/// The cells of one experiment's row of the metrics table, in the order of [`METRIC_COLUMNS`].
pub fn metric_cells(experiment: &PaperExperiment, m: &Metrics) -> [String; 8] {
    [
        experiment.id.to_uppercase(),
        format!("{:.2}", m.overshoot_deg),
        m.t90_s
            .map_or("not reached".to_string(), |t| format!("{t:.1}")),
        format!("{:.3}", m.steady_error_deg),
        format!("{:.0}", m.heading_iae_deg_s),
        format!("{:.1}", m.command_total_variation_deg),
        m.command_reversals.to_string(),
        format!("{:.2}", m.max_abs_c_deg),
    ]
}

/// A Markdown table (`|` in a cell escaped).
pub(crate) fn markdown_table(columns: &[&str], rows: &[Vec<String>]) -> String {
    let line = |cells: &[String]| {
        let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
        format!("| {} |\n", cells.join(" | "))
    };
    let header: Vec<String> = columns.iter().map(|c| c.to_string()).collect();
    let mut table = line(&header);
    table += &format!("|{}\n", "---|".repeat(columns.len()));
    for row in rows {
        table += &line(row);
    }
    table
}

/// The metrics of the closed-loop runs as a Markdown table (`|` in a cell escaped).
pub fn metrics_table(rows: &[(&PaperExperiment, &Metrics)]) -> String {
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(experiment, metrics)| metric_cells(experiment, metrics).to_vec())
        .collect();
    markdown_table(&METRIC_COLUMNS, &cells)
}

/// Text as HTML character data.
fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A run at sea, for the report.
pub struct SeaReportRow<'a> {
    pub run: &'a sea::SeaRun,
    pub metrics: &'a closed_loop::SeaMetrics,
    pub seconds: f64,
}

/// One B7 run of the report.
pub struct B7ReportRow<'a> {
    pub run: &'a b7::B7Run,
    pub metrics: &'a b7::B7Metrics,
    pub seconds: f64,
}

/// An HTML page with the plots of all runs and the metrics tables of the closed-loop ones and
/// of those at sea, rendered from the metrics themselves.
pub fn report_html(
    runs: &[(&PaperExperiment, &Outcome)],
    sea_runs: &[SeaReportRow<'_>],
    b7_runs: &[B7ReportRow<'_>],
) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Reconfigurable ship steering: the paper's experiments</title>\n<style>body{font-family:sans-serif;max-width:70em;margin:2em auto;color:#222}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em}img{max-width:100%}</style></head><body>\n<h1>Reconfigurable control system for ship course-changing/keeping: the experiments</h1>\n<p>Omerdic, Roberts and Vukic (IFAC 2002), reproduced with the SteeringGear, Mariner and RcsController FMUs coupled by the ship-cosim master (Gauss-Seidel, h = 0.1 s).</p>\n<h2>Metrics</h2>\n<table>\n",
    );
    let row = |html: &mut String, tag: &str, cells: &[String]| {
        html.push_str("<tr>");
        for cell in cells {
            let _ = write!(html, "<{tag}>{}</{tag}>", escape_html(cell));
        }
        html.push_str("</tr>\n");
    };
    let header: Vec<String> = METRIC_COLUMNS.iter().map(|c| c.to_string()).collect();
    row(&mut html, "th", &header);
    for (experiment, outcome) in runs {
        if let Some(metrics) = &outcome.metrics {
            row(&mut html, "td", &metric_cells(experiment, metrics));
        }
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
    if !sea_runs.is_empty() {
        html.push_str("<h2>At sea</h2>\n<p>Course keeping at 15 kn for 1800 s in sea states 3, 5 and 6, and a course change of 30 deg in sea state 5, with the SeaState FMU loading the ship and the Sensors FMU adding the wave yaw to the heading the controller measures. The sea states, wind and current are stated in each system's SystemStructure.ssd under experiments/. B6 faults: K1 and K2 down 70 % at t = 20 s and 80 s. In the healthy runs with a compensator on, any c is a false alarm.</p>\n<table>\n");
        let header: Vec<String> = sea::SEA_METRIC_COLUMNS
            .iter()
            .map(|c| c.to_string())
            .collect();
        row(&mut html, "th", &header);
        for sea_run in sea_runs {
            row(
                &mut html,
                "td",
                &sea::sea_metric_cells(sea_run.run, sea_run.metrics),
            );
        }
        html.push_str("</table>\n<p>Heading error: of the true heading (not the measured one); 2nd half: from 900 s to 1800 s, when a course change has settled (a limit cycle shows there); rudder rate: from the differences of the actual rudder angle at 0.1 s; reversals of delta_c by more than 0.1 deg; cross-track: distance across the desired course at the end, positive to starboard.</p>\n");
        for sea_run in sea_runs {
            let id = sea_run.run.id();
            let _ = write!(
                html,
                "<h3>{id}</h3>\n<p>{} &middot; run in {:.2} s &middot; <a href=\"sea/{id}.csv\">sea/{id}.csv</a></p>\n<img src=\"sea/{id}.png\" alt=\"{}\">\n",
                escape_html(&sea_run.run.title()),
                sea_run.seconds,
                escape_html(&sea_run.run.title()),
            );
        }
    }
    if !b7_runs.is_empty() {
        html.push_str("<h2>Sensors: B7-1 to B7-4</h2>\n<p>B7-1: a rudder sensor bias step of +3 deg at t = 100 s beside a rudder offset of +3 deg (a tiller slipped on the stock), in calm water; B7-2: the gyrocompass frozen at t = 100 s during a 30 deg course change ordered at t = 80 s. Late: the last 200 s of the 600 s run; rudder shift: late mean rudder minus its mean over the 200 s before the onset. Plain C1: the paper's law with the kit's leak, gear-lag and rate guards off.</p>\n<table>\n");
        let header: Vec<String> = b7::FAULT_COLUMNS.iter().map(|c| c.to_string()).collect();
        row(&mut html, "th", &header);
        for b7_run in b7_runs {
            if let b7::B7Metrics::Calm(m) = b7_run.metrics {
                row(&mut html, "td", &b7::fault_cells(b7_run.run, m));
            }
        }
        html.push_str("</table>\n<p><img src=\"b7/cannot-tell-apart.png\" alt=\"the rudder sensor bias and the rudder offset side by side\"></p>\n<p>B7-3 and B7-4: sea state 5 (experiments/sea-ss5), 1800 s; the wave filter off, the passive observer or the Kalman filter.</p>\n<table>\n");
        let header: Vec<String> = b7::SEA_COLUMNS.iter().map(|c| c.to_string()).collect();
        row(&mut html, "th", &header);
        for b7_run in b7_runs {
            if let b7::B7Metrics::Sea(m) = b7_run.metrics {
                row(&mut html, "td", &b7::sea_cells(b7_run.run, m));
            }
        }
        html.push_str("</table>\n");
        for b7_run in b7_runs {
            let id = b7_run.run.id;
            let _ = write!(
                html,
                "<h3>{id}</h3>\n<p>{} &middot; run in {:.2} s &middot; <a href=\"b7/{id}.csv\">b7/{id}.csv</a></p>\n<img src=\"b7/{id}.png\" alt=\"{}\">\n",
                escape_html(&b7_run.run.title()),
                b7_run.seconds,
                escape_html(&b7_run.run.title()),
            );
        }
    }
    html.push_str("</body></html>\n");
    html
}
