//! The compensators C1 and C2 (paper Section 4, eqs. 1 and 2) with anti-windup.
//!
//! # Sign convention
//!
//! The residual is `d = delta_measured - delta_hat` (deg): negative when the real rudder lags
//! behind the healthy model during a positive move. The command must then be *raised*, so the
//! laws are written with a minus sign and positive gains:
//!
//! ```text
//! C1:  c(t) = c(t-1) - k1 d(t)                                  k1 > 0 (deg/deg per sample)
//! C2:  c(t) = c(t-1) - k2 sgn(d(t)) [d(t) - d(t-1)]^2            k2 > 0 (1/deg per sample)
//! ```
//!
//! i.e. the paper's `k` is `-k1` (`-k2`). The compensated command is `delta_c = u + c`.
//!
//! # Anti-windup (beyond the paper)
//!
//! The paper gives no stability proof, and a pure integrator of the residual winds up when the
//! residual cannot vanish: with `K1` cut to 30 % the telemotor runs at 1.2 deg/s whatever the
//! command, the real rudder cannot follow the model during a fast move, and `c` grows until it
//! steers the ship itself (in run B6-2 the paper's C1 reaches 62 deg and the ship oscillates by
//! ±8 deg). Five measures, all parameters of [`CompensatorParams`], applied in this order to
//! each increment:
//!
//! 1. **Leak:** `c` decays with the time constant `leak_time_s` before each increment, so a
//!    residual that is not caused by a lasting fault (identification error in large steps, the
//!    dead band that the smooth ANFIS cannot reproduce) does not leave a stale offset. With a
//!    leak the steady `c` for a constant residual is finite: `k1 |d| / (1 - exp(-Ts / tau))`.
//! 2. **Rate limit:** `|c(t) - c(t-1)| <= rate_limit * Ts`. A compensation faster than the gear
//!    only stores up command it cannot act on, and the square in C2 turns one jump of the
//!    residual (the free-running identifier dips briefly at the start of a large step) into a
//!    large kick.
//! 3. **Hard-over freeze:** no increment that pushes `u + c` further beyond hard over: the gear
//!    saturates the command, so such increments cannot change the rudder and would only be
//!    released later as an overshoot.
//! 4. **Gear-lag freeze:** while the rudder lags its last command by more than
//!    `gear_lag_limit_deg`, no increment that widens that gap. The gear is then running at its
//!    rate limit, and raising its command further is exactly the wind-up described above. This
//!    is the measure that matters most in the reference-model scheme: what remains allowed is
//!    the increment that pulls the command back toward what the gear can do, which damps the
//!    oscillation that the rate-limited gear otherwise falls into.
//! 5. **Bound:** `|c| <= bound_deg`. A compensation of more than a few degrees means the fault
//!    is beyond what a command offset can repair.

use model_params::{non_negative, positive};
use serde::{Deserialize, Serialize};

use crate::error::RcsError;

/// Which compensator law (the paper's "Compensator Selector", Fig. 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum CompensatorKind {
    /// `c(t) = c(t-1) - k1 d(t)`: integrates the residual.
    #[default]
    C1,
    /// `c(t) = c(t-1) - k2 sgn(d(t)) [d(t) - d(t-1)]^2`: reacts to changes of the residual.
    C2,
}

/// Compensator switch, selector, gains and anti-windup. Degrees, like the residual.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CompensatorParams {
    /// The paper's "Compensator on/off" switch. Off: `c = 0` (and the state is reset, so
    /// switching on starts from 0).
    pub on: bool,
    /// The paper's "Compensator Selector". Switching between C1 and C2 is bumpless: the new law
    /// continues from the current `c`.
    pub selector: CompensatorKind,
    /// `k1 > 0` of C1, deg of `c` per deg of residual per sample.
    pub gain_c1: f64,
    /// `k2 > 0` of C2, 1/deg per sample.
    pub gain_c2: f64,
    /// Bound on `|c|`, deg.
    pub bound_deg: f64,
    /// Leak time constant of `c`, s; `None` for no leak (the paper's pure laws).
    pub leak_time_s: Option<f64>,
    /// The gear is taken to be running at its rate limit while the rudder lags the command it
    /// was given by more than this, deg; increments that would widen the gap further are then
    /// frozen. `None` disables the freeze. The default, 2 deg, is tuned for the
    /// reference-model scheme. Under the Noriega-Wang scheme the compensation works by giving
    /// the weak rudder loop a larger telemotor lead, so the limit must admit that lead (4 deg
    /// in the tests).
    pub gear_lag_limit_deg: Option<f64>,
    /// Largest rate of change of `c`, deg/s; `None` for no limit.
    pub rate_limit_deg_s: Option<f64>,
}

/// What the compensator sees at one sample, deg.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompensatorSample {
    /// Residual `d = delta_measured - delta_hat`.
    pub residual_deg: f64,
    /// The autopilot command `u` that `c` is added to.
    pub autopilot_command_deg: f64,
    /// The command of the previous sample minus the measured rudder angle: how far the gear
    /// lags behind what it was asked to do.
    pub gear_lag_deg: f64,
}

impl Default for CompensatorParams {
    fn default() -> Self {
        Self {
            on: false,
            selector: CompensatorKind::C1,
            gain_c1: 0.05,
            gain_c2: 6.0,
            bound_deg: 10.0,
            leak_time_s: Some(20.0),
            gear_lag_limit_deg: Some(2.0),
            rate_limit_deg_s: Some(2.0),
        }
    }
}

impl CompensatorParams {
    /// Checks gains (`>= 0`; 0 makes the law inert), bound (`> 0`) and leak time (`> 0`).
    ///
    /// # Errors
    /// The first offending field, see [`RcsError`].
    pub fn validate(&self) -> Result<(), RcsError> {
        non_negative("gain_c1", self.gain_c1)?;
        non_negative("gain_c2", self.gain_c2)?;
        positive("bound_deg", self.bound_deg)?;
        if let Some(tau) = self.leak_time_s {
            positive("leak_time_s", tau)?;
        }
        if let Some(gap) = self.gear_lag_limit_deg {
            positive("gear_lag_limit_deg", gap)?;
        }
        if let Some(rate) = self.rate_limit_deg_s {
            positive("rate_limit_deg_s", rate)?;
        }
        Ok(())
    }
}

/// The state of the compensator: `c(t-1)` and `d(t-1)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Compensator {
    c_deg: f64,
    previous_residual_deg: Option<f64>,
}

impl Compensator {
    /// `c = 0`, no previous residual.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// One sample: updates and returns `c(t)` (deg). `ts` is the sample time (for the leak),
    /// `hard_over_deg` the gear's command limit.
    ///
    /// A non-finite residual leaves `c` unchanged (a sensor dropout must not be integrated).
    pub fn update(
        &mut self,
        params: &CompensatorParams,
        sample: CompensatorSample,
        ts: f64,
        hard_over_deg: f64,
    ) -> f64 {
        let CompensatorSample {
            residual_deg,
            autopilot_command_deg: u,
            gear_lag_deg,
        } = sample;
        if !residual_deg.is_finite() {
            return self.c_deg;
        }
        let previous = self.previous_residual_deg.replace(residual_deg);
        if !params.on {
            self.c_deg = 0.0;
            return 0.0;
        }
        // On the first sample (or right after switching on from a fresh state) there is no
        // d(t-1); take d(t-1) = d(t) so that C2 does not see a spurious jump.
        let previous = previous.unwrap_or(residual_deg);
        let mut increment = match params.selector {
            CompensatorKind::C1 => -params.gain_c1 * residual_deg,
            CompensatorKind::C2 => {
                let change = residual_deg - previous;
                -params.gain_c2 * sign(residual_deg) * change * change
            }
        };
        let decayed = match params.leak_time_s {
            Some(tau) => self.c_deg * (-ts / tau).exp(),
            None => self.c_deg,
        };
        if let Some(rate) = params.rate_limit_deg_s {
            increment = increment.clamp(-rate * ts, rate * ts);
        }
        let saturated = (u + decayed).abs() >= hard_over_deg;
        if saturated && (u + decayed + increment).abs() > (u + decayed).abs() {
            increment = 0.0;
        }
        if let Some(limit) = params.gear_lag_limit_deg
            && gear_lag_deg.abs() > limit
            && increment * gear_lag_deg > 0.0
        {
            increment = 0.0;
        }
        self.c_deg = (decayed + increment).clamp(-params.bound_deg, params.bound_deg);
        self.c_deg
    }

    /// One sample while the compensator is blocked (a rudder sensor fault was detected, see
    /// the `sensor_check` module): no increment, `c` decays with the leak time constant, or
    /// drops to 0 at once when there is no leak. The residual is still recorded, so that C2
    /// sees no spurious jump if the block is lifted. Returns `c(t)`, deg.
    ///
    /// The decay rather than a step: the `c` a wrong residual built is removed at the rate at
    /// which the compensator forgets any transient residual, which the autopilot's integral
    /// follows without a kick of the heading; the paper's pure laws have no such rate.
    pub fn blocked(&mut self, params: &CompensatorParams, residual_deg: f64, ts: f64) -> f64 {
        if residual_deg.is_finite() {
            self.previous_residual_deg = Some(residual_deg);
        }
        self.c_deg = match params.leak_time_s {
            Some(tau) if params.on => self.c_deg * (-ts / tau).exp(),
            _ => 0.0,
        };
        self.c_deg
    }

    /// The current compensation `c`, deg.
    #[must_use]
    pub fn c_deg(&self) -> f64 {
        self.c_deg
    }

    /// Back to `c = 0` with no previous residual.
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

/// `sgn` with `sgn(0) = 0`, as in the paper's C2 (a zero residual asks for nothing).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(residual_deg: f64, autopilot_command_deg: f64) -> CompensatorSample {
        CompensatorSample {
            residual_deg,
            autopilot_command_deg,
            gear_lag_deg: 0.0,
        }
    }

    fn on(selector: CompensatorKind) -> CompensatorParams {
        // The paper's pure laws plus the bound: no leak, no freeze, no rate limit.
        CompensatorParams {
            on: true,
            selector,
            leak_time_s: None,
            gear_lag_limit_deg: None,
            rate_limit_deg_s: None,
            ..CompensatorParams::default()
        }
    }

    #[test]
    fn a_lagging_rudder_raises_the_command() {
        // The real rudder lags behind the model during a positive move: d < 0.
        for kind in [CompensatorKind::C1, CompensatorKind::C2] {
            let params = on(kind);
            let mut comp = Compensator::new();
            let mut c = 0.0;
            for k in 0..50 {
                c = comp.update(&params, sample(-0.1 * f64::from(k), 5.0), 0.1, 35.0);
            }
            assert!(c > 0.0, "{kind:?}: c = {c}");
        }
    }

    #[test]
    fn c1_is_the_paper_law_and_c2_reacts_to_changes_only() {
        let params = on(CompensatorKind::C1);
        let mut comp = Compensator::new();
        comp.update(&params, sample(2.0, 0.0), 0.1, 35.0);
        let c = comp.update(&params, sample(2.0, 0.0), 0.1, 35.0);
        assert!((c + 2.0 * 2.0 * params.gain_c1).abs() < 1e-15);

        let params = on(CompensatorKind::C2);
        let mut comp = Compensator::new();
        assert_eq!(comp.update(&params, sample(2.0, 0.0), 0.1, 35.0), 0.0);
        assert_eq!(comp.update(&params, sample(2.0, 0.0), 0.1, 35.0), 0.0);
        let c = comp.update(&params, sample(1.5, 0.0), 0.1, 35.0);
        assert!((c + params.gain_c2 * 0.25).abs() < 1e-15);
    }

    #[test]
    fn bound_freeze_and_leak() {
        let params = on(CompensatorKind::C1);
        let mut comp = Compensator::new();
        for _ in 0..10_000 {
            comp.update(&params, sample(-3.0, 0.0), 0.1, 35.0);
        }
        assert_eq!(comp.c_deg(), params.bound_deg);

        // u at hard over already: a further positive increment is frozen, a negative one is not.
        let mut comp = Compensator::new();
        assert_eq!(comp.update(&params, sample(-3.0, 35.0), 0.1, 35.0), 0.0);
        assert!(comp.update(&params, sample(3.0, 35.0), 0.1, 35.0) < 0.0);

        let leaky = CompensatorParams {
            leak_time_s: Some(10.0),
            ..params
        };
        let mut comp = Compensator::new();
        comp.update(&leaky, sample(-3.0, 0.0), 0.1, 35.0);
        let c0 = comp.c_deg();
        for _ in 0..100 {
            comp.update(&leaky, sample(0.0, 0.0), 0.1, 35.0);
        }
        assert!((comp.c_deg() - c0 * (-1.0_f64).exp()).abs() < 1e-12);

        let off = CompensatorParams {
            on: false,
            ..params
        };
        assert_eq!(comp.update(&off, sample(-3.0, 0.0), 0.1, 35.0), 0.0);
    }

    #[test]
    fn gear_lag_freeze_and_rate_limit() {
        let params = CompensatorParams {
            gear_lag_limit_deg: Some(2.0),
            rate_limit_deg_s: Some(1.0),
            ..on(CompensatorKind::C1)
        };
        let mut comp = Compensator::new();
        // The gear lags 5 deg behind a positive command: raising the command further is
        // frozen, lowering it is not.
        let lagging = |residual_deg| CompensatorSample {
            residual_deg,
            autopilot_command_deg: 0.0,
            gear_lag_deg: 5.0,
        };
        assert_eq!(comp.update(&params, lagging(-3.0), 0.1, 35.0), 0.0);
        let c = comp.update(&params, lagging(3.0), 0.1, 35.0);
        // -k1 d = -0.15 per sample, limited to 1 deg/s * 0.1 s.
        assert!((c + 0.1).abs() < 1e-15, "{c}");
    }

    /// C1 with `k1 = 1`, so that an increment is exactly `-d`.
    fn unit_c1() -> CompensatorParams {
        CompensatorParams {
            gain_c1: 1.0,
            bound_deg: 100.0,
            ..on(CompensatorKind::C1)
        }
    }

    #[test]
    fn hard_over_freeze_judges_the_compensated_command() {
        // c = 5 already, u = 30: the command u + c = 35 is at hard over (u - c = 25 is not).
        let params = unit_c1();
        let standing = || {
            let mut comp = Compensator::new();
            assert_eq!(comp.update(&params, sample(-5.0, 0.0), 0.1, 35.0), 5.0);
            comp
        };
        // Raising it further is frozen...
        assert_eq!(
            standing().update(&params, sample(-0.5, 30.0), 0.1, 35.0),
            5.0
        );
        // ...lowering it is not.
        assert_eq!(
            standing().update(&params, sample(0.5, 30.0), 0.1, 35.0),
            4.5
        );
        // u beyond hard over and c against it: u + c = 37 is saturated, and an increment that
        // brings it back toward the limit passes.
        let mut comp = Compensator::new();
        assert_eq!(comp.update(&params, sample(3.0, 0.0), 0.1, 35.0), -3.0);
        assert_eq!(comp.update(&params, sample(0.5, 40.0), 0.1, 35.0), -3.5);
        assert_eq!(comp.update(&params, sample(-0.5, 40.0), 0.1, 35.0), -3.5);
    }

    #[test]
    fn an_increment_to_the_opposite_hard_over_is_not_beyond_it() {
        // From +35 to exactly -35 does not push the command further beyond hard over.
        let mut comp = Compensator::new();
        assert_eq!(
            comp.update(&unit_c1(), sample(70.0, 35.0), 0.1, 35.0),
            -70.0
        );
    }

    #[test]
    fn a_gear_lag_of_exactly_the_limit_does_not_freeze() {
        let params = CompensatorParams {
            gear_lag_limit_deg: Some(2.0),
            ..unit_c1()
        };
        let lag = |gear_lag_deg| CompensatorSample {
            residual_deg: -0.5,
            autopilot_command_deg: 0.0,
            gear_lag_deg,
        };
        assert_eq!(Compensator::new().update(&params, lag(2.0), 0.1, 35.0), 0.5);
        assert_eq!(Compensator::new().update(&params, lag(2.5), 0.1, 35.0), 0.0);
        // An infinite lag (a broken rudder signal) is beyond any limit.
        let infinite = lag(f64::INFINITY);
        assert_eq!(Compensator::new().update(&params, infinite, 0.1, 35.0), 0.0);
        let widening_down = CompensatorSample {
            residual_deg: 0.5,
            ..lag(f64::NEG_INFINITY)
        };
        assert_eq!(
            Compensator::new().update(&params, widening_down, 0.1, 35.0),
            0.0
        );
    }

    #[test]
    fn reset_forgets_c_and_the_previous_residual() {
        let params = on(CompensatorKind::C2);
        let mut comp = Compensator::new();
        comp.update(&params, sample(1.0, 0.0), 0.1, 35.0);
        comp.update(&params, sample(2.0, 0.0), 0.1, 35.0);
        assert_eq!(comp.c_deg(), -params.gain_c2);
        comp.reset();
        assert_eq!(comp, Compensator::new());
        // No d(t-1) after a reset: the first residual is no jump.
        assert_eq!(comp.update(&params, sample(4.0, 0.0), 0.1, 35.0), 0.0);
    }

    #[test]
    fn c2_asks_nothing_of_a_zero_residual() {
        // sgn(0) = 0: a residual that falls to zero (of either sign) moves nothing, however
        // large the change; one just beside zero moves by the full k2 change^2.
        let params = on(CompensatorKind::C2);
        for zero in [0.0, -0.0] {
            let mut comp = Compensator::new();
            comp.update(&params, sample(1.0, 0.0), 0.1, 35.0);
            assert_eq!(comp.update(&params, sample(zero, 0.0), 0.1, 35.0), 0.0);
        }
        let mut comp = Compensator::new();
        comp.update(&params, sample(1.0, 0.0), 0.1, 35.0);
        // The change, -1 - MIN_POSITIVE, rounds to -1.
        let just_below_zero = sample(-f64::MIN_POSITIVE, 0.0);
        assert_eq!(
            comp.update(&params, just_below_zero, 0.1, 35.0),
            params.gain_c2
        );
    }

    #[test]
    fn validation_names_the_field() {
        let bad = CompensatorParams {
            gain_c1: -1.0,
            ..CompensatorParams::default()
        };
        assert_eq!(bad.validate().unwrap_err().parameter(), "gain_c1");
        let bad = CompensatorParams {
            leak_time_s: Some(0.0),
            ..CompensatorParams::default()
        };
        assert_eq!(bad.validate().unwrap_err().parameter(), "leak_time_s");
        let bad = CompensatorParams {
            bound_deg: f64::NAN,
            ..CompensatorParams::default()
        };
        assert_eq!(bad.validate().unwrap_err().parameter(), "bound_deg");
    }
}
