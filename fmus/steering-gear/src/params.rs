//! Parameters, faults and their validation.

use model_params::{ParameterError, finite, non_negative, positive};
use serde::{Deserialize, Serialize};

/// How the dead band `DB` and hysteresis `H` of the telemotor relay map onto its switching
/// thresholds `a_on` (switch on from 0) and `a_off` (switch back to 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RelayConvention {
    /// The hysteresis loop is centred on the dead-band edge `DB/2`:
    /// `a_on = (DB + H)/2`, `a_off = (DB - H)/2` (0.9 deg and 0.1 deg for Table 1).
    #[default]
    CentredHysteresis,
    /// The dead band is the switch-on threshold and the hysteresis lies inside it:
    /// `a_on = DB`, `a_off = DB - H` (1.0 deg and 0.2 deg for Table 1).
    DeadBandEdge,
}

/// Steering gear parameters, all SI (rad, rad/s). [`Default`] gives the paper's Table 1 and a
/// hard-over limit of 35 deg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SteeringGearParams {
    /// Relay dead band `DB`, rad (1 deg).
    pub dead_band: f64,
    /// Relay hysteresis `H`, rad (0.8 deg).
    pub hysteresis: f64,
    /// Telemotor speed `K1 = K` when the relay is on, rad/s (4 deg/s).
    pub telemotor_speed_k1: f64,
    /// Proportional band `PB` of the rudder servo, rad (7 deg).
    pub proportional_band: f64,
    /// Maximum rudder rate `N` of the healthy gear, rad/s (5 deg/s). Together with `PB` it sets
    /// the rudder loop gain `K2 = N / PB`.
    pub max_rudder_rate: f64,
    /// Mechanical rudder limit, rad (35 deg; not in the paper, the usual figure). The command is
    /// saturated to `±hard_over` before the relay.
    pub hard_over: f64,
    /// Threshold convention of the relay.
    pub relay_convention: RelayConvention,
}

impl Default for SteeringGearParams {
    fn default() -> Self {
        Self {
            dead_band: 1.0_f64.to_radians(),
            hysteresis: 0.8_f64.to_radians(),
            telemotor_speed_k1: 4.0_f64.to_radians(),
            proportional_band: 7.0_f64.to_radians(),
            max_rudder_rate: 5.0_f64.to_radians(),
            hard_over: 35.0_f64.to_radians(),
            relay_convention: RelayConvention::CentredHysteresis,
        }
    }
}

impl SteeringGearParams {
    /// Checks that every value is finite, the gains, band and limits are positive and the relay
    /// thresholds satisfy `a_on > a_off >= 0`.
    ///
    /// # Errors
    /// The first offending parameter, see [`ParamError`].
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("dead_band", self.dead_band)?;
        positive("hysteresis", self.hysteresis)?;
        positive("telemotor_speed_k1", self.telemotor_speed_k1)?;
        positive("proportional_band", self.proportional_band)?;
        positive("max_rudder_rate", self.max_rudder_rate)?;
        positive("hard_over", self.hard_over)?;
        let (a_on, a_off) = (self.switch_on_threshold(), self.switch_off_threshold());
        if !(a_off >= 0.0 && a_on > a_off) {
            return Err(ParamError::RelayThresholds { a_on, a_off });
        }
        // K2 = N / PB can underflow or overflow even when both are valid.
        let k2 = self.k2();
        if !(k2.is_finite() && k2 > 0.0) {
            return Err(ParameterError::NotPositive {
                name: "max_rudder_rate / proportional_band",
                value: k2,
            }
            .into());
        }
        Ok(())
    }

    /// Rudder loop gain `K2 = N / PB`, 1/s (5/7 for Table 1).
    #[must_use]
    pub fn k2(&self) -> f64 {
        self.max_rudder_rate / self.proportional_band
    }

    /// Telemotor loop gain `K1`, rad/s (the speed of the telemotor while the relay is on).
    #[must_use]
    pub fn k1(&self) -> f64 {
        self.telemotor_speed_k1
    }

    /// Relay switch-on threshold `a_on`, rad.
    #[must_use]
    pub fn switch_on_threshold(&self) -> f64 {
        match self.relay_convention {
            RelayConvention::CentredHysteresis => 0.5 * (self.dead_band + self.hysteresis),
            RelayConvention::DeadBandEdge => self.dead_band,
        }
    }

    /// Relay switch-off threshold `a_off`, rad. Also the static error of the telemotor after it
    /// has moved.
    #[must_use]
    pub fn switch_off_threshold(&self) -> f64 {
        match self.relay_convention {
            RelayConvention::CentredHysteresis => 0.5 * (self.dead_band - self.hysteresis),
            RelayConvention::DeadBandEdge => self.dead_band - self.hysteresis,
        }
    }
}

/// Gain faults: for `t >= t_i` the gain `K_i` is multiplied by `f_i` (the paper's switch).
/// [`Default`] is no fault (`f = 1`, `t = 0`).
///
/// `f_i` may be any finite value `>= 0`: 0 is a dead loop, values below 1 the paper's reductions
/// by `(1 - f_i) * 100 %`, values above 1 are accepted for experiments.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Faults {
    /// Factor on the telemotor gain `K1` after `t1`.
    pub f1: f64,
    /// Onset time of the `K1` fault, s.
    pub t1: f64,
    /// Factor on the rudder gain `K2` after `t2`.
    pub f2: f64,
    /// Onset time of the `K2` fault, s.
    pub t2: f64,
}

impl Default for Faults {
    fn default() -> Self {
        Self::NONE
    }
}

impl Faults {
    /// The healthy gear.
    pub const NONE: Self = Self {
        f1: 1.0,
        t1: 0.0,
        f2: 1.0,
        t2: 0.0,
    };

    /// Checks `f_i` finite and `>= 0`, `t_i` finite.
    ///
    /// # Errors
    /// The first offending field, see [`ParamError`].
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("f1", self.f1)?;
        finite("t1", self.t1)?;
        non_negative("f2", self.f2)?;
        finite("t2", self.t2)?;
        Ok(())
    }

    /// Factor on `K1` at time `t`; the fault is active from `t1` on, inclusive.
    #[must_use]
    pub fn factor1(&self, t: f64) -> f64 {
        if t >= self.t1 { self.f1 } else { 1.0 }
    }

    /// Factor on `K2` at time `t`; the fault is active from `t2` on, inclusive.
    #[must_use]
    pub fn factor2(&self, t: f64) -> f64 {
        if t >= self.t2 { self.f2 } else { 1.0 }
    }
}

/// A rudder offset fault: the tiller has slipped on the rudder stock, so from `onset` on the
/// rudder stands `size` from where the gear puts it. The gear's own feedback is on the tiller
/// and does not see it; the rudder angle indicator, on the stock, does. To the paper's residual
/// it looks exactly like a rudder sensor bias of the same size: that is what it is for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RudderOffset {
    /// The offset, rad; 0: healthy.
    pub size: f64,
    /// Its onset time, s.
    pub onset: f64,
}

impl Default for RudderOffset {
    fn default() -> Self {
        Self::NONE
    }
}

impl RudderOffset {
    /// No offset.
    pub const NONE: Self = Self {
        size: 0.0,
        onset: 0.0,
    };

    /// Checks both finite.
    ///
    /// # Errors
    /// The first offending field, see [`ParamError`].
    pub fn validate(&self) -> Result<(), ParamError> {
        finite("rudder_offset", self.size)?;
        finite("t_offset", self.onset)?;
        Ok(())
    }

    /// The offset at time `t`: `size` from `onset` on, inclusive, else 0.
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        if t >= self.onset { self.size } else { 0.0 }
    }
}

/// An invalid parameter, fault or start value. Each variant names the offending field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A value that is not finite, not positive or negative where it must not be.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// `dead_band` and `hysteresis` give thresholds violating `a_on > a_off >= 0` under the
    /// chosen `relay_convention` (for both conventions: `0 < hysteresis <= dead_band`).
    #[error(
        "`dead_band`/`hysteresis` give relay thresholds a_on = {a_on}, a_off = {a_off}; \
         need a_on > a_off >= 0 (0 < hysteresis <= dead_band)"
    )]
    RelayThresholds {
        /// Switch-on threshold, rad.
        a_on: f64,
        /// Switch-off threshold, rad.
        a_off: f64,
    },
    /// A relay state other than -1, 0, +1.
    #[error("`relay_state` must be -1, 0 or +1, got {0}")]
    RelayState(i8),
}

impl ParamError {
    /// Name of the offending parameter (for `RelayThresholds`: `"dead_band/hysteresis"`).
    #[must_use]
    pub fn parameter(&self) -> &'static str {
        match self {
            Self::Parameter(error) => error.parameter(),
            Self::RelayThresholds { .. } => "dead_band/hysteresis",
            Self::RelayState(_) => "relay_state",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn defaults_are_table_1() {
        let p = SteeringGearParams::default();
        p.validate().unwrap();
        assert_relative_eq!(p.k2(), 5.0 / 7.0, max_relative = 1e-15);
        assert_relative_eq!(p.k1().to_degrees(), 4.0, max_relative = 1e-15);
        assert_relative_eq!(
            p.switch_on_threshold().to_degrees(),
            0.9,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            p.switch_off_threshold().to_degrees(),
            0.1,
            max_relative = 1e-12
        );
        let q = SteeringGearParams {
            relay_convention: RelayConvention::DeadBandEdge,
            ..p
        };
        assert_relative_eq!(
            q.switch_on_threshold().to_degrees(),
            1.0,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            q.switch_off_threshold().to_degrees(),
            0.2,
            max_relative = 1e-12
        );
        assert_eq!(Faults::default(), Faults::NONE);
        assert_eq!(
            RelayConvention::default(),
            RelayConvention::CentredHysteresis
        );
    }

    #[test]
    fn fault_factor_switches_at_onset_inclusive() {
        let f = Faults {
            f1: 0.3,
            t1: 2.0,
            f2: 0.6,
            t2: 5.0,
        };
        assert_eq!(f.factor1(1.999), 1.0);
        assert_eq!(f.factor1(2.0), 0.3);
        assert_eq!(f.factor2(4.999), 1.0);
        assert_eq!(f.factor2(5.0), 0.6);
        assert_eq!(Faults::NONE.factor1(0.0), 1.0);
    }
}
