//! Runs the paper's scenarios A1-1, B6-1, B6-2, B6-3 (and, for comparison, B6-2/3 with the
//! Noriega-Wang residual and B6-2 with the paper's C1 without anti-windup) and prints their
//! metrics.
//!
//! `cargo run -p closed-loop --example paper_runs [csv-dir]`: with a directory, each run's samples are
//! written there as `<name>.csv` (degrees, seconds).

use std::io::Write;

use closed_loop::{LoopScenario, run};
use rcs::{CompensatorParams, ResidualScheme};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../identification/steering_gear_anfis.json"
    );
    let fis = anfis::Anfis::from_json(&std::fs::read_to_string(path)?)?;
    let csv_dir = std::env::args().nth(1);

    let mut scenarios = LoopScenario::paper_runs().to_vec();
    for base in [LoopScenario::b6_2(), LoopScenario::b6_3()] {
        scenarios.push(LoopScenario {
            name: format!("{} NW", base.name),
            ..base.with_scheme(ResidualScheme::NoriegaWang)
        });
    }
    let mut pure = LoopScenario::b6_2();
    pure.name = "B6-2 paper law".into();
    pure.config.compensator = CompensatorParams {
        bound_deg: 1000.0,
        leak_time_s: None,
        gear_lag_limit_deg: None,
        rate_limit_deg_s: None,
        ..pure.config.compensator
    };
    scenarios.push(pure);

    println!(
        "{:<15} {:>9} {:>6} {:>7} {:>8} {:>8} {:>5} {:>8} {:>7} {:>6}",
        "run", "overshoot", "t90", "steady", "IAE", "TV", "rev", "min-gap", "max|c|", "rms c"
    );
    for scenario in &scenarios {
        let result = run(scenario, &fis)?;
        let m = &result.metrics;
        println!(
            "{:<15} {:>9.2} {:>6.1} {:>7.3} {:>8.0} {:>8.1} {:>5} {:>8.1} {:>7.2} {:>6.2}",
            scenario.name,
            m.overshoot_deg,
            m.t90_s.unwrap_or(f64::NAN),
            m.steady_error_deg,
            m.heading_iae_deg_s,
            m.command_total_variation_deg,
            m.command_reversals,
            m.shortest_reversal_interval_s.unwrap_or(f64::NAN),
            m.max_abs_c_deg,
            m.rms_c_deg,
        );
        if let Some(dir) = &csv_dir {
            let mut file = std::fs::File::create(format!("{dir}/{}.csv", scenario.name))?;
            writeln!(file, "t,psi,psi_d,psi_ref,r,u,c,delta_c,delta,delta_hat,d")?;
            for s in &result.samples {
                writeln!(
                    file,
                    "{},{},{},{},{},{},{},{},{},{},{}",
                    s.t,
                    s.psi,
                    s.psi_d,
                    s.psi_ref,
                    s.r,
                    s.u,
                    s.c,
                    s.delta_c,
                    s.delta,
                    s.delta_hat,
                    s.d
                )?;
            }
        }
    }
    Ok(())
}
