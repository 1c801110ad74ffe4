//! Least-squares estimators for the consequent parameters.
//!
//! MATLAB's `anfis` identifies the consequents with a recursive least-squares estimator started
//! at `S = 1e6 I`, `theta = 0`, forgetting factor 1, restarted every epoch. After all rows `a_p`,
//! `y_p` it holds exactly
//!
//! ```text
//! theta = (S0^-1 + A^T A)^-1 (A^T y + S0^-1 theta0) = (A^T A + 1e-6 I)^-1 A^T y,
//! ```
//!
//! i.e. batch least squares with a ridge of `1 / 1e6`. The trainer solves those normal equations
//! (Cholesky); [`RecursiveLse`] is kept to show the equivalence.

use nalgebra::{DMatrix, DVector};

/// Ridge equivalent of MATLAB's recursive LSE start `S = 1e6 I`.
pub const MATLAB_RIDGE: f64 = 1e-6;

/// Initial covariance scale of MATLAB's recursive LSE (`S = 1e6 I`).
pub const MATLAB_S0: f64 = 1e6;

/// Solve `(A^T A + ridge I) theta = A^T y` by Cholesky. `a` is row-major with `y.len()` rows.
///
/// Returns `None` if the matrix is not positive definite (only possible with `ridge <= 0` or
/// non-finite data).
///
/// # Panics
/// If `a.len()` is not `y.len() * n_params`.
pub fn ridge_least_squares(a: &[f64], y: &[f64], n_params: usize, ridge: f64) -> Option<Vec<f64>> {
    assert_eq!(a.len(), y.len() * n_params, "regressor matrix shape");
    let am = DMatrix::from_row_slice(y.len(), n_params, a);
    let yv = DVector::from_column_slice(y);
    let mut ata = am.tr_mul(&am);
    for i in 0..n_params {
        ata[(i, i)] += ridge;
    }
    let aty = am.tr_mul(&yv);
    let chol = ata.cholesky()?;
    Some(chol.solve(&aty).as_slice().to_vec())
}

/// Recursive least squares (forgetting factor 1), as MATLAB's `anfis` uses for the consequents.
///
/// For each row `a` with target `y`:
/// `S <- S - S a a^T S / (1 + a^T S a)`, `theta <- theta + S a (y - a^T theta)`.
#[derive(Debug, Clone)]
pub struct RecursiveLse {
    theta: DVector<f64>,
    s: DMatrix<f64>,
}

impl RecursiveLse {
    /// Start at `theta = 0`, `S = s0 I` (MATLAB: `s0 = 1e6`, [`MATLAB_S0`]).
    pub fn new(n_params: usize, s0: f64) -> Self {
        Self {
            theta: DVector::zeros(n_params),
            s: DMatrix::identity(n_params, n_params) * s0,
        }
    }

    /// Absorb one row.
    ///
    /// # Panics
    /// If `a.len()` differs from the number of parameters.
    pub fn update(&mut self, a: &[f64], y: f64) {
        assert_eq!(a.len(), self.theta.len(), "row length");
        let av = DVector::from_column_slice(a);
        let sa = &self.s * &av;
        let denom = 1.0 + av.dot(&sa);
        // S is symmetric, so a^T S = (S a)^T.
        self.s -= (&sa * sa.transpose()) / denom;
        let sa_new = &self.s * &av;
        let resid = y - av.dot(&self.theta);
        self.theta += sa_new * resid;
    }

    /// Current estimate.
    pub fn theta(&self) -> &[f64] {
        self.theta.as_slice()
    }
}
