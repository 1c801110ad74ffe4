//! Reference experiments packed into each FMU under `extra/org.fmi-standard.fmi-ls-ref/`.
//!
//! The reference results are computed here by the plain Rust models, not by the FMUs: the test
//! suite then runs the packed FMU in fmpy with the same input and start values and compares,
//! so a fault anywhere between the model and the importer (binding, value references, units,
//! input handling) shows up as a difference.

use crate::workspace_root;
use anyhow::{Context, Result, bail};
use cosim::timeseries::TimeSeries;
use ship_cosim::plot::{self, Panel, Series};
use std::path::{Path, PathBuf};

/// The layered-standard manifest of the reference results.
pub const MANIFEST: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiLayeredStandardManifest
  xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
  fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
  fmi-ls:fmi-ls-version="1.0.0"
  fmi-ls:fmi-ls-description="Reference results: for each experiment a folder with settings.json (start values, output interval, stop time), input.csv (if the experiment has inputs) and result.csv (the expected outputs, in fmpy's CSV format)"/>
"#;

/// One reference experiment.
/// A start value of a reference experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl std::fmt::Display for Start {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Start::Real(v) => write!(f, "{v:?}"),
            Start::Integer(v) => write!(f, "{v}"),
            Start::Boolean(v) => write!(f, "{v}"),
        }
    }
}

pub struct Case {
    pub name: &'static str,
    pub input: Option<PathBuf>,
    pub start_values: Vec<(&'static str, Start)>,
    pub output_interval: f64,
    pub stop_time: f64,
    pub result: TimeSeries,
}

impl Case {
    pub fn settings_json(&self) -> String {
        let starts: Vec<String> = self
            .start_values
            .iter()
            .map(|(name, value)| format!("    \"{name}\": {value}"))
            .collect();
        format!(
            "{{\n  \"outputInterval\": {:?},\n  \"stopTime\": {:?},\n  \"startValues\": {{\n{}\n  }}\n}}\n",
            self.output_interval,
            self.stop_time,
            starts.join(",\n")
        )
    }
}

/// A figure of the documentation.
pub struct Figure {
    pub file: String,
    pub caption: String,
}

fn data_dir(identifier: &str) -> PathBuf {
    workspace_root().join("tests").join("data").join(identifier)
}

/// The Fig. 8 command of our design: 20 s segments of steps large and small, both ways,
/// including one change (5 -> 4.2 deg) smaller than the relay's switch-on threshold.
const FIG8_SEGMENTS_DEG: [f64; 15] = [
    10.0, -10.0, 20.0, -20.0, 5.0, 4.2, -15.0, 15.0, 30.0, -30.0, 2.0, -2.0, 35.0, -35.0, 0.0,
];
const FIG8_STOP: f64 = 300.0;
const STEP: f64 = 0.1;

/// The Mariner reference rudder: straight, then port and starboard turns and a return.
const MARINER_SEGMENTS: [(f64, f64); 6] = [
    (0.0, 0.0),
    (10.0, 20.0),
    (150.0, -20.0),
    (300.0, 10.0),
    (420.0, -5.0),
    (520.0, 0.0),
];
const MARINER_STOP: f64 = 600.0;

fn staircase(names: [&str; 2], stop: f64, value_at: impl Fn(f64) -> f64) -> TimeSeries {
    let mut series = TimeSeries::new(names.iter().map(|n| n.to_string()).collect());
    let samples = (stop / STEP).round() as usize;
    for n in 0..=samples {
        let t = n as f64 * STEP;
        series.rows.push(vec![t, value_at(t)]);
    }
    series
}

fn fig8_command(t: f64) -> f64 {
    let segment = ((t / 20.0 + 1e-9).floor() as usize).min(FIG8_SEGMENTS_DEG.len() - 1);
    FIG8_SEGMENTS_DEG[segment].to_radians()
}

fn mariner_rudder(t: f64) -> f64 {
    MARINER_SEGMENTS
        .iter()
        .rev()
        .find(|(start, _)| t + 1e-9 >= *start)
        .map_or(0.0, |(_, deg)| deg.to_radians())
}

fn identifier() -> Result<anfis::Anfis> {
    let path = workspace_root().join("identification/steering_gear_anfis.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    Ok(anfis::Anfis::from_json(&text)?)
}

/// The measurements of the paper's run B6-2 (faults, C1 on) in the plain Rust closed loop:
/// the input of the RcsController's reference experiment.
fn rcs_measurements() -> Result<TimeSeries> {
    let run = closed_loop::run(&closed_loop::LoopScenario::b6_2(), &identifier()?)?;
    let mut series = TimeSeries::new(
        ["time", "psi", "r", "delta", "psi_d"]
            .map(String::from)
            .to_vec(),
    );
    for (n, s) in run.samples.iter().enumerate() {
        series.rows.push(vec![
            n as f64 * STEP,
            s.psi.to_radians(),
            s.r.to_radians(),
            s.delta.to_radians(),
            s.psi_d.to_radians(),
        ]);
    }
    Ok(series)
}

/// The RcsController open loop: its outputs for the recorded B6-2 measurements, with the FMU's
/// sampling: the sample at t_k uses the inputs of t_k and is seen from t_k + Ts on; before the
/// first step the outputs are 0.
fn rcs_b6_2() -> Result<Case> {
    use rcs::{CompensatorKind, RcsConfig, RcsController, RcsInputs};
    let input = data_dir("RcsController").join("b6_2_input.csv");
    let series =
        TimeSeries::read(&input).with_context(|| format!("reading {}", input.display()))?;
    let origin = input.display().to_string();
    let columns = ["psi", "r", "delta", "psi_d"].map(|n| series.require(n, &origin));
    let [psi, r, delta, psi_d] = columns;
    let (psi, r, delta, psi_d) = (psi?, r?, delta?, psi_d?);
    let mut config = RcsConfig::default();
    config.compensator.on = true;
    config.compensator.selector = CompensatorKind::C1;
    let mut controller = RcsController::new(config, identifier()?)?;
    let names = ["time", "delta_c", "u", "c", "d", "delta_hat", "psi_ref"];
    let mut result = TimeSeries::new(names.map(String::from).to_vec());
    let row =
        |t: f64, o: &rcs::RcsOutputs| vec![t, o.delta_c, o.u, o.c, o.d, o.delta_hat, o.psi_ref];
    let inputs = |k: usize| RcsInputs {
        psi: psi[k],
        r: r[k],
        delta_measured: delta[k],
        psi_d: psi_d[k],
    };
    result.rows.push(row(0.0, &rcs::RcsOutputs::default()));
    let stop = 300.0;
    let steps = (stop / STEP).round() as usize;
    for k in 0..steps {
        let shown = controller.sample(inputs(k));
        result.rows.push(row((k + 1) as f64 * STEP, &shown));
    }
    Ok(Case {
        name: "b6_2_open_loop",
        input: Some(input),
        start_values: vec![
            ("compensator_on", Start::Boolean(true)),
            ("compensator", Start::Integer(1)),
        ],
        output_interval: STEP,
        stop_time: stop,
        result,
    })
}

/// The stand-in wave yaw's harmonics: amplitude (deg), frequency (rad/s), phase (rad).
const STAND_IN_HARMONICS: [(f64, f64, f64); 3] =
    [(0.6, 0.5, 0.3), (0.4, 0.65, 1.9), (0.25, 0.8, 4.2)];

/// A stand-in for the SeaState's first-order wave yaw, rad: three harmonics of 0.6, 0.4 and
/// 0.25 deg at 0.5, 0.65 and 0.8 rad/s (wave periods of 8 to 13 s), from t = 100 s on; exactly
/// 0 before, so that the first third of the run is calm water.
fn wave_yaw_stand_in(t: f64) -> f64 {
    if t < 100.0 - 1e-9 {
        return 0.0;
    }
    STAND_IN_HARMONICS
        .iter()
        .map(|(degrees, frequency, phase)| degrees.to_radians() * (frequency * t + phase).sin())
        .sum()
}

/// The rate of [`wave_yaw_stand_in`], rad/s: its exact derivative, 0 before t = 100 s.
fn wave_yaw_rate_stand_in(t: f64) -> f64 {
    if t < 100.0 - 1e-9 {
        return 0.0;
    }
    STAND_IN_HARMONICS
        .iter()
        .map(|(degrees, frequency, phase)| {
            degrees.to_radians() * frequency * (frequency * t + phase).cos()
        })
        .sum()
}

/// The input of the Sensors' reference experiment: the ship's motion in the paper's run B6-2
/// (the plain Rust closed loop, as for the RcsController) and the stand-in wave yaw and its
/// rate.
fn sensors_motion() -> Result<TimeSeries> {
    let measurements = rcs_measurements()?;
    let origin = "the B6-2 closed loop";
    let [psi, r, delta] = ["psi", "r", "delta"].map(|n| measurements.require(n, origin));
    let (psi, r, delta) = (psi?, r?, delta?);
    let mut series = TimeSeries::new(
        ["time", "psi", "r", "delta", "psi_wave", "r_wave"]
            .map(String::from)
            .to_vec(),
    );
    for (k, t) in measurements.time().into_iter().enumerate() {
        series.rows.push(vec![
            t,
            psi[k],
            r[k],
            delta[k],
            wave_yaw_stand_in(t),
            wave_yaw_rate_stand_in(t),
        ]);
    }
    Ok(series)
}

/// The Sensors' measurements of the B6-2 motion with waves. The outputs follow the inputs at
/// once, so the row at t_(k+1) measures the inputs set at t_k (fmpy and libcosim read the
/// outputs after the step, before they set the next inputs) and the first row those of t_0.
fn sensors_b6_2_waves() -> Result<Case> {
    use sensors::{SensorFaults, Sensors, SensorsConfig, TrueMotion};
    let input = data_dir("Sensors").join("b6_2_waves_input.csv");
    let columns = ["psi", "r", "delta", "psi_wave", "r_wave"].map(|n| read_input(&input, n));
    let [psi, r, delta, psi_wave, r_wave] = columns;
    let (psi, r, delta, psi_wave, r_wave) = (psi?, r?, delta?, psi_wave?, r_wave?);
    // The FMU's defaults: error-free sensors at 10 Hz. The input rows are on that grid, so
    // each row is the sample of its own inputs.
    let sensors = Sensors::new(SensorsConfig::IDEAL, SensorFaults::NONE, 0.0)?;
    let measure = |k: usize| {
        sensors.measure(&TrueMotion {
            heading: psi[k],
            yaw_rate: r[k],
            rudder: delta[k],
            wave_yaw: psi_wave[k],
            wave_yaw_rate: r_wave[k],
        })
    };
    let names = ["time", "psi_m", "r_m", "delta_m"];
    let mut result = TimeSeries::new(names.map(String::from).to_vec());
    let row = |t: f64, m: sensors::Measurements| vec![t, m.heading, m.yaw_rate, m.rudder];
    let stop = 300.0;
    result.rows.push(row(0.0, measure(0)));
    let steps = (stop / STEP).round() as usize;
    for k in 0..steps {
        result.rows.push(row((k + 1) as f64 * STEP, measure(k)));
    }
    Ok(Case {
        name: "b6_2_waves",
        input: Some(input),
        start_values: vec![],
        output_interval: STEP,
        stop_time: stop,
        result,
    })
}

/// `cargo xtask inputs`: the input files, one row per 0.1 s so that fmpy's linear
/// interpolation hands the FMU exactly the tabulated value at every communication point.
pub fn write_inputs() -> Result<()> {
    let dir = data_dir("SteeringGear");
    std::fs::create_dir_all(&dir)?;
    staircase(["time", "delta_c"], FIG8_STOP, fig8_command).write(dir.join("fig8_input.csv"))?;
    let dir = data_dir("Mariner");
    std::fs::create_dir_all(&dir)?;
    staircase(["time", "delta"], MARINER_STOP, mariner_rudder)
        .write(dir.join("rudder_input.csv"))?;
    let dir = data_dir("RcsController");
    std::fs::create_dir_all(&dir)?;
    rcs_measurements()?.write(dir.join("b6_2_input.csv"))?;
    let dir = data_dir("Sensors");
    std::fs::create_dir_all(&dir)?;
    sensors_motion()?.write(dir.join("b6_2_waves_input.csv"))?;
    let dir = data_dir("SeaState");
    std::fs::create_dir_all(&dir)?;
    sea_state_ship_motion().write(dir.join("ship_input.csv"))?;
    println!("wrote the input files under tests/data/");
    Ok(())
}

fn read_input(path: &Path, name: &str) -> Result<Vec<f64>> {
    let series = TimeSeries::read(path).with_context(|| format!("reading {}", path.display()))?;
    let values = series.require(name, &path.display().to_string())?;
    let time = series.time();
    for (n, t) in time.iter().enumerate() {
        if (t - n as f64 * STEP).abs() > 1e-9 {
            bail!(
                "{}: row {} has time {t}, expected one row every {STEP} s",
                path.display(),
                n + 2
            );
        }
    }
    Ok(values)
}

/// The reference experiments of an FMU.
pub fn cases(identifier: &str) -> Result<Vec<Case>> {
    match identifier {
        "SteeringGear" => Ok(vec![steering_gear_fig8()?]),
        "Mariner" => Ok(vec![mariner_rudder_steps()?]),
        "RcsController" => Ok(vec![rcs_b6_2()?]),
        "Sensors" => Ok(vec![sensors_b6_2_waves()?]),
        "SeaState" => Ok(vec![
            sea_state_rough_sea(sea_state::SpectrumKind::IttcPiersonMoskowitz)?,
            sea_state_rough_sea(sea_state::SpectrumKind::Jonswap)?,
        ]),
        other => bail!("no reference experiment defined for {other}"),
    }
}

/// The SeaState reference's ship: a zig-zag of +-10 deg every 60 s about north at a speed
/// that drops in the turns, with some sway; the inputs change every 2 s (held between).
fn sea_state_ship_motion() -> TimeSeries {
    let mut series = TimeSeries::new(["time", "psi", "U", "v"].map(String::from).to_vec());
    let samples = (SEA_STATE_STOP / STEP).round() as usize;
    for n in 0..=samples {
        let t = n as f64 * STEP;
        let held = 2.0 * (t / 2.0 + 1e-9).floor();
        let phase = std::f64::consts::TAU * held / 120.0;
        series.rows.push(vec![
            t,
            10f64.to_radians() * phase.sin(),
            7.7175 - 0.4 * phase.cos().abs(),
            0.15 * phase.cos(),
        ]);
    }
    series
}

const SEA_STATE_STOP: f64 = 600.0;

/// Sea state 5 (Hs 3.25 m; ITTC with T0 9.7 s, or JONSWAP with T0 8 s) from the starboard
/// bow, a 20 m/s wind from the north-east with gusts, a 0.5 m/s current: every output of the
/// SeaState moves. The JONSWAP case sets the Enumeration `spectrum`, which libcosim 0.0.6
/// cannot set (the libcosim check skips it); the ITTC case is the default spectrum.
fn sea_state_rough_sea(kind: sea_state::SpectrumKind) -> Result<Case> {
    use sea_state::{SeaState, SeaStateParams, ShipMotion, SpectrumKind, SpectrumParams};
    let input = data_dir("SeaState").join("ship_input.csv");
    let columns = ["psi", "U", "v"].map(|name| read_input(&input, name));
    let [psi, speed, sway] = columns;
    let (psi, speed, sway) = (psi?, speed?, sway?);
    let jonswap = kind == SpectrumKind::Jonswap;
    let peak_period = if jonswap { 8.0 } else { 9.7 };
    let params = SeaStateParams {
        spectrum: SpectrumParams {
            kind,
            significant_height: 3.25,
            peak_period,
            gamma: 3.3,
        },
        wave_direction: 0.5,
        seed: 7,
        wind_speed: 20.0,
        wind_direction: std::f64::consts::FRAC_PI_4,
        gusts: true,
        current_speed: 0.5,
        current_direction: 2.0,
        ..SeaStateParams::default()
    };
    let motion = |n: usize| ShipMotion {
        heading: psi[n],
        speed: speed[n],
        sway: sway[n],
    };
    let mut sea = SeaState::new(params, 0.0, motion(0))?;
    let names = [
        "time",
        "psi_wave",
        "zeta",
        "X_ext",
        "Y_ext",
        "N_ext",
        "current_u",
        "current_v",
        "gust_speed",
    ];
    let mut result = TimeSeries::new(names.map(String::from).to_vec());
    // An importer reads the outputs after each step, with the step's inputs still set.
    let row = |t: f64, sea: &SeaState, m: &ShipMotion| {
        let loads = sea.loads(m);
        let waves = sea.waves();
        vec![
            t,
            waves.yaw,
            waves.elevation,
            loads.x(),
            loads.y(),
            loads.n(),
            loads.current_u,
            loads.current_v,
            sea.gust_speed(),
        ]
    };
    result.rows.push(row(0.0, &sea, &motion(0)));
    let steps = (SEA_STATE_STOP / STEP).round() as usize;
    for n in 0..steps {
        let m = motion(n);
        sea.step(n as f64 * STEP, STEP, m)?;
        result.rows.push(row((n + 1) as f64 * STEP, &sea, &m));
    }
    let mut start_values = vec![];
    if jonswap {
        start_values.push(("spectrum", Start::Integer(2)));
    }
    start_values.extend([
        ("Hs", Start::Real(3.25)),
        ("T0", Start::Real(peak_period)),
        ("wave_direction", Start::Real(0.5)),
        ("seed", Start::Integer(7)),
        ("wind_speed", Start::Real(20.0)),
        ("wind_direction", Start::Real(std::f64::consts::FRAC_PI_4)),
        ("gusts", Start::Boolean(true)),
        ("current_speed", Start::Real(0.5)),
        ("current_direction", Start::Real(2.0)),
    ]);
    Ok(Case {
        name: if jonswap { "jonswap_sea" } else { "rough_sea" },
        input: Some(input),
        start_values,
        output_interval: STEP,
        stop_time: SEA_STATE_STOP,
        result,
    })
}

fn steering_gear_fig8() -> Result<Case> {
    use steering_gear::{Faults, SteeringGear, SteeringGearParams};
    let input = data_dir("SteeringGear").join("fig8_input.csv");
    let command = read_input(&input, "delta_c")?;
    let faults = Faults {
        f1: 0.6,
        t1: 100.0,
        f2: 0.3,
        t2: 200.0,
    };
    let mut gear = SteeringGear::new(SteeringGearParams::default(), faults, 0.0, 0.0, 0.0)?;
    let mut result = TimeSeries::new(
        ["time", "delta", "delta_t", "delta_rate"]
            .map(String::from)
            .to_vec(),
    );
    let steps = (FIG8_STOP / STEP).round() as usize;
    result.rows.push(vec![
        0.0,
        gear.rudder_angle(),
        gear.telemotor_position(),
        gear.rudder_rate(),
    ]);
    for (n, &u) in command.iter().enumerate().take(steps) {
        gear.set_time(n as f64 * STEP)?;
        gear.step(u, STEP);
        result.rows.push(vec![
            (n + 1) as f64 * STEP,
            gear.rudder_angle(),
            gear.telemotor_position(),
            gear.rudder_rate(),
        ]);
    }
    Ok(Case {
        name: "fig8",
        input: Some(input),
        start_values: vec![
            ("f1", Start::Real(0.6)),
            ("t1", Start::Real(100.0)),
            ("f2", Start::Real(0.3)),
            ("t2", Start::Real(200.0)),
        ],
        output_interval: STEP,
        stop_time: FIG8_STOP,
        result,
    })
}

fn mariner_rudder_steps() -> Result<Case> {
    use mariner::{HullParams, InitialConditions, Mariner, RudderMode};
    let input = data_dir("Mariner").join("rudder_input.csv");
    let rudder = read_input(&input, "delta")?;
    let mut ship = Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        InitialConditions::default(),
        mariner::DEFAULT_INTEGRATOR_STEP,
        0.0,
    )?;
    let names = ["time", "psi", "r", "u", "v", "U", "north", "east"];
    let mut result = TimeSeries::new(names.map(String::from).to_vec());
    let row = |t: f64, s: &Mariner| {
        vec![
            t,
            s.heading(),
            s.yaw_rate(),
            s.surge_perturbation(),
            s.sway(),
            s.speed(),
            s.north(),
            s.east(),
        ]
    };
    result.rows.push(row(0.0, &ship));
    let steps = (MARINER_STOP / STEP).round() as usize;
    for (n, &delta) in rudder.iter().enumerate().take(steps) {
        ship.step(delta, STEP);
        result.rows.push(row((n + 1) as f64 * STEP, &ship));
    }
    Ok(Case {
        name: "rudder_steps",
        input: Some(input),
        start_values: vec![],
        output_interval: STEP,
        stop_time: MARINER_STOP,
        result,
    })
}

/// Figures of an FMU's documentation, drawn into `dir`.
pub fn documentation_figures(identifier: &str, cases: &[Case], dir: &Path) -> Result<Vec<Figure>> {
    match identifier {
        "SteeringGear" => {
            let case = &cases[0];
            let input = TimeSeries::read(case.input.as_ref().expect("fig8 has an input"))?;
            let file = "fig8.png".to_string();
            draw_fig8(&input, &case.result, &dir.join(&file))?;
            Ok(vec![Figure {
                file,
                caption: "The Fig. 8 experiment (reference result): K1 reduced by 40 % at t = 100 s, K2 by 70 % at t = 200 s.".into(),
            }])
        }
        "Mariner" => {
            let config = mariner::manoeuvres::TrialConfig::default();
            let circle = mariner::manoeuvres::turning_circle(35f64.to_radians(), &config)?;
            let east: Vec<f64> = circle.track.iter().map(|p| p.east).collect();
            let north: Vec<f64> = circle.track.iter().map(|p| p.north).collect();
            let file = "turning_circle.png".to_string();
            plot::track(
                &dir.join(&file),
                "Mariner turning circle, rudder 35 deg at 15 kn",
                "east (m)",
                "north (m)",
                &[Series::line("track", &east, &north)],
            )?;
            Ok(vec![Figure {
                file,
                caption: format!(
                    "Turning circle with 35 deg rudder from 15 kn: advance {:.0} m, transfer {:.0} m, tactical diameter {:.0} m, steady radius {:.0} m.",
                    circle.advance_90,
                    circle.transfer_90,
                    circle.tactical_diameter_180,
                    circle.steady_turning_radius
                ),
            }])
        }
        "RcsController" => {
            let surface = rcs::control_surface(&rcs::AutopilotParams::default(), 15.0, 0.5, 121, 5);
            let file = "control_surface.png".to_string();
            draw_surface(&surface, &dir.join(&file))?;
            Ok(vec![Figure {
                file,
                caption: "Control surface of the fuzzy autopilot (without its integral part): rudder command against heading error for yaw rates of -0.5, -0.25, 0, 0.25 and 0.5 deg/s (the yaw-rate input saturates at 0.55 deg/s).".into(),
            }])
        }
        "Sensors" => {
            let case = &cases[0];
            let input = TimeSeries::read(case.input.as_ref().expect("the case has an input"))?;
            let file = "measured_heading.png".to_string();
            draw_measured_heading(&input, &case.result, &dir.join(&file))?;
            Ok(vec![Figure {
                file,
                caption: "The reference experiment: the B6-2 course change with a stand-in wave yaw from t = 100 s; the measured heading psi_m against the true heading psi, and their difference.".into(),
            }])
        }
        _ => Ok(vec![]),
    }
}

/// The Sensors' figure: true and measured heading, and the measured minus the true heading
/// (the wave yaw), in degrees.
fn draw_measured_heading(input: &TimeSeries, result: &TimeSeries, output: &Path) -> Result<()> {
    let time = result.time();
    let true_heading = input.require("psi", "input")?;
    let measured = result.require("psi_m", "result")?;
    // The row at t_(k+1) measures the inputs of t_k (see `sensors_b6_2_waves`).
    let shown: Vec<f64> = (0..time.len())
        .map(|k| true_heading[k.saturating_sub(1)].to_degrees())
        .collect();
    let measured_deg: Vec<f64> = measured.iter().map(|v| v.to_degrees()).collect();
    let difference: Vec<f64> = measured_deg
        .iter()
        .zip(&shown)
        .map(|(m, p)| m - p)
        .collect();
    plot::stacked(
        output,
        "Sensors: measured heading psi_m = psi + psi_wave",
        "time (s)",
        &[
            Panel {
                title: "heading",
                y_label: "heading (deg)",
                series: vec![
                    Series::line("psi_m", &time, &measured_deg),
                    Series::dashed("psi", &time, &shown),
                ],
            },
            Panel {
                title: "measured minus true heading",
                y_label: "psi_m - psi (deg)",
                series: vec![Series::line("psi_wave", &time, &difference)],
            },
        ],
    )?;
    Ok(())
}

/// The fuzzy control surface as curves of the command against the error, one per yaw rate.
fn draw_surface(surface: &rcs::ControlSurface, output: &Path) -> Result<()> {
    let rows: Vec<(String, Vec<f64>)> = surface
        .yaw_rate_deg_s
        .iter()
        .enumerate()
        .map(|(j, r)| {
            (
                format!("r = {r:+.2} deg/s"),
                surface.rudder_deg.iter().map(|row| row[j]).collect(),
            )
        })
        .collect();
    let series: Vec<Series<'_>> = rows
        .iter()
        .map(|(label, y)| Series {
            label,
            x: &surface.heading_error_deg,
            y,
            dashed: false,
        })
        .collect();
    plot::stacked(
        output,
        "Fuzzy autopilot: rudder command (deg) against heading error (deg)",
        "heading error psi_d - psi (deg)",
        &[Panel {
            title: "control surface",
            y_label: "command (deg)",
            series,
        }],
    )?;
    Ok(())
}

/// Fig. 8 with the master's plotting: the command from the input file, the gear's outputs
/// from the result (both in fmpy's column names).
fn draw_fig8(input: &TimeSeries, result: &TimeSeries, output: &Path) -> Result<()> {
    let command = input.require("delta_c", "input")?;
    let mut series = TimeSeries::new(
        [
            "time",
            "gear.delta_c",
            "gear.delta_t",
            "gear.delta",
            "gear.delta_rate",
        ]
        .map(String::from)
        .to_vec(),
    );
    let origin = "result";
    let columns = [
        result.require("delta_t", origin)?,
        result.require("delta", origin)?,
        result.require("delta_rate", origin)?,
    ];
    for (k, t) in result.time().into_iter().enumerate() {
        // The command held over the step that starts at t (the last value also for the end point).
        let u = command[k.min(command.len() - 1)];
        series
            .rows
            .push(vec![t, u, columns[0][k], columns[1][k], columns[2][k]]);
    }
    ship_cosim::experiments::draw_to(
        &ship_cosim::experiments::EXPERIMENTS[0],
        &series,
        &[output.to_path_buf()],
    )?;
    Ok(())
}

/// `cargo xtask plot-fig8 RESULT OUTPUT`: Fig. 8 from a simulation result (fmpy's CSV) and the
/// checked-in command.
pub fn plot_fig8(result: &Path, output: &Path) -> Result<()> {
    let input = TimeSeries::read(data_dir("SteeringGear").join("fig8_input.csv"))?;
    let result =
        TimeSeries::read(result).with_context(|| format!("reading {}", result.display()))?;
    draw_fig8(&input, &result, output)?;
    println!("wrote {}", output.display());
    Ok(())
}

/// Generated tables of an FMU's documentation (the autopilot's rule table).
pub fn documentation_tables(identifier: &str) -> String {
    if identifier != "RcsController" {
        return String::new();
    }
    let mut html = String::from(
        "<h3>Rule table of the fuzzy autopilot</h3>\n<p>Rows: heading error; columns: yaw rate; entries: the rudder command's set.</p>\n<table>\n<tr><th>e \\ r</th>",
    );
    for label in rcs::autopilot::LABEL_NAMES {
        html.push_str(&format!("<th>{label}</th>"));
    }
    html.push_str("</tr>\n");
    for (i, row) in rcs::autopilot::RULE_TABLE.iter().enumerate() {
        html.push_str(&format!("<tr><th>{}</th>", rcs::autopilot::LABEL_NAMES[i]));
        for &k in row {
            html.push_str(&format!("<td>{}</td>", rcs::autopilot::LABEL_NAMES[k]));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</table>\n");
    html
}
