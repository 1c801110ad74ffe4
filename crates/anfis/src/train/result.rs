//! What training returns: the minimum-error FIS and the per-epoch history.

use crate::fis::Anfis;

/// Per-epoch training record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainingHistory {
    /// Training RMSE of each epoch (with that epoch's least-squares consequents).
    pub rmse: Vec<f64>,
    /// Step size used for the premise update of each epoch.
    pub step_size: Vec<f64>,
}

/// Result of [`Anfis::train`].
#[derive(Debug, Clone)]
pub struct TrainResult {
    /// The FIS with the minimum training RMSE over all epochs.
    pub fis: Anfis,
    /// RMSE and step size per epoch.
    pub history: TrainingHistory,
    /// 1-based epoch of the minimum.
    pub best_epoch: usize,
    /// The minimum RMSE (that of `fis` on the training data).
    pub best_rmse: f64,
    /// Whether training stopped early because the error goal was reached.
    pub reached_goal: bool,
}
