//! Step 4 of an epoch: the step length of the next premise update.

/// MATLAB's step-size rule.
///
/// With `e[i]` the RMSE of epoch `i` (0-based), after epoch `i`:
/// * decrease (`step *= decrease`) if `i - last_decrease >= 4` and the last five errors went
///   up, down, up, down: `e[i] < e[i-1] > e[i-2] < e[i-3] > e[i-4]`;
/// * otherwise increase (`step *= increase`) if `i - last_increase >= 4` and
///   `e[i] < e[i-1] < e[i-2] < e[i-3] < e[i-4]`.
///
/// Both counters start at 0. With a monotone error the first increase happens after epoch 5
/// (1-based; `i = 4`) to 0.011, then every 4 epochs: 0.0121 after epoch 9, 0.01331 after 13.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSizeController {
    step: f64,
    decrease: f64,
    increase: f64,
    last_decrease: usize,
    last_increase: usize,
}

impl StepSizeController {
    /// Start at `initial` with the given rates.
    pub fn new(initial: f64, decrease: f64, increase: f64) -> Self {
        Self {
            step: initial,
            decrease,
            increase,
            last_decrease: 0,
            last_increase: 0,
        }
    }

    /// The current step size.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Update after the epoch whose error is the last element of `errors` (the full history
    /// `e[0..=i]`); returns the new step size.
    pub fn update(&mut self, errors: &[f64]) -> f64 {
        let Some(i) = errors.len().checked_sub(1) else {
            return self.step;
        };
        if i < 4 {
            return self.step;
        }
        let e = |k: usize| errors[i - k];
        let up_down = e(0) < e(1) && e(1) > e(2) && e(2) < e(3) && e(3) > e(4);
        let monotone = e(0) < e(1) && e(1) < e(2) && e(2) < e(3) && e(3) < e(4);
        if up_down && i - self.last_decrease >= 4 {
            self.step *= self.decrease;
            self.last_decrease = i;
        } else if monotone && i - self.last_increase >= 4 {
            self.step *= self.increase;
            self.last_increase = i;
        }
        self.step
    }
}
