//! The sensor experiments B7-1 to B7-4 (issue 14, beyond the paper): what the paper's residual
//! makes of a sensor fault, and what a wave filter does for the autopilot at sea.
//!
//! - **B7-1**, calm water, course keeping: a rudder sensor bias step of +3 deg at t = 100 s
//!   beside its actuator twin, a rudder offset of +3 deg (a tiller slipped on the stock), with
//!   the compensator off, C1 or C2; under the paper's reference-model residual (Fig. 10) with
//!   the kit's anti-windup guards, under the same residual with C1 as the paper writes it (no
//!   guards), and under Noriega and Wang's residual (Fig. 9) with that plain C1, without and
//!   with the rudder sensor check that blocks the compensator.
//! - **B7-2**, calm water: a 30 deg course change ordered at t = 80 s, the gyrocompass frozen
//!   at t = 100 s, in the middle of the turn; beside the same turn with healthy sensors.
//! - **B7-3**, sea state 5 (`experiments/sea-ss5`), healthy gear: the wave filter off, the
//!   passive observer and the Kalman filter.
//! - **B7-4**, sea state 5 with the B6 faults: each wave filter with the compensator off, C1
//!   and C2, and the false alarm of C1 and C2 with a healthy gear.
//!
//! Each run is a system under `experiments/` and a scenario of [`B7_SCENARIOS`], so any tool
//! that runs SSP and OSP scenarios can repeat it.

use super::{LoopSample, ResultsError, TimeSeries, loop_samples};
use crate::plot::{self, Column, Panel, Series};
use closed_loop::SeaMetrics;
use std::path::{Path, PathBuf};

/// The runs of the figure "what the residual cannot tell apart", bias first: Noriega and Wang's
/// residual with the paper's C1, under which the two faults leave the same residual.
pub const CANNOT_TELL_APART: [&str; 2] = ["b7-1-nw-bias-c1", "b7-1-nw-offset-c1"];

/// The folder of the B7 scenarios, under the experiments folder.
pub const B7_SCENARIOS: &str = "b7-scenarios";

/// Which experiment a run belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum B7Experiment {
    /// Rudder sensor bias against a rudder offset, calm water.
    SensorBias,
    /// Gyro freeze during a course change, calm water.
    GyroFreeze,
    /// The wave filter at sea, healthy gear.
    WaveFilter,
    /// The B6 faults at sea with the wave filter on.
    FaultsAtSea,
}

impl B7Experiment {
    /// "B7-1" ... "B7-4".
    pub fn label(self) -> &'static str {
        match self {
            B7Experiment::SensorBias => "B7-1",
            B7Experiment::GyroFreeze => "B7-2",
            B7Experiment::WaveFilter => "B7-3",
            B7Experiment::FaultsAtSea => "B7-4",
        }
    }
}

/// One run: a system folder and a scenario.
pub struct B7Run {
    /// The run's id, also the name of its CSV and figures.
    pub id: &'static str,
    pub experiment: B7Experiment,
    /// The system folder under `experiments/`.
    pub system: &'static str,
    /// The scenario's file stem under [`B7_SCENARIOS`].
    pub scenario: &'static str,
    /// What is broken, for the tables.
    pub fault: &'static str,
    /// The residual scheme and compensator guards, for the tables.
    pub residual: &'static str,
    pub compensator: &'static str,
    pub wave_filter: &'static str,
    /// When the fault (or, for B7-3, nothing) starts, s.
    pub onset: f64,
    /// Scored by [`SeaMetrics`] (B7-3, B7-4), else by [`FaultMetrics`].
    pub sea_metrics: bool,
}

const CALM: &str = "b7-calm";
const CALM_NORIEGA_WANG: &str = "b7-calm-nw";
const SEA: &str = "sea-ss5";
const SEA_TURN: &str = "sea-ss5-turn";
const REFERENCE: &str = "reference model (Fig. 10)";
const REFERENCE_PLAIN: &str = "reference model (Fig. 10), plain C1";
const NORIEGA_WANG_PLAIN: &str = "Noriega-Wang (Fig. 9), plain C1";
const NORIEGA_WANG_CHECK: &str = "Noriega-Wang (Fig. 9), plain C1, sensor check";
const BIAS: &str = "rudder sensor bias +3 deg";
const OFFSET: &str = "rudder offset +3 deg";

const fn calm(
    id: &'static str,
    system: &'static str,
    scenario: &'static str,
    fault: &'static str,
    residual: &'static str,
    compensator: &'static str,
) -> B7Run {
    B7Run {
        id,
        experiment: B7Experiment::SensorBias,
        system,
        scenario,
        fault,
        residual,
        compensator,
        wave_filter: "off",
        onset: 100.0,
        sea_metrics: false,
    }
}

#[allow(clippy::too_many_arguments)]
const fn scored(
    id: &'static str,
    experiment: B7Experiment,
    system: &'static str,
    scenario: &'static str,
    fault: &'static str,
    compensator: &'static str,
    wave_filter: &'static str,
) -> B7Run {
    B7Run {
        id,
        experiment,
        system,
        scenario,
        fault,
        residual: REFERENCE,
        compensator,
        wave_filter,
        onset: 0.0,
        sea_metrics: true,
    }
}

const fn at_sea(
    id: &'static str,
    experiment: B7Experiment,
    fault: &'static str,
    compensator: &'static str,
    wave_filter: &'static str,
) -> B7Run {
    scored(id, experiment, SEA, id, fault, compensator, wave_filter)
}

/// A B7-4 run of the course change in sea state 5, with the scenario of the course keeping.
const fn turn(
    id: &'static str,
    scenario: &'static str,
    compensator: &'static str,
    wave_filter: &'static str,
) -> B7Run {
    scored(
        id,
        B7Experiment::FaultsAtSea,
        SEA_TURN,
        scenario,
        "B6",
        compensator,
        wave_filter,
    )
}

/// A B7-4 run of the paper's B6 course change in calm water, with a wave filter.
const fn calm_b6(id: &'static str, compensator: &'static str, wave_filter: &'static str) -> B7Run {
    scored(
        id,
        B7Experiment::FaultsAtSea,
        CALM,
        id,
        "B6",
        compensator,
        wave_filter,
    )
}

/// Every B7 run.
pub const B7_RUNS: [B7Run; 50] = [
    calm("b7-1-bias", CALM, "b7-1-bias", BIAS, REFERENCE, "off"),
    calm("b7-1-bias-c1", CALM, "b7-1-bias-c1", BIAS, REFERENCE, "C1"),
    calm("b7-1-bias-c2", CALM, "b7-1-bias-c2", BIAS, REFERENCE, "C2"),
    calm("b7-1-offset", CALM, "b7-1-offset", OFFSET, REFERENCE, "off"),
    calm(
        "b7-1-offset-c1",
        CALM,
        "b7-1-offset-c1",
        OFFSET,
        REFERENCE,
        "C1",
    ),
    calm(
        "b7-1-offset-c2",
        CALM,
        "b7-1-offset-c2",
        OFFSET,
        REFERENCE,
        "C2",
    ),
    calm(
        "b7-1-bias-c1-plain",
        CALM,
        "b7-1-bias-c1-plain",
        BIAS,
        REFERENCE_PLAIN,
        "C1",
    ),
    calm(
        "b7-1-offset-c1-plain",
        CALM,
        "b7-1-offset-c1-plain",
        OFFSET,
        REFERENCE_PLAIN,
        "C1",
    ),
    calm(
        "b7-1-nw-bias",
        CALM_NORIEGA_WANG,
        "b7-1-bias",
        BIAS,
        NORIEGA_WANG_PLAIN,
        "off",
    ),
    calm(
        "b7-1-nw-offset",
        CALM_NORIEGA_WANG,
        "b7-1-offset",
        OFFSET,
        NORIEGA_WANG_PLAIN,
        "off",
    ),
    calm(
        "b7-1-nw-bias-c1",
        CALM_NORIEGA_WANG,
        "b7-1-bias-c1-plain",
        BIAS,
        NORIEGA_WANG_PLAIN,
        "C1",
    ),
    calm(
        "b7-1-nw-offset-c1",
        CALM_NORIEGA_WANG,
        "b7-1-offset-c1-plain",
        OFFSET,
        NORIEGA_WANG_PLAIN,
        "C1",
    ),
    calm(
        "b7-1-nw-bias-c1-check",
        CALM_NORIEGA_WANG,
        "b7-1-bias-c1-plain-check",
        BIAS,
        NORIEGA_WANG_CHECK,
        "C1",
    ),
    calm(
        "b7-1-nw-offset-c1-check",
        CALM_NORIEGA_WANG,
        "b7-1-offset-c1-plain-check",
        OFFSET,
        NORIEGA_WANG_CHECK,
        "C1",
    ),
    B7Run {
        id: "b7-2-turn",
        experiment: B7Experiment::GyroFreeze,
        system: CALM,
        scenario: "b7-2-turn",
        fault: "none (the reference turn)",
        residual: REFERENCE,
        compensator: "off",
        wave_filter: "off",
        onset: 100.0,
        sea_metrics: false,
    },
    B7Run {
        id: "b7-2-freeze",
        experiment: B7Experiment::GyroFreeze,
        system: CALM,
        scenario: "b7-2-freeze",
        fault: "gyro freeze at 100 s",
        residual: REFERENCE,
        compensator: "off",
        wave_filter: "off",
        onset: 100.0,
        sea_metrics: false,
    },
    B7Run {
        id: "b7-2-freeze-c1",
        experiment: B7Experiment::GyroFreeze,
        system: CALM,
        scenario: "b7-2-freeze-c1",
        fault: "gyro freeze at 100 s",
        residual: REFERENCE,
        compensator: "C1",
        wave_filter: "off",
        onset: 100.0,
        sea_metrics: false,
    },
    at_sea("b7-3-off", B7Experiment::WaveFilter, "none", "off", "off"),
    at_sea(
        "b7-3-passive",
        B7Experiment::WaveFilter,
        "none",
        "off",
        "passive",
    ),
    at_sea(
        "b7-3-kalman",
        B7Experiment::WaveFilter,
        "none",
        "off",
        "kalman",
    ),
    at_sea("b7-4-off", B7Experiment::FaultsAtSea, "B6", "off", "off"),
    at_sea("b7-4-off-c1", B7Experiment::FaultsAtSea, "B6", "C1", "off"),
    at_sea("b7-4-off-c2", B7Experiment::FaultsAtSea, "B6", "C2", "off"),
    at_sea(
        "b7-4-passive",
        B7Experiment::FaultsAtSea,
        "B6",
        "off",
        "passive",
    ),
    at_sea(
        "b7-4-passive-c1",
        B7Experiment::FaultsAtSea,
        "B6",
        "C1",
        "passive",
    ),
    at_sea(
        "b7-4-passive-c2",
        B7Experiment::FaultsAtSea,
        "B6",
        "C2",
        "passive",
    ),
    at_sea(
        "b7-4-passive-healthy-c1",
        B7Experiment::FaultsAtSea,
        "none",
        "C1",
        "passive",
    ),
    at_sea(
        "b7-4-passive-healthy-c2",
        B7Experiment::FaultsAtSea,
        "none",
        "C2",
        "passive",
    ),
    at_sea(
        "b7-4-kalman",
        B7Experiment::FaultsAtSea,
        "B6",
        "off",
        "kalman",
    ),
    at_sea(
        "b7-4-kalman-c1",
        B7Experiment::FaultsAtSea,
        "B6",
        "C1",
        "kalman",
    ),
    at_sea(
        "b7-4-kalman-c2",
        B7Experiment::FaultsAtSea,
        "B6",
        "C2",
        "kalman",
    ),
    at_sea(
        "b7-4-kalman-healthy-c1",
        B7Experiment::FaultsAtSea,
        "none",
        "C1",
        "kalman",
    ),
    at_sea(
        "b7-4-kalman-healthy-c2",
        B7Experiment::FaultsAtSea,
        "none",
        "C2",
        "kalman",
    ),
    at_sea(
        "b7-4-off-healthy-c1",
        B7Experiment::FaultsAtSea,
        "none",
        "C1",
        "off",
    ),
    at_sea(
        "b7-4-off-healthy-c2",
        B7Experiment::FaultsAtSea,
        "none",
        "C2",
        "off",
    ),
    turn("b7-4-turn-passive", "b7-4-passive", "off", "passive"),
    turn("b7-4-turn-passive-c1", "b7-4-passive-c1", "C1", "passive"),
    turn("b7-4-turn-passive-c2", "b7-4-passive-c2", "C2", "passive"),
    turn("b7-4-turn-kalman", "b7-4-kalman", "off", "kalman"),
    turn("b7-4-turn-kalman-c1", "b7-4-kalman-c1", "C1", "kalman"),
    turn("b7-4-turn-kalman-c2", "b7-4-kalman-c2", "C2", "kalman"),
    calm_b6("b7-4-calm-off", "off", "off"),
    calm_b6("b7-4-calm-off-c1", "C1", "off"),
    calm_b6("b7-4-calm-off-c2", "C2", "off"),
    calm_b6("b7-4-calm-passive", "off", "passive"),
    calm_b6("b7-4-calm-passive-c1", "C1", "passive"),
    calm_b6("b7-4-calm-passive-c2", "C2", "passive"),
    calm_b6("b7-4-calm-kalman", "off", "kalman"),
    calm_b6("b7-4-calm-kalman-c1", "C1", "kalman"),
    calm_b6("b7-4-calm-kalman-c2", "C2", "kalman"),
];

impl B7Run {
    pub fn system_path(&self, experiments: &Path) -> PathBuf {
        experiments.join(self.system).join("SystemStructure.ssd")
    }

    pub fn scenario_path(&self, experiments: &Path) -> PathBuf {
        experiments
            .join(B7_SCENARIOS)
            .join(format!("{}.json", self.scenario))
    }

    pub fn title(&self) -> String {
        format!(
            "{} {}: {}; {} residual; compensator {}, wave filter {}",
            self.experiment.label(),
            self.id,
            self.fault,
            self.residual,
            self.compensator,
            self.wave_filter
        )
    }

    /// The variables to record.
    pub fn variables(&self) -> Vec<&'static str> {
        let mut variables = if self.system.starts_with("sea") {
            super::sea::SEA_VARIABLES.to_vec()
        } else {
            let mut calm = super::CLOSED_LOOP_VARIABLES.to_vec();
            calm.extend([
                "ship.north",
                "ship.east",
                "sensors.psi_m",
                "sensors.r_m",
                "sensors.delta_m",
            ]);
            calm
        };
        variables.extend(["rcs.psi_lf", "rcs.r_lf"]);
        variables
    }
}

/// The sensor-fault measures of a calm run (deg, deg/s), after the fault's onset; "late" is
/// the last [`LATE_WINDOW_S`] of the run, when the loop has settled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultMetrics {
    /// Largest |psi_d - psi| of the true heading after the onset.
    pub max_abs_heading_error_deg: f64,
    /// Mean true heading error (psi_d - psi), late.
    pub late_mean_heading_error_deg: f64,
    /// The true heading at the end (not wrapped).
    pub final_heading_deg: f64,
    /// Mean yaw rate, late.
    pub late_mean_yaw_rate_deg_s: f64,
    /// Mean true rudder angle, late, minus its mean over the [`LATE_WINDOW_S`] before the
    /// onset: what the fault and the loop's answer to it leave on the real rudder.
    pub rudder_shift_deg: f64,
    /// Largest |delta - its mean before the onset| after the onset.
    pub max_rudder_excursion_deg: f64,
    /// Mean measured rudder angle minus mean true rudder angle, late (the sensor's error).
    pub late_rudder_sensor_error_deg: f64,
    /// Mean FC1 command, late.
    pub late_mean_u_deg: f64,
    /// Largest |c| and mean c, late.
    pub max_abs_c_deg: f64,
    pub late_mean_c_deg: f64,
    /// Mean residual d, late.
    pub late_mean_d_deg: f64,
}

/// The window of the "late" means, s.
pub const LATE_WINDOW_S: f64 = 200.0;

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// The [`FaultMetrics`] of a calm run with its fault at `onset`.
pub fn fault_metrics(series: &TimeSeries, onset: f64) -> Result<FaultMetrics, ResultsError> {
    let samples: Vec<LoopSample> = loop_samples(series)?;
    let measured = super::column_deg(series, "sensors.delta_m");
    let end = samples.last().map_or(0.0, |s| s.t);
    let late = |s: &&LoopSample| s.t >= end - LATE_WINDOW_S;
    let after = |s: &&LoopSample| s.t >= onset;
    let before_rudder = mean(
        samples
            .iter()
            .filter(|s| s.t < onset && s.t >= onset - LATE_WINDOW_S)
            .map(|s| s.delta),
    );
    let late_rudder = mean(samples.iter().filter(late).map(|s| s.delta));
    // `samples` starts at the second row (as the calm metrics do), `measured` at the first.
    let late_measured = mean(
        samples
            .iter()
            .zip(measured.iter().skip(1))
            .filter(|(s, _)| s.t >= end - LATE_WINDOW_S)
            .map(|(_, m)| *m),
    );
    let max_abs = |values: &mut dyn Iterator<Item = f64>| values.map(f64::abs).fold(0.0, f64::max);
    Ok(FaultMetrics {
        max_abs_heading_error_deg: max_abs(
            &mut samples.iter().filter(after).map(|s| s.psi_d - s.psi),
        ),
        late_mean_heading_error_deg: mean(samples.iter().filter(late).map(|s| s.psi_d - s.psi)),
        final_heading_deg: samples.last().map_or(f64::NAN, |s| s.psi),
        late_mean_yaw_rate_deg_s: mean(samples.iter().filter(late).map(|s| s.r)),
        rudder_shift_deg: late_rudder - before_rudder,
        max_rudder_excursion_deg: max_abs(
            &mut samples
                .iter()
                .filter(after)
                .map(|s| s.delta - before_rudder),
        ),
        late_rudder_sensor_error_deg: late_measured - late_rudder,
        late_mean_u_deg: mean(samples.iter().filter(late).map(|s| s.u)),
        max_abs_c_deg: max_abs(&mut samples.iter().map(|s| s.c)),
        late_mean_c_deg: mean(samples.iter().filter(late).map(|s| s.c)),
        late_mean_d_deg: mean(samples.iter().filter(late).map(|s| s.d)),
    })
}

/// The columns of the table of the calm runs.
pub const FAULT_COLUMNS: [&str; 15] = [
    "run",
    "exp.",
    "fault",
    "residual",
    "comp.",
    "max heading error after onset (deg)",
    "late mean heading error (deg)",
    "heading at the end (deg)",
    "late yaw rate (deg/s)",
    "rudder shift (deg)",
    "max rudder excursion (deg)",
    "late u (deg)",
    "max |c| (deg)",
    "late c (deg)",
    "late d (deg)",
];

/// The cells of a calm run's row, in the order of [`FAULT_COLUMNS`].
pub fn fault_cells(run: &B7Run, m: &FaultMetrics) -> Vec<String> {
    vec![
        run.id.to_string(),
        run.experiment.label().to_string(),
        run.fault.to_string(),
        run.residual.to_string(),
        run.compensator.to_string(),
        format!("{:.2}", m.max_abs_heading_error_deg),
        format!("{:.3}", m.late_mean_heading_error_deg),
        format!("{:.1}", m.final_heading_deg),
        format!("{:.3}", m.late_mean_yaw_rate_deg_s),
        format!("{:.2}", m.rudder_shift_deg),
        format!("{:.2}", m.max_rudder_excursion_deg),
        format!("{:.2}", m.late_mean_u_deg),
        format!("{:.2}", m.max_abs_c_deg),
        format!("{:.2}", m.late_mean_c_deg),
        format!("{:.2}", m.late_mean_d_deg),
    ]
}

/// The columns of the table of the runs at sea.
pub const SEA_COLUMNS: [&str; 15] = [
    "run",
    "exp.",
    "system",
    "gear",
    "wave filter",
    "comp.",
    "RMS heading error (deg)",
    "2nd half: RMS heading error (deg)",
    "2nd half: max heading error (deg)",
    "RMS rudder rate (deg/s)",
    "command TV (deg)",
    "reversals / min",
    "max |c| (deg)",
    "RMS c (deg)",
    "2nd half: mean d (deg)",
];

/// The cells of a run at sea, in the order of [`SEA_COLUMNS`].
pub fn sea_cells(run: &B7Run, m: &SeaMetrics) -> Vec<String> {
    vec![
        run.id.to_string(),
        run.experiment.label().to_string(),
        match run.system {
            SEA => "SS5, course keeping",
            SEA_TURN => "SS5, course change 30 deg",
            _ => "calm, course change 30 deg",
        }
        .to_string(),
        if run.fault == "B6" {
            "B6 faults"
        } else {
            "healthy"
        }
        .to_string(),
        run.wave_filter.to_string(),
        run.compensator.to_string(),
        format!("{:.3}", m.rms_heading_error_deg),
        format!("{:.3}", m.settled_rms_heading_error_deg),
        format!("{:.2}", m.settled_max_abs_heading_error_deg),
        format!("{:.3}", m.rms_rudder_rate_deg_s),
        format!("{:.0}", m.command_total_variation_deg),
        format!("{:.1}", m.command_reversals_per_minute),
        format!("{:.2}", m.max_abs_c_deg),
        format!("{:.3}", m.rms_c_deg),
        format!("{:.2}", m.settled_mean_residual_deg),
    ]
}

/// The measures of one run: calm runs by [`FaultMetrics`], runs at sea by [`SeaMetrics`].
#[derive(Clone, Debug, PartialEq)]
pub enum B7Metrics {
    Calm(FaultMetrics),
    Sea(SeaMetrics),
}

/// The measures of a recorded run.
pub fn b7_metrics(run: &B7Run, series: &TimeSeries) -> Result<B7Metrics, ResultsError> {
    if run.sea_metrics {
        super::sea::sea_metrics(series).map(B7Metrics::Sea)
    } else {
        fault_metrics(series, run.onset).map(B7Metrics::Calm)
    }
}

/// The two tables (calm runs, then the runs at sea), in Markdown.
pub fn b7_tables(rows: &[(&B7Run, &B7Metrics)]) -> String {
    let calm: Vec<Vec<String>> = rows
        .iter()
        .filter_map(|(run, m)| match m {
            B7Metrics::Calm(m) => Some(fault_cells(run, m)),
            B7Metrics::Sea(_) => None,
        })
        .collect();
    let sea: Vec<Vec<String>> = rows
        .iter()
        .filter_map(|(run, m)| match m {
            B7Metrics::Sea(m) => Some(sea_cells(run, m)),
            B7Metrics::Calm(_) => None,
        })
        .collect();
    let mut text = String::new();
    if !calm.is_empty() {
        text.push_str(&super::markdown_table(&FAULT_COLUMNS, &calm));
    }
    if !sea.is_empty() {
        if !text.is_empty() {
            text.push('\n');
        }
        text.push_str(&super::markdown_table(&SEA_COLUMNS, &sea));
    }
    text
}

/// The panels of one run, in `dir` as `<id>.png` and `<id>.svg`.
pub fn draw_b7(
    run: &B7Run,
    series: &TimeSeries,
    dir: &Path,
) -> Result<Vec<PathBuf>, plot::PlotError> {
    let t = series.time();
    let col = |name: &str| super::column_deg(series, name);
    let (psi, psi_m, psi_lf, psi_d) = (
        col("ship.psi"),
        col("sensors.psi_m"),
        col("rcs.psi_lf"),
        col("rcs.psi_d"),
    );
    let (delta_c, delta, delta_m, delta_hat) = (
        col("rcs.delta_c"),
        col("gear.delta"),
        col("sensors.delta_m"),
        col("rcs.delta_hat"),
    );
    let (c, d) = (col("rcs.c"), col("rcs.d"));
    let mut heading = vec![
        Series::line("psi_m (measured)", &t, &psi_m),
        Series::line("psi (true)", &t, &psi),
    ];
    if run.wave_filter != "off" {
        heading.push(Series::line("psi_lf (filter)", &t, &psi_lf));
    }
    heading.push(Series::dashed("psi_d", &t, &psi_d));
    let panels = [
        Panel {
            title: "heading: measured, true, the filter's estimate and desired",
            y_label: "heading (deg)",
            series: heading,
        },
        Panel {
            title: "rudder: command, actual, measured and the ANFIS estimate",
            y_label: "rudder (deg)",
            series: vec![
                Series::line("delta_c (command)", &t, &delta_c),
                Series::line("delta (actual)", &t, &delta),
                Series::line("delta_m (measured)", &t, &delta_m),
                Series::dashed("delta_hat", &t, &delta_hat),
            ],
        },
        super::compensation_panel(&t, &c, &d),
    ];
    super::save_stacked(dir, run.id, &run.title(), &panels)
}

/// The README's figure "what the residual cannot tell apart": the rudder sensor bias and the
/// rudder offset side by side, the same rows and y ranges, in `dir` as `<stem>.png`/`.svg`.
pub fn draw_cannot_tell_apart(
    bias: (&B7Run, &TimeSeries),
    offset: (&B7Run, &TimeSeries),
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, plot::PlotError> {
    struct Columns {
        t: Vec<f64>,
        d: Vec<f64>,
        c: Vec<f64>,
        delta: Vec<f64>,
        delta_m: Vec<f64>,
        error: Vec<f64>,
    }
    let columns = |series: &TimeSeries| {
        let col = |name: &str| super::column_deg(series, name);
        let (psi, psi_d) = (col("ship.psi"), col("rcs.psi_d"));
        Columns {
            t: series.time(),
            d: col("rcs.d"),
            c: col("rcs.c"),
            delta: col("gear.delta"),
            delta_m: col("sensors.delta_m"),
            error: psi_d.iter().zip(&psi).map(|(d, p)| d - p).collect(),
        }
    };
    let (left, right) = (columns(bias.1), columns(offset.1));
    fn panels(c: &Columns) -> Vec<Panel<'_>> {
        vec![
            Panel {
                title: "residual d = delta_m - delta_hat",
                y_label: "d (deg)",
                series: vec![Series::line("d", &c.t, &c.d)],
            },
            Panel {
                title: "compensation c",
                y_label: "c (deg)",
                series: vec![Series::line("c", &c.t, &c.c)],
            },
            Panel {
                title: "rudder: true and measured",
                y_label: "rudder (deg)",
                series: vec![
                    Series::line("delta (true)", &c.t, &c.delta),
                    Series::dashed("delta_m (measured)", &c.t, &c.delta_m),
                ],
            },
            Panel {
                title: "heading error psi_d - psi (true)",
                y_label: "error (deg)",
                series: vec![Series::line("psi_d - psi", &c.t, &c.error)],
            },
        ]
    }
    let bias_title = format!("{}: {}", bias.0.id, bias.0.fault);
    let offset_title = format!("{}: {}", offset.0.id, offset.0.fault);
    let figure = [
        Column {
            title: &bias_title,
            panels: panels(&left),
        },
        Column {
            title: &offset_title,
            panels: panels(&right),
        },
    ];
    let title = format!(
        "What the residual cannot tell apart: {} residual",
        bias.0.residual
    );
    let paths = super::figure_paths(dir, stem);
    for path in &paths {
        plot::side_by_side(path, &title, "time (s)", &figure)?;
    }
    Ok(paths)
}
