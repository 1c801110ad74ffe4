//! The crate's error type.

use model_params::ParameterError;

/// An invalid parameter, configuration or identifier. Every variant names the offending field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RcsError {
    /// A parameter of the controller that is not finite, out of its range, or of the wrong
    /// sign.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The ANFIS does not have the identifier's structure (4 inputs).
    #[error("the ANFIS is not a 4-input steering-gear identifier: {0}")]
    Identifier(String),
    /// The reference ship could not be built.
    #[error("hull: {0}")]
    Hull(#[source] ParameterError),
}

impl RcsError {
    /// Name of the offending field (`"fis"` for [`RcsError::Identifier`], `"hull"` for the
    /// reference ship).
    #[must_use]
    pub fn parameter(&self) -> &'static str {
        match self {
            Self::Parameter(error) => error.parameter(),
            Self::Identifier(_) => "fis",
            Self::Hull(_) => "hull",
        }
    }
}
