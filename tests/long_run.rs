//! 24 hours of simulated course keeping through the master (the three FMUs, Gauss-Seidel,
//! h = 0.1 s, 864 000 steps): no NaN anywhere, the time grid exactly `n / 10` to the last
//! point, the heading kept, and the process's memory flat (resident set sampled every
//! simulated hour). Alone in its test binary, so that nothing else moves the memory.

mod common;

use cosim::execution::{self, Execution, ExecutionError, Observer, Probe};

const HOUR_STEPS: u64 = 36_000;

/// Resident set size of this process, KiB.
fn resident_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .expect("resident pages");
    pages * 4
}

struct Watch {
    probes: Vec<Probe>,
    values: Vec<f64>,
    points: u64,
    /// The first point whose time was not `n / 10`, or whose values were not finite.
    first_problem: Option<String>,
    /// (hour, resident KiB).
    memory: Vec<(u64, u64)>,
    /// Largest |psi - psi_d| over the last simulated hour, deg.
    last_hour_error_deg: f64,
}

impl Observer for Watch {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        let n = self.points;
        self.points += 1;
        if time.to_bits() != (n as f64 / 10.0).to_bits() && self.first_problem.is_none() {
            self.first_problem = Some(format!(
                "point {n} is at t = {time}, not {}",
                n as f64 / 10.0
            ));
        }
        for (k, probe) in self.probes.iter().enumerate() {
            self.values[k] = execution.get(probe)?.as_f64();
        }
        if let Some(k) = self.values.iter().position(|v| !v.is_finite()) {
            if self.first_problem.is_none() {
                self.first_problem = Some(format!(
                    "{} = {} at t = {time}",
                    self.probes[k].label, self.values[k]
                ));
            }
        }
        if n > 23 * HOUR_STEPS {
            let error = (self.values[0] - self.values[1]).to_degrees().abs();
            self.last_hour_error_deg = self.last_hour_error_deg.max(error);
        }
        if n % HOUR_STEPS == 0 {
            self.memory.push((n / HOUR_STEPS, resident_kib()));
        }
        Ok(())
    }
}

#[test]
fn twenty_four_hours_of_course_keeping() {
    let (mut execution, parameters) = common::load_experiment("a1-1");
    let stop = 24.0 * 3600.0;
    execution.set_stop_time(Some(stop));
    execution.initialize(&parameters).unwrap();
    let probes: Vec<Probe> = [
        "ship.psi",
        "rcs.psi_d",
        "ship.r",
        "ship.U",
        "ship.north",
        "ship.east",
        "gear.delta",
        "rcs.delta_c",
        "rcs.delta_hat",
        "rcs.c",
    ]
    .iter()
    .map(|p| execution.probe(p).unwrap())
    .collect();
    let mut watch = Watch {
        values: vec![0.0; probes.len()],
        probes,
        points: 0,
        first_problem: None,
        memory: Vec::new(),
        last_hour_error_deg: 0.0,
    };
    let outcome = execution::run(&mut execution, stop, None, &mut [&mut watch], |_| {});
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    assert_eq!(outcome.steps, 864_000);
    assert_eq!(outcome.end_time, stop);
    assert_eq!(watch.points, 864_001);
    assert_eq!(watch.first_problem, None);
    // The heading is kept at the set point, a day after the course change.
    assert!(
        watch.last_hour_error_deg < 0.5,
        "{}",
        watch.last_hour_error_deg
    );
    // Memory: from the first simulated hour on (allocations of the start are done by then)
    // the resident set does not grow.
    eprintln!("resident memory (hour, KiB): {:?}", watch.memory);
    assert_eq!(watch.memory.len(), 25);
    let after_first_hour = watch.memory[1].1;
    let largest = watch.memory[1..].iter().map(|m| m.1).max().unwrap();
    assert!(
        largest <= after_first_hour + 256,
        "the resident set grew from {after_first_hour} KiB to {largest} KiB: {:?}",
        watch.memory
    );
}
