//! The steering gear state and its exact event-locating integrator.

use model_params::finite;
use serde::{Deserialize, Serialize};

use crate::params::{Faults, ParamError, RudderOffset, SteeringGearParams};

/// Upper bound on events handled inside one step. The structure of the dynamics allows at most
/// about a dozen (one relay switch-off, two fault instants, two band crossings per constant-gain
/// segment); the bound only guarantees termination should rounding ever defeat that reasoning.
const MAX_EVENTS_PER_STEP: usize = 64;

/// Two-loop steering gear: telemotor position servo with a three-position relay, in series with
/// a rate-limited rudder servo. See the [crate documentation](crate) for the equations.
///
/// The state is the telemotor position `delta_t`, the rudder lag `e2 = delta_t - delta` and the
/// relay state. Storing the lag rather than the rudder angle lets a band crossing set
/// `e2 = ±PB` exactly, which the switching logic then sees unambiguously.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteeringGear {
    params: SteeringGearParams,
    faults: Faults,
    time: f64,
    /// Rounding error of `time` (compensated summation), so that many small steps add up to
    /// the same time as one large step.
    time_residual: f64,
    telemotor: f64,
    lag: f64,
    relay: i8,
    /// The last command, already saturated to the hard-over limit.
    command: f64,
    /// A slipped tiller: outside the gear's loops, on its output only.
    #[serde(default)]
    rudder_offset: RudderOffset,
}

/// Where the rudder servo is relative to its proportional band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Band {
    Linear,
    SaturatedPositive,
    SaturatedNegative,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Event {
    RelayOff,
    /// The lag reaches this band edge (`±PB`).
    BandEdge(f64),
    /// A gain changes at this absolute time.
    Fault(f64),
}

/// The constants of one event-free piece of the trajectory.
#[derive(Clone, Copy, Debug)]
struct Segment {
    /// Telemotor speed `K1_eff * s`.
    speed: f64,
    /// `K2_eff`.
    k2: f64,
    /// `PB`.
    pb: f64,
    band: Band,
}

impl Segment {
    fn new(speed: f64, k2: f64, pb: f64, lag: f64) -> Self {
        // On the band edge the rate of e2 is the same in both regimes (speed - k2*PB), so its
        // sign decides: outward keeps/enters saturation, inward or zero is the linear regime.
        // The same expressions are used for the crossing conditions below, so a lag snapped
        // to the edge never produces a zero-length crossing back.
        let band = if lag > pb || (lag == pb && speed - k2 * pb > 0.0) {
            Band::SaturatedPositive
        } else if lag < -pb || (lag == -pb && speed + k2 * pb < 0.0) {
            Band::SaturatedNegative
        } else {
            Band::Linear
        };
        Self {
            speed,
            k2,
            pb,
            band,
        }
    }

    /// Time until the lag reaches a band edge, with that edge.
    fn band_crossing(&self, lag: f64) -> Option<(f64, f64)> {
        let Self { speed, k2, pb, .. } = *self;
        match self.band {
            Band::Linear => {
                // e2(tau) = e* + (e2_0 - e*) exp(-k2 tau), e* = speed/k2, leaves the band only
                // if e* lies outside. Written with ln_1p of a positive argument so the time is
                // accurate and never negative even when e2_0 is close to the edge.
                let up = speed - k2 * pb;
                let down = speed + k2 * pb;
                if up > 0.0 && lag < pb {
                    let tau = if k2 > 0.0 {
                        (k2 * (pb - lag) / up).ln_1p() / k2
                    } else {
                        (pb - lag) / speed
                    };
                    Some((tau, pb))
                } else if down < 0.0 && lag > -pb {
                    let tau = if k2 > 0.0 {
                        (k2 * (lag + pb) / -down).ln_1p() / k2
                    } else {
                        (lag + pb) / -speed
                    };
                    Some((tau, -pb))
                } else {
                    None
                }
            }
            Band::SaturatedPositive => {
                let drift = speed - k2 * pb;
                (drift < 0.0).then(|| (((lag - pb) / -drift).max(0.0), pb))
            }
            Band::SaturatedNegative => {
                let drift = speed + k2 * pb;
                (drift > 0.0).then(|| (((-pb - lag) / drift).max(0.0), -pb))
            }
        }
    }

    /// Exact solution after `tau`: new (telemotor, lag).
    fn advance(&self, telemotor: f64, lag: f64, tau: f64) -> (f64, f64) {
        let telemotor = telemotor + self.speed * tau;
        let lag = match self.band {
            // e2(tau) = e2_0 + (speed - k2 e2_0) (1 - exp(-k2 tau)) / k2, via expm1 so that
            // short sub-intervals and k2 -> 0 stay accurate.
            Band::Linear => {
                let phi = if self.k2 > 0.0 {
                    -(-self.k2 * tau).exp_m1() / self.k2
                } else {
                    tau
                };
                lag + (self.speed - self.k2 * lag) * phi
            }
            Band::SaturatedPositive => lag + (self.speed - self.k2 * self.pb) * tau,
            Band::SaturatedNegative => lag + (self.speed + self.k2 * self.pb) * tau,
        };
        (telemotor, lag)
    }
}

/// The relay's switching rule with memory.
fn relay_next(state: i8, e: f64, a_on: f64, a_off: f64) -> i8 {
    match state {
        1 if e <= -a_on => -1,
        1 if e <= a_off => 0,
        1 => 1,
        -1 if e >= a_on => 1,
        -1 if e >= -a_off => 0,
        -1 => -1,
        _ if e >= a_on => 1,
        _ if e <= -a_on => -1,
        _ => 0,
    }
}

impl SteeringGear {
    /// A gear at rest at `start_time` with the given telemotor and rudder positions (rad) and
    /// the relay off. The held command starts at the (saturated) telemotor position, so nothing
    /// moves until [`step`](Self::step) supplies a command.
    ///
    /// # Errors
    /// Invalid parameters or faults, or a non-finite start value.
    pub fn new(
        params: SteeringGearParams,
        faults: Faults,
        start_time: f64,
        telemotor0: f64,
        rudder0: f64,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        faults.validate()?;
        finite("start_time", start_time)?;
        finite("telemotor0", telemotor0)?;
        finite("rudder0", rudder0)?;
        Ok(Self {
            params,
            faults,
            time: start_time,
            time_residual: 0.0,
            telemotor: telemotor0,
            lag: telemotor0 - rudder0,
            relay: 0,
            command: telemotor0.clamp(-params.hard_over, params.hard_over),
            rudder_offset: RudderOffset::NONE,
        })
    }

    /// Advances the model by `dt` with `commanded_rudder` (rad) held constant over the step.
    ///
    /// The command is saturated to `±hard_over`; a NaN command is ignored (the previous one is
    /// held). Every event inside the step is located exactly, so splitting a step into smaller
    /// ones with the same command gives the same result up to rounding. `dt` must be positive
    /// and finite; other values leave the model unchanged.
    pub fn step(&mut self, commanded_rudder: f64, dt: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        if !commanded_rudder.is_nan() {
            let h = self.params.hard_over;
            self.command = commanded_rudder.clamp(-h, h);
        }
        // Neumaier two-sum: t_end + residual is the exact start + sum of all dt.
        let increment = dt + self.time_residual;
        let t_end = self.time + increment;
        let applied = t_end - self.time;
        let residual = (self.time - (t_end - applied)) + (increment - applied);
        // A new command acts at once: the relay reacts to it before anything moves.
        self.update_relay();

        let a_off = self.params.switch_off_threshold();
        let mut events = 0;
        while self.time < t_end {
            let horizon = t_end - self.time;
            let s = f64::from(self.relay);
            let k1 = self.k1_effective();
            let seg = Segment::new(
                k1 * s,
                self.k2_effective(),
                self.params.proportional_band,
                self.lag,
            );

            let mut next: Option<(f64, Event)> = None;
            let mut consider = |tau: f64, event: Event| {
                if tau <= horizon && next.is_none_or(|(best, _)| tau < best) {
                    next = Some((tau, event));
                }
            };
            if self.relay != 0 && k1 > 0.0 {
                // The relay is on, so e1 moves linearly towards the switch-off threshold; the
                // opposite switch-on threshold lies beyond it and cannot come first.
                let e1 = self.command - self.telemotor;
                let distance = if self.relay > 0 {
                    e1 - a_off
                } else {
                    -a_off - e1
                };
                consider(distance.max(0.0) / k1, Event::RelayOff);
            }
            if let Some((tau, edge)) = seg.band_crossing(self.lag) {
                consider(tau, Event::BandEdge(edge));
            }
            for t_fault in [self.faults.t1, self.faults.t2] {
                if t_fault > self.time && t_fault < t_end {
                    consider(t_fault - self.time, Event::Fault(t_fault));
                }
            }
            debug_assert!(
                events < MAX_EVENTS_PER_STEP,
                "event bound reached at t = {}",
                self.time
            );
            if events >= MAX_EVENTS_PER_STEP {
                // Finish the step without further events rather than loop.
                next = None;
            }

            match next {
                Some((tau, event)) => {
                    events += 1;
                    (self.telemotor, self.lag) = seg.advance(self.telemotor, self.lag, tau);
                    match event {
                        // Land exactly on the threshold/edge/instant so the new discrete state
                        // is consistent and the same event cannot fire again (no chatter).
                        Event::RelayOff => {
                            self.telemotor = self.command - s * a_off;
                            self.relay = 0;
                            self.time += tau;
                        }
                        Event::BandEdge(edge) => {
                            self.lag = edge;
                            self.time += tau;
                        }
                        Event::Fault(t_fault) => self.time = t_fault,
                    }
                }
                None => {
                    (self.telemotor, self.lag) = seg.advance(self.telemotor, self.lag, horizon);
                    self.time = t_end;
                }
            }
        }
        self.time = t_end;
        self.time_residual = residual;
        // A switch-off that rounding put just past the step end is taken here, so the reported
        // relay state and telemotor speed match the state.
        self.update_relay();
    }

    fn update_relay(&mut self) {
        let e1 = self.command - self.telemotor;
        self.relay = relay_next(
            self.relay,
            e1,
            self.params.switch_on_threshold(),
            self.params.switch_off_threshold(),
        );
    }

    /// Model time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the model time (e.g. to re-align with the master's communication point). Fault
    /// instants are absolute times, so this also decides which gains are active.
    ///
    /// # Errors
    /// A non-finite time.
    pub fn set_time(&mut self, time: f64) -> Result<(), ParamError> {
        finite("time", time)?;
        self.time = time;
        self.time_residual = 0.0;
        Ok(())
    }

    /// Rudder angle `delta`, rad: where the gear puts the rudder, plus a rudder offset fault
    /// once it is active (a zero offset adds nothing, not even to the sign of a zero).
    #[must_use]
    pub fn rudder_angle(&self) -> f64 {
        let gear = self.telemotor - self.lag;
        match self.rudder_offset.at(self.time) {
            0.0 => gear,
            offset => gear + offset,
        }
    }

    /// The rudder offset fault.
    #[must_use]
    pub fn rudder_offset(&self) -> &RudderOffset {
        &self.rudder_offset
    }

    /// Replaces the rudder offset fault; allowed at any time. It acts on the rudder angle from
    /// its onset on, at the communication points (it has no dynamics of its own).
    ///
    /// # Errors
    /// A non-finite field; the old offset is kept.
    pub fn set_rudder_offset(&mut self, offset: RudderOffset) -> Result<(), ParamError> {
        offset.validate()?;
        self.rudder_offset = offset;
        Ok(())
    }

    /// Telemotor position `delta_t`, rad.
    #[must_use]
    pub fn telemotor_position(&self) -> f64 {
        self.telemotor
    }

    /// Rudder rate `d(delta)/dt = K2_eff * sat(e2, PB)` at the current state and time, rad/s.
    #[must_use]
    pub fn rudder_rate(&self) -> f64 {
        let pb = self.params.proportional_band;
        self.k2_effective() * self.lag.clamp(-pb, pb)
    }

    /// Telemotor speed `d(delta_t)/dt = K1_eff * s` at the current state and time, rad/s.
    #[must_use]
    pub fn telemotor_speed(&self) -> f64 {
        self.k1_effective() * f64::from(self.relay)
    }

    /// Relay state `s` in {-1, 0, +1}.
    #[must_use]
    pub fn relay_state(&self) -> i8 {
        self.relay
    }

    /// The command currently held, after saturation to `±hard_over`, rad.
    #[must_use]
    pub fn commanded_rudder(&self) -> f64 {
        self.command
    }

    /// Telemotor gain `f1 * K1` or `K1` at the current time, rad/s.
    #[must_use]
    pub fn k1_effective(&self) -> f64 {
        self.faults.factor1(self.time) * self.params.k1()
    }

    /// Rudder gain `f2 * K2` or `K2` at the current time, 1/s.
    #[must_use]
    pub fn k2_effective(&self) -> f64 {
        self.faults.factor2(self.time) * self.params.k2()
    }

    /// The fault settings.
    #[must_use]
    pub fn faults(&self) -> &Faults {
        &self.faults
    }

    /// Replaces the fault settings; allowed at any time. A fault whose onset `t_i` lies in the
    /// past acts at once (also on [`rudder_rate`](Self::rudder_rate)), one in the future at
    /// exactly `t_i`, even inside a step.
    ///
    /// # Errors
    /// Invalid faults; the old ones are kept.
    pub fn set_faults(&mut self, faults: Faults) -> Result<(), ParamError> {
        faults.validate()?;
        self.faults = faults;
        Ok(())
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &SteeringGearParams {
        &self.params
    }

    /// Replaces the parameters (e.g. during FMU initialisation). The held command is
    /// re-saturated to the new hard-over limit; the relay reacts at the next step.
    ///
    /// # Errors
    /// Invalid parameters; the old ones are kept.
    pub fn set_params(&mut self, params: SteeringGearParams) -> Result<(), ParamError> {
        params.validate()?;
        self.params = params;
        self.command = self.command.clamp(-params.hard_over, params.hard_over);
        Ok(())
    }

    /// Overwrites the continuous state (telemotor and rudder angle, rad) and the relay state.
    ///
    /// # Errors
    /// A non-finite angle or a relay state outside {-1, 0, +1}; nothing is changed then.
    pub fn set_state(&mut self, telemotor: f64, rudder: f64, relay: i8) -> Result<(), ParamError> {
        finite("telemotor", telemotor)?;
        finite("rudder", rudder)?;
        if !(-1..=1).contains(&relay) {
            return Err(ParamError::RelayState(relay));
        }
        self.telemotor = telemotor;
        self.lag = telemotor - rudder;
        self.relay = relay;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relay_transitions() {
        let (on, off) = (0.9, 0.1);
        // From off: only the switch-on thresholds matter.
        assert_eq!(relay_next(0, 0.89, on, off), 0);
        assert_eq!(relay_next(0, 0.9, on, off), 1);
        assert_eq!(relay_next(0, -0.9, on, off), -1);
        assert_eq!(relay_next(0, -0.89, on, off), 0);
        // From +1: stays on until a_off (hysteresis), reverses beyond -a_on.
        assert_eq!(relay_next(1, 0.11, on, off), 1);
        assert_eq!(relay_next(1, 0.1, on, off), 0);
        assert_eq!(relay_next(1, -0.5, on, off), 0);
        assert_eq!(relay_next(1, -0.9, on, off), -1);
        // From -1, mirrored.
        assert_eq!(relay_next(-1, -0.11, on, off), -1);
        assert_eq!(relay_next(-1, -0.1, on, off), 0);
        assert_eq!(relay_next(-1, 0.5, on, off), 0);
        assert_eq!(relay_next(-1, 0.9, on, off), 1);
    }

    #[test]
    fn relay_result_is_a_fixed_point() {
        // One evaluation is enough: re-evaluating with the same error never switches again.
        let (on, off) = (0.9, 0.1);
        for state in [-1, 0, 1] {
            for i in -300..=300 {
                let e = f64::from(i) * 0.01;
                let s = relay_next(state, e, on, off);
                assert_eq!(relay_next(s, e, on, off), s, "state {state}, e {e}");
            }
        }
    }

    #[test]
    fn band_edge_snapping_never_recrosses() {
        let (k2, pb) = (5.0 / 7.0, 0.12);
        for speed in [-0.2, -0.0857, -0.05, 0.0, 0.05, k2 * pb, 0.0857, 0.2] {
            for edge in [pb, -pb] {
                let seg = Segment::new(speed, k2, pb, edge);
                if let Some((tau, target)) = seg.band_crossing(edge) {
                    assert!(
                        tau > 0.0 && target != edge,
                        "speed {speed}, edge {edge}: crossing back after {tau}"
                    );
                }
            }
        }
    }

    #[test]
    fn linear_crossing_time_lands_on_the_edge() {
        let (k2, pb) = (0.3, 0.12);
        let seg = Segment::new(0.07, k2, pb, 0.01);
        assert_eq!(seg.band, Band::Linear);
        let (tau, edge) = seg.band_crossing(0.01).unwrap();
        assert_eq!(edge, pb);
        let (_, lag) = seg.advance(0.0, 0.01, tau);
        assert!((lag - pb).abs() < 1e-15, "lag {lag}");
    }
}
