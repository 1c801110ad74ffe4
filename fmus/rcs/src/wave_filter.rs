//! The wave filter: the low-frequency heading and yaw rate estimated from the measured heading,
//! so that the autopilot FC1 does not move the rudder against first-order wave yaw it cannot
//! (and need not) counteract.
//!
//! # The model (SI: rad, rad/s, s)
//!
//! The measured heading is the low-frequency (LF) heading of the ship plus the wave-frequency
//! yaw, `y = psi_m = psi + psi_w`. One linear model serves both filters, with the state
//! `x = [xi, psi_w, psi, r, b]`:
//!
//! ```text
//! xi'    = psi_w                                    wave model: psi_w = h(s) w,
//! psi_w' = -w0^2 xi - 2 lambda w0 psi_w (+ w_w)     h(s) = s / (s^2 + 2 lambda w0 s + w0^2)
//! psi'   = r
//! r'     = (-r + K (delta + b)) / T (+ w_r)         Nomoto, first order: T r' + r = K (delta + b)
//! b'     = 0 (+ w_b)                                bias: a slowly varying rudder offset
//! y      = psi + psi_w (+ v)
//! ```
//!
//! The wave model is the 2nd-order `h(s)` of Fossen (2021, §10.2) that the SeaState FMU also
//! uses for its wave yaw: centre `w0` (`wave_frequency`, the encounter frequency of the
//! spectral peak) and damping `lambda` (`wave_damping`). The Nomoto model has the gain `K` and
//! time constant `T` of the Mariner at its design speed, identified by least squares from a
//! 10/10 zig-zag (`tests/nomoto.rs`: K = 0.0542 1/s, T = 23.95 s; the defaults are
//! K = 0.054 1/s and T = 24 s). The bias `b` is a rudder angle, rad: the offset that the hull's
//! asymmetry (the Mariner's trim rudder is about -1.1 deg), the wind and the wave drift call
//! for, so that `r = 0` needs `delta = -b`. Its sign convention is the project's: a positive
//! rudder gives a positive yaw rate, hence `K > 0`.
//!
//! The rudder input `delta` is the **measured** rudder angle, not the last command: the ship
//! responds to the rudder it has, and the steering gear between command and rudder is slow
//! (rate limited) and, in the paper's scenarios, faulty. With the command, a K1 or K2 fault
//! would look to the filter like a yaw disturbance and bias its LF estimates; with the measured
//! angle the filter stays consistent with the ship whatever the gear does (a rudder *sensor*
//! fault then enters the filter, as it enters the residual).
//!
//! Both filters run once per controller sample `Ts` on this linear model, discretised exactly
//! at `Ts` by the matrix exponential (the inputs are held over a sample, as the sampled signals
//! are): there is no Euler step.
//!
//! # The passive observer (Fossen and Strand 1999; Fossen 2021, §13.3), reduced to heading
//!
//! ```text
//! e      = y - psi^ - psi_w^                      (wrapped to ±pi)
//! xi^'   = psi_w^ + k11 e
//! psi_w^'= -w0^2 xi^ - 2 lambda w0 psi_w^ + k12 e
//! psi^'  = r^ + k2 e
//! r^'    = (-r^ + K (delta + b^ + k4 e)) / T
//! b^'    = k3 e
//! ```
//!
//! The wave gains give the notch (Fossen 2021, eqs. 13.117 and 13.118, for one degree of
//! freedom): `k11 = -2 (zeta_n - lambda) w_c / w0`, `k12 = 2 w0 (zeta_n - lambda)` and
//! `k2 = w_c`. With the LF part left aside, the transfer function from `y` to `psi^` is then
//! exactly
//!
//! ```text
//! psi^/y = w_c / (s + w_c) * (s^2 + 2 lambda w0 s + w0^2) / (s^2 + 2 zeta_n w0 s + w0^2)
//! ```
//!
//! a notch of depth `lambda / zeta_n` at `w0` in series with a first-order low pass at `w_c`
//! (`w_c = cutoff_ratio * w0`, above the notch, `zeta_n = notch_damping > lambda`).
//! `k3` and `k4` (rudder angle per heading error, and its rate) are Fossen's injection into
//! the velocity and bias equations, which must satisfy `K3/K4 < w0 < w_c` for passivity. We
//! choose them by placing the poles of the LF estimation error (waves left aside):
//! its characteristic polynomial is
//! `s^3 + (w_c + 1/T) s^2 + (w_c/T + K k4/T) s + K k3/T`, and we match it to
//! `(s + p) (s^2 + 2 zeta_lf w_lf s + w_lf^2)` with `w_lf = observer_bandwidth` and
//! `zeta_lf = 1/sqrt 2`:
//!
//! ```text
//! p  = w_c + 1/T - 2 zeta_lf w_lf                        (must be > 0)
//! k4 = (T/K) (2 zeta_lf w_lf p + w_lf^2 - w_c/T)         (must be >= 0)
//! k3 = (T/K) p w_lf^2
//! ```
//!
//! (the defaults give `k3/k4 = 0.16 1/s`, well below `w0`).
//!
//! # The Kalman filter
//!
//! The same model with white process noise of intensities `q_wave` (on `psi_w'`), `q_yaw` (on
//! `r'`) and `q_bias` (on `b'`), and white measurement noise of variance `r_heading`. `Phi` and
//! the input matrix come from the matrix exponential of the model with its input, and the
//! discrete process covariance from Van Loan's method (the exponential of
//! `[[-A, G Q G^T], [0, A^T]] Ts`). At each sample: update with `psi_m` (Joseph form), report
//! the updated estimate, predict to the next sample with the measured rudder. The covariance
//! starts at `diag(q_wave/(4 lambda w0^3), q_wave/(4 lambda w0), r_heading, (0.1 deg/s)^2,
//! (2 deg)^2)` (the stationary variance of the wave states and what the first measurement
//! leaves unknown), and converges to the steady-state solution within a few minutes.
//!
//! # Start, switching and bad measurements
//!
//! A filter starts at its first sample as on a steady course: `psi^ = psi_m`, `r^ = 0`, no
//! wave yaw, and the measured rudder as the trim, `b^ = -delta_m`. The measured yaw rate is not
//! used: at sea it carries the wave-frequency yaw rate. Switching the kind
//! (off, passive, Kalman) starts the new filter that way at the next sample; changing its other
//! parameters keeps the state and re-discretises the model. A non-finite heading skips the
//! measurement (the estimates run on the model), a non-finite rudder is replaced by the last
//! finite one (0 before any), so neither reaches the state.

use nalgebra::{DMatrix, SMatrix, SVector};
use serde::{Deserialize, Serialize};

use model_params::{ParameterError, finite, non_negative, positive};

use crate::error::RcsError;

/// Number of filter states `[xi, psi_w, psi, r, b]`.
const N: usize = 5;
const XI: usize = 0;
const PSI_W: usize = 1;
const PSI: usize = 2;
const R: usize = 3;
const BIAS: usize = 4;

type Matrix5 = SMatrix<f64, N, N>;
type Vector5 = SVector<f64, N>;

/// Damping of the LF error poles of the passive observer (see the module docs).
const LF_DAMPING: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// Initial standard deviation of the yaw-rate estimate of the Kalman filter, rad/s.
const INITIAL_YAW_RATE_STD: f64 = 0.1 * std::f64::consts::PI / 180.0;
/// Initial standard deviation of the bias estimate of the Kalman filter, rad.
const INITIAL_BIAS_STD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// Which wave filter FC1 steers on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum WaveFilterKind {
    /// No filter: FC1 gets the measured heading and yaw rate, exactly as without the filter.
    #[default]
    Off,
    /// Fossen and Strand's passive observer.
    Passive,
    /// A Kalman filter on the same model.
    Kalman,
}

impl WaveFilterKind {
    /// The FMU's enumeration value: 1 = off, 2 = passive, 3 = Kalman.
    #[must_use]
    pub fn number(self) -> i32 {
        match self {
            Self::Off => 1,
            Self::Passive => 2,
            Self::Kalman => 3,
        }
    }

    /// The kind of an FMU enumeration value.
    ///
    /// # Errors
    /// A value other than 1, 2 or 3.
    pub fn from_number(value: i32) -> Result<Self, RcsError> {
        match value {
            1 => Ok(Self::Off),
            2 => Ok(Self::Passive),
            3 => Ok(Self::Kalman),
            other => Err(ParameterError::OutOfRange {
                name: "wave_filter",
                value: f64::from(other),
                reason: "must be 1 (off), 2 (passive) or 3 (kalman)",
            }
            .into()),
        }
    }
}

/// The wave filter's settings, SI. The defaults are tuned for sea state 5 met at 15 kn with
/// the waves 45 deg on the bow (the system `experiments/sea-ss5`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WaveFilterParams {
    /// Off, passive observer or Kalman filter.
    pub kind: WaveFilterKind,
    /// Centre `w0` of the wave model, rad/s: the encounter frequency of the wave spectrum's
    /// peak. Default 0.88 rad/s: the ITTC spectrum of Hs = 3.25 m, T0 = 9.7 s (peak at
    /// 0.648 rad/s) met at 15 kn with the waves 45 deg on the bow,
    /// `w0 + w0^2/g U cos 45 deg`.
    pub wave_frequency: f64,
    /// Damping `lambda` of the wave model, as the SeaState's `wave_yaw_damping` (0.1).
    pub wave_damping: f64,
    /// Nomoto gain `K`, 1/s (positive: positive rudder, positive yaw rate).
    pub nomoto_gain: f64,
    /// Nomoto time constant `T`, s.
    pub nomoto_time_constant: f64,
    /// Passive observer: relative damping `zeta_n` of the notch's poles; the notch's depth at
    /// `w0` is `wave_damping / notch_damping`. Must exceed `wave_damping`.
    pub notch_damping: f64,
    /// Passive observer: the low-pass cut-off `w_c` over `w0`; above 1 (Fossen's condition
    /// `w0 < w_c`).
    pub cutoff_ratio: f64,
    /// Passive observer: natural frequency `w_lf` of the LF estimation error, rad/s.
    pub observer_bandwidth: f64,
    /// Kalman: intensity of the white noise that drives the wave yaw rate, rad^2/s^3.
    pub q_wave: f64,
    /// Kalman: intensity of the white yaw acceleration the Nomoto model leaves out (gusts,
    /// nonlinearity), rad^2/s^3.
    pub q_yaw: f64,
    /// Kalman: intensity of the random walk of the rudder bias, rad^2/s.
    pub q_bias: f64,
    /// Kalman: variance of the heading measurement, rad^2.
    pub r_heading: f64,
}

impl Default for WaveFilterParams {
    fn default() -> Self {
        Self {
            kind: WaveFilterKind::Off,
            wave_frequency: 0.88,
            wave_damping: 0.1,
            nomoto_gain: 0.054,
            nomoto_time_constant: 24.0,
            notch_damping: 2.0,
            cutoff_ratio: 1.1,
            observer_bandwidth: 0.15,
            q_wave: 3.0e-5,
            q_yaw: 1.0e-9,
            q_bias: 3.0e-4,
            r_heading: 1.0e-6,
        }
    }
}

/// The passive observer's injection gains (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassiveGains {
    /// Into `xi^'`, dimensionless.
    pub k11: f64,
    /// Into `psi_w^'`, 1/s.
    pub k12: f64,
    /// Into `psi^'`, 1/s (`w_c`).
    pub k2: f64,
    /// Into the bias, 1/s (rudder angle per heading error per second).
    pub k3: f64,
    /// Into the Nomoto equation, rudder angle per heading error.
    pub k4: f64,
}

impl WaveFilterParams {
    /// Checks every setting, whatever the kind (so that a bad value is refused when it is
    /// set, not when the filter is switched on).
    ///
    /// # Errors
    /// The first offending field, named as the FMU names it.
    pub fn validate(&self) -> Result<(), RcsError> {
        self.validate_ranges()?;
        if self.notch_damping <= self.wave_damping {
            return Err(ParameterError::OutOfRange {
                name: "notch_damping",
                value: self.notch_damping,
                reason: "must be greater than wave_damping (the notch's depth is their ratio)",
            }
            .into());
        }
        self.gains_unchecked().map(|_| ())
    }

    /// Checks each setting against its own range only, not against the others (the notch
    /// deeper than the wave model's damping, gains that place the poles): what an FMU can
    /// check while its importer sets the values one by one, in any order.
    ///
    /// # Errors
    /// The first offending field.
    pub fn validate_ranges(&self) -> Result<(), RcsError> {
        positive("wave_frequency", self.wave_frequency)?;
        positive("wave_damping", self.wave_damping)?;
        positive("nomoto_gain", self.nomoto_gain)?;
        positive("nomoto_time_constant", self.nomoto_time_constant)?;
        positive("notch_damping", self.notch_damping)?;
        finite("cutoff_ratio", self.cutoff_ratio)?;
        if self.cutoff_ratio <= 1.0 {
            return Err(ParameterError::OutOfRange {
                name: "cutoff_ratio",
                value: self.cutoff_ratio,
                reason: "must be > 1: the observer's cut-off lies above the wave frequency",
            }
            .into());
        }
        positive("observer_bandwidth", self.observer_bandwidth)?;
        non_negative("q_wave", self.q_wave)?;
        non_negative("q_yaw", self.q_yaw)?;
        non_negative("q_bias", self.q_bias)?;
        positive("r_heading", self.r_heading)?;
        Ok(())
    }

    /// The passive observer's gains.
    ///
    /// # Errors
    /// Invalid settings, see [`validate`](Self::validate).
    pub fn passive_gains(&self) -> Result<PassiveGains, RcsError> {
        self.validate()?;
        self.gains_unchecked()
    }

    fn gains_unchecked(&self) -> Result<PassiveGains, RcsError> {
        let (w0, lambda, zeta_n) = (self.wave_frequency, self.wave_damping, self.notch_damping);
        let (k, t) = (self.nomoto_gain, self.nomoto_time_constant);
        let w_c = self.cutoff_ratio * w0;
        let w_lf = self.observer_bandwidth;
        let p = w_c + 1.0 / t - 2.0 * LF_DAMPING * w_lf;
        let k4 = t / k * (2.0 * LF_DAMPING * w_lf * p + w_lf * w_lf - w_c / t);
        if p <= 0.0 || k4 < 0.0 {
            return Err(ParameterError::OutOfRange {
                name: "observer_bandwidth",
                value: w_lf,
                reason: "the gains k3 and k4 that place the heading error's poles there \
                         would be negative (with the defaults, keep it within 0.03 to 0.7 rad/s)",
            }
            .into());
        }
        Ok(PassiveGains {
            k11: -2.0 * (zeta_n - lambda) * w_c / w0,
            k12: 2.0 * w0 * (zeta_n - lambda),
            k2: w_c,
            k3: t / k * p * w_lf * w_lf,
            k4,
        })
    }

    /// The model matrices `A` (5 x 5) and `B` (the rudder input).
    fn model(&self) -> (Matrix5, Vector5) {
        let (w0, lambda) = (self.wave_frequency, self.wave_damping);
        let (k, t) = (self.nomoto_gain, self.nomoto_time_constant);
        let mut a = Matrix5::zeros();
        a[(XI, PSI_W)] = 1.0;
        a[(PSI_W, XI)] = -w0 * w0;
        a[(PSI_W, PSI_W)] = -2.0 * lambda * w0;
        a[(PSI, R)] = 1.0;
        a[(R, R)] = -1.0 / t;
        a[(R, BIAS)] = k / t;
        let mut b = Vector5::zeros();
        b[R] = k / t;
        (a, b)
    }
}

/// What the filter reports at a sample, rad and rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WaveEstimate {
    /// The LF heading FC1 steers on.
    pub psi_lf: f64,
    /// The LF yaw rate FC1 steers on.
    pub r_lf: f64,
    /// The estimated wave yaw.
    pub psi_wave: f64,
}

/// The discretised model at `Ts` of one parameter set.
#[derive(Clone, Debug, PartialEq)]
struct Discrete {
    params: WaveFilterParams,
    ts: f64,
    /// The model, open loop: `x+ = phi x + gamma delta`.
    phi: Matrix5,
    gamma: Vector5,
    /// The Kalman filter's process covariance over a sample.
    q: Matrix5,
    /// The passive observer, closed over its injection: `x+ = phi_obs x + gamma_obs_delta delta
    /// + gamma_obs_y y`.
    phi_obs: Matrix5,
    gamma_obs_delta: Vector5,
    gamma_obs_y: Vector5,
}

impl Discrete {
    fn new(params: WaveFilterParams, ts: f64) -> Result<Self, RcsError> {
        let gains = params.passive_gains()?;
        positive("ts", ts)?;
        let (a, b) = params.model();
        let (phi, gamma) = zero_order_hold(&a, &[b], ts);
        let mut injection = Vector5::zeros();
        injection[XI] = gains.k11;
        injection[PSI_W] = gains.k12;
        injection[PSI] = gains.k2;
        injection[R] = params.nomoto_gain / params.nomoto_time_constant * gains.k4;
        injection[BIAS] = gains.k3;
        let c = measurement_row();
        let a_obs = a - injection * c.transpose();
        let (phi_obs, gamma_obs) = zero_order_hold(&a_obs, &[b, injection], ts);
        let mut noise = Matrix5::zeros();
        noise[(PSI_W, PSI_W)] = params.q_wave;
        noise[(R, R)] = params.q_yaw;
        noise[(BIAS, BIAS)] = params.q_bias;
        let q = van_loan(&a, &noise, ts);
        Ok(Self {
            params,
            ts,
            phi,
            gamma: gamma[0],
            q,
            phi_obs,
            gamma_obs_delta: gamma_obs[0],
            gamma_obs_y: gamma_obs[1],
        })
    }
}

/// `y = C x`: the measured heading is the LF heading plus the wave yaw.
fn measurement_row() -> Vector5 {
    let mut c = Vector5::zeros();
    c[PSI] = 1.0;
    c[PSI_W] = 1.0;
    c
}

/// `exp(A Ts)` and `integral_0^Ts exp(A s) ds b_i` for each input column, from the exponential
/// of the augmented matrix `[[A, B], [0, 0]] Ts`.
fn zero_order_hold(a: &Matrix5, inputs: &[Vector5], ts: f64) -> (Matrix5, Vec<Vector5>) {
    let m = inputs.len();
    let mut augmented = DMatrix::<f64>::zeros(N + m, N + m);
    augmented.view_mut((0, 0), (N, N)).copy_from(&(a * ts));
    for (j, b) in inputs.iter().enumerate() {
        augmented.view_mut((0, N + j), (N, 1)).copy_from(&(b * ts));
    }
    let e = augmented.exp();
    let phi = Matrix5::from_fn(|i, j| e[(i, j)]);
    let gammas = (0..m)
        .map(|j| Vector5::from_fn(|i, _| e[(i, N + j)]))
        .collect();
    (phi, gammas)
}

/// Van Loan's discrete process covariance `integral_0^Ts exp(A s) Q exp(A^T s) ds` for the
/// continuous noise intensity `Q` (already in state coordinates, `G Q G^T`).
fn van_loan(a: &Matrix5, noise: &Matrix5, ts: f64) -> Matrix5 {
    let mut m = DMatrix::<f64>::zeros(2 * N, 2 * N);
    m.view_mut((0, 0), (N, N)).copy_from(&(-a * ts));
    m.view_mut((0, N), (N, N)).copy_from(&(noise * ts));
    m.view_mut((N, N), (N, N)).copy_from(&(a.transpose() * ts));
    let e = m.exp();
    let phi_t = Matrix5::from_fn(|i, j| e[(N + i, N + j)]);
    let upper = Matrix5::from_fn(|i, j| e[(i, N + j)]);
    let q = phi_t.transpose() * upper;
    // Symmetric by construction; remove the rounding.
    (q + q.transpose()) * 0.5
}

/// The filter's state at one sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct FilterState {
    kind: WaveFilterKind,
    /// The estimate at the next sample before its measurement (the Kalman filter's prior; the
    /// passive observer's state), `[xi, psi_w, psi, r, b]`.
    x: [f64; N],
    /// The Kalman filter's prior covariance, column-major (unused by the passive observer).
    p: [f64; N * N],
    /// The last finite measured rudder angle, rad.
    rudder: f64,
}

/// The wave filter's state. It runs only while its kind is not [`WaveFilterKind::Off`]; see the
/// module docs for the equations.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct WaveFilter {
    state: Option<FilterState>,
    /// Derived from the parameters and `Ts`: rebuilt when they change, and after a restore.
    #[serde(skip)]
    discrete: Option<Box<Discrete>>,
}

impl PartialEq for WaveFilter {
    /// Two filters are equal when their states are: the discretisation is derived data.
    fn eq(&self, other: &Self) -> bool {
        self.state == other.state
    }
}

impl WaveFilter {
    /// A filter that starts at its first sample.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the state: the next sample starts the filter again from the measurements.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// Whether the filter has started.
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.state.is_some()
    }

    /// The Kalman filter's prior covariance for the next sample (row `i`, column `j`), once
    /// started.
    #[must_use]
    pub fn covariance(&self) -> Option<[[f64; N]; N]> {
        let state = self.state.as_ref()?;
        (state.kind == WaveFilterKind::Kalman).then(|| {
            let p = Matrix5::from_column_slice(&state.p);
            std::array::from_fn(|i| std::array::from_fn(|j| p[(i, j)]))
        })
    }

    /// One sample: the measured heading `psi_m` (rad), yaw rate `r_m` (rad/s, passed on while
    /// there is no heading to start from) and rudder angle `delta_m` (rad). With the kind off, it forgets its state and
    /// returns the measurements as they are.
    ///
    /// # Errors
    /// Invalid parameters or sample time; the state is unchanged then.
    pub fn sample(
        &mut self,
        params: &WaveFilterParams,
        ts: f64,
        psi_m: f64,
        r_m: f64,
        delta_m: f64,
    ) -> Result<WaveEstimate, RcsError> {
        if params.kind == WaveFilterKind::Off {
            self.state = None;
            return Ok(WaveEstimate {
                psi_lf: psi_m,
                r_lf: r_m,
                psi_wave: 0.0,
            });
        }
        let stale = self
            .discrete
            .as_ref()
            .is_none_or(|d| d.params != *params || d.ts != ts);
        if stale {
            self.discrete = Some(Box::new(Discrete::new(*params, ts)?));
        }
        let discrete = self.discrete.as_deref().expect("built above");
        if self.state.as_ref().is_some_and(|s| s.kind != params.kind) {
            self.state = None;
        }
        let state = match &mut self.state {
            Some(state) => state,
            None => {
                if !psi_m.is_finite() {
                    // Nothing to start from yet: pass the measurement on (FC1 treats it).
                    return Ok(WaveEstimate {
                        psi_lf: psi_m,
                        r_lf: r_m,
                        psi_wave: 0.0,
                    });
                }
                self.state
                    .insert(FilterState::aligned(params, psi_m, delta_m))
            }
        };
        if delta_m.is_finite() {
            state.rudder = delta_m;
        }
        Ok(state.step(discrete, psi_m))
    }
}

impl FilterState {
    fn aligned(params: &WaveFilterParams, psi_m: f64, delta_m: f64) -> Self {
        let rudder = if delta_m.is_finite() { delta_m } else { 0.0 };
        // A filter starts as on a steady course: the measured heading, no yaw rate, and the
        // rudder the ship holds as its trim (delta + b = 0). Not the measured yaw rate: at sea
        // the rate gyro carries the wave-frequency yaw rate (up to about 1 deg/s in sea state
        // 5), which FC1 would steer on until the filter unlearns it; started that way, the
        // passive observer's RMS heading error in B7-3 was 0.43 deg instead of 0.21 deg.
        let mut x = [0.0; N];
        x[PSI] = psi_m;
        x[R] = 0.0;
        x[BIAS] = -rudder;
        let (w0, lambda, q) = (params.wave_frequency, params.wave_damping, params.q_wave);
        let mut p = Matrix5::zeros();
        p[(XI, XI)] = q / (4.0 * lambda * w0.powi(3));
        p[(PSI_W, PSI_W)] = q / (4.0 * lambda * w0);
        p[(PSI, PSI)] = params.r_heading;
        p[(R, R)] = INITIAL_YAW_RATE_STD * INITIAL_YAW_RATE_STD;
        p[(BIAS, BIAS)] = INITIAL_BIAS_STD * INITIAL_BIAS_STD;
        let mut packed = [0.0; N * N];
        packed.copy_from_slice(p.as_slice());
        Self {
            kind: params.kind,
            x,
            p: packed,
            rudder,
        }
    }

    /// Reports the estimate at this sample and advances to the next one.
    fn step(&mut self, d: &Discrete, psi_m: f64) -> WaveEstimate {
        let mut x = Vector5::from_column_slice(&self.x);
        let c = measurement_row();
        let measured = psi_m.is_finite();
        let estimate;
        match self.kind {
            WaveFilterKind::Passive => {
                estimate = WaveEstimate::of(&x);
                x = if measured {
                    // The injection acts on the wrapped innovation: fold the measurement to
                    // within half a turn of the prediction.
                    let innovation = wrap_pi(psi_m - c.dot(&x));
                    let y = c.dot(&x) + innovation;
                    d.phi_obs * x + d.gamma_obs_delta * self.rudder + d.gamma_obs_y * y
                } else {
                    d.phi * x + d.gamma * self.rudder
                };
            }
            WaveFilterKind::Kalman => {
                let mut p = Matrix5::from_column_slice(&self.p);
                if measured {
                    let innovation = wrap_pi(psi_m - c.dot(&x));
                    let s = (c.transpose() * p * c)[(0, 0)] + d.params.r_heading;
                    let gain = p * c / s;
                    x += gain * innovation;
                    let joseph = Matrix5::identity() - gain * c.transpose();
                    p = joseph * p * joseph.transpose()
                        + gain * gain.transpose() * d.params.r_heading;
                }
                estimate = WaveEstimate::of(&x);
                x = d.phi * x + d.gamma * self.rudder;
                p = d.phi * p * d.phi.transpose() + d.q;
                p = (p + p.transpose()) * 0.5;
                self.p.copy_from_slice(p.as_slice());
            }
            WaveFilterKind::Off => unreachable!("an off filter has no state"),
        }
        self.x.copy_from_slice(x.as_slice());
        estimate
    }
}

impl WaveEstimate {
    fn of(x: &Vector5) -> Self {
        Self {
            psi_lf: x[PSI],
            r_lf: x[R],
            psi_wave: x[PSI_W],
        }
    }
}

/// `angle` wrapped to `[-pi, pi)`.
fn wrap_pi(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (angle + PI).rem_euclid(TAU) - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 0.1;

    fn params(kind: WaveFilterKind) -> WaveFilterParams {
        WaveFilterParams {
            kind,
            ..WaveFilterParams::default()
        }
    }

    /// A Nomoto ship (the filter's own K and T, stepped exactly with the rudder held) steered
    /// by a slow rudder sinusoid, its heading measured with a wave yaw of `wave_deg` at `w`:
    /// the filter's estimates and the true heading and yaw rate at every sample.
    fn run(kind: WaveFilterKind, wave_deg: f64, w: f64, seconds: f64) -> Vec<[f64; 5]> {
        let p = params(kind);
        let (k, t) = (p.nomoto_gain, p.nomoto_time_constant);
        let mut filter = WaveFilter::new();
        let (mut psi, mut r) = (0.0_f64, 0.0_f64);
        let mut rows = Vec::new();
        for n in 0..(seconds / TS) as usize {
            let time = n as f64 * TS;
            let rudder = 3f64.to_radians() * (0.02 * time).sin();
            let measured = psi + wave_deg.to_radians() * (w * time).sin();
            let e = filter.sample(&p, TS, measured, r, rudder).unwrap();
            rows.push([time, e.psi_lf, e.r_lf, psi, r]);
            // Exact step of T r' + r = K delta, psi' = r.
            let decay = (-TS / t).exp();
            let r_next = k * rudder + (r - k * rudder) * decay;
            psi += k * rudder * TS + (r - k * rudder) * t * (1.0 - decay);
            r = r_next;
        }
        rows
    }

    /// Amplitude of the component at `w` of `values` (sampled at TS from `t0`), by projection
    /// over whole periods.
    fn amplitude_at(w: f64, t0: f64, values: &[f64]) -> f64 {
        let period_samples = (std::f64::consts::TAU / w / TS).round() as usize;
        let n = values.len() / period_samples * period_samples;
        let (mut s, mut c) = (0.0, 0.0);
        for (i, v) in values[..n].iter().enumerate() {
            let phase = w * (t0 + i as f64 * TS);
            s += v * phase.sin();
            c += v * phase.cos();
        }
        2.0 * s.hypot(c) / n as f64
    }

    #[test]
    fn the_wave_frequency_is_cut_from_the_heading_and_the_yaw_rate() {
        let w0 = WaveFilterParams::default().wave_frequency;
        for (kind, factor) in [
            (WaveFilterKind::Passive, 10.0),
            (WaveFilterKind::Kalman, 10.0),
        ] {
            let rows = run(kind, 1.0, w0, 1200.0);
            let settled = &rows[6000..];
            let heading_error: Vec<f64> = settled.iter().map(|r| r[1] - r[3]).collect();
            let rate_error: Vec<f64> = settled.iter().map(|r| r[2] - r[4]).collect();
            let left = amplitude_at(w0, settled[0][0], &heading_error);
            let rate_left = amplitude_at(w0, settled[0][0], &rate_error);
            let attenuation = 1f64.to_radians() / left;
            println!(
                "{kind:?}: wave yaw at w0 attenuated {attenuation:.1} times in psi_lf; \
                 left in r_lf {:.4} deg/s (in the measured heading's rate {:.4} deg/s)",
                rate_left.to_degrees(),
                w0
            );
            assert!(attenuation >= factor, "{kind:?}: {attenuation}");
            // The wave's yaw rate is w0 * 1 deg = 0.88 deg/s: r_lf keeps under a tenth of it.
            assert!(rate_left.to_degrees() < 0.088, "{kind:?}: {rate_left}");
        }
    }

    #[test]
    fn a_slow_ramp_passes_with_a_small_lag() {
        // A steady turn of 0.2 deg/s with the rudder amidships, which the model can only
        // explain by the bias: after it has settled the estimates follow.
        for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
            let p = params(kind);
            let mut filter = WaveFilter::new();
            let rate = 0.2f64.to_radians();
            let mut worst = (0.0_f64, 0.0_f64);
            for n in 0..12_000 {
                let time = n as f64 * TS;
                let e = filter.sample(&p, TS, rate * time, 0.0, 0.0).unwrap();
                if time >= 600.0 {
                    worst.0 = worst.0.max((e.psi_lf - rate * time).abs());
                    worst.1 = worst.1.max((e.r_lf - rate).abs());
                }
            }
            println!(
                "{kind:?}: ramp lag {:.5} deg, rate error {:.6} deg/s",
                worst.0.to_degrees(),
                worst.1.to_degrees()
            );
            // Under one sample of the ramp (0.02 deg): the passive observer lags by the half
            // sample of the hold on its input.
            assert!(worst.0.to_degrees() < 0.015, "{kind:?}: {worst:?}");
            assert!(worst.1.to_degrees() < 0.001, "{kind:?}: {worst:?}");
        }
    }

    #[test]
    fn the_passive_observer_is_a_notch_at_w0_followed_by_a_low_pass() {
        // With the LF part left aside, psi^/y = w_c/(s + w_c) (s^2 + 2 lambda w0 s + w0^2) /
        // (s^2 + 2 zeta_n w0 s + w0^2): its gain at w0 is lambda/zeta_n |w_c/(j w0 + w_c)|.
        let p = params(WaveFilterKind::Passive);
        let g = p.passive_gains().unwrap();
        let w0 = p.wave_frequency;
        let numerator = 2.0 * w0 * (p.notch_damping - p.wave_damping);
        assert!((g.k12 - numerator).abs() < 1e-15);
        assert!((-g.k11 * w0 * w0 - numerator * g.k2).abs() < 1e-12);
        assert!((g.k2 - p.cutoff_ratio * w0).abs() < 1e-15);
        // Fossen's ordering for passivity: K3/K4 < w0 < w_c.
        assert!(g.k3 / g.k4 < w0 && w0 < g.k2, "{g:?}");
    }

    #[test]
    fn the_kalman_covariance_converges_to_the_riccati_fixed_point() {
        let p = params(WaveFilterKind::Kalman);
        let mut filter = WaveFilter::new();
        let mut previous: Option<Matrix5> = None;
        let mut change = f64::INFINITY;
        // 2000 s: the bias, with its small random walk, is the slowest to settle.
        for _ in 0..20_000 {
            filter.sample(&p, TS, 0.0, 0.0, 0.0).unwrap();
            let now = Matrix5::from_column_slice(&filter.state.as_ref().unwrap().p);
            if let Some(before) = previous {
                change = (now - before).norm() / now.norm();
            }
            previous = Some(now);
        }
        assert!(change < 1e-12, "relative change per sample {change}");
        // The limit solves P = Phi (P - P c c^T P / (c^T P c + R)) Phi^T + Q.
        let d = Discrete::new(p, TS).unwrap();
        let prior = previous.unwrap();
        let c = measurement_row();
        let s = (c.transpose() * prior * c)[(0, 0)] + p.r_heading;
        let updated = prior - prior * c * c.transpose() * prior / s;
        let next = d.phi * updated * d.phi.transpose() + d.q;
        assert!((next - prior).norm() / prior.norm() < 1e-10);
        // And the same limit from a covariance ten times larger.
        let mut wide = FilterState::aligned(&p, 0.0, 0.0);
        for v in &mut wide.p {
            *v *= 10.0;
        }
        for _ in 0..20_000 {
            wide.step(&d, 0.0);
        }
        let other = Matrix5::from_column_slice(&wide.p);
        assert!((other - prior).norm() / prior.norm() < 1e-9);
    }

    #[test]
    fn the_exact_discretisation_matches_a_fine_integration() {
        // Phi and Gamma against 1000 RK4 steps of the model over Ts.
        let p = params(WaveFilterKind::Kalman);
        let d = Discrete::new(p, TS).unwrap();
        let (a, b) = p.model();
        let x0 = Vector5::from_column_slice(&[0.01, -0.02, 0.3, 0.004, -0.02]);
        let rudder = 0.05;
        let f = |x: &Vector5| a * x + b * rudder;
        let mut x = x0;
        let h = TS / 1000.0;
        for _ in 0..1000 {
            let k1 = f(&x);
            let k2 = f(&(x + k1 * (h / 2.0)));
            let k3 = f(&(x + k2 * (h / 2.0)));
            let k4 = f(&(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        let exact = d.phi * x0 + d.gamma * rudder;
        assert!((exact - x).norm() < 1e-14, "{}", (exact - x).norm());
    }

    #[test]
    fn non_finite_measurements_do_not_reach_the_state() {
        for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
            let p = params(kind);
            let mut filter = WaveFilter::new();
            // Not started by a NaN heading: the measurement is passed on.
            let e = filter.sample(&p, TS, f64::NAN, 0.0, 0.0).unwrap();
            assert!(e.psi_lf.is_nan() && !filter.is_running());
            let mut clean = WaveFilter::new();
            for n in 0..500 {
                // A turn of 0.06 deg/s.
                let psi = 1e-4 * n as f64;
                let (bad_psi, bad_rudder) = if n % 7 == 3 {
                    (f64::NAN, f64::INFINITY)
                } else {
                    (psi, 0.01)
                };
                let e = filter.sample(&p, TS, bad_psi, 0.0, bad_rudder).unwrap();
                clean.sample(&p, TS, psi, 0.0, 0.01).unwrap();
                assert!(e.psi_lf.is_finite() && e.r_lf.is_finite() && e.psi_wave.is_finite());
            }
            let state = filter.state.as_ref().unwrap();
            assert!(state.x.iter().chain(&state.p).all(|v| v.is_finite()));
            assert_eq!(state.rudder, 0.01, "the last finite rudder is kept");
            // Skipped samples leave the estimate close to the one that saw them all (within
            // a few samples' turn).
            let gap = (state.x[PSI] - clean.state.as_ref().unwrap().x[PSI]).abs();
            assert!(gap < 5e-4, "{kind:?}: {gap}");
        }
    }

    #[test]
    fn a_restored_filter_continues_bit_for_bit() {
        for kind in [WaveFilterKind::Passive, WaveFilterKind::Kalman] {
            let p = params(kind);
            let mut filter = WaveFilter::new();
            let input = |n: usize| {
                let t = n as f64 * TS;
                (
                    0.1 * (0.01 * t).sin() + 0.02 * (0.9 * t).sin(),
                    0.02 * (0.03 * t).cos(),
                )
            };
            for n in 0..1000 {
                let (psi, rudder) = input(n);
                filter.sample(&p, TS, psi, 0.0, rudder).unwrap();
            }
            let text = serde_json::to_string(&filter).unwrap();
            let mut restored: WaveFilter = serde_json::from_str(&text).unwrap();
            assert_eq!(restored, filter);
            for n in 1000..1500 {
                let (psi, rudder) = input(n);
                let a = filter.sample(&p, TS, psi, 0.0, rudder).unwrap();
                let b = restored.sample(&p, TS, psi, 0.0, rudder).unwrap();
                assert_eq!(a.psi_lf.to_bits(), b.psi_lf.to_bits());
                assert_eq!(a.r_lf.to_bits(), b.r_lf.to_bits());
                assert_eq!(a.psi_wave.to_bits(), b.psi_wave.to_bits());
            }
        }
    }

    #[test]
    fn bad_settings_name_the_field() {
        type Spoil = fn(&mut WaveFilterParams);
        let cases: [(Spoil, &str); 10] = [
            (|p| p.wave_frequency = 0.0, "wave_frequency"),
            (|p| p.wave_damping = f64::NAN, "wave_damping"),
            (|p| p.nomoto_gain = -0.05, "nomoto_gain"),
            (
                |p| p.nomoto_time_constant = f64::INFINITY,
                "nomoto_time_constant",
            ),
            (|p| p.notch_damping = 0.05, "notch_damping"),
            (|p| p.cutoff_ratio = 0.9, "cutoff_ratio"),
            (|p| p.observer_bandwidth = 0.001, "observer_bandwidth"),
            (|p| p.q_wave = -1.0, "q_wave"),
            (|p| p.q_bias = f64::NAN, "q_bias"),
            (|p| p.r_heading = 0.0, "r_heading"),
        ];
        for (spoil, name) in cases {
            let mut p = WaveFilterParams::default();
            spoil(&mut p);
            assert_eq!(p.validate().unwrap_err().parameter(), name);
        }
        assert_eq!(
            WaveFilterKind::from_number(4).unwrap_err().parameter(),
            "wave_filter"
        );
        assert!(WaveFilterParams::default().validate().is_ok());
    }
}
