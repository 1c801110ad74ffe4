//! The epoch loop of hybrid learning: least squares, error, gradient step, step-size update.

use super::options::TrainOptions;
use super::result::{TrainResult, TrainingHistory};
use super::step_size::StepSizeController;
use super::trainer::Trainer;
use crate::data::TrainingData;
use crate::error::AnfisError;
use crate::fis::Anfis;

impl Anfis {
    /// Hybrid learning without progress reporting. See [`Anfis::train_with_progress`].
    pub fn train(
        &self,
        data: &TrainingData<'_>,
        options: &TrainOptions,
    ) -> Result<TrainResult, AnfisError> {
        self.train_with_progress(data, options, |_, _, _| {})
    }

    /// Hybrid learning starting from `self` (usually [`Anfis::grid_init`]); `self` is not
    /// changed.
    ///
    /// `progress(epoch, rmse, step)` is called after every epoch (1-based epoch, its RMSE, the
    /// step size used in it), e.g. to draw a progress bar.
    ///
    /// Returns the minimum-RMSE FIS (premise parameters of that epoch with the consequents
    /// fitted in it) and the history. The premise update after the last epoch is never
    /// evaluated, so the returned FIS is always one whose error was measured. Premise
    /// parameters are not constrained (as in MATLAB): in pathological cases a width could
    /// become `<= 0`, which [`Anfis::from_json`] would then reject.
    ///
    /// # Errors
    /// Invalid options, data not matching the FIS, or a numerical failure (non-finite error or
    /// gradient, failed Cholesky — not expected with finite data).
    pub fn train_with_progress<F: FnMut(usize, f64, f64)>(
        &self,
        data: &TrainingData<'_>,
        options: &TrainOptions,
        mut progress: F,
    ) -> Result<TrainResult, AnfisError> {
        options.validate()?;
        let mut tr = Trainer::new(self, data)?;
        let mut alpha = self.premise_params();
        let mut grad = vec![0.0; alpha.len()];
        let mut ctrl = StepSizeController::new(
            options.initial_step,
            options.step_decrease,
            options.step_increase,
        );
        let mut history = TrainingHistory::default();
        let mut best_alpha = alpha.clone();
        let mut best_theta = self.consequents.clone();
        let mut best_rmse = f64::INFINITY;
        let mut best_epoch = 0;
        let mut reached_goal = false;
        let nn = data.len() as f64;
        for epoch in 1..=options.epochs {
            tr.forward(&alpha);
            tr.solve_consequents(epoch)?;
            let sse = tr.backward(&mut grad);
            let rmse = (sse / nn).sqrt();
            if !rmse.is_finite() {
                return Err(AnfisError::NumericalFailure {
                    epoch,
                    what: "training error",
                });
            }
            let step = ctrl.step();
            history.rmse.push(rmse);
            history.step_size.push(step);
            if rmse < best_rmse {
                best_rmse = rmse;
                best_epoch = epoch;
                best_alpha.copy_from_slice(&alpha);
                best_theta.copy_from_slice(&tr.theta);
            }
            progress(epoch, rmse, step);
            if options.error_goal > 0.0 && rmse <= options.error_goal {
                reached_goal = true;
                break;
            }
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return Err(AnfisError::NumericalFailure {
                    epoch,
                    what: "premise gradient",
                });
            }
            if norm > 0.0 {
                let k = step / norm;
                for (a, g) in alpha.iter_mut().zip(&grad) {
                    *a -= k * g;
                }
            }
            ctrl.update(&history.rmse);
        }
        let mut fis = self.clone();
        fis.set_premise_unchecked(&best_alpha);
        fis.consequents = best_theta;
        Ok(TrainResult {
            fis,
            history,
            best_epoch,
            best_rmse,
            reached_goal,
        })
    }
}
