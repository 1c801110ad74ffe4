//! Build tasks of the kit.
//!
//! - `cargo xtask package [--debug]`: builds the FMU libraries and writes `target/fmu/<Id>.fmu`,
//!   then the foreign test FMUs `target/fixtures/<Id>.fmu` (C, see `cargo xtask fixtures`);
//! - `cargo xtask fixtures`: compiles the foreign test FMUs of tests/ with the C compiler and
//!   packs `target/fixtures/<Id>.fmu`;
//! - `cargo xtask inputs`: rewrites the checked-in input signals of the reference experiments;
//! - `cargo xtask manoeuvres`: IMO manoeuvres of the Mariner through its FMU;
//! - `cargo xtask plot-fig8 RESULT.csv OUT.png`: the paper's Fig. 8 panels from a result file.

mod docs;
mod fixtures;
mod fmus;
mod manoeuvres;
mod reference;
mod ssp;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(about = "Build tasks of the ship steering co-simulation kit")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the FMU libraries and pack target/fmu/<ModelIdentifier>.fmu; with no FMU named,
    /// also the foreign test FMUs (target/fixtures/<ModelIdentifier>.fmu).
    Package {
        /// Pack the debug build instead of the release build.
        #[arg(long)]
        debug: bool,
        /// Only these FMUs (model identifiers); all by default.
        only: Vec<String>,
    },
    /// Compile the foreign test FMUs (C) and pack target/fixtures/<ModelIdentifier>.fmu.
    Fixtures,
    /// Pack each experiment of experiments/ as target/ssp/<name>.ssp with its FMUs.
    Ssp,
    /// Rewrite the checked-in input signals of the reference experiments.
    Inputs,
    /// IMO turning circles and 20/20 zig-zag of the Mariner, through the packed FMU.
    Manoeuvres {
        /// Output folder for the table, tracks and plots.
        #[arg(long, default_value = "out/manoeuvres")]
        out: PathBuf,
        /// Also write the figures as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Plot the Fig. 8 experiment (command, telemotor and rudder; rudder rate) from a CSV.
    PlotFig8 { result: PathBuf, output: PathBuf },
}

/// The workspace root (the parent of xtask/).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Package { debug, only } => {
            fmus::package(debug, &only)?;
            if only.is_empty() {
                fixtures::package()?;
            }
            Ok(())
        }
        Command::Fixtures => fixtures::package(),
        Command::Inputs => reference::write_inputs(),
        Command::Ssp => ssp::pack_all(),
        Command::Manoeuvres { out, json } => manoeuvres::run(&out, json.as_deref()),
        Command::PlotFig8 { result, output } => reference::plot_fig8(&result, &output),
    }
}

/// Runs a command, failing with its name when it fails.
pub fn run(command: &mut std::process::Command) -> Result<()> {
    let status = command
        .status()
        .with_context(|| format!("cannot start {command:?}"))?;
    if !status.success() {
        bail!("{command:?} failed with {status}");
    }
    Ok(())
}
