//! Parameter checks shared by the model crates (steering gear, Mariner, RCS).
//!
//! Each check takes the parameter's name (its field name in the model's API) and value, and on
//! failure returns a [`ParameterError`] that carries both, so that a message reads e.g.
//! "`dead_band` must be > 0, got -1". A model crate whose errors are all parameter errors
//! returns [`ParameterError`] itself; one with other errors wraps it in its own type.
//!
//! ```
//! use model_params::{ParameterError, positive};
//!
//! assert!(positive("length", 160.93).is_ok());
//! let error = positive("length", -3.0).unwrap_err();
//! assert_eq!(error, ParameterError::NotPositive { name: "length", value: -3.0 });
//! assert_eq!(error.parameter(), "length");
//! assert_eq!(error.to_string(), "`length` must be > 0, got -3");
//! ```

/// An invalid parameter value. Every variant names the parameter and keeps the value.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// The value is NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NotFinite {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("`{name}` must be > 0, got {value}")]
    NotPositive {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The value must be non-negative.
    #[error("`{name}` must be >= 0, got {value}")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The value must not be zero.
    #[error("`{name}` must be non-zero, got {value}")]
    Zero {
        /// Parameter name.
        name: &'static str,
        /// Offending value (`0` or `-0`).
        value: f64,
    },
    /// The value lies outside the interval it must lie in.
    #[error("`{name}` = {value} is out of range: {reason}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the range is.
        reason: &'static str,
    },
}

impl ParameterError {
    /// Name of the offending parameter.
    #[must_use]
    pub fn parameter(&self) -> &'static str {
        match *self {
            Self::NotFinite { name, .. }
            | Self::NotPositive { name, .. }
            | Self::Negative { name, .. }
            | Self::Zero { name, .. }
            | Self::OutOfRange { name, .. } => name,
        }
    }

    /// The rejected value.
    #[must_use]
    pub fn value(&self) -> f64 {
        match *self {
            Self::NotFinite { value, .. }
            | Self::NotPositive { value, .. }
            | Self::Negative { value, .. }
            | Self::Zero { value, .. }
            | Self::OutOfRange { value, .. } => value,
        }
    }

    /// The same error for a parameter called `name`: for an interface that exposes the
    /// parameter under another name than the model's field (an FMU variable, say).
    #[must_use]
    pub fn renamed(mut self, new_name: &'static str) -> Self {
        match &mut self {
            Self::NotFinite { name, .. }
            | Self::NotPositive { name, .. }
            | Self::Negative { name, .. }
            | Self::Zero { name, .. }
            | Self::OutOfRange { name, .. } => *name = new_name,
        }
        self
    }
}

/// `value` must be finite (not NaN, not infinite).
///
/// # Errors
/// [`ParameterError::NotFinite`].
pub fn finite(name: &'static str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParameterError::NotFinite { name, value })
    }
}

/// `value` must be finite and `> 0`.
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::NotPositive`].
pub fn positive(name: &'static str, value: f64) -> Result<(), ParameterError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::NotPositive { name, value })
    }
}

/// `value` must be finite and `>= 0` (`-0` passes).
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::Negative`].
pub fn non_negative(name: &'static str, value: f64) -> Result<(), ParameterError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ParameterError::Negative { name, value })
    }
}

/// `value` must be finite and not zero.
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::Zero`].
pub fn non_zero(name: &'static str, value: f64) -> Result<(), ParameterError> {
    finite(name, value)?;
    if value == 0.0 {
        Err(ParameterError::Zero { name, value })
    } else {
        Ok(())
    }
}

/// `value` must be finite and `<= max`; `reason` says why (it ends the message).
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::OutOfRange`] with `reason`.
pub fn at_most(
    name: &'static str,
    value: f64,
    max: f64,
    reason: &'static str,
) -> Result<(), ParameterError> {
    finite(name, value)?;
    if value <= max {
        Ok(())
    } else {
        Err(ParameterError::OutOfRange {
            name,
            value,
            reason,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

    #[test]
    fn non_finite_values_fail_every_check_first() {
        for value in BAD {
            let not_finite = ParameterError::NotFinite { name: "x", value };
            // NaN != NaN: compare the variant, the name and the bits of the value.
            for result in [
                finite("x", value),
                positive("x", value),
                non_negative("x", value),
                non_zero("x", value),
                at_most("x", value, f64::INFINITY, "r"),
            ] {
                let error = result.unwrap_err();
                assert!(
                    matches!(error, ParameterError::NotFinite { name: "x", .. }),
                    "{error:?}"
                );
                assert_eq!(error.value().to_bits(), value.to_bits());
                assert_eq!(error.to_string(), not_finite.to_string());
            }
        }
        assert_eq!(finite("x", -1e300), Ok(()));
    }

    #[test]
    fn each_check_draws_its_line_where_it_says() {
        let tiny = f64::MIN_POSITIVE * f64::EPSILON;
        assert_eq!(positive("x", tiny), Ok(()));
        for value in [0.0, -0.0, -tiny] {
            assert_eq!(
                positive("x", value),
                Err(ParameterError::NotPositive { name: "x", value })
            );
        }
        assert_eq!(non_negative("x", 0.0), Ok(()));
        assert_eq!(non_negative("x", -0.0), Ok(()));
        assert_eq!(
            non_negative("x", -tiny),
            Err(ParameterError::Negative {
                name: "x",
                value: -tiny
            })
        );
        assert_eq!(non_zero("x", -tiny), Ok(()));
        for value in [0.0, -0.0] {
            assert_eq!(
                non_zero("x", value),
                Err(ParameterError::Zero { name: "x", value })
            );
        }
        assert_eq!(at_most("x", 2.0, 2.0, "at most 2"), Ok(()));
        assert_eq!(
            at_most("x", 2.5, 2.0, "at most 2"),
            Err(ParameterError::OutOfRange {
                name: "x",
                value: 2.5,
                reason: "at most 2"
            })
        );
    }

    #[test]
    fn messages_name_the_parameter_and_the_value() {
        let cases = [
            (finite("t1", f64::NAN), "`t1` must be finite, got NaN"),
            (positive("ts", 0.0), "`ts` must be > 0, got 0"),
            (non_negative("f2", -0.5), "`f2` must be >= 0, got -0.5"),
            (non_zero("rudder", 0.0), "`rudder` must be non-zero, got 0"),
            (
                at_most("hard_over_deg", 120.0, 90.0, "at most 90 deg"),
                "`hard_over_deg` = 120 is out of range: at most 90 deg",
            ),
        ];
        for (result, message) in cases {
            assert_eq!(result.unwrap_err().to_string(), message);
        }
    }

    #[test]
    fn parameter_value_and_renamed() {
        let error = non_negative("surge", -2.0).unwrap_err();
        assert_eq!((error.parameter(), error.value()), ("surge", -2.0));
        let renamed = error.renamed("u_start");
        assert_eq!(
            renamed,
            ParameterError::Negative {
                name: "u_start",
                value: -2.0
            }
        );
        assert_eq!(renamed.to_string(), "`u_start` must be >= 0, got -2");
        let error = at_most("a", 3.0, 1.0, "why").unwrap_err().renamed("b");
        assert_eq!(error.parameter(), "b");
        assert_eq!(error.value(), 3.0);
        let error = non_zero("a", 0.0).unwrap_err().renamed("b");
        assert_eq!(
            error,
            ParameterError::Zero {
                name: "b",
                value: 0.0
            }
        );
        let error = positive("a", -1.0).unwrap_err().renamed("b");
        assert_eq!(error.parameter(), "b");
    }
}
