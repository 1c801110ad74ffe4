//! `cargo xtask manoeuvres`: the IMO standard manoeuvres of the Mariner, run through the packed
//! FMU's C interface (the same trial code as the plain model's, on a [`Vessel`] that is the
//! FMU), side by side with the plain model; a markdown table, CSV tracks and plots.

use crate::workspace_root;
use anyhow::{Context, Result, bail};
use cosim::timeseries::TimeSeries;
use fmi2_harness::{Instance, Library, OK};
use mariner::manoeuvres::{self, TrackPoint, TrialConfig, TrialError, Vessel};
use ship_cosim::plot::{self, Panel, Series};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The Mariner FMU as a trial vessel.
struct FmuVessel<'a> {
    instance: Instance<'a>,
    time: f64,
    delta: u32,
    outputs: [u32; 6],
}

impl Vessel for FmuVessel<'_> {
    fn step(&mut self, rudder: f64, dt: f64) -> Result<(), TrialError> {
        let fail = |what: &str, instance: &Instance<'_>| TrialError::Vessel {
            time: self.time,
            message: format!("{what}: {}", instance.last_error()),
        };
        if self.instance.set_real(&[self.delta], &[rudder]) != OK {
            return Err(fail("fmi2SetReal", &self.instance));
        }
        if self.instance.do_step(self.time, dt) != OK {
            return Err(fail("fmi2DoStep", &self.instance));
        }
        self.time += dt;
        Ok(())
    }

    fn sample(&self) -> TrackPoint {
        let v = self
            .instance
            .get_real(&self.outputs)
            .unwrap_or_else(|_| vec![f64::NAN; 6]);
        TrackPoint {
            t: self.time,
            north: v[0],
            east: v[1],
            heading: v[2],
            yaw_rate: v[3],
            speed: v[4],
            rudder: v[5],
        }
    }
}

/// Unpacks the FMU's binary into a temporary folder and loads it.
fn load(fmu: &Path) -> Result<(Library, model_description::ModelDescription, PathBuf)> {
    let file = std::fs::File::open(fmu).with_context(|| {
        format!(
            "cannot open {}; run `cargo xtask package` first",
            fmu.display()
        )
    })?;
    let mut archive = zip::ZipArchive::new(file)
        .with_context(|| format!("{} is not a zip file", fmu.display()))?;
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")?
        .read_to_string(&mut xml)?;
    let description = model_description::parse(&xml, &fmu.display().to_string())?;
    let identifier = description
        .model_identifier()
        .context("not a co-simulation FMU")?
        .to_string();
    let dir = std::env::temp_dir().join(format!("manoeuvres-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let library_path = dir.join(format!("{identifier}.so"));
    let mut binary = Vec::new();
    archive
        .by_name(&format!("binaries/linux64/{identifier}.so"))?
        .read_to_end(&mut binary)?;
    std::fs::write(&library_path, binary)?;
    Ok((Library::load(&library_path), description, dir))
}

fn vr(description: &model_description::ModelDescription, name: &str) -> Result<u32> {
    description
        .variable(name)
        .map(|v| v.value_reference)
        .with_context(|| format!("the FMU has no variable {name}"))
}

fn fmu_vessel<'a>(
    library: &'a Library,
    description: &model_description::ModelDescription,
) -> Result<FmuVessel<'a>> {
    let instance = library
        .instantiate(Some("trial"), Some(&description.guid), None, false)
        .map_err(|messages| anyhow::anyhow!("fmi2Instantiate failed: {messages:?}"))?;
    instance.initialize(0.0, None);
    let outputs = [
        vr(description, "north")?,
        vr(description, "east")?,
        vr(description, "psi")?,
        vr(description, "r")?,
        vr(description, "U")?,
        vr(description, "delta_actual")?,
    ];
    Ok(FmuVessel {
        instance,
        time: 0.0,
        delta: vr(description, "delta")?,
        outputs,
    })
}

fn track_series(track: &[TrackPoint]) -> TimeSeries {
    let mut series = TimeSeries::new(
        ["time", "north", "east", "psi", "r", "U", "delta"]
            .map(String::from)
            .to_vec(),
    );
    for p in track {
        series.rows.push(vec![
            p.t, p.north, p.east, p.heading, p.yaw_rate, p.speed, p.rudder,
        ]);
    }
    series
}

pub fn run(out: &Path, json: Option<&Path>) -> Result<()> {
    let fmu = workspace_root().join("target/fmu/Mariner.fmu");
    let (library, description, tmp) = load(&fmu)?;
    let config = TrialConfig::default();
    std::fs::create_dir_all(out)?;

    let mut table =
        String::from("| trial | figure | through the FMU | plain model |\n|---|---|---|---|\n");
    let mut figures = Vec::new();
    let mut circles = Vec::new();
    for rudder_deg in [35.0, -35.0] {
        let rudder = f64::to_radians(rudder_deg);
        let through_fmu = manoeuvres::turning_circle_on(
            &mut fmu_vessel(&library, &description)?,
            rudder,
            &config,
        )?;
        let plain = manoeuvres::turning_circle(rudder, &config)?;
        let name = if rudder_deg > 0.0 {
            "turning circle, 35 deg starboard"
        } else {
            "turning circle, 35 deg port"
        };
        let rows = [
            (
                "advance at 90 deg (m)",
                through_fmu.advance_90,
                plain.advance_90,
            ),
            (
                "transfer at 90 deg (m)",
                through_fmu.transfer_90,
                plain.transfer_90,
            ),
            (
                "tactical diameter at 180 deg (m)",
                through_fmu.tactical_diameter_180,
                plain.tactical_diameter_180,
            ),
            (
                "steady turning radius (m)",
                through_fmu.steady_turning_radius,
                plain.steady_turning_radius,
            ),
            (
                "steady yaw rate (deg/s)",
                through_fmu.steady_yaw_rate.to_degrees(),
                plain.steady_yaw_rate.to_degrees(),
            ),
            (
                "steady speed (m/s)",
                through_fmu.steady_speed,
                plain.steady_speed,
            ),
        ];
        for (figure, a, b) in rows {
            table.push_str(&format!("| {name} | {figure} | {a:.2} | {b:.2} |\n"));
            figures.push((format!("{name}: {figure}"), a, b));
        }
        let file = if rudder_deg > 0.0 {
            "turning_circle_starboard.csv"
        } else {
            "turning_circle_port.csv"
        };
        track_series(&through_fmu.track).write(out.join(file))?;
        circles.push((rudder_deg, through_fmu));
    }
    let through_fmu = manoeuvres::zigzag_on(
        &mut fmu_vessel(&library, &description)?,
        20f64.to_radians(),
        20f64.to_radians(),
        &config,
    )?;
    let plain = manoeuvres::zigzag(20f64.to_radians(), 20f64.to_radians(), &config)?;
    for (figure, a, b) in [
        (
            "first overshoot (deg)",
            through_fmu.first_overshoot.to_degrees(),
            plain.first_overshoot.to_degrees(),
        ),
        (
            "second overshoot (deg)",
            through_fmu.second_overshoot.to_degrees(),
            plain.second_overshoot.to_degrees(),
        ),
        (
            "initial turning time (s)",
            through_fmu.initial_turning_time,
            plain.initial_turning_time,
        ),
    ] {
        table.push_str(&format!("| zig-zag 20/20 | {figure} | {a:.2} | {b:.2} |\n"));
        figures.push((format!("zig-zag 20/20: {figure}"), a, b));
    }
    track_series(&through_fmu.track).write(out.join("zigzag_20_20.csv"))?;

    let worst = figures
        .iter()
        .map(|(_, a, b)| (a - b).abs() / b.abs().max(1.0))
        .fold(0.0, f64::max);
    if worst > 1e-6 {
        bail!("the FMU and the plain model disagree (largest relative difference {worst:e})");
    }

    draw(out, &circles, &through_fmu)?;
    std::fs::write(out.join("manoeuvres.md"), &table)?;
    if let Some(json) = json {
        let entries: Vec<String> = figures
            .iter()
            .map(|(name, a, _)| format!("  \"{name}\": {a:?}"))
            .collect();
        std::fs::write(json, format!("{{\n{}\n}}\n", entries.join(",\n")))?;
    }
    print!("{table}");
    println!("wrote the tracks, plots and table to {}", out.display());
    std::fs::remove_dir_all(tmp).ok();
    Ok(())
}

/// The plots: the two turning circles, and the zig-zag's heading and rudder.
fn draw(
    out: &Path,
    circles: &[(f64, manoeuvres::TurningCircleResult)],
    through_fmu: &manoeuvres::ZigZagResult,
) -> Result<()> {
    let tracks: Vec<(String, Vec<f64>, Vec<f64>)> = circles
        .iter()
        .map(|(deg, c)| {
            (
                format!("rudder {deg:+} deg"),
                c.track.iter().map(|p| p.east).collect(),
                c.track.iter().map(|p| p.north).collect(),
            )
        })
        .collect();
    let series: Vec<Series<'_>> = tracks
        .iter()
        .map(|(label, x, y)| Series::line(label, x, y))
        .collect();
    plot::track(
        &out.join("turning_circles.png"),
        "Mariner turning circles at 15 kn (through the FMU)",
        "east (m)",
        "north (m)",
        &series,
    )?;
    let t: Vec<f64> = through_fmu.track.iter().map(|p| p.t).collect();
    let psi: Vec<f64> = through_fmu
        .track
        .iter()
        .map(|p| p.heading.to_degrees())
        .collect();
    let rudder: Vec<f64> = through_fmu
        .track
        .iter()
        .map(|p| p.rudder.to_degrees())
        .collect();
    plot::stacked(
        &out.join("zigzag_20_20.png"),
        "Mariner 20/20 zig-zag at 15 kn (through the FMU)",
        "time (s)",
        &[Panel {
            title: "heading and rudder",
            y_label: "angle (deg)",
            series: vec![
                Series::line("psi", &t, &psi),
                Series::dashed("delta", &t, &rudder),
            ],
        }],
    )?;
    Ok(())
}
