//! Two-loop electro-hydraulic ship steering gear (the actuator of the steering loop).
//!
//! The model follows the "two-loop" steering gear of Omerdic, Roberts and Vukic (IFAC 2002,
//! Section 2 and Table 1): a telemotor position servo driven by a three-position relay, in series
//! with a rudder servo whose rate is limited by a proportional band. Faults are abrupt reductions
//! of the two direct-path gains (Section 3, "Faults in actuator").
//!
//! # Units and sign
//!
//! Everything is SI, at the API and inside: angles in rad, rates in rad/s, time in s. The
//! paper's degree values are only the defaults (see [`deg`]). There is no sign inversion in the
//! gear: a positive commanded angle `delta_c` produces a positive rudder angle `delta`.
//!
//! # Equations
//!
//! ```text
//! delta_c_sat = clamp(delta_c, -hard_over, +hard_over)
//!
//! loop 1, telemotor:  e1 = delta_c_sat - delta_t
//!                     s  = relay(e1) in {-1, 0, +1}
//!                     d(delta_t)/dt = K1_eff * s                      K1 = 4 deg/s
//!
//! loop 2, rudder:     e2 = delta_t - delta
//!                     d(delta)/dt = K2_eff * sat(e2, -PB, +PB)        K2 = N / PB = 5/7 1/s
//!
//! faults:             K_i_eff = f_i * K_i for t >= t_i, K_i otherwise
//!
//! output:             delta_out = delta + offset for t >= t_offset, delta otherwise
//! ```
//!
//! The rudder offset fault ([`RudderOffset`], not in the paper) is a tiller slipped on the
//! rudder stock: the gear's loops, whose feedback is on the tiller, do not see it, while the
//! rudder and the rudder angle indicator on the stock do. To the paper's residual it looks
//! exactly like a bias of the rudder angle sensor of the same size, which is why it is here: the
//! B7-1 experiment sets the two side by side.
//!
//! The rate limiter of the rudder servo is modelled as the proportional band *in front of* the
//! gain `K2`, i.e. `K2 * sat(e2, PB)` rather than `sat(K2 * e2, N)`. Both are the same for a
//! healthy gear (the maximum rudder rate is `N`), but after a `K2` fault the maximum rate becomes
//! `f2 * N`: the fault models a weaker hydraulic pump, which lowers the top speed as well as the
//! small-signal gain.
//!
//! The relay has memory (hysteresis). With thresholds `a_on > a_off >= 0`:
//!
//! ```text
//! s =  0:  -> +1 if e1 >= a_on,  -> -1 if e1 <= -a_on
//! s = +1:  -> -1 if e1 <= -a_on, else -> 0 if e1 <= a_off
//! s = -1:  -> +1 if e1 >= a_on,  else -> 0 if e1 >= -a_off
//! ```
//!
//! How the paper's dead band `DB` and hysteresis `H` map onto the thresholds is not certain (the
//! figure is missing), so it is a parameter, [`RelayConvention`]:
//! [`RelayConvention::CentredHysteresis`] (default) uses `a_on = (DB + H)/2`,
//! `a_off = (DB - H)/2` (0.9 deg and 0.1 deg); [`RelayConvention::DeadBandEdge`] uses
//! `a_on = DB`, `a_off = DB - H` (1.0 deg and 0.2 deg).
//!
//! Consequences: a command step smaller than `a_on` moves nothing; after the telemotor has moved
//! it stops exactly at `|e1| = a_off`, so the static rudder error tends to `a_off`; the sustained
//! slew rate is `min(K1, N)` (4 deg/s healthy); inside the proportional band the rudder lags the
//! telemotor with time constant `1/K2` = 1.4 s.
//!
//! # Integration
//!
//! With the command held constant over a step (zero-order hold, as in FMI co-simulation) the
//! dynamics are piecewise linear: the telemotor moves at a constant speed and `e2` either ramps
//! (rudder saturated) or relaxes exponentially (inside the band). [`SteeringGear::step`] locates
//! every event inside the step in closed form (relay switch-off, band entry and exit, fault
//! instants) and evaluates the exact solution between them, so the result does not depend on how
//! the time axis is cut into steps (up to rounding, about 1e-13 rad). The model time is the
//! start time plus the sum of the step sizes, accumulated with compensated summation so that
//! ten thousand 1 ms steps land on the same instant as one 10 s step.
//!
//! ```
//! use steering_gear::{Faults, SteeringGear, SteeringGearParams, deg};
//!
//! let mut gear = SteeringGear::new(SteeringGearParams::default(), Faults::NONE, 0.0, 0.0, 0.0)?;
//! gear.step(deg(10.0), 20.0);
//! // The telemotor parks a_off = 0.1 deg short of the command; the rudder follows it.
//! assert!((gear.rudder_angle() - deg(9.9)).abs() < deg(0.01));
//! # Ok::<(), steering_gear::ParamError>(())
//! ```

mod gear;
mod params;

pub use gear::SteeringGear;
pub use model_params::ParameterError;
pub use params::{Faults, ParamError, RelayConvention, RudderOffset, SteeringGearParams};

/// Converts an angle given in degrees to radians: `deg(35.0)` reads "35 degrees".
///
/// Also usable for rates: `deg(4.0)` is 4 deg/s expressed in rad/s.
#[must_use]
pub fn deg(degrees: f64) -> f64 {
    degrees.to_radians()
}

/// Converts an angle (or rate) in radians to degrees, for reporting.
#[must_use]
pub fn to_deg(radians: f64) -> f64 {
    radians.to_degrees()
}
