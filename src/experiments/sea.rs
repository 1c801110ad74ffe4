//! The experiments at sea: course keeping in sea states 3, 5 and 6 and a course change in sea
//! state 5, each in six configurations of the gear and the compensator. Each sea state is an
//! SSP system under `experiments/` (the SeaState, Sensors, Mariner, SteeringGear and
//! RcsController FMUs) and each configuration an OSP scenario under
//! `experiments/sea-scenarios/`, so that any tool that runs SSP and OSP scenarios can run them.

use super::{LoopSample, MetricOptions, ResultsError, TimeSeries, loop_samples};
use crate::plot::{self, Panel, Series};
use closed_loop::{Position, SeaMetrics};
use std::path::{Path, PathBuf};

/// A sea state of the experiments: a system folder under `experiments/`.
pub struct SeaSystem {
    pub folder: &'static str,
    /// For the tables, e.g. "SS5 (Hs 3.25 m, T0 9.7 s)".
    pub sea_state: &'static str,
    /// The desired heading of the run (deg) from the initial heading 0: 0 for course keeping.
    pub course_change_deg: f64,
}

/// The sea states. The values are the most probable modal periods of the sea-state tables
/// for the open North Atlantic (sea state 3: Hs 0.5-1.25 m, 5: 2.5-4 m, 6: 4-6 m), with the
/// ITTC-modified Pierson-Moskowitz spectrum; waves and a 20 m/s wind from 045 deg, on the
/// starboard bow of a ship heading north, and a 0.5 m/s current setting toward 090 deg, across
/// the track to starboard. Each system's SSD states its values.
pub const SEA_SYSTEMS: [SeaSystem; 4] = [
    SeaSystem {
        folder: "sea-ss3",
        sea_state: "SS3 (Hs 0.9 m, T0 7.5 s)",
        course_change_deg: 0.0,
    },
    SeaSystem {
        folder: "sea-ss5",
        sea_state: "SS5 (Hs 3.25 m, T0 9.7 s)",
        course_change_deg: 0.0,
    },
    SeaSystem {
        folder: "sea-ss6",
        sea_state: "SS6 (Hs 5 m, T0 12.4 s)",
        course_change_deg: 0.0,
    },
    SeaSystem {
        folder: "sea-ss5-turn",
        sea_state: "SS5, course change 30 deg",
        course_change_deg: 30.0,
    },
];

/// The folder of the configurations' scenarios, under the experiments folder.
pub const SEA_SCENARIOS: &str = "sea-scenarios";

/// A configuration of gear and compensator: a scenario of [`SEA_SCENARIOS`].
pub struct SeaConfiguration {
    /// The scenario's file stem, which also ends the run's id.
    pub scenario: &'static str,
    pub gear: &'static str,
    pub compensator: &'static str,
}

/// The configurations. The healthy runs with a compensator on measure its false alarm: any
/// `c` there is compensation of a fault that is not there.
pub const SEA_CONFIGURATIONS: [SeaConfiguration; 6] = [
    SeaConfiguration {
        scenario: "healthy",
        gear: "healthy",
        compensator: "off",
    },
    SeaConfiguration {
        scenario: "healthy-c1",
        gear: "healthy",
        compensator: "C1",
    },
    SeaConfiguration {
        scenario: "healthy-c2",
        gear: "healthy",
        compensator: "C2",
    },
    SeaConfiguration {
        scenario: "b6",
        gear: "B6 faults",
        compensator: "off",
    },
    SeaConfiguration {
        scenario: "b6-c1",
        gear: "B6 faults",
        compensator: "C1",
    },
    SeaConfiguration {
        scenario: "b6-c2",
        gear: "B6 faults",
        compensator: "C2",
    },
];

/// One run at sea: a sea state in a configuration.
pub struct SeaRun {
    pub system: &'static SeaSystem,
    pub configuration: &'static SeaConfiguration,
}

impl SeaRun {
    /// Every sea state in every configuration.
    pub fn all() -> Vec<SeaRun> {
        SEA_SYSTEMS
            .iter()
            .flat_map(|system| {
                SEA_CONFIGURATIONS.iter().map(move |configuration| SeaRun {
                    system,
                    configuration,
                })
            })
            .collect()
    }

    /// E.g. `sea-ss5-b6-c1`.
    pub fn id(&self) -> String {
        format!("{}-{}", self.system.folder, self.configuration.scenario)
    }

    pub fn title(&self) -> String {
        format!(
            "{}: {} gear, compensator {}",
            self.system.sea_state, self.configuration.gear, self.configuration.compensator
        )
    }

    pub fn system_path(&self, experiments: &Path) -> PathBuf {
        experiments
            .join(self.system.folder)
            .join("SystemStructure.ssd")
    }

    pub fn scenario_path(&self, experiments: &Path) -> PathBuf {
        experiments
            .join(SEA_SCENARIOS)
            .join(format!("{}.json", self.configuration.scenario))
    }
}

/// The variables recorded at sea: those of the calm runs, the ship's position, the wave yaw
/// and its rate, the elevation, and the heading and yaw rate the controller measures.
pub const SEA_VARIABLES: [&str; 17] = [
    "ship.psi",
    "rcs.psi_d",
    "ship.r",
    "rcs.u",
    "rcs.c",
    "rcs.delta_c",
    "gear.delta",
    "rcs.delta_hat",
    "rcs.d",
    "ship.north",
    "ship.east",
    "sea.psi_wave",
    "sea.r_wave",
    "sea.zeta",
    "sensors.psi_m",
    "sensors.r_m",
    "sensors.delta_m",
];

/// The metrics of a recorded run at sea (the definitions of [`closed_loop::SeaMetrics`]), from
/// the first point after the start, as the calm metrics.
pub fn sea_metrics(series: &TimeSeries) -> Result<SeaMetrics, ResultsError> {
    let samples: Vec<LoopSample> = loop_samples(series)?;
    let north = series.require("ship.north", "the results")?;
    let east = series.require("ship.east", "the results")?;
    let positions: Vec<Position> = (1..north.len())
        .map(|k| Position {
            north: north[k],
            east: east[k],
        })
        .collect();
    Ok(SeaMetrics::of(
        &samples,
        &positions,
        &MetricOptions::default(),
    ))
}

/// The columns of the table of the runs at sea.
pub const SEA_METRIC_COLUMNS: [&str; 13] = [
    "run",
    "sea",
    "gear",
    "comp.",
    "RMS heading error (deg)",
    "2nd half: RMS heading error (deg)",
    "2nd half: max heading error (deg)",
    "RMS rudder rate (deg/s)",
    "command TV (deg)",
    "reversals / min",
    "max |c| (deg)",
    "RMS c (deg)",
    "cross-track (m)",
];

/// The cells of one run's row, in the order of [`SEA_METRIC_COLUMNS`].
pub fn sea_metric_cells(run: &SeaRun, m: &SeaMetrics) -> [String; 13] {
    [
        run.id(),
        run.system.sea_state.to_string(),
        run.configuration.gear.to_string(),
        run.configuration.compensator.to_string(),
        format!("{:.3}", m.rms_heading_error_deg),
        format!("{:.3}", m.settled_rms_heading_error_deg),
        format!("{:.2}", m.settled_max_abs_heading_error_deg),
        format!("{:.3}", m.rms_rudder_rate_deg_s),
        format!("{:.0}", m.command_total_variation_deg),
        format!("{:.1}", m.command_reversals_per_minute),
        format!("{:.2}", m.max_abs_c_deg),
        format!("{:.3}", m.rms_c_deg),
        format!("{:.0}", m.cross_track_m),
    ]
}

/// The table of the runs at sea, in Markdown.
pub fn sea_metrics_table(rows: &[(&SeaRun, &SeaMetrics)]) -> String {
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(run, m)| sea_metric_cells(run, m).to_vec())
        .collect();
    super::markdown_table(&SEA_METRIC_COLUMNS, &cells)
}

/// The panels of a run at sea, in `dir` as `<id>.png` and `<id>.svg`.
pub fn draw_sea(
    run: &SeaRun,
    series: &TimeSeries,
    dir: &Path,
) -> Result<Vec<PathBuf>, plot::PlotError> {
    let t = series.time();
    let col = |name: &str| super::column_deg(series, name);
    let (psi, psi_m, psi_d, delta_c, delta, c, d) = (
        col("ship.psi"),
        col("sensors.psi_m"),
        col("rcs.psi_d"),
        col("rcs.delta_c"),
        col("gear.delta"),
        col("rcs.c"),
        col("rcs.d"),
    );
    let panels = [
        Panel {
            title: "heading: true, measured (with the wave yaw) and desired",
            y_label: "heading (deg)",
            series: vec![
                Series::line("psi_m (measured)", &t, &psi_m),
                Series::line("psi (true)", &t, &psi),
                Series::dashed("psi_d", &t, &psi_d),
            ],
        },
        Panel {
            title: "command and actual rudder",
            y_label: "rudder (deg)",
            series: vec![
                Series::line("delta_c (command)", &t, &delta_c),
                Series::line("delta (actual)", &t, &delta),
            ],
        },
        super::compensation_panel(&t, &c, &d),
    ];
    super::save_stacked(dir, &run.id(), &run.title(), &panels)
}
