//! Beyond the paper: a consistency check that tells a rudder **sensor** fault from an
//! **actuator** fault, and blocks the compensator when the sensor is at fault.
//!
//! # Why the residual cannot do it
//!
//! The compensator's residual `d = delta_m - delta_hat` compares the measured rudder with what
//! a healthy gear would do. A rudder sensor that reads 3 deg too much and a rudder that really
//! sits 3 deg off (a tiller slipped on the stock: the gear's own loops do not see it, the
//! sensor on the stock does) give the same `d`, and C1 answers both with the same `c`. In the
//! first case it moves a healthy gear 3 deg away from where the autopilot wants it.
//!
//! # The analytical redundancy used
//!
//! The ship answers the rudder it really has. Passed through a model of the hull, the measured
//! rudder predicts a yaw rate; the gyro (or, at sea, the wave filter's low-frequency estimate)
//! measures it. With a true rudder offset the sensor reads the rudder the ship answers, and
//! the two agree; with a sensor bias `beta` the prediction runs `K beta` ahead of the ship for
//! as long as the bias lasts, whatever the autopilot and the compensator do with the command.
//!
//! # The equations (SI: rad, rad/s, s; one step per controller sample `Ts`)
//!
//! ```text
//! r^(k+1)  = a r^(k) + (1 - a) K (delta_m(k) + b^(k))      a = exp(-Ts/T): Nomoto, exact
//! e(k)     = r^(k) - r_y(k)                                 the consistency residual, rad/s
//! g+(k)    = max(0, g+(k-1) + (e(k) - nu) Ts)               two-sided CUSUM, rad
//! g-(k)    = max(0, g-(k-1) + (-e(k) - nu) Ts)              (both 0 until armed)
//! b^(k+1)  = b^(k) - (Ts / tau) e(k) / K                    trim, only while g+ = g- = 0
//! fault    = max(g+, g-) > h                                latched
//! ```
//!
//! * `K`, `T` are the wave filter's Nomoto gain and time constant (the Mariner's, fitted from a
//!   10/10 zig-zag at 15 kn); `delta_m` the measured rudder; `r_y` the measured yaw rate with
//!   the wave filter off and the filter's `r_lf` with it on (at sea the gyro carries the
//!   wave-frequency yaw rate, which no rudder explains).
//! * **Sign:** `e > 0` when the measured rudder says the ship should turn to starboard faster
//!   than it does: a positive rudder sensor bias drives `e` toward `+K beta`.
//! * **Trim `b^`**: the rudder offset the ship needs to hold `r = 0` (the hull's asymmetry, the
//!   mean wind and wave drift, the drift angle), a rudder angle in rad, so that
//!   `r = K (delta + b)` holds in the steady state. A constant bias of the sensor cannot be
//!   told from a trim: only a *change* of the relation between rudder and yaw is detected. The
//!   trim adapts with the time constant `tau` (`trim_time`); the loop of the trim and the
//!   Nomoto lag has the characteristic polynomial `T s^2 + s + 1/tau` (relative damping
//!   `sqrt(tau/T)/2`: 0.71 with the default 48 s). At sea the rudder the ship needs wanders by
//!   degrees within minutes (gusts of a 20 m/s wind, the drift, the speed the ship loses in
//!   waves), so the trim must be quick; a quick trim would learn a fault as fast, so it is
//!   **frozen while the CUSUM statistic is above zero**, i.e. while evidence of a fault is being
//!   gathered. In healthy running the statistic is zero most of the time and the trim follows.
//! * **Arming:** the check starts as on a steady course (`r^ = r_y`, `b^ = r_y/K - delta_m`),
//!   and makes no decision for the first `arming_time` while the trim settles: after a start
//!   the ship needs a trim it has not found yet (at sea the speed drops from 15 kn to about
//!   12.5 kn over the first minutes, and the rudder the wind asks for grows with it). Armed
//!   early, the freeze would hold a trim that is still wrong and the statistic would run away.
//! * **Decision: a CUSUM** (Page 1954). For a shift of the mean of a noisy signal, the CUSUM
//!   with the allowance `nu` at half the shift to be detected is the detector with the
//!   shortest worst-case delay for a given mean time between false alarms (Lorden 1971). Its
//!   statistic is here an angle: the heading the ship has *not* turned although the measured
//!   rudder said it would, beyond the allowance. A windowed threshold on `e` would either need
//!   a long window (slow) or alarm on one gust; the CUSUM integrates a lasting discrepancy and
//!   forgets short ones. A 3 deg bias gives `K beta = 2.8e-3 rad/s` with the Mariner's
//!   default model; the allowance `nu = 1.2e-3 rad/s` sits a little under half of that, and
//!   the threshold `h = 5 deg` sets the trade between the false-alarm rate and the delay. The
//!   defaults were chosen on sea state 5 (`experiments/sea-ss5`, Kalman filter, wave seeds 101
//!   to 120, a +3 deg bias or offset at 300 s), over a grid of `tau`, `nu`, `h` and the arming
//!   time; the figures on seeds 1 to 100 are in the FMU documentation.
//! * **Latched:** a detected fault stays until the controller is reset or the check is
//!   switched off; the sensor does not heal by itself.
//!
//! # What it can and cannot tell apart
//!
//! It separates a change of the rudder *sensor* (bias step, and a stuck sensor while the
//! rudder moves) from faults of the *actuator* that the sensor sees (rudder offset, slow or
//! weak gear: the ship still answers the measured rudder). It cannot tell a sensor bias that
//! was there from the start from a trim, nor a slowly drifting sensor (slower than `tau`) from
//! a change of the wind. A yaw moment that appears as a step (a sudden wind shift, a towline)
//! looks like a sensor fault of the opposite sign. A fault of the gyro also breaks the
//! consistency: the check then reports a rudder sensor fault that is a gyro fault.

use model_params::{non_negative, positive};
use serde::{Deserialize, Serialize};

use crate::error::RcsError;

/// The settings of the consistency check, SI.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SensorCheckParams {
    /// The check runs and may block the compensator. Off by default: the controller is then
    /// bit for bit the controller without the check.
    pub on: bool,
    /// CUSUM threshold `h`, rad: how much heading the ship may fall behind (or run ahead of)
    /// the measured rudder's prediction, beyond the allowance, before the sensor is declared
    /// faulty.
    pub threshold: f64,
    /// CUSUM allowance `nu`, rad/s: the yaw-rate discrepancy that is tolerated for ever
    /// (model error, gusts).
    pub allowance: f64,
    /// Time constant `tau` of the trim adaptation, s.
    pub trim_time: f64,
    /// No decision before this time after the check started, s (the trim adapts meanwhile).
    pub arming_time: f64,
}

impl Default for SensorCheckParams {
    fn default() -> Self {
        Self {
            on: false,
            threshold: 5.0_f64.to_radians(),
            allowance: 1.2e-3,
            trim_time: 48.0,
            arming_time: 200.0,
        }
    }
}

impl SensorCheckParams {
    /// Checks every setting (whether the check is on or off, so that a bad value is refused
    /// when it is set).
    ///
    /// # Errors
    /// The first offending field, named as the FMU names it.
    pub fn validate(&self) -> Result<(), RcsError> {
        positive("check_threshold", self.threshold)?;
        non_negative("check_allowance", self.allowance)?;
        positive("trim_time", self.trim_time)?;
        non_negative("arming_time", self.arming_time)?;
        Ok(())
    }
}

/// What the check reports at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorCheckReport {
    /// The consistency residual `e = r^ - r_y`, rad/s.
    pub residual: f64,
    /// The larger of the two CUSUM statistics, rad.
    pub statistic: f64,
    /// A rudder sensor fault has been detected (latched).
    pub fault: bool,
}

/// The running state of the check.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorCheck {
    state: Option<CheckState>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct CheckState {
    /// Predicted yaw rate `r^`, rad/s.
    predicted_yaw_rate: f64,
    /// Trim `b^`, rad.
    trim: f64,
    /// CUSUM statistics `g+`, `g-`, rad.
    upper: f64,
    lower: f64,
    /// Time since the check started, s.
    elapsed: f64,
    fault: bool,
    last: SensorCheckReport,
}

/// The Nomoto model the check predicts with: `T r' + r = K (delta + b)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NomotoModel {
    /// Gain `K`, 1/s.
    pub gain: f64,
    /// Time constant `T`, s.
    pub time_constant: f64,
}

impl SensorCheck {
    /// Not started: the first [`sample`](Self::sample) starts it.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Back to not started.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// Whether a fault has been detected.
    #[must_use]
    pub fn fault(&self) -> bool {
        self.state.as_ref().is_some_and(|s| s.fault)
    }

    /// The trim `b^`, rad, once started.
    #[must_use]
    pub fn trim(&self) -> Option<f64> {
        self.state.as_ref().map(|s| s.trim)
    }

    /// One sample with the measured rudder `delta_m` (rad) and the yaw rate `yaw_rate` (rad/s)
    /// the check compares with. A non-finite input skips the sample: the state holds and the
    /// last report is repeated.
    pub fn sample(
        &mut self,
        params: &SensorCheckParams,
        model: NomotoModel,
        ts: f64,
        delta_m: f64,
        yaw_rate: f64,
    ) -> SensorCheckReport {
        if !(delta_m.is_finite() && yaw_rate.is_finite()) {
            return self.state.as_ref().map(|s| s.last).unwrap_or_default();
        }
        let NomotoModel {
            gain,
            time_constant,
        } = model;
        let state = self.state.get_or_insert_with(|| CheckState {
            predicted_yaw_rate: yaw_rate,
            trim: yaw_rate / gain - delta_m,
            upper: 0.0,
            lower: 0.0,
            elapsed: 0.0,
            fault: false,
            last: SensorCheckReport::default(),
        });
        let residual = state.predicted_yaw_rate - yaw_rate;
        let armed = state.elapsed >= params.arming_time;
        if armed {
            state.upper = (state.upper + (residual - params.allowance) * ts).max(0.0);
            state.lower = (state.lower + (-residual - params.allowance) * ts).max(0.0);
            if state.upper.max(state.lower) > params.threshold {
                state.fault = true;
            }
        }
        // The trim must not learn the fault while the statistic gathers the evidence of it.
        if state.upper.max(state.lower) == 0.0 {
            state.trim -= ts / params.trim_time * residual / gain;
        }
        let a = (-ts / time_constant).exp();
        state.predicted_yaw_rate =
            a * state.predicted_yaw_rate + (1.0 - a) * gain * (delta_m + state.trim);
        state.elapsed += ts;
        state.last = SensorCheckReport {
            residual,
            statistic: state.upper.max(state.lower),
            fault: state.fault,
        };
        state.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: NomotoModel = NomotoModel {
        gain: 0.054,
        time_constant: 24.0,
    };
    const TS: f64 = 0.1;

    fn on() -> SensorCheckParams {
        SensorCheckParams {
            on: true,
            ..SensorCheckParams::default()
        }
    }

    /// Armed well before the faults of [`detection_time`] at 100 s.
    fn armed_at_60_s() -> SensorCheckParams {
        SensorCheckParams {
            arming_time: 60.0,
            ..on()
        }
    }

    /// A first-order Nomoto ship (the check's own model, so that only the fault breaks the
    /// consistency), steered by a proportional rudder on the yaw rate around a trim of
    /// -1.1 deg; `sensor_bias` and `rudder_offset` step in at 100 s. Returns the time of
    /// detection, if any, within `seconds`.
    fn detection_time(sensor_bias: f64, rudder_offset: f64, seconds: f64) -> Option<f64> {
        let mut check = SensorCheck::new();
        let hull_trim = 1.1_f64.to_radians();
        let mut r = 0.0;
        let mut rudder_command = -hull_trim;
        let a = (-TS / MODEL.time_constant).exp();
        let steps = (seconds / TS) as usize;
        for k in 0..steps {
            let t = k as f64 * TS;
            let (bias, offset) = if t >= 100.0 {
                (sensor_bias, rudder_offset)
            } else {
                (0.0, 0.0)
            };
            let rudder = rudder_command + offset;
            let report = check.sample(&armed_at_60_s(), MODEL, TS, rudder + bias, r);
            if report.fault {
                return Some(t);
            }
            r = a * r + (1.0 - a) * MODEL.gain * (rudder + hull_trim);
            // The autopilot's yaw damping and slow integral bring r back to 0.
            rudder_command -= 0.02 * r / MODEL.gain;
        }
        None
    }

    #[test]
    fn a_sensor_bias_step_is_detected_within_two_minutes_and_a_rudder_offset_is_not() {
        // The closed form: e rises to K beta = 2.8e-3 rad/s with the lag T, and the statistic
        // then grows at K beta - nu = 1.6e-3 rad/s to h = 5 deg: about 55 s after a lag of
        // about 20 s.
        let beta = 3_f64.to_radians();
        let bias = detection_time(beta, 0.0, 600.0).expect("the bias is detected");
        assert!((150.0..200.0).contains(&bias), "detected at {bias} s");
        let negative = detection_time(-beta, 0.0, 600.0).expect("a negative bias too");
        assert!(
            (150.0..200.0).contains(&negative),
            "detected at {negative} s"
        );
        assert_eq!(detection_time(0.0, beta, 600.0), None);
        assert_eq!(detection_time(0.0, 0.0, 600.0), None);
    }

    #[test]
    fn the_residual_settles_at_k_times_the_bias_and_is_positive_for_a_positive_bias() {
        // The ship holds r = 0 on its trim; the sensor reads 2 deg more from the start of
        // arming on: the residual rises toward K beta with the Nomoto lag.
        let mut check = SensorCheck::new();
        let params = SensorCheckParams {
            arming_time: 1e6,
            trim_time: 1e9,
            ..on()
        };
        check.sample(&params, MODEL, TS, 0.0, 0.0);
        // No trim adaptation to speak of (tau = 1e9 s): the residual is the Nomoto lag alone.
        let beta = 2_f64.to_radians();
        let mut last = 0.0;
        for _ in 0..(MODEL.time_constant / TS) as usize {
            last = check.sample(&params, MODEL, TS, beta, 0.0).residual;
        }
        let lag_only = MODEL.gain * beta * (1.0 - (-1.0_f64).exp());
        assert!(last > 0.0);
        assert!(
            (last - lag_only).abs() < 0.01 * lag_only,
            "{last} vs {lag_only}"
        );
    }

    #[test]
    fn the_trim_converges_to_what_the_ship_needs() {
        let mut check = SensorCheck::new();
        let hull_trim = 1.1_f64.to_radians();
        // The ship holds r = 0 with the rudder at -hull_trim; the check started as if the
        // rudder at 0 were the trim (it saw the ship turning at start).
        check.sample(&on(), MODEL, TS, 0.0, 0.0);
        for _ in 0..(6000.0 / TS) as usize {
            check.sample(&on(), MODEL, TS, -hull_trim, 0.0);
        }
        let trim = check.trim().unwrap();
        assert!((trim - hull_trim).abs() < 1e-3 * hull_trim, "{trim}");
    }

    #[test]
    fn a_detection_is_latched_and_a_reset_clears_it() {
        let mut check = SensorCheck::new();
        let params = SensorCheckParams {
            arming_time: 0.0,
            ..on()
        };
        check.sample(&params, MODEL, TS, 0.0, 0.0);
        // A yaw rate far from anything the rudder explains.
        for _ in 0..200 {
            check.sample(&params, MODEL, TS, 0.0, -0.05);
        }
        assert!(check.fault());
        for _ in 0..20_000 {
            assert!(check.sample(&params, MODEL, TS, 0.0, 0.0).fault);
        }
        check.reset();
        assert!(!check.fault());
        assert!(!check.sample(&params, MODEL, TS, 0.0, 0.0).fault);
    }

    #[test]
    fn no_decision_while_arming() {
        let mut check = SensorCheck::new();
        let params = SensorCheckParams {
            arming_time: 30.0,
            ..on()
        };
        check.sample(&params, MODEL, TS, 0.0, 0.0);
        for _ in 0..290 {
            let report = check.sample(&params, MODEL, TS, 0.0, -0.05);
            assert!(!report.fault);
            assert_eq!(report.statistic, 0.0);
        }
    }

    #[test]
    fn non_finite_inputs_do_not_reach_the_state() {
        let mut check = SensorCheck::new();
        let params = on();
        check.sample(&params, MODEL, TS, 0.01, 0.0);
        let before = check.clone();
        let report = check.sample(&params, MODEL, TS, f64::NAN, 0.0);
        assert_eq!(check, before);
        assert!(report.residual.is_finite());
        check.sample(&params, MODEL, TS, 0.0, f64::INFINITY);
        assert_eq!(check, before);
    }

    #[test]
    fn bad_settings_are_named() {
        let bad = [
            (
                SensorCheckParams {
                    threshold: 0.0,
                    ..on()
                },
                "check_threshold",
            ),
            (
                SensorCheckParams {
                    allowance: -1e-3,
                    ..on()
                },
                "check_allowance",
            ),
            (
                SensorCheckParams {
                    trim_time: f64::NAN,
                    ..on()
                },
                "trim_time",
            ),
            (
                SensorCheckParams {
                    arming_time: f64::INFINITY,
                    ..on()
                },
                "arming_time",
            ),
        ];
        for (params, name) in bad {
            assert_eq!(params.validate().unwrap_err().parameter(), name);
        }
        assert!(SensorCheckParams::default().validate().is_ok());
    }
}
