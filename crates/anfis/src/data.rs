//! A validated, borrowed view of training data.

use crate::error::AnfisError;

/// Training pairs: a row-major input matrix (`n_inputs` values per row) and one target per row.
///
/// Construction checks the shapes and that every value is finite.
#[derive(Debug, Clone, Copy)]
pub struct TrainingData<'a> {
    inputs: &'a [f64],
    targets: &'a [f64],
    n_inputs: usize,
}

impl<'a> TrainingData<'a> {
    /// `inputs` holds `targets.len()` rows of `n_inputs` values each (row-major).
    pub fn new(inputs: &'a [f64], targets: &'a [f64], n_inputs: usize) -> Result<Self, AnfisError> {
        if n_inputs == 0 {
            return Err(AnfisError::InvalidData("n_inputs must be >= 1".into()));
        }
        if targets.is_empty() {
            return Err(AnfisError::InvalidData("no training pairs".into()));
        }
        if inputs.len() != n_inputs * targets.len() {
            return Err(AnfisError::InvalidData(format!(
                "{} input values for {} targets with {} inputs (expected {})",
                inputs.len(),
                targets.len(),
                n_inputs,
                n_inputs * targets.len()
            )));
        }
        if let Some(i) = inputs.iter().position(|v| !v.is_finite()) {
            return Err(AnfisError::NonFiniteData {
                row: i / n_inputs,
                column: i % n_inputs,
            });
        }
        if let Some(row) = targets.iter().position(|v| !v.is_finite()) {
            return Err(AnfisError::NonFiniteData {
                row,
                column: n_inputs,
            });
        }
        Ok(Self {
            inputs,
            targets,
            n_inputs,
        })
    }

    /// Number of training pairs.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Always false (construction rejects empty data).
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Number of inputs per pair.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// The row-major inputs.
    pub fn inputs(&self) -> &'a [f64] {
        self.inputs
    }

    /// The targets.
    pub fn targets(&self) -> &'a [f64] {
        self.targets
    }

    /// Input row `p`.
    pub fn row(&self, p: usize) -> &'a [f64] {
        &self.inputs[p * self.n_inputs..(p + 1) * self.n_inputs]
    }

    /// `[min, max]` of every input column.
    pub fn input_ranges(&self) -> Vec<[f64; 2]> {
        let mut r = vec![[f64::INFINITY, f64::NEG_INFINITY]; self.n_inputs];
        for row in self.inputs.chunks_exact(self.n_inputs) {
            for (rj, &x) in r.iter_mut().zip(row) {
                rj[0] = rj[0].min(x);
                rj[1] = rj[1].max(x);
            }
        }
        r
    }

    /// `[min, max]` of the targets.
    pub fn target_range(&self) -> [f64; 2] {
        self.targets
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |r, &t| {
                [r[0].min(t), r[1].max(t)]
            })
    }
}
