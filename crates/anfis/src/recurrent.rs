//! The second-order ANFIS identifier as a dynamic model.
//!
//! # Regressor layout
//!
//! The identifier of the paper (Section 3, Fig. 2) has 4 inputs and 1 output:
//!
//! ```text
//! input 1: y(t-1)   input 2: y(t-2)   input 3: u(t-1)   input 4: u(t-2)   ->   output: y(t)
//! ```
//!
//! with `u` the commanded and `y` the actual rudder angle. From signals `u[0..N]`, `y[0..N]`
//! (same sampling instants) the training pairs are the rows `t = 2 .. N-1`, i.e. `N - 2` pairs
//! (5921 samples -> 5919 pairs), row `t - 2` being `[y[t-1], y[t-2], u[t-1], u[t-2]] -> y[t]`
//! ([`identifier_data`]).
//!
//! * [`one_step_ahead`]: predictions from *measured* past outputs.
//! * [`simulate_free_run`] / [`FreeRun`]: the ANFIS running on its *own* past outputs
//!   (recurrent, as the reference model of the reconfigurable control loop).
//!
//! Both return series aligned with the inputs (`out[t]` estimates `y[t]`), whose first two
//! values are the given initial outputs.

use crate::error::AnfisError;
use crate::fis::Anfis;

/// Number of inputs of the identifier: `[y(t-1), y(t-2), u(t-1), u(t-2)]`.
pub const IDENTIFIER_INPUTS: usize = 4;

/// The regressor `[y(t-1), y(t-2), u(t-1), u(t-2)]`.
pub const fn identifier_regressor(y1: f64, y2: f64, u1: f64, u2: f64) -> [f64; 4] {
    [y1, y2, u1, u2]
}

fn check_fis(fis: &Anfis) -> Result<(), AnfisError> {
    if fis.n_inputs() != IDENTIFIER_INPUTS {
        return Err(AnfisError::InvalidStructure(format!(
            "identifier needs {IDENTIFIER_INPUTS} inputs [y(t-1), y(t-2), u(t-1), u(t-2)], \
             the FIS has {}",
            fis.n_inputs()
        )));
    }
    Ok(())
}

/// Training pairs from signals `u`, `y` of equal length `N >= 3`: row-major inputs
/// (`4 (N-2)` values, rows `[y[t-1], y[t-2], u[t-1], u[t-2]]` for `t = 2..N`) and targets
/// `y[2..N]`. Feed them to [`crate::TrainingData::new`] with `n_inputs = 4`.
pub fn identifier_data(u: &[f64], y: &[f64]) -> Result<(Vec<f64>, Vec<f64>), AnfisError> {
    if u.len() != y.len() {
        return Err(AnfisError::InvalidData(format!(
            "u has {} samples, y has {}",
            u.len(),
            y.len()
        )));
    }
    if u.len() < 3 {
        return Err(AnfisError::InvalidData(
            "need at least 3 samples for a second-order regressor".into(),
        ));
    }
    let mut inputs = Vec::with_capacity(4 * (u.len() - 2));
    for t in 2..u.len() {
        inputs.extend_from_slice(&identifier_regressor(
            y[t - 1],
            y[t - 2],
            u[t - 1],
            u[t - 2],
        ));
    }
    Ok((inputs, y[2..].to_vec()))
}

/// One-step-ahead predictions on measured data: `out[t] = F(y[t-1], y[t-2], u[t-1], u[t-2])`
/// for `t >= 2`, `out[0..2] = y[0..2]`. Same length as `u` and `y`.
pub fn one_step_ahead(fis: &Anfis, u: &[f64], y: &[f64]) -> Result<Vec<f64>, AnfisError> {
    check_fis(fis)?;
    let (inputs, _) = identifier_data(u, y)?;
    let mut out = Vec::with_capacity(y.len());
    out.extend_from_slice(&y[..2]);
    out.extend(inputs.chunks_exact(4).map(|r| fis.eval(r)));
    Ok(out)
}

/// Free-running (recurrent) simulation: `out[0..2] = y_init`, then
/// `out[t] = F(out[t-1], out[t-2], u[t-1], u[t-2])` for `t = 2..u.len()`. Same length as `u`
/// (which must have at least 2 samples).
pub fn simulate_free_run(fis: &Anfis, u: &[f64], y_init: [f64; 2]) -> Result<Vec<f64>, AnfisError> {
    check_fis(fis)?;
    if u.len() < 2 {
        return Err(AnfisError::InvalidData(
            "need at least 2 input samples".into(),
        ));
    }
    let mut run = FreeRun::new(fis, [y_init[1], y_init[0]], [u[1], u[0]])?;
    let mut out = Vec::with_capacity(u.len());
    out.extend_from_slice(&y_init);
    for &ut in &u[2..] {
        out.push(run.step(ut));
    }
    Ok(out)
}

/// Step-by-step free-running identifier, e.g. inside a controller sampled at the training
/// rate.
///
/// The state is `(y(t-1), y(t-2), u(t-1), u(t-2))`; [`FreeRun::step`] returns
/// `y_hat(t) = F(state)` and then shifts in `y_hat(t)` and the input `u(t)` given to it.
#[derive(Debug, Clone)]
pub struct FreeRun<'a> {
    fis: &'a Anfis,
    y: [f64; 2],
    u: [f64; 2],
}

impl<'a> FreeRun<'a> {
    /// Start with `y_past = [y(t-1), y(t-2)]` and `u_past = [u(t-1), u(t-2)]`.
    pub fn new(fis: &'a Anfis, y_past: [f64; 2], u_past: [f64; 2]) -> Result<Self, AnfisError> {
        check_fis(fis)?;
        Ok(Self {
            fis,
            y: y_past,
            u: u_past,
        })
    }

    /// The estimate `y_hat(t)` for the current state, without advancing.
    pub fn output(&self) -> f64 {
        self.fis.eval(&identifier_regressor(
            self.y[0], self.y[1], self.u[0], self.u[1],
        ))
    }

    /// Return `y_hat(t)`, then advance to `t + 1` with the input `u(t)`.
    pub fn step(&mut self, u_t: f64) -> f64 {
        let y = self.output();
        self.y = [y, self.y[0]];
        self.u = [u_t, self.u[0]];
        y
    }

    /// `[y_hat(t-1), y_hat(t-2)]`.
    pub fn past_outputs(&self) -> [f64; 2] {
        self.y
    }

    /// `[u(t-1), u(t-2)]`.
    pub fn past_inputs(&self) -> [f64; 2] {
        self.u
    }
}
