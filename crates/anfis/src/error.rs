//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong when building, training, loading or exporting an ANFIS.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AnfisError {
    /// The training (or evaluation) data are inconsistent: empty, or the input slice is not
    /// `n_inputs` times as long as the target slice.
    #[error("invalid data: {0}")]
    InvalidData(String),

    /// A data value is NaN or infinite.
    #[error("non-finite data value at row {row}, column {column}")]
    NonFiniteData {
        /// 0-based row (training pair).
        row: usize,
        /// 0-based column; `n_inputs` means the target.
        column: usize,
    },

    /// An input is constant over the training data, so no grid partition can be laid over it.
    #[error("input {input} is constant over the data (min = max = {value}); cannot partition it")]
    DegenerateInputRange {
        /// 0-based input index.
        input: usize,
        /// The constant value.
        value: f64,
    },

    /// The structure is invalid (no inputs, an input without MFs, too few MFs for a grid, ...).
    #[error("invalid structure: {0}")]
    InvalidStructure(String),

    /// A training option is out of its domain.
    #[error("invalid training option: {0}")]
    InvalidOptions(String),

    /// The number of parameters does not match the structure.
    #[error("wrong parameter count for {what}: expected {expected}, found {found}")]
    ParameterCount {
        /// Which parameter group.
        what: String,
        /// Count implied by the structure.
        expected: usize,
        /// Count found.
        found: usize,
    },

    /// A parameter (or range bound) is NaN or infinite.
    #[error("non-finite parameter: {0}")]
    NonFiniteParameter(String),

    /// A bell MF width `a` is not strictly positive.
    #[error("MF {mf} of input {input} has width a = {a}, which must be > 0")]
    NonPositiveWidth {
        /// 0-based input index.
        input: usize,
        /// 0-based MF index within the input.
        mf: usize,
        /// The offending width.
        a: f64,
    },

    /// A variable range has `min > max`.
    #[error("invalid range for {what}: [{min}, {max}]")]
    InvalidRange {
        /// Which variable.
        what: String,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },

    /// A name cannot be written to a `.fis` file (empty, or contains a quote or a line break).
    #[error("invalid name {0:?}: names must be non-empty and contain no quote or line break")]
    InvalidName(String),

    /// The JSON document is not an `anfis-fis` document.
    #[error("unsupported format {found:?} (expected \"anfis-fis\")")]
    UnsupportedFormat {
        /// The `format` field found.
        found: String,
    },

    /// The JSON document has a version this crate does not read.
    #[error("unsupported anfis-fis version {found} (this crate reads version 1)")]
    UnsupportedVersion {
        /// The `version` field found.
        found: u64,
    },

    /// The JSON text could not be parsed or does not have the expected shape.
    #[error("JSON error: {0}")]
    Json(#[from] serde_json::Error),

    /// The least-squares normal matrix could not be factorised (only with non-finite values).
    #[error("least-squares solve failed in epoch {epoch}: normal matrix not positive definite")]
    LeastSquaresFailed {
        /// 1-based epoch.
        epoch: usize,
    },

    /// The error or the premise gradient became NaN or infinite during training.
    #[error("numerical failure in epoch {epoch}: {what} is not finite")]
    NumericalFailure {
        /// 1-based epoch.
        epoch: usize,
        /// What became non-finite.
        what: &'static str,
    },
}
