//! How long the FMUs' calls and the master's own work take, measured on request.

use std::time::{Duration, Instant};

/// Time spent in each slave's FMU calls and in the whole loop, when measured
/// ([`Execution::measure_time`]). Whatever the loop spends outside the FMU calls is the
/// master's own overhead.
///
/// Reading the clock around every call costs time of its own, part of it inside the measured
/// interval and part outside. Both parts are calibrated when measuring starts (timing an empty
/// call many times) and subtracted by [`Timings::fmu`] and [`Timings::master`]; the raw
/// figures stay available.
#[derive(Debug, Clone, Default)]
pub struct Timings {
    /// Per slave (in the system's order): time inside its FMU calls, raw, and the number of
    /// calls.
    pub in_fmu: Vec<Duration>,
    pub calls: Vec<u64>,
    /// The whole of the measured communication steps (manipulator, transfers, steps,
    /// observers), raw.
    pub total: Duration,
    pub steps: u64,
    /// Calibration: what timing one call adds inside and outside the measured interval.
    pub clock_inside: Duration,
    pub clock_outside: Duration,
}

impl Timings {
    pub(crate) fn new(slaves: usize) -> Self {
        Timings {
            in_fmu: vec![Duration::ZERO; slaves],
            calls: vec![0; slaves],
            ..Timings::default()
        }
    }

    /// Measures what [`timed`] costs for a call that does nothing: the quickest of several
    /// batches, since a batch that an interruption slowed would make the subtraction too large.
    pub(crate) fn calibrated(slaves: usize) -> Self {
        const CALLS: u32 = 4_000;
        let mut best: Option<(Duration, Duration)> = None;
        for _ in 0..8 {
            let mut probe = Some(Timings::new(1));
            let started = Instant::now();
            for _ in 0..CALLS {
                timed(&mut probe, 0, || std::hint::black_box(()));
            }
            let elapsed = started.elapsed();
            let inside = probe.expect("set above").in_fmu[0];
            if best.is_none_or(|(i, o)| elapsed < i + o) {
                best = Some((inside, elapsed.saturating_sub(inside)));
            }
        }
        let (inside, outside) = best.expect("eight batches");
        Timings {
            clock_inside: inside / CALLS,
            clock_outside: outside / CALLS,
            ..Timings::new(slaves)
        }
    }

    /// Time inside slave `index`'s FMU calls, the clock's share subtracted.
    pub fn fmu(&self, index: usize) -> Duration {
        self.in_fmu[index].saturating_sub(times(self.clock_inside, self.calls[index]))
    }

    /// The master's own time (outside the FMU calls), the clock's share subtracted.
    pub fn master(&self) -> Duration {
        let calls: u64 = self.calls.iter().sum();
        self.total
            .saturating_sub(self.in_fmu.iter().sum::<Duration>())
            .saturating_sub(times(self.clock_outside, calls))
    }

    /// The whole of the measured steps without the clock's cost.
    pub fn corrected_total(&self) -> Duration {
        self.master()
            + (0..self.in_fmu.len())
                .map(|i| self.fmu(i))
                .sum::<Duration>()
    }
}

fn times(duration: Duration, count: u64) -> Duration {
    Duration::from_secs_f64(duration.as_secs_f64() * count as f64)
}

/// Runs one FMU call, adding its duration to `slave`'s account when timing is on.
pub(crate) fn timed<T>(timings: &mut Option<Timings>, slave: usize, call: impl FnOnce() -> T) -> T {
    match timings {
        None => call(),
        Some(timings) => {
            let started = Instant::now();
            let result = call();
            timings.in_fmu[slave] += started.elapsed();
            timings.calls[slave] += 1;
            result
        }
    }
}
