//! The fuzzy heading autopilot (FC1 and FC2 of the paper's Fig. 10).
//!
//! The paper does not reproduce its autopilot (it refers to Omerdic et al. 2002 and shows only
//! that a 30 deg course change has no overshoot and that the command looks like an experienced
//! helmsman's). This is our own design with the same inputs and output: a PD-type fuzzy
//! controller (heading error and yaw rate in, rudder command out) plus a slow, gated integral of
//! the heading error that finds the trim rudder the asymmetric Mariner hull needs on a straight
//! course (about -1.1 deg). See [`FuzzyAutopilot`] for the rule base.

use model_params::{ParameterError, at_most, non_negative, positive};
use serde::{Deserialize, Serialize};

use crate::error::RcsError;

/// Number of linguistic labels per variable: NB, NM, NS, ZE, PS, PM, PB.
pub const LABELS: usize = 7;

/// The labels, in order from most negative to most positive.
pub const LABEL_NAMES: [&str; LABELS] = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];

/// Rule table, `RULE_TABLE[i][j]` = output label index for error label `i` and yaw-rate label
/// `j` (indices into [`LABEL_NAMES`]). See [`FuzzyAutopilot`] for the table as text.
pub const RULE_TABLE: [[usize; LABELS]; LABELS] = build_rule_table();

const fn build_rule_table() -> [[usize; LABELS]; LABELS] {
    let mut table = [[0; LABELS]; LABELS];
    let mut i = 0;
    while i < LABELS {
        let mut j = 0;
        while j < LABELS {
            // Output label = error label "minus" yaw-rate label, clipped to NB..PB: the ship
            // should turn toward the set course, and a yaw rate already going that way asks
            // for less rudder ("meet her").
            let k = i as i64 - j as i64 + 3;
            table[i][j] = if k < 0 {
                0
            } else if k > 6 {
                6
            } else {
                k as usize
            };
            j += 1;
        }
        i += 1;
    }
    table
}

/// Parameters of the fuzzy autopilot. Degrees and seconds, because the fuzzy sets are
/// designed in the units a helmsman thinks in; the controller converts at its SI interface.
///
/// [`Default`] is the tuning for the Mariner with the healthy two-loop steering gear at
/// `Ts = 0.1 s` (see the crate documentation for the closed-loop figures it achieves).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AutopilotParams {
    /// Heading error at which the error is "positive big" (PB): `e_n = e / error_scale`,
    /// clipped to [-1, 1], deg.
    pub error_scale_deg: f64,
    /// Yaw rate at which the rate is "positive big": `r_n = r / yaw_rate_scale`, clipped to
    /// [-1, 1], deg/s.
    pub yaw_rate_scale_deg_s: f64,
    /// Rudder command of the output label PB at level 1, deg; the fuzzy part of the command is
    /// `output_scale * f(e_n, r_n)` with `f` in `[-output_levels[2], +output_levels[2]]`.
    pub output_scale_deg: f64,
    /// Output singletons of PS, PM, PB (NS, NM, NB are their negatives, ZE is 0), as fractions
    /// of `output_scale_deg`. Strictly increasing and positive.
    pub output_levels: [f64; 3],
    /// Integral gain: the integral part grows at `integral_gain * e` deg/s (1/s).
    /// 0 disables it.
    pub integral_gain_per_s: f64,
    /// Bound on the integral part, deg (anti-windup).
    pub integral_limit_deg: f64,
    /// The integral runs only while `|e|` is below this, deg, so a course change does not wind
    /// it up (which would cause overshoot); outside the band it holds its value.
    pub integral_band_deg: f64,
    /// The integral pauses while the ship approaches the set course faster than this, deg/s
    /// (`e r > 0`, i.e. the error is shrinking, and `|r|` above this): the PD part is already
    /// bringing her back, and integrating the shrinking error would only wind up a trim of the
    /// wrong sign and cause overshoot. A steady error, or one growing under the hull's bias, is
    /// integrated.
    pub integral_approach_rate_deg_s: f64,
    /// Mechanical rudder limit, deg: the command is saturated at `±hard_over`.
    pub hard_over_deg: f64,
}

impl Default for AutopilotParams {
    fn default() -> Self {
        Self {
            error_scale_deg: 5.5,
            yaw_rate_scale_deg_s: 0.55,
            output_scale_deg: 35.0,
            output_levels: [0.5, 0.85, 1.0],
            integral_gain_per_s: 0.1,
            integral_limit_deg: 5.0,
            integral_band_deg: 3.0,
            integral_approach_rate_deg_s: 0.0,
            hard_over_deg: 35.0,
        }
    }
}

impl AutopilotParams {
    /// Checks that every value is finite, scales and limits are positive, the output levels are
    /// positive and strictly increasing, and the hard-over limit is at most 90 deg.
    ///
    /// # Errors
    /// The first offending field, see [`RcsError`].
    pub fn validate(&self) -> Result<(), RcsError> {
        positive("error_scale_deg", self.error_scale_deg)?;
        positive("yaw_rate_scale_deg_s", self.yaw_rate_scale_deg_s)?;
        positive("output_scale_deg", self.output_scale_deg)?;
        let [ps, pm, pb] = self.output_levels;
        positive("output_levels[0]", ps)?;
        positive("output_levels[1]", pm)?;
        positive("output_levels[2]", pb)?;
        if !(ps < pm && pm < pb) {
            return Err(ParameterError::OutOfRange {
                name: "output_levels",
                value: pm,
                reason: "levels of PS, PM, PB must be strictly increasing",
            }
            .into());
        }
        non_negative("integral_gain_per_s", self.integral_gain_per_s)?;
        non_negative("integral_limit_deg", self.integral_limit_deg)?;
        positive("integral_band_deg", self.integral_band_deg)?;
        non_negative(
            "integral_approach_rate_deg_s",
            self.integral_approach_rate_deg_s,
        )?;
        positive("hard_over_deg", self.hard_over_deg)?;
        at_most(
            "hard_over_deg",
            self.hard_over_deg,
            90.0,
            "a rudder limit must not exceed 90 deg",
        )?;
        Ok(())
    }

    /// The output singleton of label `k` (0 = NB .. 6 = PB), as a fraction of
    /// `output_scale_deg`.
    #[must_use]
    pub fn singleton(&self, label: usize) -> f64 {
        match label {
            0..=2 => -self.output_levels[2 - label],
            3 => 0.0,
            _ => self.output_levels[(label - 4).min(2)],
        }
    }

    /// The static fuzzy map (no integral, no saturation at hard over): the rudder command in
    /// deg for a heading error `e` (deg) and yaw rate `r` (deg/s). This is the control surface.
    #[must_use]
    pub fn fuzzy_command_deg(&self, heading_error_deg: f64, yaw_rate_deg_s: f64) -> f64 {
        let (i, wi) = fuzzify(heading_error_deg / self.error_scale_deg);
        let (j, wj) = fuzzify(yaw_rate_deg_s / self.yaw_rate_scale_deg_s);
        // Product inference over the (at most) 2 x 2 rules that fire, weighted-average
        // defuzzification. The memberships of each input sum to 1, so the weights do too and
        // the result is the bilinear interpolation of the singletons: continuous everywhere,
        // which keeps the command smooth.
        let mut f = 0.0;
        for (di, mi) in [(0, 1.0 - wi), (1, wi)] {
            for (dj, mj) in [(0, 1.0 - wj), (1, wj)] {
                let weight = mi * mj;
                if weight > 0.0 {
                    f += weight * self.singleton(RULE_TABLE[i + di][j + dj]);
                }
            }
        }
        self.output_scale_deg * f
    }

    /// Small-signal gains of the fuzzy map about the origin: `(Kp, Kd)` with
    /// `u ~ Kp e - Kd r` (deg/deg and deg per deg/s = s).
    #[must_use]
    pub fn small_signal_gains(&self) -> (f64, f64) {
        let slope = self.output_scale_deg * self.output_levels[0] * 3.0;
        (
            slope / self.error_scale_deg,
            slope / self.yaw_rate_scale_deg_s,
        )
    }
}

/// Triangular MFs centred at -1, -2/3, ..., 1 on the normalised axis, the outer ones acting as
/// shoulders because the input is clipped to [-1, 1]. Returns the left label index `i` of the
/// cell the value lies in and the membership `w` of label `i + 1` (label `i` has `1 - w`).
/// A NaN input is treated as 0 (ZE) so that a bad sensor value cannot poison the state.
fn fuzzify(normalised: f64) -> (usize, f64) {
    let x = if normalised.is_nan() {
        0.0
    } else {
        normalised.clamp(-1.0, 1.0)
    };
    let position = (x + 1.0) * 3.0; // 0 ..= 6
    let i = (position.floor() as usize).min(LABELS - 2);
    (i, position - i as f64)
}

/// The fuzzy heading autopilot: a PD-type fuzzy map of heading error and yaw rate plus a gated
/// integral, saturated at hard over.
///
/// # Inputs and normalisation
///
/// `e = psi_d - psi` wrapped to ±180 deg and `r` (deg/s, positive to starboard) are scaled to
/// `e_n = e / E` and `r_n = r / R` and clipped to [-1, 1] (`E` =
/// [`AutopilotParams::error_scale_deg`], `R` = [`AutopilotParams::yaw_rate_scale_deg_s`]).
///
/// # Membership functions
///
/// Seven triangles on each normalised axis, NB NM NS ZE PS PM PB, centred at
/// -1, -2/3, -1/3, 0, 1/3, 2/3, 1, each reaching zero at its neighbours' centres; NB and PB are
/// shoulders (the input is clipped). Any input has membership in at most two adjacent labels,
/// summing to 1.
///
/// # Rule table (output label; rows: heading error, columns: yaw rate)
///
/// | e \ r | NB | NM | NS | ZE | PS | PM | PB |
/// |-------|----|----|----|----|----|----|----|
/// | NB    | ZE | NS | NM | NB | NB | NB | NB |
/// | NM    | PS | ZE | NS | NM | NB | NB | NB |
/// | NS    | PM | PS | ZE | NS | NM | NB | NB |
/// | ZE    | PB | PM | PS | ZE | NS | NM | NB |
/// | PS    | PB | PB | PM | PS | ZE | NS | NM |
/// | PM    | PB | PB | PB | PM | PS | ZE | NS |
/// | PB    | PB | PB | PB | PB | PM | PS | ZE |
///
/// Read: "if the heading error is positive small and the ship is not turning, put the rudder
/// positive small"; "if the error is positive small but the ship already swings to starboard at
/// a medium rate, meet her with negative small rudder". Positive rudder gives a positive yaw
/// rate (Mariner convention), so positive error asks for positive rudder.
///
/// # Inference and defuzzification
///
/// Zero-order Sugeno: the output labels are singletons at `U * [-b, -m, -s, 0, s, m, b]`
/// (`U` = [`AutopilotParams::output_scale_deg`], `[s, m, b]` =
/// [`AutopilotParams::output_levels`]); AND is the product; the output is the weighted average.
/// With the complementary triangles this is the bilinear interpolation of the table, a
/// continuous, piecewise-bilinear surface ([`AutopilotParams::fuzzy_command_deg`],
/// [`control_surface`]). With equally spaced levels the surface would be `U (e_n - r_n)`
/// clipped at `±U b`. About the origin it is a PD law with `Kp = U s 3 / E` and
/// `Kd = U s 3 / R` ([`AutopilotParams::small_signal_gains`]); far from it a saturated "turn at
/// a governed yaw rate" law: with the error saturated, the rudder eases off as `r` approaches
/// `R`. That is what a helmsman does in a large course change: put the rudder over, ease it as
/// she swings, meet her as the new course comes up.
///
/// The defaults (`E` = 5.5 deg, `R` = 0.55 deg/s, `U` = 35 deg, levels 0.5, 0.85, 1) make the
/// surface steep about the origin (`Kp` = 9.5 deg/deg, `Kd` = 95 s: with the Nomoto time
/// constant of about 107 s this is a damping ratio of about 0.7) and flat toward hard over.
/// They were tuned in closed loop with the healthy steering gear and the Mariner hull (run
/// A1-1): no overshoot beyond 0.5 deg, 90 % of a 30 deg change within 63 s, course kept to
/// better than 0.1 deg, reversals at least 6.8 s apart.
///
/// # Integral part (beyond the paper's PD-type description)
///
/// The Mariner hull is asymmetric and needs about -1.1 deg of rudder on a straight course; a PD
/// law alone would hold the course with a steady error of that trim over `Kp`, and after a
/// starboard course change that error lies beyond the new course (an overshoot). The integral
/// `I` grows at `Ki e` only while `|e| < integral_band_deg` and the ship is not approaching the
/// set course (`e r > 0` with `|r| > integral_approach_rate_deg_s` pauses it): during the
/// approach the error is positive while the trim to be learnt is negative, so integrating it
/// would wind up the wrong sign. Once the ship drifts past or holds a steady error, the error
/// is integrated. `I` is bounded by `integral_limit_deg` and does not integrate further while
/// the command is saturated at hard over (conditional integration). The command is
/// `clamp(fuzzy + I, ±hard_over)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyAutopilot {
    params: AutopilotParams,
    ts: f64,
    integral_deg: f64,
}

impl FuzzyAutopilot {
    /// An autopilot sampled every `ts` seconds, with the integral part at 0.
    ///
    /// # Errors
    /// Invalid parameters or a non-positive sample time.
    pub fn new(params: AutopilotParams, ts: f64) -> Result<Self, RcsError> {
        params.validate()?;
        positive("ts", ts)?;
        Ok(Self {
            params,
            ts,
            integral_deg: 0.0,
        })
    }

    /// One sample: the rudder command (deg) for heading error `e` (deg, wrapped to ±180 here)
    /// and yaw rate `r` (deg/s). Updates the integral part.
    ///
    /// The command is always finite: a NaN or infinite input counts as ZE in the fuzzy map and
    /// is not integrated, so a sensor dropout cannot pass NaN to the gear or poison the trim.
    pub fn command_deg(&mut self, heading_error_deg: f64, yaw_rate_deg_s: f64) -> f64 {
        let p = &self.params;
        let e = wrap_deg(heading_error_deg);
        let fuzzy = p.fuzzy_command_deg(e, yaw_rate_deg_s);
        let approaching =
            e * yaw_rate_deg_s > 0.0 && yaw_rate_deg_s.abs() > p.integral_approach_rate_deg_s;
        let keeping_course = e.abs() < p.integral_band_deg && !approaching;
        if keeping_course && p.integral_gain_per_s > 0.0 {
            let candidate = (self.integral_deg + p.integral_gain_per_s * e * self.ts)
                .clamp(-p.integral_limit_deg, p.integral_limit_deg);
            let into_saturation = (fuzzy + candidate).abs() > p.hard_over_deg
                && candidate.abs() > self.integral_deg.abs();
            if !into_saturation {
                self.integral_deg = candidate;
            }
        }
        (fuzzy + self.integral_deg).clamp(-p.hard_over_deg, p.hard_over_deg)
    }

    /// The integral part (the learnt trim rudder), deg.
    #[must_use]
    pub fn integral_deg(&self) -> f64 {
        self.integral_deg
    }

    /// Sets the integral part (e.g. to start with a known trim), deg; clipped to its bound.
    pub fn set_integral_deg(&mut self, value: f64) {
        if value.is_finite() {
            let limit = self.params.integral_limit_deg;
            self.integral_deg = value.clamp(-limit, limit);
        }
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &AutopilotParams {
        &self.params
    }

    /// Sample time, s.
    #[must_use]
    pub fn ts(&self) -> f64 {
        self.ts
    }
}

/// Wraps an angle in degrees to (-180, 180].
#[must_use]
pub fn wrap_deg(angle_deg: f64) -> f64 {
    let wrapped = (angle_deg + 180.0).rem_euclid(360.0) - 180.0;
    if wrapped == -180.0 { 180.0 } else { wrapped }
}

/// The fuzzy control surface sampled on a grid (the integral part and the hard-over
/// saturation are not included): `rudder_deg[i][j]` is the command for `heading_error_deg[i]`
/// and `yaw_rate_deg_s[j]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlSurface {
    /// Grid of heading errors, deg.
    pub heading_error_deg: Vec<f64>,
    /// Grid of yaw rates, deg/s.
    pub yaw_rate_deg_s: Vec<f64>,
    /// Command, deg, row per heading error.
    pub rudder_deg: Vec<Vec<f64>>,
}

/// Samples the fuzzy map on an `n_error x n_rate` grid spanning ±`error_span_deg` and
/// ±`rate_span_deg_s` (both grids include the ends; `n < 2` gives the single point 0).
#[must_use]
pub fn control_surface(
    params: &AutopilotParams,
    error_span_deg: f64,
    rate_span_deg_s: f64,
    n_error: usize,
    n_rate: usize,
) -> ControlSurface {
    let grid = |span: f64, n: usize| -> Vec<f64> {
        if n < 2 {
            return vec![0.0];
        }
        (0..n)
            .map(|k| -span + 2.0 * span * k as f64 / (n - 1) as f64)
            .collect()
    };
    let heading_error_deg = grid(error_span_deg, n_error);
    let yaw_rate_deg_s = grid(rate_span_deg_s, n_rate);
    let rudder_deg = heading_error_deg
        .iter()
        .map(|&e| {
            yaw_rate_deg_s
                .iter()
                .map(|&r| params.fuzzy_command_deg(e, r))
                .collect()
        })
        .collect();
    ControlSurface {
        heading_error_deg,
        yaw_rate_deg_s,
        rudder_deg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_table_is_the_documented_one() {
        let text = [
            "ZE NS NM NB NB NB NB",
            "PS ZE NS NM NB NB NB",
            "PM PS ZE NS NM NB NB",
            "PB PM PS ZE NS NM NB",
            "PB PB PM PS ZE NS NM",
            "PB PB PB PM PS ZE NS",
            "PB PB PB PB PM PS ZE",
        ];
        for (i, row) in text.iter().enumerate() {
            let labels: Vec<&str> = RULE_TABLE[i].iter().map(|&k| LABEL_NAMES[k]).collect();
            assert_eq!(labels.join(" "), *row, "row {}", LABEL_NAMES[i]);
        }
    }

    #[test]
    fn surface_is_odd_monotone_and_matches_the_singletons_at_the_grid() {
        let p = AutopilotParams::default();
        for (i, row) in RULE_TABLE.iter().enumerate() {
            for (j, &label) in row.iter().enumerate() {
                let e = (i as f64 / 3.0 - 1.0) * p.error_scale_deg;
                let r = (j as f64 / 3.0 - 1.0) * p.yaw_rate_scale_deg_s;
                let expected = p.output_scale_deg * p.singleton(label);
                assert!((p.fuzzy_command_deg(e, r) - expected).abs() < 1e-12);
            }
        }
        for k in -50..=50 {
            let e = f64::from(k) * 0.7;
            let r = f64::from(k) * 0.013;
            assert!((p.fuzzy_command_deg(e, r) + p.fuzzy_command_deg(-e, -r)).abs() < 1e-12);
            assert!(p.fuzzy_command_deg(e + 0.1, r) >= p.fuzzy_command_deg(e, r));
            assert!(p.fuzzy_command_deg(e, r + 0.01) <= p.fuzzy_command_deg(e, r));
        }
        let (kp, kd) = p.small_signal_gains();
        let slope = (p.fuzzy_command_deg(0.5, 0.0) - p.fuzzy_command_deg(-0.5, 0.0)) / 1.0;
        assert!((slope - kp).abs() < 1e-9);
        let slope = (p.fuzzy_command_deg(0.0, -0.01) - p.fuzzy_command_deg(0.0, 0.01)) / 0.02;
        assert!((slope - kd).abs() < 1e-6);
    }

    #[test]
    fn wrap_is_into_the_half_open_interval() {
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-190.0), 170.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(540.0), 180.0);
        assert!((wrap_deg(30.0) - 30.0).abs() < 1e-12);
    }

    #[test]
    fn command_saturates_and_integral_is_bounded_and_gated() {
        let mut ap = FuzzyAutopilot::new(AutopilotParams::default(), 0.1).unwrap();
        assert_eq!(ap.command_deg(90.0, -5.0), 35.0);
        // Outside the band: no integration.
        assert_eq!(ap.integral_deg(), 0.0);
        for _ in 0..100_000 {
            ap.command_deg(1.0, 0.0);
        }
        assert_eq!(ap.integral_deg(), ap.params().integral_limit_deg);
        // Bad sensor values neither reach the gear nor the integral.
        let trim = ap.integral_deg();
        assert!(ap.command_deg(f64::NAN, 0.0).is_finite());
        assert!(ap.command_deg(f64::INFINITY, f64::NAN).is_finite());
        assert!(ap.command_deg(0.5, f64::NEG_INFINITY).is_finite());
        assert!(ap.integral_deg().is_finite());
        assert!(ap.integral_deg() <= trim);

        // Approaching the set course (error shrinking): the integral pauses; drifting past it
        // under the hull's bias: the integral learns the (negative) trim.
        let mut ap = FuzzyAutopilot::new(AutopilotParams::default(), 0.1).unwrap();
        for _ in 0..100 {
            ap.command_deg(1.0, 0.1);
        }
        assert_eq!(ap.integral_deg(), 0.0);
        for _ in 0..100 {
            ap.command_deg(-0.5, 0.02);
        }
        assert!((ap.integral_deg() + 100.0 * 0.1 * 0.5 * 0.1).abs() < 1e-12);
    }
}
