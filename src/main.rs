//! `ship-cosim`: the command line of the fault-tolerant ship steering co-simulation kit.

use anyhow::{Context, Result};
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use ship_cosim::cli::{AlgorithmChoice, AnfisCommand, Cli, Command, RunArgs};
use ship_cosim::identification::{self, SAMPLE_TIME};

/// Prints to stdout; a closed stdout (`ship-cosim ... | head`) is not an error worth a panic,
/// which `println!` would make of it.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

macro_rules! outln {
    ($($arg:tt)*) => {
        out!("{}\n", format_args!($($arg)*))
    };
}

fn main() {
    cosim::slave::install_logger(true);
    if let Err(error) = run(Cli::parse()) {
        eprintln!("ship-cosim: error: {error:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(args) => run_system(&args),
        Command::Inspect { path } => inspect(&path),
        Command::Studio(args) => studio(&args),
        Command::Sweep {
            spec,
            jobs,
            out,
            metric,
            reduce,
        } => sweep(&spec, jobs, &out, metric.as_deref(), &reduce),
        Command::Experiments {
            dir,
            out,
            step,
            only,
        } => experiments(&dir, &out, step, only),
        Command::Anfis(AnfisCommand::Data {
            out,
            seed,
            samples,
            ts,
        }) => {
            anyhow::ensure!(samples >= 3, "--samples must be at least 3");
            anyhow::ensure!(
                ts.is_finite() && ts > 0.0,
                "--ts must be a positive number of seconds"
            );
            let signals = identification::training_signals(seed, samples, ts)?;
            create_parent(&out)?;
            signals
                .write(&out)
                .with_context(|| format!("writing {}", out.display()))?;
            outln!(
                "wrote {} samples ({} training pairs) to {}",
                samples,
                samples - 2,
                out.display()
            );
            Ok(())
        }
        Command::Anfis(AnfisCommand::Train {
            data,
            epochs,
            out,
            figures,
            report,
        }) => train(&data, epochs, &out, &figures, report.as_deref()),
    }
}

fn run_system(args: &RunArgs) -> Result<()> {
    use cosim::execution::{Algorithm, Execution, ExecutionError, Observer};
    let mut simulation = cosim::Simulation::load(&args.system)?.step(args.step)?;
    simulation = match args.algorithm {
        AlgorithmChoice::Jacobi => {
            anyhow::ensure!(
                args.order.is_empty(),
                "--order applies to the Gauss-Seidel algorithm only"
            );
            simulation.algorithm(Algorithm::Jacobi)
        }
        AlgorithmChoice::GaussSeidel if !args.order.is_empty() => {
            simulation.gauss_seidel_order(&args.order)?
        }
        AlgorithmChoice::GaussSeidel => simulation,
    };
    if let Some(path) = &args.scenario {
        simulation = simulation.scenario(path)?;
    }
    if let Some(stop) = args.stop {
        simulation = simulation.stop(stop);
    }
    simulation = if args.variables.is_empty() {
        simulation.record_outputs()?
    } else {
        simulation.record(&args.variables)?
    };
    simulation = simulation.measure_time(args.timing);
    let stop = simulation
        .stop_time()
        .context("no stop time: give --stop, or a DefaultExperiment stopTime, or a scenario end")?;
    let start = simulation.execution().start_time();
    let bar = ProgressBar::new(((stop - start) / args.step).ceil() as u64);
    bar.set_style(
        ProgressStyle::with_template("running [{bar:40}] {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    /// Moves the bar now and then: every step would cost a clock read in the bar.
    struct Progress<'a>(&'a ProgressBar, u64);
    impl Observer for Progress<'_> {
        fn observe(&mut self, time: f64, _: &mut Execution) -> Result<(), ExecutionError> {
            self.1 += 1;
            if self.1 % 1000 == 0 {
                self.0.set_position(self.1);
                self.0.set_message(format!("t = {time:.1} s"));
            }
            Ok(())
        }
    }
    let run = simulation.run(&mut [&mut Progress(&bar, 0)])?;
    bar.finish_and_clear();
    if let Some(timings) = &run.timings {
        out!(
            "{}",
            timing_table(simulation.execution().slave_names(), timings)
        );
    }
    create_parent(&args.output)?;
    run.recording
        .write(&args.output)
        .with_context(|| format!("writing {}", args.output.display()))?;
    if let Some(plot) = &args.plot {
        plot_series(&run.recording, plot)?;
    }
    match run.failure {
        None => {
            let simulated = run.end_time - start;
            outln!(
                "ran {} steps to t = {} s in {:.4} s (real-time factor {:.0}); results in {}",
                run.steps,
                run.end_time,
                run.seconds,
                simulated / run.seconds.max(1e-9),
                args.output.display()
            );
            Ok(())
        }
        Some(failure) => Err(anyhow::anyhow!(
            "{failure}; the results up to t = {} s are in {}",
            run.end_time,
            args.output.display()
        )),
    }
}

/// Per communication step: the time inside each FMU's calls and the master's own time.
fn timing_table(names: &[String], timings: &cosim::execution::Timings) -> String {
    let steps = timings.steps.max(1) as f64;
    let total = timings.corrected_total().as_secs_f64().max(1e-12);
    let per_step = |d: std::time::Duration| d.as_secs_f64() / steps * 1e6;
    let mut table =
        String::from("| part | time per step (us) | share | calls per step |\n|---|---|---|---|\n");
    for (index, name) in names.iter().enumerate() {
        let spent = timings.fmu(index);
        table += &format!(
            "| FMU {name} | {:.3} | {:.1} % | {:.1} |\n",
            per_step(spent),
            100.0 * spent.as_secs_f64() / total,
            timings.calls[index] as f64 / steps
        );
    }
    let master = timings.master();
    table += &format!(
        "| master (outside the FMU calls) | {:.3} | {:.1} % | |\n| whole step | {:.3} | 100 % | |\n",
        per_step(master),
        100.0 * master.as_secs_f64() / total,
        per_step(timings.corrected_total())
    );
    table += &format!(
        "\nThe clock's own cost, calibrated and subtracted: {:.1} ns inside and {:.1} ns outside \
         each timed call; measured whole step before subtraction {:.3} us.\n",
        timings.clock_inside.as_secs_f64() * 1e9,
        timings.clock_outside.as_secs_f64() * 1e9,
        per_step(timings.total)
    );
    table
}

fn sweep(
    spec: &std::path::Path,
    jobs: Option<usize>,
    out: &std::path::Path,
    metric: Option<&str>,
    reductions: &[ship_cosim::sweep::Reduce],
) -> Result<()> {
    use ship_cosim::sweep::{self, Sweep};
    let mut grid = Sweep::from_path(spec)?;
    grid.override_heat_maps(metric, reductions)?;
    let threads = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    anyhow::ensure!(threads >= 1, "--jobs must be at least 1");
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let count = grid.len();
    let bar = ProgressBar::new(count as u64);
    bar.set_style(
        ProgressStyle::with_template("sweeping [{bar:40}] {pos}/{len} scenarios")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    // The reasons of failed scenarios go to the CSV; printed, thousands of them would bury
    // the progress bar.
    cosim::slave::print_fmu_messages(false);
    let started = std::time::Instant::now();
    let rows = sweep::run(&grid, threads, |done| bar.set_position(done as u64))?;
    let seconds = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let csv = out.join("sweep.csv");
    sweep::write_csv(&grid, &rows, &csv)?;
    let failed: Vec<_> = rows.iter().filter(|r| r.outcome.is_err()).collect();
    for map in &grid.heat_maps {
        let table = sweep::heat_map_table(&grid, map, &rows)?;
        let stem = grid.heat_map_stem(map);
        for extension in ["png", "svg"] {
            table.draw(&out.join(format!("{stem}.{extension}")))?;
        }
        table.write_summary(&out.join(format!("{stem}.md")))?;
        if !reductions.is_empty() {
            outln!("{}", table.summary());
        }
    }
    let simulated = count as f64 * grid.stop;
    outln!(
        "ran {count} scenarios of {} s on {threads} threads in {seconds:.3} s: {:.1} scenarios/s, \
         real-time factor {:.0}; {} failed; results in {}",
        grid.stop,
        count as f64 / seconds,
        simulated / seconds,
        failed.len(),
        csv.display()
    );
    if let Some(first) = failed.first() {
        let error = first
            .outcome
            .as_ref()
            .err()
            .map(ToString::to_string)
            .unwrap_or_default();
        anyhow::bail!(
            "{} of {count} scenarios failed (the first, scenario {}: {error}); the others are in {}",
            failed.len(),
            first.index,
            csv.display()
        );
    }
    Ok(())
}

fn experiments(
    dir: &std::path::Path,
    out: &std::path::Path,
    step: f64,
    only: ship_cosim::cli::ExperimentSet,
) -> Result<()> {
    use ship_cosim::cli::ExperimentSet;
    use ship_cosim::experiments::{self as ex, Outcome};
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let wanted = |set: ExperimentSet| only == ExperimentSet::All || only == set;
    let calm = if wanted(ExperimentSet::Calm) {
        calm_experiments(dir, out, step)?
    } else {
        Vec::new()
    };
    let sea = if wanted(ExperimentSet::Sea) {
        sea_experiments(dir, out, step)?
    } else {
        Vec::new()
    };
    let b7 = if wanted(ExperimentSet::B7) {
        b7_experiments(dir, out, step)?
    } else {
        Vec::new()
    };
    let mut written = Vec::new();
    if !calm.is_empty() {
        let rows: Vec<_> = calm
            .iter()
            .filter_map(|(e, o)| o.metrics.as_ref().map(|m| (*e, m)))
            .collect();
        let table = ex::metrics_table(&rows);
        std::fs::write(out.join("metrics.md"), &table)?;
        out!("{table}");
        written.push("metrics.md");
    }
    if !sea.is_empty() {
        let rows: Vec<_> = sea.iter().map(|(run, _, m)| (run, m)).collect();
        let table = ex::sea::sea_metrics_table(&rows);
        std::fs::write(out.join("sea-metrics.md"), &table)?;
        out!("\n{table}");
        written.push("sea-metrics.md");
    }
    if !b7.is_empty() {
        let rows: Vec<_> = b7.iter().map(|(run, _, m)| (*run, m)).collect();
        let tables = ex::b7::b7_tables(&rows);
        std::fs::write(out.join("b7-metrics.md"), &tables)?;
        out!("\n{tables}");
        written.push("b7-metrics.md");
    }
    let runs: Vec<(&ex::PaperExperiment, &Outcome)> = calm.iter().map(|(e, o)| (*e, o)).collect();
    let sea_runs: Vec<ex::SeaReportRow<'_>> = sea
        .iter()
        .map(|(run, seconds, metrics)| ex::SeaReportRow {
            run,
            metrics,
            seconds: *seconds,
        })
        .collect();
    let b7_runs: Vec<ex::B7ReportRow<'_>> = b7
        .iter()
        .map(|(run, seconds, metrics)| ex::B7ReportRow {
            run,
            metrics,
            seconds: *seconds,
        })
        .collect();
    std::fs::write(
        out.join("report.html"),
        ex::report_html(&runs, &sea_runs, &b7_runs),
    )?;
    outln!(
        "wrote the CSVs, plots (PNG, SVG), {} and report.html to {}",
        written.join(", "),
        out.display()
    );
    Ok(())
}

/// Runs an experiment's system with its scenario, writes its CSV and fails, naming it, if the
/// run stopped early (the CSV keeps the results up to the failure).
fn run_experiment(
    id: &str,
    system: &std::path::Path,
    scenario: &std::path::Path,
    step: f64,
    variables: &[&str],
    csv: &std::path::Path,
) -> Result<(cosim::timeseries::TimeSeries, f64)> {
    use ship_cosim::experiments as ex;
    let started = std::time::Instant::now();
    let (series, failure) = ex::run_system(system, Some(scenario), step, None, variables, None)
        .with_context(|| format!("experiment {id}"))?;
    let seconds = started.elapsed().as_secs_f64();
    series.write(csv)?;
    if let Some(failure) = failure {
        anyhow::bail!(
            "experiment {id}: {failure}; the results so far are in {}",
            csv.display()
        );
    }
    outln!("{id}: {} steps in {seconds:.2} s", series.rows.len() - 1);
    Ok((series, seconds))
}

fn calm_experiments(
    dir: &std::path::Path,
    out: &std::path::Path,
    step: f64,
) -> Result<
    Vec<(
        &'static ship_cosim::experiments::PaperExperiment,
        ship_cosim::experiments::Outcome,
    )>,
> {
    use ship_cosim::experiments::{self as ex, EXPERIMENTS, Outcome};
    let mut outcomes = Vec::new();
    for experiment in &EXPERIMENTS {
        let folder = dir.join(experiment.id);
        let variables: Vec<&str> = match experiment.course_change_deg {
            Some(_) => ex::CLOSED_LOOP_VARIABLES.to_vec(),
            None => vec![
                "gear.delta_c",
                "gear.delta_t",
                "gear.delta",
                "gear.delta_rate",
            ],
        };
        let (series, seconds) = run_experiment(
            &format!("{} ({})", experiment.id, experiment.figure),
            &folder.join("SystemStructure.ssd"),
            &folder.join("scenario.json"),
            step,
            &variables,
            &out.join(format!("{}.csv", experiment.id)),
        )?;
        ex::draw(experiment, &series, out)?;
        let metrics = match experiment.course_change_deg {
            Some(change) => Some(ex::metrics(&series, change)?),
            None => None,
        };
        outcomes.push((
            experiment,
            Outcome {
                series,
                metrics,
                seconds,
            },
        ));
    }
    Ok(outcomes)
}

/// The runs at sea, into `out/sea/`.
fn sea_experiments(
    dir: &std::path::Path,
    out: &std::path::Path,
    step: f64,
) -> Result<
    Vec<(
        ship_cosim::experiments::sea::SeaRun,
        f64,
        closed_loop::SeaMetrics,
    )>,
> {
    use ship_cosim::experiments::sea::{self, SEA_VARIABLES, SeaRun};
    let folder = out.join("sea");
    std::fs::create_dir_all(&folder)
        .with_context(|| format!("cannot create {}", folder.display()))?;
    let mut outcomes = Vec::new();
    for run in SeaRun::all() {
        let id = run.id();
        let (series, seconds) = run_experiment(
            &id,
            &run.system_path(dir),
            &run.scenario_path(dir),
            step,
            &SEA_VARIABLES,
            &folder.join(format!("{id}.csv")),
        )?;
        sea::draw_sea(&run, &series, &folder)?;
        let metrics = sea::sea_metrics(&series).with_context(|| format!("experiment {id}"))?;
        outcomes.push((run, seconds, metrics));
    }
    Ok(outcomes)
}

/// The sensor experiments B7-1 to B7-4, into `out/b7/`, with the figure of the bias beside
/// its actuator twin.
fn b7_experiments(
    dir: &std::path::Path,
    out: &std::path::Path,
    step: f64,
) -> Result<
    Vec<(
        &'static ship_cosim::experiments::b7::B7Run,
        f64,
        ship_cosim::experiments::b7::B7Metrics,
    )>,
> {
    use ship_cosim::experiments::b7::{self, B7_RUNS, CANNOT_TELL_APART};
    let folder = out.join("b7");
    std::fs::create_dir_all(&folder)
        .with_context(|| format!("cannot create {}", folder.display()))?;
    let mut outcomes = Vec::new();
    let mut pair = Vec::new();
    for run in &B7_RUNS {
        let (series, seconds) = run_experiment(
            run.id,
            &run.system_path(dir),
            &run.scenario_path(dir),
            step,
            &run.variables(),
            &folder.join(format!("{}.csv", run.id)),
        )?;
        b7::draw_b7(run, &series, &folder)?;
        let metrics =
            b7::b7_metrics(run, &series).with_context(|| format!("experiment {}", run.id))?;
        if CANNOT_TELL_APART.contains(&run.id) {
            pair.push((run, series));
        }
        outcomes.push((run, seconds, metrics));
    }
    if let [bias, offset] = pair.as_slice() {
        b7::draw_cannot_tell_apart(
            (bias.0, &bias.1),
            (offset.0, &offset.1),
            &folder,
            "cannot-tell-apart",
        )?;
    }
    Ok(outcomes)
}

fn plot_series(series: &cosim::timeseries::TimeSeries, path: &std::path::Path) -> Result<()> {
    use ship_cosim::plot::{Panel, Series};
    let time = series.time();
    let columns: Vec<(String, Vec<f64>)> = series.names[1..]
        .iter()
        .map(|name| (name.clone(), series.column(name).unwrap_or_default()))
        .collect();
    let panels: Vec<Panel<'_>> = columns
        .iter()
        .map(|(name, values)| Panel {
            title: name,
            y_label: "",
            series: vec![Series::line(name, &time, values)],
        })
        .collect();
    create_parent(path)?;
    ship_cosim::plot::stacked(path, "co-simulation results", "time (s)", &panels)?;
    Ok(())
}

#[cfg(feature = "studio")]
fn studio(args: &ship_cosim::cli::StudioArgs) -> Result<()> {
    let mut options = ship_cosim::studio::Options::new(&args.system);
    options.port = args.port;
    options.bind = args.bind;
    options.max_sessions = args.max_sessions;
    // For work on the page: serve it from its build folder instead of the binary.
    options.assets = std::env::var_os("SHIP_COSIM_STUDIO_ASSETS").map(Into::into);
    ship_cosim::studio::run(options)
}

#[cfg(not(feature = "studio"))]
fn studio(_: &ship_cosim::cli::StudioArgs) -> Result<()> {
    anyhow::bail!("this ship-cosim was built without the studio (the cargo feature `studio`)")
}

fn inspect(path: &std::path::Path) -> Result<()> {
    let is_fmu = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    if is_fmu {
        let fmu = cosim::slave::LoadedFmu::load(path)?;
        out!("{}", ship_cosim::inspect::describe_fmu(fmu.description()));
        return Ok(());
    }
    let structure = cosim::ssp::SystemStructure::from_path(path)?;
    structure.validate()?;
    out!("{}", ship_cosim::inspect::describe_system(&structure));
    Ok(())
}

fn create_parent(path: &std::path::Path) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    Ok(())
}

fn train(
    data: &std::path::Path,
    epochs: usize,
    out: &std::path::Path,
    figures: &std::path::Path,
    report: Option<&std::path::Path>,
) -> Result<()> {
    let (u, y) = identification::read_signals(data)
        .with_context(|| format!("reading the training data {}", data.display()))?;
    let options = anfis::TrainOptions {
        epochs,
        ..anfis::TrainOptions::default()
    };
    let bar = ProgressBar::new(epochs as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} epochs {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("training");
    let started = std::time::Instant::now();
    let (initial, result) = identification::train(&u, &y, &options, |epoch, rmse, step| {
        bar.set_position(epoch as u64);
        bar.set_message(format!("RMSE {rmse:.5} deg, step {step:.5}"));
    })?;
    let elapsed = started.elapsed();
    bar.finish_and_clear();
    outln!("{}", result.fis.summary(u.len() - 2));
    outln!(
        "trained {} epochs in {:.2} s; minimum training RMSE {:.6} deg at epoch {}",
        result.history.rmse.len(),
        elapsed.as_secs_f64(),
        result.best_rmse,
        result.best_epoch
    );

    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let json = out.join("steering_gear_anfis.json");
    std::fs::write(&json, result.fis.to_json())
        .with_context(|| format!("writing {}", json.display()))?;
    let fis = out.join("steering_gear_anfis.fis");
    std::fs::write(&fis, result.fis.to_fis_text("steering_gear_anfis")?)
        .with_context(|| format!("writing {}", fis.display()))?;
    let mut history = cosim::timeseries::TimeSeries::new(vec![
        "epoch".into(),
        "rmse_deg".into(),
        "step_size".into(),
    ]);
    for (epoch, (rmse, step)) in result
        .history
        .rmse
        .iter()
        .zip(&result.history.step_size)
        .enumerate()
    {
        history.rows.push(vec![(epoch + 1) as f64, *rmse, *step]);
    }
    let history_path = out.join("training_history.csv");
    history.write(&history_path)?;

    let (training, _, _) = identification::errors(&result.fis, &u, &y)?;
    let u_test = identification::sinusoid_test_input(3001, SAMPLE_TIME);
    let y_test = identification::simulate_gear(&u_test, SAMPLE_TIME)?;
    let (test, _, free) = identification::errors(&result.fis, &u_test, &y_test)?;
    outln!(
        "training data: one-step-ahead RMSE {:.4} deg (max {:.3}), free-run RMSE {:.4} deg (max {:.3})",
        training.one_step_rmse,
        training.one_step_max,
        training.free_run_rmse,
        training.free_run_max
    );
    outln!(
        "sinusoid test (Fig. 6): one-step-ahead RMSE {:.4} deg (max {:.3}), free-run RMSE {:.4} deg (max {:.3})",
        test.one_step_rmse,
        test.one_step_max,
        test.free_run_rmse,
        test.free_run_max
    );
    if let Some(report) = report {
        let text = format!(
            "{{\n  \"epochs\": {},\n  \"training_seconds\": {:?},\n  \"best_rmse_deg\": {:?},\n  \"best_epoch\": {},\n  \"free_run_rmse_training_deg\": {:?},\n  \"free_run_rmse_sinusoid_deg\": {:?}\n}}\n",
            result.history.rmse.len(),
            elapsed.as_secs_f64(),
            result.best_rmse,
            result.best_epoch,
            training.free_run_rmse,
            test.free_run_rmse
        );
        std::fs::write(report, text).with_context(|| format!("writing {}", report.display()))?;
    }
    std::fs::create_dir_all(figures)
        .with_context(|| format!("cannot create {}", figures.display()))?;
    identification::draw_figures(
        figures,
        &u,
        &y,
        &initial,
        &result,
        (&u_test, &y_test, &free),
    )?;
    outln!(
        "wrote {}, {}, {} and the figures in {}",
        json.display(),
        fis.display(),
        history_path.display(),
        figures.display()
    );
    Ok(())
}
