//! ANFIS identification of the healthy steering gear (paper Section 3, Table 2, Figs. 3-6).
//!
//! Angles are in **degrees** throughout the identifier: the FIS maps
//! `[y(t-1), y(t-2), u(t-1), u(t-2)]` (actual and commanded rudder angle, deg) to `y(t)`, at the
//! sample time `Ts` (0.1 s). Degrees keep the bell functions' parameters of order one, as in the
//! paper's figures; the RcsController FMU converts at its SI interface.
//!
//! The training data come from the same Rust steering-gear model that the SteeringGear FMU packs,
//! driven by [`excitation`], a seeded sequence of segments chosen to cover the reachable region
//! evenly: large and small steps, steps near the relay's dead band, ramps at various rates and
//! sinusoids. The command is held over each sample (zero-order hold), as a sampled autopilot
//! would.

use crate::plot::{self, Panel, Series};
use anfis::{Anfis, TrainOptions, TrainResult, TrainingData};
use cosim::timeseries::TimeSeries;
use std::path::Path;
use steering_gear::{Faults, SteeringGear, SteeringGearParams};

/// Samples of the paper's training signals (5921 of u and y give 5919 pairs).
pub const TRAINING_SAMPLES: usize = 5921;
/// Sample time of the identifier, s.
pub const SAMPLE_TIME: f64 = 0.1;
/// Seed of the excitation.
pub const DEFAULT_SEED: u64 = 2002;
/// Hard-over limit the excitation respects, deg.
const LIMIT_DEG: f64 = 35.0;

/// Why an identification step failed.
#[derive(Debug, thiserror::Error)]
pub enum IdentificationError {
    #[error(transparent)]
    Anfis(#[from] anfis::AnfisError),
    #[error(transparent)]
    Results(#[from] cosim::timeseries::ResultsError),
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    #[error("steering gear: {0}")]
    Gear(#[from] steering_gear::ParamError),
    #[error("{path}: {message}")]
    Data { path: String, message: String },
}

/// A small deterministic generator (xorshift64*), so the excitation is the same on every
/// machine without a dependency.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }
}

/// The commanded rudder angle (deg) of the training experiment, `samples` long at `ts`.
///
/// The first half is a random sequence of segments; the second half repeats it with the sign
/// reversed, so port and starboard are covered alike (the gear is symmetric, and a lopsided
/// data set makes the identifier extrapolate on one side).
pub fn excitation(seed: u64, samples: usize, ts: f64) -> Vec<f64> {
    let half = segments(seed, samples.div_ceil(2), ts);
    let mut u = half.clone();
    u.extend(half.iter().map(|v| -v));
    u.truncate(samples);
    u
}

fn segments(seed: u64, samples: usize, ts: f64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    let mut u = Vec::with_capacity(samples);
    let mut level = 0.0_f64;
    let clamp = |x: f64| x.clamp(-LIMIT_DEG, LIMIT_DEG);
    let hold = |u: &mut Vec<f64>, value: f64, seconds: f64| {
        let n = (seconds / ts).round().max(1.0) as usize;
        u.extend(std::iter::repeat_n(value, n));
    };
    while u.len() < samples {
        match rng.next_u64() % 5 {
            // A large step anywhere in the range.
            0 => {
                level = rng.uniform(-LIMIT_DEG, LIMIT_DEG);
                hold(&mut u, level, rng.uniform(8.0, 20.0));
            }
            // A small step from the current level.
            1 => {
                level = clamp(level + rng.sign() * rng.uniform(1.0, 5.0));
                hold(&mut u, level, rng.uniform(4.0, 10.0));
            }
            // A step near the relay's switch-on threshold (0.9 deg): some move, some do not.
            2 => {
                level = clamp(level + rng.sign() * rng.uniform(0.5, 1.5));
                hold(&mut u, level, rng.uniform(3.0, 6.0));
            }
            // A ramp to a new level at a rate below and above the gear's 4 deg/s.
            3 => {
                let target = rng.uniform(-LIMIT_DEG, LIMIT_DEG);
                let rate = rng.uniform(0.5, 6.0);
                let steps = (((target - level).abs() / rate) / ts).ceil().max(1.0) as usize;
                for k in 1..=steps {
                    u.push(level + (target - level) * k as f64 / steps as f64);
                }
                level = target;
                hold(&mut u, level, 3.0);
            }
            // A sinusoid about an offset.
            _ => {
                let amplitude = rng.uniform(2.0, 20.0);
                let period = rng.uniform(5.0, 40.0);
                let offset = rng.uniform(-15.0, 15.0);
                let cycles = rng.uniform(1.0, 2.0);
                let steps = (cycles * period / ts).round() as usize;
                for k in 0..steps {
                    let t = k as f64 * ts;
                    u.push(clamp(
                        offset + amplitude * (2.0 * std::f64::consts::PI * t / period).sin(),
                    ));
                }
                level = *u.last().unwrap_or(&0.0);
            }
        }
    }
    u.truncate(samples);
    u
}

/// The Fig. 6 test input: a sum of sinusoids (deg), not used in training.
pub fn sinusoid_test_input(samples: usize, ts: f64) -> Vec<f64> {
    (0..samples)
        .map(|k| {
            let t = k as f64 * ts;
            12.0 * (2.0 * std::f64::consts::PI * t / 60.0).sin()
                + 6.0 * (2.0 * std::f64::consts::PI * t / 23.0 + 0.7).sin()
                + 2.5 * (2.0 * std::f64::consts::PI * t / 9.0 + 1.9).sin()
        })
        .collect()
}

/// The healthy gear's actual rudder angle (deg) at each sample for the held command `u` (deg).
pub fn simulate_gear(u: &[f64], ts: f64) -> Result<Vec<f64>, IdentificationError> {
    let mut gear = SteeringGear::new(SteeringGearParams::default(), Faults::NONE, 0.0, 0.0, 0.0)?;
    let mut y = Vec::with_capacity(u.len());
    for &command in u {
        y.push(gear.rudder_angle().to_degrees());
        gear.step(command.to_radians(), ts);
    }
    Ok(y)
}

/// The training signals: `(time, u, y)` in s and deg.
pub fn training_signals(
    seed: u64,
    samples: usize,
    ts: f64,
) -> Result<TimeSeries, IdentificationError> {
    let u = excitation(seed, samples, ts);
    let y = simulate_gear(&u, ts)?;
    let mut series = TimeSeries::new(vec!["time".into(), "u_deg".into(), "y_deg".into()]);
    for (k, (u, y)) in u.iter().zip(&y).enumerate() {
        series.rows.push(vec![k as f64 * ts, *u, *y]);
    }
    Ok(series)
}

/// `(u, y)` of a training-signal file written by [`training_signals`].
pub fn read_signals(path: &Path) -> Result<(Vec<f64>, Vec<f64>), IdentificationError> {
    let series = TimeSeries::read(path)?;
    let origin = path.display().to_string();
    let u = series.require("u_deg", &origin)?;
    let y = series.require("y_deg", &origin)?;
    if u.len() < 3 {
        return Err(IdentificationError::Data {
            path: origin,
            message: format!("{} samples; at least 3 are needed", u.len()),
        });
    }
    Ok((u, y))
}

/// Trains the 4-input, 2-MF identifier on the signals; `progress(epoch, rmse, step)`.
pub fn train(
    u: &[f64],
    y: &[f64],
    options: &TrainOptions,
    progress: impl FnMut(usize, f64, f64),
) -> Result<(Anfis, TrainResult), IdentificationError> {
    let (inputs, targets) = anfis::recurrent::identifier_data(u, y)?;
    let data = TrainingData::new(&inputs, &targets, 4)?;
    let mut initial = Anfis::grid_init(&data, 2)?;
    initial.set_input_names(&["y1", "y2", "u1", "u2"])?;
    initial.set_output_name("y")?;
    let result = initial.train_with_progress(&data, options, progress)?;
    Ok((initial, result))
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

/// Errors of an identifier on a signal pair, deg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    pub one_step_rmse: f64,
    pub one_step_max: f64,
    pub free_run_rmse: f64,
    pub free_run_max: f64,
}

/// One-step-ahead and free-run errors of `fis` on `(u, y)`.
pub fn errors(
    fis: &Anfis,
    u: &[f64],
    y: &[f64],
) -> Result<(Errors, Vec<f64>, Vec<f64>), IdentificationError> {
    let one_step = anfis::recurrent::one_step_ahead(fis, u, y)?;
    let free = anfis::recurrent::simulate_free_run(fis, u, [y[0], y[1]])?;
    let max = |a: &[f64]| {
        a.iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    Ok((
        Errors {
            one_step_rmse: rmse(&one_step, y),
            one_step_max: max(&one_step),
            free_run_rmse: rmse(&free, y),
            free_run_max: max(&free),
        },
        one_step,
        free,
    ))
}

/// The paper's figures of the identification, as PNG files in `dir`.
pub fn draw_figures(
    dir: &Path,
    u: &[f64],
    y: &[f64],
    initial: &Anfis,
    result: &TrainResult,
    test: (&[f64], &[f64], &[f64]),
) -> Result<(), IdentificationError> {
    let t: Vec<f64> = (0..u.len()).map(|k| k as f64 * SAMPLE_TIME).collect();
    training_signals_figure(dir, &t, u, y)?;
    membership_figures(dir, initial, &result.fis)?;
    training_figure(dir, &t, u, y, result)?;
    sinusoid_test_figure(dir, test)
}

/// Fig. 3: the training data.
fn training_signals_figure(
    dir: &Path,
    t: &[f64],
    u: &[f64],
    y: &[f64],
) -> Result<(), IdentificationError> {
    plot::stacked(
        &dir.join("fig3_training_signals.png"),
        "Fig. 3: signals of the training data set",
        "time (s)",
        &[
            Panel {
                title: "u: commanded rudder angle",
                y_label: "deg",
                series: vec![Series::line("u", t, u)],
            },
            Panel {
                title: "y: actual rudder angle",
                y_label: "deg",
                series: vec![Series::line("y", t, y)],
            },
        ],
    )?;
    Ok(())
}

/// Fig. 4: the membership functions before and after training.
fn membership_figures(
    dir: &Path,
    initial: &Anfis,
    trained: &Anfis,
) -> Result<(), IdentificationError> {
    for (fis, file, title) in [
        (
            initial,
            "fig4a_initial_mfs.png",
            "Fig. 4(a): initial membership functions (grid partition)",
        ),
        (
            trained,
            "fig4b_final_mfs.png",
            "Fig. 4(b): final membership functions",
        ),
    ] {
        let curves: Vec<(String, Vec<Vec<f64>>, Vec<f64>)> = fis
            .inputs()
            .iter()
            .map(|input| {
                let [lo, hi] = input.range;
                let x: Vec<f64> = (0..=400)
                    .map(|i| lo + (hi - lo) * i as f64 / 400.0)
                    .collect();
                let mus = input
                    .mfs
                    .iter()
                    .map(|mf| x.iter().map(|&v| mf.eval(v)).collect())
                    .collect();
                (input.name.clone(), mus, x)
            })
            .collect();
        let labels = ["MF 1", "MF 2", "MF 3", "MF 4"];
        let panels: Vec<Panel<'_>> = curves
            .iter()
            .map(|(name, mus, x)| Panel {
                title: name,
                y_label: "degree of membership",
                series: mus
                    .iter()
                    .enumerate()
                    .map(|(m, mu)| Series {
                        label: labels[m.min(3)],
                        x,
                        y: mu,
                        dashed: false,
                    })
                    .collect(),
            })
            .collect();
        plot::stacked(&dir.join(file), title, "input (deg)", &panels)?;
    }
    Ok(())
}

/// Fig. 5: the step size, the training error and the one-step-ahead fit.
fn training_figure(
    dir: &Path,
    t: &[f64],
    u: &[f64],
    y: &[f64],
    result: &TrainResult,
) -> Result<(), IdentificationError> {
    let epochs: Vec<f64> = (1..=result.history.rmse.len()).map(|e| e as f64).collect();
    let (_, one_step, _) = errors(&result.fis, u, y)?;
    let error: Vec<f64> = one_step.iter().zip(y).map(|(a, b)| b - a).collect();
    plot::stacked(
        &dir.join("fig5_training.png"),
        "Fig. 5: training the ANFIS identifier",
        "epoch / time (s)",
        &[
            Panel {
                title: "(a) step size",
                y_label: "step size",
                series: vec![Series::line(
                    "step size",
                    &epochs,
                    &result.history.step_size,
                )],
            },
            Panel {
                title: "(b) training error",
                y_label: "RMSE (deg)",
                series: vec![Series::line("RMSE", &epochs, &result.history.rmse)],
            },
            Panel {
                title: "(c) desired and ANFIS output (one step ahead)",
                y_label: "deg",
                series: vec![
                    Series::line("desired y", t, y),
                    Series::dashed("ANFIS", t, &one_step),
                ],
            },
            Panel {
                title: "(d) identification error",
                y_label: "deg",
                series: vec![Series::line("y - ANFIS", t, &error)],
            },
        ],
    )?;
    Ok(())
}

/// Fig. 6: the identifier run free on a sum of sinusoids.
fn sinusoid_test_figure(
    dir: &Path,
    (u_test, y_test, free): (&[f64], &[f64], &[f64]),
) -> Result<(), IdentificationError> {
    let t_test: Vec<f64> = (0..u_test.len()).map(|k| k as f64 * SAMPLE_TIME).collect();
    let error: Vec<f64> = free.iter().zip(y_test).map(|(a, b)| b - a).collect();
    plot::stacked(
        &dir.join("fig6_sinusoid_test.png"),
        "Fig. 6: the ANFIS identifier run free on a sum of sinusoids",
        "time (s)",
        &[
            Panel {
                title: "actuator and ANFIS identifier",
                y_label: "deg",
                series: vec![
                    Series::dashed("command u", &t_test, u_test),
                    Series::line("actuator y", &t_test, y_test),
                    Series::line("ANFIS (free run)", &t_test, free),
                ],
            },
            Panel {
                title: "identification error",
                y_label: "deg",
                series: vec![Series::line("y - ANFIS", &t_test, &error)],
            },
        ],
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_excitation_is_deterministic_bounded_and_covers_the_range() {
        let u = excitation(DEFAULT_SEED, TRAINING_SAMPLES, SAMPLE_TIME);
        assert_eq!(u.len(), TRAINING_SAMPLES);
        assert_eq!(u, excitation(DEFAULT_SEED, TRAINING_SAMPLES, SAMPLE_TIME));
        assert_ne!(
            u,
            excitation(DEFAULT_SEED + 1, TRAINING_SAMPLES, SAMPLE_TIME)
        );
        assert!(u.iter().all(|v| v.abs() <= LIMIT_DEG));
        // Every tenth of the range is visited.
        for decile in 0..10 {
            let lo = -LIMIT_DEG + 7.0 * decile as f64;
            assert!(
                u.iter().any(|v| (lo..lo + 7.0).contains(v)),
                "no sample in [{lo}, {})",
                lo + 7.0
            );
        }
        // Small changes near the dead band occur.
        let small = u
            .windows(2)
            .filter(|w| (0.5..1.5).contains(&(w[1] - w[0]).abs()))
            .count();
        assert!(small >= 10, "{small} steps near the dead band");
    }

    #[test]
    fn the_gear_follows_the_command_with_lag() {
        let u = vec![10.0; 100];
        let y = simulate_gear(&u, SAMPLE_TIME).unwrap();
        assert_eq!(y[0], 0.0);
        assert!((y[99] - 10.0).abs() < 0.2, "{}", y[99]);
    }
}
