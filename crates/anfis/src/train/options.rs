//! The options of hybrid learning and their domains.

use crate::error::AnfisError;

/// Hybrid-learning options (MATLAB defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainOptions {
    /// Number of epochs (default 500, the paper's value; MATLAB's default is 10).
    pub epochs: usize,
    /// Initial step size (default 0.01).
    pub initial_step: f64,
    /// Step size decrease rate, in (0, 1) (default 0.9).
    pub step_decrease: f64,
    /// Step size increase rate, > 1 (default 1.1).
    pub step_increase: f64,
    /// Training stops once the RMSE is `<=` this (default 0 = no goal, run all epochs).
    pub error_goal: f64,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            epochs: 500,
            initial_step: 0.01,
            step_decrease: 0.9,
            step_increase: 1.1,
            error_goal: 0.0,
        }
    }
}

impl TrainOptions {
    pub(super) fn validate(&self) -> Result<(), AnfisError> {
        let bad = |m: &str| Err(AnfisError::InvalidOptions(m.to_owned()));
        if self.epochs == 0 {
            return bad("epochs must be >= 1");
        }
        if !(self.initial_step.is_finite() && self.initial_step > 0.0) {
            return bad("initial_step must be finite and > 0");
        }
        if !(self.step_decrease > 0.0 && self.step_decrease < 1.0) {
            return bad("step_decrease must be in (0, 1)");
        }
        if !(self.step_increase.is_finite() && self.step_increase > 1.0) {
            return bad("step_increase must be finite and > 1");
        }
        if !(self.error_goal.is_finite() && self.error_goal >= 0.0) {
            return bad("error_goal must be finite and >= 0");
        }
        Ok(())
    }
}
