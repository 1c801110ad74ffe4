//! The sea state as a whole: parameters, inputs, the step, the outputs.

use crate::SeaStateError;
use crate::realization::WaveComponents;
use crate::spectrum::{GRAVITY, Spectrum, SpectrumParams};
use crate::trig::sin_cos_into;
use crate::wind::{GustComponents, WindGeometry, gust_clock_rate, isherwood_loads, relative_wind};
use model_params::{finite, non_negative, positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Partial sums of the component loop.
const LANES: usize = 4;

/// Density of sea water, kg/m³.
pub const WATER_DENSITY: f64 = 1025.0;

/// Everything that defines a sea state. Field names are the parameters' names in errors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeaStateParams {
    pub spectrum: SpectrumParams,
    /// Direction the waves come FROM, clockwise from north, rad (`= psi` is head seas).
    pub wave_direction: f64,
    /// Number of harmonic wave components.
    pub components: i32,
    /// Highest grid frequency, rad/s; 0 takes `3 w0`. Otherwise at least `2 w0` (MSS's
    /// smallest cut-off factor).
    pub cutoff_frequency: f64,
    /// Seed of the waves (stream 0) and the gusts (stream 1).
    pub seed: i32,
    /// Mean wind speed at 10 m, m/s.
    pub wind_speed: f64,
    /// Direction the wind comes FROM, clockwise from north, rad.
    pub wind_direction: f64,
    /// Gusts from the NORSOK spectrum on top of the mean wind.
    pub gusts: bool,
    /// Current speed, m/s.
    pub current_speed: f64,
    /// Direction the current flows TOWARD (the set), clockwise from north, rad.
    pub current_direction: f64,
    pub geometry: WindGeometry,
    /// Length between perpendiculars `L`, m: the length of the drift loads.
    pub length: f64,
    /// Yaw amplitude per metre of wave amplitude at the peak of the yaw filter, rad/m.
    pub wave_yaw_gain: f64,
    /// Relative damping `lambda` of the yaw filter.
    pub wave_yaw_damping: f64,
    /// Draught `T` of the hull, m: how deep the hull reaches into the waves, which sets how
    /// much of each wave it reflects (see [`reflection_coefficient`]).
    #[serde(default = "default_draught")]
    pub draught: f64,
    /// Drift coefficients `C_X`, `C_Y`, `C_N` (see the crate documentation).
    pub drift_coefficient_x: f64,
    pub drift_coefficient_y: f64,
    pub drift_coefficient_n: f64,
}

impl Default for SeaStateParams {
    /// A calm sea, no wind, no current, the Mariner's geometry.
    fn default() -> Self {
        SeaStateParams {
            spectrum: SpectrumParams::default(),
            wave_direction: 0.0,
            components: 200,
            cutoff_frequency: 0.0,
            seed: 1,
            wind_speed: 0.0,
            wind_direction: 0.0,
            gusts: false,
            current_speed: 0.0,
            current_direction: 0.0,
            geometry: WindGeometry::MARINER,
            length: 160.93,
            wave_yaw_gain: DEFAULT_WAVE_YAW_GAIN,
            wave_yaw_damping: 0.1,
            draught: MARINER_DRAUGHT,
            drift_coefficient_x: 1.0,
            drift_coefficient_y: 1.0,
            drift_coefficient_n: 0.04,
        }
    }
}

/// The Mariner's maximum (loaded) draught, m (published particulars of the class, as the
/// freeboard of [`WindGeometry::MARINER`] assumes).
pub const MARINER_DRAUGHT: f64 = 9.0;

fn default_draught() -> f64 {
    MARINER_DRAUGHT
}

/// The share of a regular wave's amplitude that a wall-sided hull of draught `draught`
/// reflects, for the wave number `wavenumber` (deep water): Ursell's (1947) exact result for a
/// fixed thin vertical barrier reaching from the surface to the depth `T`,
/// `R = pi I1(k T) / sqrt(pi² I1(k T)² + K1(k T)²)`, with the modified Bessel functions `I1`
/// and `K1`. Short waves (`k T` large) are reflected whole (`R -> 1`, Faltinsen's short-wave
/// limit); waves much longer than the draught pass under the hull (`R -> 0`).
#[must_use]
pub fn reflection_coefficient(wavenumber: f64, draught: f64) -> f64 {
    let x = wavenumber * draught;
    if x <= 0.0 {
        return 0.0;
    }
    // For large k T both Bessel functions overflow or underflow: there R is 1 to double
    // precision (K1/I1 falls like exp(-2x)).
    if x > 30.0 {
        return 1.0;
    }
    let i1 = std::f64::consts::PI * puruspe::In(1, x);
    let k1 = puruspe::Kn(1, x);
    i1 / i1.hypot(k1)
}

/// The default yaw amplitude per metre of wave amplitude at the peak encounter frequency,
/// rad/m: 1.2 deg/m, which gives a significant yaw amplitude (twice the standard deviation) of
/// about 1 deg in sea state 5 (see the crate documentation).
pub const DEFAULT_WAVE_YAW_GAIN: f64 = 1.2 * (PI / 180.0);

impl SeaStateParams {
    /// Checks every parameter; `Ok` with the spectrum.
    ///
    /// # Errors
    /// The first invalid parameter, by its field name.
    pub fn validate(&self) -> Result<Spectrum, SeaStateError> {
        let spectrum = Spectrum::new(self.spectrum)?;
        finite("wave_direction", self.wave_direction)?;
        if self.components <= 0 || self.components > 100_000 {
            return Err(SeaStateError::Count {
                name: "components",
                value: i64::from(self.components),
                reason: "the number of wave components must be between 1 and 100000",
            });
        }
        non_negative("cutoff_frequency", self.cutoff_frequency)?;
        let w0 = spectrum.peak_frequency();
        if self.cutoff_frequency != 0.0 && self.cutoff_frequency < 2.0 * w0 {
            return Err(model_params::ParameterError::OutOfRange {
                name: "cutoff_frequency",
                value: self.cutoff_frequency,
                reason: "it must be 0 (3 w0) or at least twice the peak frequency 2 pi/T0",
            }
            .into());
        }
        self.validate_tunables()?;
        let g = &self.geometry;
        positive("length_overall", g.length_overall)?;
        positive("beam", g.beam)?;
        positive("lateral_area", g.lateral_area)?;
        positive("frontal_area", g.frontal_area)?;
        non_negative("superstructure_area", g.superstructure_area)?;
        non_negative("lateral_perimeter", g.lateral_perimeter)?;
        non_negative("lateral_centroid", g.lateral_centroid)?;
        positive("length", self.length)?;
        non_negative("wave_yaw_gain", self.wave_yaw_gain)?;
        positive("wave_yaw_damping", self.wave_yaw_damping)?;
        positive("draught", self.draught)?;
        finite("drift_coefficient_x", self.drift_coefficient_x)?;
        finite("drift_coefficient_y", self.drift_coefficient_y)?;
        finite("drift_coefficient_n", self.drift_coefficient_n)?;
        Ok(spectrum)
    }

    /// The parameters that may change during a run: wind and current.
    ///
    /// # Errors
    /// A negative or non-finite speed, a non-finite direction.
    pub fn validate_tunables(&self) -> Result<(), SeaStateError> {
        non_negative("wind_speed", self.wind_speed)?;
        finite("wind_direction", self.wind_direction)?;
        non_negative("current_speed", self.current_speed)?;
        finite("current_direction", self.current_direction)?;
        Ok(())
    }

    /// The cut-off in use, rad/s.
    #[must_use]
    pub fn cutoff(&self, spectrum: &Spectrum) -> f64 {
        if self.cutoff_frequency == 0.0 {
            3.0 * spectrum.peak_frequency()
        } else {
            self.cutoff_frequency
        }
    }
}

/// The inputs from the ship.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShipMotion {
    /// Heading, clockwise from north, rad (not wrapped).
    pub heading: f64,
    /// Total speed through the water `U`, m/s.
    pub speed: f64,
    /// Sway velocity through the water, + to starboard, m/s.
    pub sway: f64,
}

/// A quantity that grows at a piecewise-constant rate, kept as its value at the last change of
/// rate plus rate times the time since: exact in time, so that the step size does not matter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Anchor {
    pub time: f64,
    pub value: f64,
    pub rate: f64,
}

impl Anchor {
    fn at(&self, time: f64) -> f64 {
        self.value + self.rate * (time - self.time)
    }

    /// From `time` on, grow at `rate`; nothing changes if the rate is the same.
    fn change_rate(&mut self, time: f64, rate: f64) -> bool {
        if rate.to_bits() == self.rate.to_bits() {
            return false;
        }
        *self = Anchor {
            time,
            value: self.at(time),
            rate,
        };
        true
    }
}

/// The wave outputs at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WaveState {
    /// Elevation at the ship, m.
    pub elevation: f64,
    /// First-order wave-induced yaw, rad.
    pub yaw: f64,
    /// Its rate, rad/s: the exact derivative of the harmonic sum with the ship's motion as the
    /// last step held it (each phase advances at its encounter frequency).
    pub yaw_rate: f64,
    /// Squared envelope `|sum a_k exp(i theta_k)|²`, m².
    pub envelope: f64,
    /// Squared envelope of the reflected waves `|sum R_k a_k exp(i theta_k)|²`, m², with
    /// `R_k` the [`reflection_coefficient`] of component `k`: what the drift loads scale with.
    pub reflected_envelope: f64,
}

/// The loads and the current at the current time, body frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Loads {
    pub x_drift: f64,
    pub y_drift: f64,
    pub n_drift: f64,
    pub x_wind: f64,
    pub y_wind: f64,
    pub n_wind: f64,
    /// Relative wind speed and angle of the true wind (0 without wind).
    pub wind_speed_relative: f64,
    pub wind_angle_relative: f64,
    pub current_u: f64,
    pub current_v: f64,
}

impl Loads {
    /// `X_ext = X_drift + X_wind`.
    #[must_use]
    pub fn x(&self) -> f64 {
        self.x_drift + self.x_wind
    }
    #[must_use]
    pub fn y(&self) -> f64 {
        self.y_drift + self.y_wind
    }
    #[must_use]
    pub fn n(&self) -> f64 {
        self.n_drift + self.n_wind
    }
}

/// `x` with a negative zero made positive: every output of a calm sea is exactly `+0.0`.
fn positive_zero(x: f64) -> f64 {
    x + 0.0
}

/// Scratch space of one evaluation (not part of the state).
#[derive(Clone, Debug, Default)]
struct Scratch {
    phase: Vec<f64>,
    sine: Vec<f64>,
    cosine: Vec<f64>,
    gust_phase: Vec<f64>,
    gust_sine: Vec<f64>,
    gust_cosine: Vec<f64>,
}

/// A running sea state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SeaState {
    params: SeaStateParams,
    spectrum: Spectrum,
    waves: WaveComponents,
    gusts: GustComponents,
    start_time: f64,
    time: f64,
    /// Distance sailed along the waves' direction of travel, `integral of U cos(beta) dt`, m.
    distance: Anchor,
    /// The gust clock `integral of (U0/10)^(3/4) dt`, s.
    gust_clock: Anchor,
    /// The complex gain of each component into the yaw, times its amplitude (for the rate of
    /// `distance`).
    yaw_gain_re: Vec<f64>,
    yaw_gain_im: Vec<f64>,
    /// The same gains times the phase rate, `-re theta'` and `-im theta'`: the yaw rate is
    /// `sum rate_sin sin(theta) + rate_cos cos(theta)`.
    yaw_rate_gain_sin: Vec<f64>,
    yaw_rate_gain_cos: Vec<f64>,
    /// Each component's amplitude times the share the hull reflects, m: the amplitudes of
    /// the drift envelope.
    drift_amplitude: Vec<f64>,
    wave_state: WaveState,
    gust_speed: f64,
    #[serde(skip)]
    scratch: Scratch,
}

impl PartialEq for SeaState {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params
            && self.waves == other.waves
            && self.gusts == other.gusts
            && self.start_time == other.start_time
            && self.time == other.time
            && self.distance == other.distance
            && self.gust_clock == other.gust_clock
            && self.yaw_gain_re == other.yaw_gain_re
            && self.drift_amplitude == other.drift_amplitude
            && self.yaw_gain_im == other.yaw_gain_im
            && self.yaw_rate_gain_sin == other.yaw_rate_gain_sin
            && self.yaw_rate_gain_cos == other.yaw_rate_gain_cos
            && self.wave_state == other.wave_state
            && self.gust_speed == other.gust_speed
    }
}

impl SeaState {
    /// The sea state of `params` at `start_time`, seen from a ship moving as `motion`.
    ///
    /// # Errors
    /// An invalid parameter; a non-finite start time or motion.
    pub fn new(
        params: SeaStateParams,
        start_time: f64,
        motion: ShipMotion,
    ) -> Result<Self, SeaStateError> {
        let spectrum = params.validate()?;
        finite("start_time", start_time)?;
        check_motion(&motion)?;
        let count = usize::try_from(params.components).unwrap_or(1);
        let waves = WaveComponents::new(
            &spectrum,
            count,
            params.cutoff(&spectrum),
            i64::from(params.seed),
        );
        let gusts = if params.gusts {
            GustComponents::new(i64::from(params.seed))
        } else {
            GustComponents::default()
        };
        let mut sea = SeaState {
            params,
            spectrum,
            waves,
            gusts,
            start_time,
            time: start_time,
            distance: Anchor {
                time: start_time,
                value: 0.0,
                rate: 0.0,
            },
            gust_clock: Anchor {
                time: start_time,
                value: 0.0,
                rate: gust_clock_rate(params.wind_speed),
            },
            yaw_gain_re: Vec::new(),
            yaw_gain_im: Vec::new(),
            yaw_rate_gain_sin: Vec::new(),
            yaw_rate_gain_cos: Vec::new(),
            drift_amplitude: Vec::new(),
            wave_state: WaveState::default(),
            gust_speed: 0.0,
            scratch: Scratch::default(),
        };
        sea.drift_amplitude = sea
            .waves
            .amplitude
            .iter()
            .zip(&sea.waves.wavenumber)
            .map(|(a, k)| a * reflection_coefficient(*k, params.draught))
            .collect();
        sea.distance.rate = sea.distance_rate(&motion);
        sea.update_yaw_gains();
        sea.evaluate();
        Ok(sea)
    }

    #[must_use]
    pub fn params(&self) -> &SeaStateParams {
        &self.params
    }

    #[must_use]
    pub fn spectrum(&self) -> &Spectrum {
        &self.spectrum
    }

    #[must_use]
    pub fn components(&self) -> &WaveComponents {
        &self.waves
    }

    /// The time of the outputs, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The wave outputs at [`time`](Self::time).
    #[must_use]
    pub fn waves(&self) -> WaveState {
        self.wave_state
    }

    /// The gust speed on top of the mean wind at [`time`](Self::time), m/s.
    #[must_use]
    pub fn gust_speed(&self) -> f64 {
        self.gust_speed
    }

    /// The distance sailed along the waves' direction of travel since the start, m.
    #[must_use]
    pub fn distance_along_waves(&self) -> f64 {
        self.distance.at(self.time)
    }

    /// Changes the wind (it acts at once on the loads; the gust clock from the next step).
    ///
    /// # Errors
    /// A negative or non-finite speed, a non-finite direction; nothing changes then.
    pub fn set_wind(&mut self, speed: f64, direction: f64) -> Result<(), SeaStateError> {
        let mut params = self.params;
        params.wind_speed = speed;
        params.wind_direction = direction;
        params.validate_tunables()?;
        self.params = params;
        Ok(())
    }

    /// Changes the current (it acts at once).
    ///
    /// # Errors
    /// A negative or non-finite speed, a non-finite direction; nothing changes then.
    pub fn set_current(&mut self, speed: f64, direction: f64) -> Result<(), SeaStateError> {
        let mut params = self.params;
        params.current_speed = speed;
        params.current_direction = direction;
        params.validate_tunables()?;
        self.params = params;
        Ok(())
    }

    /// The direction of travel of the waves relative to the bow, `beta` (rad): pi is head seas.
    #[must_use]
    pub fn relative_wave_direction(&self, heading: f64) -> f64 {
        self.params.wave_direction + PI - heading
    }

    /// `U cos(beta)`: the rate of the distance along the waves' direction of travel.
    fn distance_rate(&self, motion: &ShipMotion) -> f64 {
        motion.speed * self.relative_wave_direction(motion.heading).cos()
    }

    /// The encounter frequency `w - w²/g U cos(beta)` of the wave frequency `w` while the ship
    /// moves as the last step's inputs said.
    #[must_use]
    pub fn encounter_frequency(&self, w: f64) -> f64 {
        w - w * w / GRAVITY * self.distance.rate
    }

    /// Advances from `time` to `time + step` with `motion` held (zero-order hold).
    ///
    /// # Errors
    /// A non-finite motion or a step that is not positive; nothing changes then.
    pub fn step(&mut self, time: f64, step: f64, motion: ShipMotion) -> Result<(), SeaStateError> {
        positive("step", step)?;
        finite("time", time)?;
        check_motion(&motion)?;
        let rate = self.distance_rate(&motion);
        if self.distance.change_rate(time, rate) {
            self.update_yaw_gains();
        }
        self.gust_clock
            .change_rate(time, gust_clock_rate(self.params.wind_speed));
        self.time = time + step;
        self.evaluate();
        Ok(())
    }

    /// The yaw filter `h(s) = K_w s/(s² + 2 lambda w_c s + w_c²)`, `K_w = 2 lambda w_c k`,
    /// at each component's encounter frequency, times its amplitude. The centre `w_c` is the
    /// encounter frequency of the spectral peak, at least a tenth of the peak frequency (a
    /// ship running with the waves at their speed would otherwise meet a filter of zero width).
    fn update_yaw_gains(&mut self) {
        let n = self.waves.len();
        self.yaw_gain_re.resize(n, 0.0);
        self.yaw_gain_im.resize(n, 0.0);
        self.yaw_rate_gain_sin.resize(n, 0.0);
        self.yaw_rate_gain_cos.resize(n, 0.0);
        let w0 = self.spectrum.peak_frequency();
        let centre = self.encounter_frequency(w0).abs().max(0.1 * w0);
        let lambda = self.params.wave_yaw_damping;
        let k_w = 2.0 * lambda * centre * self.params.wave_yaw_gain;
        let rate = self.distance.rate;
        let gains = self.yaw_gain_re.iter_mut().zip(self.yaw_gain_im.iter_mut());
        let components = self.waves.frequency.iter().zip(&self.waves.amplitude);
        for ((re, im), (w, amplitude)) in gains.zip(components) {
            let we = w - w * w / GRAVITY * rate;
            // h(j we) = K_w j we / (centre² - we² + j 2 lambda centre we)
            //         = K_w we (b + j a) / (a² + b²), a = centre² - we², b = 2 lambda centre we.
            let a = centre * centre - we * we;
            let b = 2.0 * lambda * centre * we;
            let scale = k_w * we / (a * a + b * b) * amplitude;
            *re = scale * b;
            *im = scale * a;
        }
        // theta_k = phi_k + w_k (t - t0) - k_k x(t) advances at w_k - k_k dx/dt.
        let rates = self.waves.frequency.iter().zip(&self.waves.wavenumber);
        let rate_gains = self
            .yaw_rate_gain_sin
            .iter_mut()
            .zip(self.yaw_rate_gain_cos.iter_mut());
        let gains = self.yaw_gain_re.iter().zip(&self.yaw_gain_im);
        for (((sin_gain, cos_gain), (re, im)), (w, k)) in rate_gains.zip(gains).zip(rates) {
            let phase_rate = w - k * rate;
            *sin_gain = -re * phase_rate;
            *cos_gain = -im * phase_rate;
        }
    }

    /// The wave and gust outputs at `self.time`.
    fn evaluate(&mut self) {
        let n = self.waves.len();
        let elapsed = self.time - self.start_time;
        let distance = self.distance.at(self.time);
        let mut wave_state = WaveState::default();
        if n > 0 {
            let scratch = &mut self.scratch;
            scratch.phase.resize(n, 0.0);
            scratch.sine.resize(n, 0.0);
            scratch.cosine.resize(n, 0.0);
            let waves = &self.waves;
            // theta_k = phi_k + w_k (t - t0) - k_k x: its rate is the encounter frequency.
            let components = waves
                .phase
                .iter()
                .zip(&waves.frequency)
                .zip(&waves.wavenumber);
            for (theta, ((phi, w), k)) in scratch.phase.iter_mut().zip(components) {
                *theta = phi + w * elapsed - k * distance;
            }
            sin_cos_into(&scratch.phase, &mut scratch.sine, &mut scratch.cosine);
            // Four partial sums each, in a fixed order: independent chains the processor can
            // overlap, and the same result on every build.
            let (mut elevation, mut quadrature, mut yaw, mut yaw_rate) =
                ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
            let (mut reflected, mut reflected_quadrature) = ([0.0; LANES], [0.0; LANES]);
            let chunks = waves
                .amplitude
                .chunks_exact(LANES)
                .zip(scratch.sine.chunks_exact(LANES))
                .zip(scratch.cosine.chunks_exact(LANES))
                .zip(self.yaw_gain_re.chunks_exact(LANES))
                .zip(self.yaw_gain_im.chunks_exact(LANES))
                .zip(self.drift_amplitude.chunks_exact(LANES))
                .zip(self.yaw_rate_gain_sin.chunks_exact(LANES))
                .zip(self.yaw_rate_gain_cos.chunks_exact(LANES));
            for (((((((a, s), c), re), im), r), gs), gc) in chunks {
                for lane in 0..LANES {
                    elevation[lane] += a[lane] * c[lane];
                    quadrature[lane] += a[lane] * s[lane];
                    yaw[lane] += re[lane] * c[lane] - im[lane] * s[lane];
                    yaw_rate[lane] += gs[lane] * s[lane] + gc[lane] * c[lane];
                    reflected[lane] += r[lane] * c[lane];
                    reflected_quadrature[lane] += r[lane] * s[lane];
                }
            }
            let tail = n - n % LANES;
            for i in tail..n {
                let (s, c) = (scratch.sine[i], scratch.cosine[i]);
                elevation[0] += waves.amplitude[i] * c;
                quadrature[0] += waves.amplitude[i] * s;
                yaw[0] += self.yaw_gain_re[i] * c - self.yaw_gain_im[i] * s;
                yaw_rate[0] += self.yaw_rate_gain_sin[i] * s + self.yaw_rate_gain_cos[i] * c;
                reflected[0] += self.drift_amplitude[i] * c;
                reflected_quadrature[0] += self.drift_amplitude[i] * s;
            }
            let total = |x: [f64; LANES]| (x[0] + x[1]) + (x[2] + x[3]);
            let (elevation, quadrature, yaw) = (total(elevation), total(quadrature), total(yaw));
            let yaw_rate = total(yaw_rate);
            let (reflected, reflected_quadrature) = (total(reflected), total(reflected_quadrature));
            wave_state = WaveState {
                elevation,
                yaw,
                yaw_rate,
                envelope: elevation * elevation + quadrature * quadrature,
                reflected_envelope: reflected * reflected
                    + reflected_quadrature * reflected_quadrature,
            };
        }
        self.wave_state = wave_state;
        self.gust_speed = if self.gusts.rate.is_empty() || self.params.wind_speed == 0.0 {
            0.0
        } else {
            let scratch = &mut self.scratch;
            self.gusts.speed_batched(
                self.params.wind_speed,
                self.gust_clock.at(self.time),
                &mut scratch.gust_phase,
                &mut scratch.gust_sine,
                &mut scratch.gust_cosine,
            )
        };
    }

    /// The loads and the current for the ship moving as `motion` now.
    #[must_use]
    pub fn loads(&self, motion: &ShipMotion) -> Loads {
        let p = &self.params;
        let mut loads = Loads::default();
        let (sin_psi, cos_psi) = motion.heading.sin_cos();
        if p.current_speed != 0.0 {
            // cos(beta_c - psi) and sin(beta_c - psi) by the angle-difference identities.
            let (sin_c, cos_c) = p.current_direction.sin_cos();
            loads.current_u = p.current_speed * (cos_c * cos_psi + sin_c * sin_psi);
            loads.current_v = p.current_speed * (sin_c * cos_psi - cos_c * sin_psi);
        }
        let envelope = self.wave_state.reflected_envelope;
        if envelope != 0.0 {
            let beta = self.relative_wave_direction(motion.heading);
            let (sin_b, cos_b) = beta.sin_cos();
            let force = 0.5 * WATER_DENSITY * GRAVITY * envelope;
            loads.x_drift = force * p.geometry.beam * p.drift_coefficient_x * cos_b;
            loads.y_drift = force * p.length * p.drift_coefficient_y * sin_b;
            loads.n_drift =
                -force * p.length * p.length * p.drift_coefficient_n * (2.0 * beta).sin();
        }
        if p.wind_speed != 0.0 {
            // Over ground = through the water + current; the air moves toward
            // wind_direction + pi at the mean speed plus the gust.
            let surge = (motion.speed * motion.speed - motion.sway * motion.sway)
                .max(0.0)
                .sqrt();
            let u_ground = surge + loads.current_u;
            let v_ground = motion.sway + loads.current_v;
            let wind = p.wind_speed + self.gust_speed;
            let (sin_w, cos_w) = p.wind_direction.sin_cos();
            let cos_rel = cos_w * cos_psi + sin_w * sin_psi;
            let sin_rel = sin_w * cos_psi - cos_w * sin_psi;
            let (speed, angle) =
                relative_wind(u_ground + wind * cos_rel, v_ground + wind * sin_rel);
            let (x, y, n) = isherwood_loads(&p.geometry, speed, angle);
            // The hull model's calm-water resistance holds in still air: only the change the
            // wind makes is a load.
            let (still_speed, still_angle) = relative_wind(u_ground, v_ground);
            let (x0, y0, n0) = isherwood_loads(&p.geometry, still_speed, still_angle);
            loads.x_wind = x - x0;
            loads.y_wind = y - y0;
            loads.n_wind = n - n0;
            loads.wind_speed_relative = speed;
            loads.wind_angle_relative = angle;
        }
        Loads {
            x_drift: positive_zero(loads.x_drift),
            y_drift: positive_zero(loads.y_drift),
            n_drift: positive_zero(loads.n_drift),
            x_wind: positive_zero(loads.x_wind),
            y_wind: positive_zero(loads.y_wind),
            n_wind: positive_zero(loads.n_wind),
            wind_speed_relative: positive_zero(loads.wind_speed_relative),
            wind_angle_relative: positive_zero(loads.wind_angle_relative),
            current_u: positive_zero(loads.current_u),
            current_v: positive_zero(loads.current_v),
        }
    }
}

fn check_motion(motion: &ShipMotion) -> Result<(), SeaStateError> {
    finite("psi", motion.heading)?;
    non_negative("U", motion.speed)?;
    finite("v", motion.sway)?;
    Ok(())
}
