//! The command line of `ship-cosim`, as clap reads it. It lives in the library so that tests
//! can parse the commands the documentation quotes without running them.

use crate::identification::{DEFAULT_SEED, SAMPLE_TIME, TRAINING_SAMPLES};
use crate::sweep::Reduce;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(version, about = "Fault-tolerant ship steering co-simulation kit")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run a system (an SSP .ssd, .ssp or folder) with fixed-step co-simulation.
    Run(RunArgs),
    /// Run the paper's experiments (Fig. 8, A1-1, B6-1, B6-2, B6-3) and the runs at sea (sea
    /// states 3, 5 and 6, healthy and faulted, compensator off, C1 and C2) from experiments/:
    /// CSVs, plots, metrics and an HTML report.
    Experiments {
        /// Folder with one sub-folder per experiment (SystemStructure.ssd, scenario.json).
        #[arg(long, default_value = "experiments")]
        dir: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/experiments")]
        out: PathBuf,
        /// Communication step, s.
        #[arg(long, default_value_t = 0.1)]
        step: f64,
        /// Which experiments: the paper's in calm water, those at sea, or all. The report
        /// (report.html) covers the runs made.
        #[arg(long, value_enum, default_value_t = ExperimentSet::All)]
        only: ExperimentSet,
    },
    /// Run a grid of scenarios (fault factors and times, compensator settings, course
    /// changes...) in parallel, each scored with the closed-loop metrics: one CSV and heat maps.
    Sweep {
        /// The sweep file (YAML or JSON): the system, the stop time and the axes.
        spec: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Output folder for sweep.csv and the heat maps (PNG, SVG and a Markdown table each).
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Heat maps of this metric (default: the sweep file's, else command_total_variation_deg).
        #[arg(long)]
        metric: Option<String>,
        /// Draw every heat map of the sweep file once per reduction listed (mean, min, max,
        /// median, or a percentile p0 to p100 such as p95 or p99.5) instead of the file's, and
        /// print their tables.
        #[arg(long, value_delimiter = ',')]
        reduce: Vec<Reduce>,
    },
    /// Show an FMU's variables with units, or a system's components and connections.
    Inspect {
        /// An .fmu, or a system (.ssd, .ssp, folder).
        path: PathBuf,
    },
    /// ANFIS identification of the healthy steering gear (paper Section 3).
    #[command(subcommand)]
    Anfis(AnfisCommand),
    /// Serve the studio: run a system live in the browser, inject faults by hand, save them
    /// as a scenario that `run` replays bit for bit.
    Studio(StudioArgs),
}

#[derive(Args)]
pub struct StudioArgs {
    /// A system (.ssd, .ssp, folder), or a folder whose systems the page offers.
    #[arg(default_value = "experiments")]
    pub system: PathBuf,
    /// The TCP port (0: any free one; the URL printed tells which).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The address to listen on. Anything but loopback makes the studio reachable from other
    /// machines, and it says so.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: std::net::IpAddr,
    /// At most this many sessions (browser tabs) at once, 1 or more.
    #[arg(long, default_value_t = 8, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub max_sessions: usize,
}

/// A choice of the experiments to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExperimentSet {
    All,
    /// The paper's experiments, in calm water.
    Calm,
    /// Course keeping and a course change at sea.
    Sea,
    /// The sensor experiments B7-1 to B7-4: sensor faults, and the wave filter at sea.
    B7,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum AlgorithmChoice {
    /// All components step from the same point (libcosim's fixed-step algorithm).
    Jacobi,
    /// Components step in the order of the connection graph.
    GaussSeidel,
}

#[derive(Subcommand)]
pub enum AnfisCommand {
    /// Generate the training signals by simulating the healthy steering-gear model.
    Data {
        /// Output CSV (time, u_deg, y_deg).
        #[arg(long, default_value = "identification/training_data.csv")]
        out: PathBuf,
        /// Seed of the excitation.
        #[arg(long, default_value_t = DEFAULT_SEED)]
        seed: u64,
        /// Number of samples (5921 give the paper's 5919 training pairs).
        #[arg(long, default_value_t = TRAINING_SAMPLES)]
        samples: usize,
        /// Sample time, s.
        #[arg(long, default_value_t = SAMPLE_TIME)]
        ts: f64,
    },
    /// Train the identifier (hybrid learning) and write the FIS, the history and the figures.
    Train {
        /// Training signals written by `anfis data`.
        #[arg(long, default_value = "identification/training_data.csv")]
        data: PathBuf,
        /// Number of epochs.
        #[arg(long, default_value_t = 500)]
        epochs: usize,
        /// Folder for the trained FIS (JSON and MATLAB .fis) and the training history.
        #[arg(long, default_value = "identification")]
        out: PathBuf,
        /// Folder for the figures (Figs. 3-6 of the paper).
        #[arg(long, default_value = "out/identification")]
        figures: PathBuf,
        /// Also write the training time and errors as JSON here.
        #[arg(long)]
        report: Option<PathBuf>,
    },
}

/// The options of `ship-cosim run`.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// The system structure: SystemStructure.ssd, an .ssp archive or a folder holding one.
    pub system: PathBuf,
    /// A scenario file (OSP/libcosim format, JSON or YAML) with timed events.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Stop time, s (default: the system's default experiment, else the scenario's end).
    #[arg(long)]
    pub stop: Option<f64>,
    /// Communication step, s.
    #[arg(long, default_value_t = 0.1)]
    pub step: f64,
    /// The co-simulation algorithm.
    #[arg(long, value_enum, default_value_t = AlgorithmChoice::GaussSeidel)]
    pub algorithm: AlgorithmChoice,
    /// Gauss-Seidel order as component names (default: from the connection graph).
    #[arg(long, value_delimiter = ',')]
    pub order: Vec<String>,
    /// Results as CSV in fmpy's format.
    #[arg(long, default_value = "out/run.csv")]
    pub output: PathBuf,
    /// Variables to record, as component.variable (default: every output).
    #[arg(long, value_delimiter = ',')]
    pub variables: Vec<String>,
    /// Also plot the recorded variables (PNG or SVG by extension).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Measure the time inside each FMU's calls and the master's own time per
    /// communication step, and print them (reading the clock adds a little to the run).
    #[arg(long)]
    pub timing: bool,
}
