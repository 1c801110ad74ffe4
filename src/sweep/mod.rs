//! Parameter sweeps of the closed loop: a grid of scenarios (fault factors and onset times,
//! compensator settings, course changes, any parameter of any component) run in parallel on a
//! pool of threads, each scenario scored with the closed-loop metrics, into one CSV and heat
//! maps of chosen metrics (see [`heat_map_table`]).
//!
//! The grid is written in a sweep file (YAML or JSON):
//!
//! ```yaml
//! system: ../experiments/b6-1/SystemStructure.ssd   # relative to this file
//! stop: 300                                         # s
//! step: 0.1                                         # s (default 0.1)
//! algorithm: gauss-seidel                           # or jacobi (default gauss-seidel)
//! scenario: ../experiments/b6-1/scenario.json       # optional, applied to every run
//! set: {gear.t1: 20, gear.t2: 80}                   # optional, for every run
//! axes:
//!   - {name: f1, parameter: gear.f1, values: [0.2, 0.5, 1.0]}
//!   - {name: course (deg), parameter: rcs.psi_d, unit: deg, values: [10, 30]}
//!   - name: compensator
//!     levels:
//!       - {label: "off", set: {rcs.compensator_on: false}}
//!       - {label: C1, set: {rcs.compensator_on: true, rcs.compensator: 1}}
//! heatmap: {x: f1, y: compensator, metric: overshoot_deg, reduce: mean}
//! ```
//!
//! `heatmap` is one map or a list of them. Each map has two axes `x` and `y`, one metric or a
//! list, one reduction or a list (`mean`, `min`, `max`, `median`, a percentile `p95`,
//! `p99.5`...; see [`Reduce`]), and may hold other axes at one level (`where: {compensator:
//! C1}`); the cells reduce over the axes left, which `over: [...]` may list to say so (and
//! then must list them all). A list of metrics or reductions gives one map per combination.
//! A single mapping that gives one map keeps the short output names
//! `heatmap-<metric>.png/.svg/.md`; other maps are named by everything that tells them apart
//! (see [`Sweep::heat_map_stem`]).
//!
//! Values are SI unless an axis says `unit: deg` (then they are degrees, converted to rad).
//! Every scenario is the product of one level of each axis; they are numbered with the last
//! axis varying fastest.
//!
//! Each worker thread loads the system once and runs its scenarios one after another on it,
//! resetting the FMUs (`fmi2Reset`) in between: loading (unzipping, `dlopen`) would otherwise
//! cost more than a 300 s run. A run gives the same numbers on any thread and in any order.

mod detection;
mod file;
mod heat_map;
mod output;
mod reduce;
mod run;

pub use detection::{DETECTION_VARIABLES, DetectionMetrics, DetectionSample};
pub use heat_map::{CellCount, HeatMapTable, heat_map_table};
pub use output::write_csv;
pub use reduce::{Reduce, ReduceError, percentile};
pub use run::{Row, RunError, Runner, run};

use closed_loop::{Metrics, SeaMetrics};
use cosim::execution::{Algorithm, ExecutionError};
use cosim::slave::Value;
use std::path::{Path, PathBuf};

/// Why a sweep could not be read or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Syntax { path: String, message: String },
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
    #[error("{path}: {source}")]
    Execution {
        path: String,
        source: Box<ExecutionError>,
    },
    #[error("cannot start {threads} worker threads: {message}")]
    Pool { threads: usize, message: String },
    #[error("{path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
}

/// One level of an axis: its label in the CSV and the variables it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub label: String,
    /// (component.variable, value) in SI.
    pub set: Vec<(String, Value)>,
}

/// One swept quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub levels: Vec<Level>,
}

/// What to draw: `metric` over the levels of axes `x` and `y`, the scenarios of a cell
/// reduced by `reduce`: those at the `fixed_levels` of their axes, over every level of the
/// axes left.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMapSpec {
    pub x: String,
    pub y: String,
    pub metric: String,
    pub reduce: Reduce,
    /// Axes held at one level (`where:` in the file): (axis, level label), in the order of
    /// the axes.
    pub fixed_levels: Vec<(String, String)>,
}

/// A sweep file, read and checked on its own (names are checked against the system by
/// [`run`]).
#[derive(Debug, Clone)]
pub struct Sweep {
    pub path: PathBuf,
    pub system: PathBuf,
    pub stop: f64,
    pub step: f64,
    pub algorithm: Option<Algorithm>,
    pub scenario: Option<PathBuf>,
    fixed: Vec<(String, Value)>,
    pub axes: Vec<Axis>,
    /// The heat maps to draw, none, one or several.
    pub heat_maps: Vec<HeatMapSpec>,
    /// The file gave one map as a mapping, which keeps the short output names.
    short_heat_map_names: bool,
    /// The metrics the runs are scored with.
    pub metrics: MetricSet,
}

/// Reads one metric of a run as a number (NaN where it has none).
pub type MetricOf = fn(&Metrics) -> f64;

/// The metrics written for every scenario: (CSV column, value).
pub const METRICS: [(&str, MetricOf); 12] = [
    ("overshoot_deg", |m| m.overshoot_deg),
    ("t90_s", |m| m.t90_s.unwrap_or(f64::NAN)),
    ("steady_error_deg", |m| m.steady_error_deg),
    ("heading_iae_deg_s", |m| m.heading_iae_deg_s),
    ("command_total_variation_deg", |m| {
        m.command_total_variation_deg
    }),
    ("command_reversals", |m| m.command_reversals as f64),
    ("shortest_reversal_interval_s", |m| {
        m.shortest_reversal_interval_s.unwrap_or(f64::NAN)
    }),
    ("autopilot_total_variation_deg", |m| {
        m.autopilot_total_variation_deg
    }),
    ("max_abs_c_deg", |m| m.max_abs_c_deg),
    ("rms_c_deg", |m| m.rms_c_deg),
    ("rms_residual_deg", |m| m.rms_residual_deg),
    ("steady_mean_error_deg", |m| m.steady_mean_error_deg),
];

/// Reads one metric of a run at sea as a number.
pub type SeaMetricOf = fn(&SeaMetrics) -> f64;

/// The metrics at sea written for every scenario of a sweep with `metrics: sea`, after
/// [`METRICS`] (the definitions of [`closed_loop::SeaMetrics`]).
pub const SEA_METRICS: [(&str, SeaMetricOf); 10] = [
    ("rms_heading_error_deg", |m| m.rms_heading_error_deg),
    ("max_abs_heading_error_deg", |m| m.max_abs_heading_error_deg),
    ("settled_rms_heading_error_deg", |m| {
        m.settled_rms_heading_error_deg
    }),
    ("settled_max_abs_heading_error_deg", |m| {
        m.settled_max_abs_heading_error_deg
    }),
    ("settled_mean_rudder_deg", |m| m.settled_mean_rudder_deg),
    ("settled_mean_residual_deg", |m| m.settled_mean_residual_deg),
    ("rms_rudder_rate_deg_s", |m| m.rms_rudder_rate_deg_s),
    ("command_reversals_per_minute", |m| {
        m.command_reversals_per_minute
    }),
    ("cross_track_m", |m| m.cross_track_m),
    ("max_abs_cross_track_m", |m| m.max_abs_cross_track_m),
];

/// Reads one detection metric of a run as a number.
pub type DetectionMetricOf = fn(&DetectionMetrics) -> f64;

/// The metrics of the rudder sensor check written for every scenario of a sweep with
/// `metrics: detection`, after [`METRICS`] and [`SEA_METRICS`].
pub const DETECTION_METRICS: [(&str, DetectionMetricOf); 3] = [
    ("sensor_fault_detected", |m| m.detected),
    ("sensor_fault_time_s", |m| {
        m.detection_time_s.unwrap_or(f64::NAN)
    }),
    ("max_consistency_sum_deg", |m| m.max_consistency_sum_deg),
];

/// Which metrics score the runs of a sweep (`metrics:` in the sweep file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MetricSet {
    /// [`METRICS`], from the closed-loop variables alone.
    #[default]
    Calm,
    /// [`METRICS`] and [`SEA_METRICS`]; the system must also have `ship.north` and
    /// `ship.east` (the Mariner's position) for the drift across the course.
    Sea,
    /// [`METRICS`], [`SEA_METRICS`] and [`DETECTION_METRICS`]; the system must also have the
    /// RcsController's rudder sensor check outputs [`DETECTION_VARIABLES`] as `rcs`.
    Detection,
}

impl MetricSet {
    /// The metric columns, in the order of the CSV.
    pub fn names(self) -> Vec<&'static str> {
        let mut names: Vec<&'static str> = METRICS.iter().map(|(n, _)| *n).collect();
        if self.at_sea() {
            names.extend(SEA_METRICS.iter().map(|(n, _)| *n));
        }
        if self == MetricSet::Detection {
            names.extend(DETECTION_METRICS.iter().map(|(n, _)| *n));
        }
        names
    }

    /// With [`SEA_METRICS`] (and the ship's position).
    pub fn at_sea(self) -> bool {
        matches!(self, MetricSet::Sea | MetricSet::Detection)
    }

    fn has(self, name: &str) -> bool {
        self.names().contains(&name)
    }
}

/// The metrics of one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scores {
    pub calm: Metrics,
    /// With [`MetricSet::Sea`] and [`MetricSet::Detection`].
    pub sea: Option<SeaMetrics>,
    /// With [`MetricSet::Detection`].
    pub detection: Option<DetectionMetrics>,
}

impl Scores {
    /// The value of the metric `name` (NaN where the run has none, e.g. a t90 not reached);
    /// `None` if these scores do not have that metric.
    pub fn value(&self, name: &str) -> Option<f64> {
        if let Some((_, of)) = METRICS.iter().find(|(n, _)| *n == name) {
            return Some(of(&self.calm));
        }
        if let Some((_, of)) = DETECTION_METRICS.iter().find(|(n, _)| *n == name) {
            return self.detection.as_ref().map(of);
        }
        let sea = self.sea.as_ref()?;
        SEA_METRICS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, of)| of(sea))
    }
}

/// The scores of a recorded run, as a sweep scores its scenarios: the closed-loop metrics
/// (the course change is the set point at the controller's first sample) and, with
/// [`MetricSet::Sea`], those at sea, with [`MetricSet::Detection`] those of the rudder sensor
/// check too. The series must hold the closed-loop variables
/// ([`crate::experiments::CLOSED_LOOP_VARIABLES`]), `ship.north` and `ship.east` at sea, and
/// [`DETECTION_VARIABLES`] for the detection.
///
/// # Errors
/// A variable the metrics need is not in the series, or the series has no point after the
/// start.
pub fn scores_of_series(
    series: &cosim::timeseries::TimeSeries,
    metrics: MetricSet,
) -> Result<Scores, cosim::timeseries::ResultsError> {
    let psi_d = series.require("rcs.psi_d", "the results")?;
    let course_change_deg = psi_d
        .get(1)
        .copied()
        .ok_or_else(|| cosim::timeseries::ResultsError::Format {
            path: "the results".to_string(),
            line: 2,
            message: "no point after the start".to_string(),
        })?
        .to_degrees();
    let calm = crate::experiments::metrics(series, course_change_deg)?;
    let sea = match metrics {
        MetricSet::Calm => None,
        MetricSet::Sea | MetricSet::Detection => {
            Some(crate::experiments::sea::sea_metrics(series)?)
        }
    };
    let detection = match metrics {
        MetricSet::Detection => {
            let [flag, sum] = DETECTION_VARIABLES.map(|name| series.require(name, "the results"));
            let (flag, sum) = (flag?, sum?);
            let time = series.time();
            // From the first point after the start, as the sweep reads them.
            let samples: Vec<DetectionSample> = (1..time.len())
                .map(|k| DetectionSample {
                    t: time[k],
                    sensor_fault: flag[k],
                    consistency_sum: sum[k],
                })
                .collect();
            Some(DetectionMetrics::of(&samples))
        }
        MetricSet::Calm | MetricSet::Sea => None,
    };
    Ok(Scores {
        calm,
        sea,
        detection,
    })
}

impl Sweep {
    /// Reads a sweep file (`.yaml`, `.yml` or `.json`).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Sweep, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Sweep::parse(&text, path)
    }

    /// The number of scenarios of the grid.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.levels.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// What scenario `index` is, as one line of text: the run settings (stop, step, the
    /// fixed settings) and, per axis, its level's label and settings. Two scenarios with the
    /// same key run the same (on the same system); a distributed sweep hashes it to tell a
    /// row it has from one it lacks.
    pub fn scenario_key(&self, index: usize) -> String {
        let mut key = format!(
            "stop={:?};step={:?};algorithm={:?};metrics={:?};set={:?}",
            self.stop, self.step, self.algorithm, self.metrics, self.fixed
        );
        for (axis, &level) in self.axes.iter().zip(&self.levels_of(index)) {
            let level = &axis.levels[level];
            key.push_str(&format!(
                ";{:?}={:?}{:?}",
                axis.name, level.label, level.set
            ));
        }
        key
    }

    /// The level of each axis in scenario `index` (the last axis varies fastest).
    pub fn levels_of(&self, mut index: usize) -> Vec<usize> {
        let mut levels = vec![0; self.axes.len()];
        for (slot, axis) in levels.iter_mut().zip(&self.axes).rev() {
            *slot = index % axis.levels.len();
            index /= axis.levels.len();
        }
        levels
    }

    fn error(&self, message: String) -> SweepError {
        SweepError::Invalid {
            path: self.path.display().to_string(),
            message,
        }
    }
}

fn axis_names(axes: &[Axis]) -> String {
    axes.iter()
        .map(|a| format!("\"{}\"", a.name))
        .collect::<Vec<_>>()
        .join(", ")
}
