//! The ship's sensors, between the plant (the Mariner, the steering gear, the sea state) and
//! the controller: a gyrocompass for the heading, a rate gyro for the yaw rate and a rudder
//! angle indicator, with their errors and faults.
//!
//! # Equations
//!
//! Each sensor `s` measures a true value `x`: the gyrocompass `psi + psi_wave` (the
//! first-order wave yaw is body motion the compass sees), the rate gyro `r + r_wave`, the
//! indicator `delta`. A sensor with a sample rate `f_s > 0` takes samples at `t_k = k / f_s` and holds
//! each until the next:
//!
//! ```text
//! y_k = Q( x(t_k) + bias + ramp(t_k) + step(t_k) + b_k + sigma w_k )
//! b_k = b_(k-1) + (sigma_rw / sqrt(f_s)) v_k,   b at the first sample = 0
//! ramp(t) = rate (t - t_ramp) for t >= t_ramp, else 0;   step(t) = size for t >= t_step, else 0
//! Q(v) = q round(v / q)  (half away from zero; Q(v) = v when q = 0)
//! ```
//!
//! `w_k` and `v_k` are standard normal numbers drawn from a counter-based generator indexed by
//! the seed, the sensor's stream and `k` ([`noise::standard_normal`]): the noise of sample `k`
//! is the same whatever communication step brought the sensor there. The random walk `b_k`
//! has increments of variance `sigma_rw^2 / f_s`, summed in the order of `k`. A hold fault
//! (gyro freeze, rudder sensor stuck) active at `t_k` means sample `k` is not taken: the
//! output keeps the last sample before the onset, bit for bit (a sensor held from its very
//! first sample keeps that one). Every fault acts on the first sample with `t_k >= onset`.
//!
//! The sample rate must be positive: every sensor is sampled, [`DEFAULT_SAMPLE_RATE`] by
//! default. A zero rate is refused with the parameter's name, like any other bad value.
//!
//! A zero term of either sign adds nothing, not even to the sign of a zero: in IEEE 754
//! arithmetic `-0.0 + 0.0` is `+0.0`, so a plain sum would turn a heading of `-0.0` into
//! `+0.0` in calm water. [`offset`] skips zero terms, so with `psi_wave = 0`, no errors and no
//! faults the measurements are the true values bit for bit (sampled and held, when sampled);
//! with a non-zero term they are the IEEE sums, in the order of the equation.
//!
//! # Time
//!
//! A sample belongs to the instant `t_k`: at a time `t` within `1e-9` (relative) of `t_k`,
//! the sample is taken from the inputs as they stand, so [`Sensors::measure`] after new
//! inputs at `t_k` answers the sample of those inputs, and [`Sensors::step`] from `t_k` keeps
//! it. Between grid instants the output is the held sample. A start time between two grid
//! instants counts as the earlier one: the first sample is taken from the inputs at the start.
//!
//! # Units and signs
//!
//! SI throughout: angles in rad, rates in rad/s, times in s, sample rates in Hz, the drift
//! sigma in rad/sqrt(s) (rad/s/sqrt(s) for the rate gyro), the drift-fault rate in rad/s.
//! The heading is clockwise from north (NED) and continuous, never wrapped, like the
//! Mariner's; the wave yaw has the sign of the heading; a positive rudder angle gives a
//! positive (starboard) yaw rate. Every error adds to the measurement with its own sign: a
//! positive bias, ramp or step makes the sensor read high.
//!
//! # The rate gyro and the wave-induced yaw rate
//!
//! A rate gyro measures the body's yaw rate, and the wave-induced yaw is body motion, so it
//! reads `r + r_wave`, where `r_wave = d(psi_wave)/dt` is the sea state's analytic derivative
//! of its harmonic sum (an input, not a difference across communication steps, which would
//! depend on the step and lag by half of it). In calm water `r_wave = 0` adds nothing.
//!
//! ```
//! use sensors::{SensorFaults, SensorSpec, Sensors, SensorsConfig, TrueMotion};
//!
//! // A gyrocompass sampled at 10 Hz with 0.05 deg of white noise; the rest ideal.
//! let config = SensorsConfig {
//!     heading: SensorSpec { sample_rate: 10.0, noise_sigma: 0.05f64.to_radians(), ..SensorSpec::IDEAL },
//!     ..SensorsConfig::IDEAL
//! };
//! let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0)?;
//! let truth = TrueMotion { heading: 0.5, yaw_rate: 0.01, rudder: -0.1, ..TrueMotion::default() };
//! let first = sensors.measure(&truth);
//! assert!(first.heading != 0.5 && (first.heading - 0.5).abs() < 0.01);
//! assert_eq!((first.yaw_rate, first.rudder), (0.01, -0.1));
//! // Between samples the output holds, whatever the inputs do.
//! sensors.step(&truth, 0.05)?;
//! let later = TrueMotion { heading: 0.6, ..truth };
//! assert_eq!(sensors.measure(&later).heading, first.heading);
//! # Ok::<(), sensors::SensorError>(())
//! ```

pub mod noise;

pub use model_params::ParameterError;
use serde::{Deserialize, Serialize};

/// The sample rate of every sensor unless set, Hz: a common gyrocompass output rate, and the
/// controller's own rate, so that a loop stepped at 0.1 s sees every sample as it is taken.
pub const DEFAULT_SAMPLE_RATE: f64 = 10.0;

/// The highest sample rate a sensor takes, Hz: far above any ship sensor's, and low enough
/// that the longest step the export layer takes (10^5 s) stays a bounded amount of work.
pub const MAX_SAMPLE_RATE: f64 = 1000.0;

/// Relative tolerance of a time on the sample grid: a communication point `n h` computed by
/// an importer is off `k / f_s` by a few ulps, and must still count as that grid instant.
const GRID_TOLERANCE: f64 = 1e-9;

/// The largest sample index, 2^52: beyond it `t f_s` cannot tell neighbouring samples apart.
const LARGEST_INDEX: f64 = 4_503_599_627_370_496.0;

/// The true motion at one instant: what the sensors measure.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TrueMotion {
    /// Heading, rad, clockwise from north, continuous (not wrapped).
    pub heading: f64,
    /// Yaw rate, rad/s, positive to starboard.
    pub yaw_rate: f64,
    /// Rudder angle, rad; positive gives a positive yaw rate.
    pub rudder: f64,
    /// First-order wave-induced yaw, rad, with the sign of the heading; 0 in calm water.
    pub wave_yaw: f64,
    /// Its rate `d(psi_wave)/dt`, rad/s; 0 in calm water.
    pub wave_yaw_rate: f64,
}

/// What the sensors report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Gyrocompass heading, rad: the true heading plus the wave yaw and the errors.
    pub heading: f64,
    /// Rate-gyro yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Rudder angle indicator, rad.
    pub rudder: f64,
}

/// The three sensors, in the order of [`Sensors`]' channels; the number is the sensor's
/// stream in the noise generator (white noise `2 n`, random walk `2 n + 1`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Sensor {
    /// The gyrocompass, measuring the heading.
    Gyrocompass = 0,
    /// The rate gyro, measuring the yaw rate.
    RateGyro = 1,
    /// The rudder angle indicator.
    RudderIndicator = 2,
}

/// The model's names of one sensor's parameters (the FMU maps them to its variable names).
struct Names {
    sample_rate: &'static str,
    quantum: &'static str,
    noise_sigma: &'static str,
    bias: &'static str,
    drift_sigma: &'static str,
    hold_onset: &'static str,
    ramp_rate: &'static str,
    ramp_onset: &'static str,
    step_size: &'static str,
    step_onset: &'static str,
}

macro_rules! names {
    ($prefix:literal) => {
        Names {
            sample_rate: concat!($prefix, "_sample_rate"),
            quantum: concat!($prefix, "_quantum"),
            noise_sigma: concat!($prefix, "_noise_sigma"),
            bias: concat!($prefix, "_bias"),
            drift_sigma: concat!($prefix, "_drift_sigma"),
            hold_onset: concat!($prefix, "_hold_onset"),
            ramp_rate: concat!($prefix, "_ramp_rate"),
            ramp_onset: concat!($prefix, "_ramp_onset"),
            step_size: concat!($prefix, "_step_size"),
            step_onset: concat!($prefix, "_step_onset"),
        }
    };
}

impl Sensor {
    /// Every sensor, in channel order.
    pub const ALL: [Sensor; 3] = [
        Sensor::Gyrocompass,
        Sensor::RateGyro,
        Sensor::RudderIndicator,
    ];

    fn names(self) -> &'static Names {
        static HEADING: Names = names!("heading");
        static YAW_RATE: Names = names!("yaw_rate");
        static RUDDER: Names = names!("rudder");
        match self {
            Sensor::Gyrocompass => &HEADING,
            Sensor::RateGyro => &YAW_RATE,
            Sensor::RudderIndicator => &RUDDER,
        }
    }

    fn noise_stream(self) -> u64 {
        2 * self as u64
    }

    fn walk_stream(self) -> u64 {
        2 * self as u64 + 1
    }
}

/// One sensor's sampling and errors, in the unit of its measurement (see the crate's
/// equations). [`SensorSpec::IDEAL`] is the exact sensor at the default rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorSpec {
    /// Sample rate `f_s`, Hz: > 0 and at most [`MAX_SAMPLE_RATE`].
    pub sample_rate: f64,
    /// Quantisation step `q`; 0: none.
    pub quantum: f64,
    /// White-noise standard deviation `sigma` per sample.
    pub noise_sigma: f64,
    /// Constant bias.
    pub bias: f64,
    /// Random-walk drift `sigma_rw`, per sqrt(s).
    pub drift_sigma: f64,
}

impl SensorSpec {
    /// A sensor without errors, sampled at [`DEFAULT_SAMPLE_RATE`].
    pub const IDEAL: SensorSpec = SensorSpec {
        sample_rate: DEFAULT_SAMPLE_RATE,
        quantum: 0.0,
        noise_sigma: 0.0,
        bias: 0.0,
        drift_sigma: 0.0,
    };

    fn validate(&self, names: &Names) -> Result<(), ParameterError> {
        model_params::positive(names.sample_rate, self.sample_rate)?;
        model_params::at_most(
            names.sample_rate,
            self.sample_rate,
            MAX_SAMPLE_RATE,
            "a sensor samples at 1000 Hz at most",
        )?;
        model_params::non_negative(names.quantum, self.quantum)?;
        model_params::non_negative(names.noise_sigma, self.noise_sigma)?;
        model_params::finite(names.bias, self.bias)?;
        model_params::non_negative(names.drift_sigma, self.drift_sigma)?;
        Ok(())
    }
}

/// Every sensor's specification and the one seed of their noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorsConfig {
    /// The gyrocompass.
    pub heading: SensorSpec,
    /// The rate gyro.
    pub yaw_rate: SensorSpec,
    /// The rudder angle indicator.
    pub rudder: SensorSpec,
    /// Seed of the noise; each sensor draws its own streams under it.
    pub seed: u64,
}

impl SensorsConfig {
    /// Sensors without errors, sampled at [`DEFAULT_SAMPLE_RATE`].
    pub const IDEAL: SensorsConfig = SensorsConfig {
        heading: SensorSpec::IDEAL,
        yaw_rate: SensorSpec::IDEAL,
        rudder: SensorSpec::IDEAL,
        seed: 0,
    };

    fn spec(&self, sensor: Sensor) -> SensorSpec {
        match sensor {
            Sensor::Gyrocompass => self.heading,
            Sensor::RateGyro => self.yaw_rate,
            Sensor::RudderIndicator => self.rudder,
        }
    }

    /// Every rate must be finite, > 0 and at most [`MAX_SAMPLE_RATE`], every sigma and
    /// quantum finite and >= 0, a bias finite.
    ///
    /// # Errors
    /// The first bad parameter, named as `<sensor>_<field>`, e.g. `heading_noise_sigma`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        Sensor::ALL
            .iter()
            .try_for_each(|&s| self.spec(s).validate(s.names()))
    }
}

/// The faults of one sensor; each acts from its onset time (s) on. The FMU exposes the
/// gyrocompass's hold (freeze) and ramp (drift fault) and the rudder indicator's hold (stuck)
/// and step (bias step); the model has all three for every sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelFaults {
    /// The onset of a hold (freeze, stuck): the output keeps its last value; `None`: healthy.
    pub hold: Option<f64>,
    /// Rate of a ramp added from `ramp_onset` on, per second (rad/s for the gyrocompass); 0:
    /// none.
    pub ramp_rate: f64,
    /// Onset of the ramp, s.
    pub ramp_onset: f64,
    /// Size of a step added from `step_onset` on; 0: none.
    pub step_size: f64,
    /// Onset of the step, s.
    pub step_onset: f64,
}

impl ChannelFaults {
    /// No fault.
    pub const NONE: ChannelFaults = ChannelFaults {
        hold: None,
        ramp_rate: 0.0,
        ramp_onset: 0.0,
        step_size: 0.0,
        step_onset: 0.0,
    };

    fn validate(&self, names: &Names) -> Result<(), ParameterError> {
        if let Some(onset) = self.hold {
            model_params::finite(names.hold_onset, onset)?;
        }
        model_params::finite(names.ramp_rate, self.ramp_rate)?;
        model_params::finite(names.ramp_onset, self.ramp_onset)?;
        model_params::finite(names.step_size, self.step_size)?;
        model_params::finite(names.step_onset, self.step_onset)
    }

    fn holding(&self, t: f64) -> bool {
        self.hold.is_some_and(|onset| t >= onset)
    }

    fn ramp(&self, t: f64) -> f64 {
        if self.ramp_rate != 0.0 && t >= self.ramp_onset {
            self.ramp_rate * (t - self.ramp_onset)
        } else {
            0.0
        }
    }

    fn step(&self, t: f64) -> f64 {
        if t >= self.step_onset {
            self.step_size
        } else {
            0.0
        }
    }
}

/// The faults of every sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorFaults {
    /// The gyrocompass.
    pub heading: ChannelFaults,
    /// The rate gyro.
    pub yaw_rate: ChannelFaults,
    /// The rudder angle indicator.
    pub rudder: ChannelFaults,
}

impl SensorFaults {
    /// Healthy sensors.
    pub const NONE: SensorFaults = SensorFaults {
        heading: ChannelFaults::NONE,
        yaw_rate: ChannelFaults::NONE,
        rudder: ChannelFaults::NONE,
    };

    fn of(&self, sensor: Sensor) -> ChannelFaults {
        match sensor {
            Sensor::Gyrocompass => self.heading,
            Sensor::RateGyro => self.yaw_rate,
            Sensor::RudderIndicator => self.rudder,
        }
    }

    /// Every onset, rate and size must be finite.
    ///
    /// # Errors
    /// The first bad one, named as `<sensor>_<field>`, e.g. `rudder_step_onset`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        Sensor::ALL
            .iter()
            .try_for_each(|&s| self.of(s).validate(s.names()))
    }
}

/// What can go wrong while the sensors run.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SensorError {
    /// A parameter is out of its range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A time whose sample index does not fit the grid.
    #[error(
        "t = {time} s is beyond the sample grid of the {sensor:?} at {rate} Hz (more than 2^52 samples from t = 0)"
    )]
    OffTheGrid {
        /// The sensor.
        sensor: Sensor,
        /// The time.
        time: f64,
        /// Its sample rate, Hz.
        rate: f64,
    },
    /// A step that is not finite and positive, or a start time that is not finite.
    #[error("{what} must be finite{positive}, got {value}")]
    BadTime {
        /// Which time.
        what: &'static str,
        /// ", > 0" for a step.
        positive: &'static str,
        /// The value.
        value: f64,
    },
}

/// One sensor's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Channel {
    sensor: Sensor,
    spec: SensorSpec,
    faults: ChannelFaults,
    /// The index of the next sample to take.
    next_index: i64,
    /// The last sample taken.
    held: Option<f64>,
    /// The index the random walk stands at, and its value there.
    walk_index: i64,
    walk: f64,
}

/// `t f_s`, the grid position of `t`, when the index fits.
fn grid_position(t: f64, rate: f64) -> Option<f64> {
    let x = t * rate;
    (x.abs() <= LARGEST_INDEX).then_some(x)
}

fn tolerance(x: f64) -> f64 {
    GRID_TOLERANCE * x.abs().max(1.0)
}

/// The last grid index at or before position `x` (a position a hair below an index is on it).
// |x| <= 2^52 (checked by `grid_position`), so the cast is exact.
fn floor_index(x: f64) -> i64 {
    (x + tolerance(x)).floor() as i64
}

/// The first grid index at or after position `x`.
// |x| <= 2^52 (checked by `grid_position`), so the cast is exact.
fn ceil_index(x: f64) -> i64 {
    (x - tolerance(x)).ceil() as i64
}

impl Channel {
    fn new(
        sensor: Sensor,
        spec: SensorSpec,
        faults: ChannelFaults,
        start: f64,
    ) -> Result<Channel, SensorError> {
        let x = grid_position(start, spec.sample_rate).ok_or(SensorError::OffTheGrid {
            sensor,
            time: start,
            rate: spec.sample_rate,
        })?;
        let first = floor_index(x);
        Ok(Channel {
            sensor,
            spec,
            faults,
            next_index: first,
            held: None,
            walk_index: first,
            walk: 0.0,
        })
    }

    // |k| <= 2^52: the conversion is exact.
    fn sample_time(&self, k: i64) -> f64 {
        k as f64 / self.spec.sample_rate
    }

    /// The random walk at sample `k >= walk_index`.
    fn walk_at(&self, k: i64, seed: u64) -> f64 {
        if self.spec.drift_sigma == 0.0 {
            return self.walk;
        }
        let scale = self.spec.drift_sigma / self.spec.sample_rate.sqrt();
        let stream = self.sensor.walk_stream();
        // A negative index (a start before t = 0) is just another counter.
        (self.walk_index + 1..=k).fold(self.walk, |walk, j| {
            walk + scale * noise::standard_normal(seed, stream, j as u64)
        })
    }

    fn advance_walk(&mut self, k: i64, seed: u64) {
        if k > self.walk_index {
            self.walk = self.walk_at(k, seed);
            self.walk_index = k;
        }
    }

    /// Sample `k` of `truth`, with the random walk at `walk`.
    fn sample(&self, k: i64, truth: f64, walk: f64, seed: u64) -> f64 {
        let t = self.sample_time(k);
        let noise = if self.spec.noise_sigma > 0.0 {
            let z = noise::standard_normal(seed, self.sensor.noise_stream(), k as u64);
            self.spec.noise_sigma * z
        } else {
            0.0
        };
        let value = offset(truth, self.spec.bias);
        let value = offset(value, self.faults.ramp(t));
        let value = offset(value, self.faults.step(t));
        let value = offset(value, walk);
        quantize(offset(value, noise), self.spec.quantum)
    }

    /// Whether sample `k` is taken: not under a hold, unless nothing was taken yet.
    fn takes(&self, k: i64) -> bool {
        self.held.is_none() || !self.faults.holding(self.sample_time(k))
    }

    fn output(&self, time: f64, truth: f64, seed: u64) -> f64 {
        let now = grid_position(time, self.spec.sample_rate).map_or(self.next_index, floor_index);
        // At a grid instant whose sample is not taken yet, it is taken from the inputs as
        // they stand (a step from here keeps exactly this value).
        if now >= self.next_index && self.takes(now) {
            return self.sample(now, truth, self.walk_at(now, seed), seed);
        }
        self.held
            .unwrap_or_else(|| self.sample(now, truth, self.walk_at(now, seed), seed))
    }

    fn step(&mut self, to: f64, truth: f64, seed: u64) -> Result<(), SensorError> {
        let end = grid_position(to, self.spec.sample_rate).ok_or(SensorError::OffTheGrid {
            sensor: self.sensor,
            time: to,
            rate: self.spec.sample_rate,
        })?;
        let end = ceil_index(end);
        if end <= self.next_index {
            return Ok(());
        }
        // The samples of [from, to) are next_index..end; only the last one taken is seen.
        // A hold is active from some index on, so that one is the last before the hold, or
        // the first of the range when nothing was ever taken.
        let last = (self.next_index..end)
            .rev()
            .find(|&k| !self.faults.holding(self.sample_time(k)))
            .or(self.held.is_none().then_some(self.next_index));
        if let Some(k) = last {
            self.advance_walk(k, seed);
            self.held = Some(self.sample(k, truth, self.walk, seed));
        }
        self.advance_walk(end - 1, seed);
        self.next_index = end;
        Ok(())
    }
}

/// The three sensors of the steering loop, with their clock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    config: SensorsConfig,
    channels: [Channel; 3],
    time: f64,
}

impl Sensors {
    /// The sensors of `config` with `faults`, starting at `start` s.
    ///
    /// # Errors
    /// A bad parameter ([`SensorsConfig::validate`], [`SensorFaults::validate`]), a start time
    /// that is not finite or whose sample index does not fit a sensor's grid.
    pub fn new(
        config: SensorsConfig,
        faults: SensorFaults,
        start: f64,
    ) -> Result<Sensors, SensorError> {
        config.validate()?;
        faults.validate()?;
        if !start.is_finite() {
            return Err(SensorError::BadTime {
                what: "the start time",
                positive: "",
                value: start,
            });
        }
        let channel = |s: Sensor| Channel::new(s, config.spec(s), faults.of(s), start);
        Ok(Sensors {
            config,
            channels: [
                channel(Sensor::Gyrocompass)?,
                channel(Sensor::RateGyro)?,
                channel(Sensor::RudderIndicator)?,
            ],
            time: start,
        })
    }

    /// The configuration the sensors were built with.
    #[must_use]
    pub fn config(&self) -> SensorsConfig {
        self.config
    }

    /// The faults as they stand.
    #[must_use]
    pub fn faults(&self) -> SensorFaults {
        let [heading, yaw_rate, rudder] = self.channels.each_ref().map(|c| c.faults);
        SensorFaults {
            heading,
            yaw_rate,
            rudder,
        }
    }

    /// Changes the faults while running; each acts on every sample not yet taken whose
    /// instant is at or after its onset. The sample of the current grid instant is taken by
    /// the step that leaves it, so a hold set there with a past onset keeps the sample before
    /// it.
    ///
    /// # Errors
    /// A value that is not finite ([`SensorFaults::validate`]); the faults are then unchanged.
    pub fn set_faults(&mut self, faults: SensorFaults) -> Result<(), ParameterError> {
        faults.validate()?;
        for channel in &mut self.channels {
            channel.faults = faults.of(channel.sensor);
        }
        Ok(())
    }

    /// The sensors' time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    fn truths(truth: &TrueMotion) -> [f64; 3] {
        [
            offset(truth.heading, truth.wave_yaw),
            offset(truth.yaw_rate, truth.wave_yaw_rate),
            truth.rudder,
        ]
    }

    /// The measurements at the current time, the inputs being `truth`.
    #[must_use]
    pub fn measure(&self, truth: &TrueMotion) -> Measurements {
        let seed = self.config.seed;
        let values = Self::truths(truth);
        let [heading, yaw_rate, rudder] =
            [0, 1, 2].map(|i| self.channels[i].output(self.time, values[i], seed));
        Measurements {
            heading,
            yaw_rate,
            rudder,
        }
    }

    /// Advances by `h` s with the inputs `truth` held: the samples of `[t, t + h)` are taken.
    ///
    /// # Errors
    /// `h` not finite and > 0, or an end time off a sensor's grid; the sensors are then
    /// unchanged.
    pub fn step(&mut self, truth: &TrueMotion, h: f64) -> Result<(), SensorError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SensorError::BadTime {
                what: "the step",
                positive: " and > 0",
                value: h,
            });
        }
        let to = self.time + h;
        let values = Self::truths(truth);
        let mut channels = self.channels.clone();
        for (channel, value) in channels.iter_mut().zip(values) {
            channel.step(to, value, self.config.seed)?;
        }
        self.channels = channels;
        self.time = to;
        Ok(())
    }
}

/// `value + term`, except that a zero `term` of either sign returns `value` unchanged: the
/// IEEE sum `-0.0 + 0.0` is `+0.0`, and a measurement of a calm, unbiased path must keep even
/// the sign of a zero. For every non-zero `term` it is the IEEE sum.
#[must_use]
pub fn offset(value: f64, term: f64) -> f64 {
    if term == 0.0 { value } else { value + term }
}

/// `value` rounded to the nearest multiple of `quantum` (half away from zero); `value` itself
/// when `quantum` is 0, or when `value / quantum` is beyond 2^52 (then every double near it
/// is already such a multiple, as far as a double can say).
#[must_use]
pub fn quantize(value: f64, quantum: f64) -> f64 {
    if quantum == 0.0 {
        return value;
    }
    let steps = value / quantum;
    if steps.abs() < LARGEST_INDEX {
        steps.round() * quantum
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of every kind an importer may hand over: signed zeros, subnormals, huge, tiny,
    /// several turns of heading, ordinary angles.
    const VALUES: [f64; 12] = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE / 4.0,
        -f64::MIN_POSITIVE / 4.0,
        1e-300,
        0.1,
        -0.1,
        0.523_598_775_598_298_8,
        -2.9,
        4.0 * std::f64::consts::PI + 0.01,
        1e300,
        -1e300,
    ];

    fn truth(heading: f64, wave_yaw: f64) -> TrueMotion {
        TrueMotion {
            heading,
            yaw_rate: heading / 3.0,
            rudder: -heading / 7.0,
            wave_yaw,
            wave_yaw_rate: 0.0,
        }
    }

    fn ideal() -> Sensors {
        Sensors::new(SensorsConfig::IDEAL, SensorFaults::NONE, 0.0).unwrap()
    }

    fn with_biases(heading: f64, yaw_rate: f64, rudder: f64) -> Sensors {
        let spec = |bias| SensorSpec {
            bias,
            ..SensorSpec::IDEAL
        };
        let config = SensorsConfig {
            heading: spec(heading),
            yaw_rate: spec(yaw_rate),
            rudder: spec(rudder),
            seed: 0,
        };
        Sensors::new(config, SensorFaults::NONE, 0.0).unwrap()
    }

    #[test]
    fn calm_water_measurements_are_the_true_values_bit_for_bit() {
        let sensors = ideal();
        for value in VALUES {
            for calm in [0.0, -0.0] {
                let t = truth(value, calm);
                let m = sensors.measure(&t);
                assert_eq!(m.heading.to_bits(), value.to_bits(), "psi = {value:e}");
                assert_eq!(m.yaw_rate.to_bits(), t.yaw_rate.to_bits());
                assert_eq!(m.rudder.to_bits(), t.rudder.to_bits());
            }
        }
    }

    #[test]
    fn a_plain_sum_would_lose_the_sign_of_a_zero_heading() {
        // What `offset` exists for: the naive sum differs exactly here.
        assert_eq!((-0.0f64 + 0.0).to_bits(), 0.0f64.to_bits());
        let m = ideal().measure(&truth(-0.0, 0.0));
        assert!(m.heading == 0.0 && m.heading.is_sign_negative());
    }

    #[test]
    fn the_measured_heading_is_the_ieee_sum_with_the_wave_yaw() {
        let sensors = ideal();
        for heading in VALUES {
            for wave_yaw in VALUES.into_iter().filter(|w| *w != 0.0) {
                let m = sensors.measure(&truth(heading, wave_yaw));
                assert_eq!(
                    m.heading.to_bits(),
                    (heading + wave_yaw).to_bits(),
                    "{heading:e} + {wave_yaw:e}"
                );
            }
        }
        // Cancellation gives +0 as IEEE 754 says, not the heading.
        let m = sensors.measure(&truth(0.1, -0.1));
        assert_eq!(m.heading.to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn the_rate_gyro_sees_the_wave_yaw_rate_and_the_compass_the_wave_yaw() {
        let sensors = ideal();
        let still = sensors.measure(&truth(0.3, 0.0));
        let waves = sensors.measure(&TrueMotion {
            wave_yaw_rate: -0.02,
            ..truth(0.3, 0.05)
        });
        assert_eq!(waves.yaw_rate.to_bits(), (0.3f64 / 3.0 - 0.02).to_bits());
        assert_eq!(still.rudder, waves.rudder);
        assert_eq!(waves.heading - still.heading, (0.3f64 + 0.05) - 0.3);
        // A calm wave yaw rate of either sign keeps the yaw rate's bits, the sign of 0 too.
        for calm in [0.0, -0.0] {
            let m = sensors.measure(&TrueMotion {
                yaw_rate: -0.0,
                wave_yaw_rate: calm,
                ..truth(0.3, 0.0)
            });
            assert!(m.yaw_rate == 0.0 && m.yaw_rate.is_sign_negative());
        }
    }

    #[test]
    fn biases_add_to_their_own_measurement() {
        let sensors = with_biases(0.01, -0.002, 0.05);
        assert_eq!(sensors.config().heading.bias, 0.01);
        let t = truth(0.4, 0.03);
        let m = sensors.measure(&t);
        assert_eq!(m.heading, (0.4 + 0.03) + 0.01);
        assert_eq!(m.yaw_rate, t.yaw_rate - 0.002);
        assert_eq!(m.rudder, t.rudder + 0.05);
        // Zero biases of either sign are ideal sensors.
        assert_eq!(
            with_biases(-0.0, -0.0, -0.0).measure(&t),
            ideal().measure(&t)
        );
    }

    #[test]
    fn a_bias_that_is_not_finite_is_refused_with_its_name() {
        for (spec_of, name) in [
            (0, "heading_bias"),
            (1, "yaw_rate_bias"),
            (2, "rudder_bias"),
        ] {
            let bad = SensorSpec {
                bias: [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][spec_of],
                ..SensorSpec::IDEAL
            };
            let mut config = SensorsConfig::IDEAL;
            match spec_of {
                0 => config.heading = bad,
                1 => config.yaw_rate = bad,
                _ => config.rudder = bad,
            }
            let error = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap_err();
            let SensorError::Parameter(error) = error else {
                panic!("{error:?}")
            };
            assert_eq!(error.parameter(), name);
            assert!(error.to_string().contains("must be finite"), "{error}");
        }
    }

    #[test]
    fn quantisation_rounds_to_the_nearest_step_and_keeps_zeros() {
        assert_eq!(quantize(0.123_456, 0.0), 0.123_456);
        assert_eq!(quantize(0.1234, 0.001), 123.0 * 0.001);
        assert_eq!(quantize(-0.1236, 0.001), -124.0 * 0.001);
        assert_eq!(quantize(0.0025, 0.001), 3.0 * 0.001, "half away from zero");
        assert_eq!(quantize(-0.0, 0.01).to_bits(), (-0.0f64).to_bits());
        assert_eq!(quantize(1e300, 1e-300), 1e300, "beyond 2^52 steps");
        assert_eq!(quantize(1e300, 5e-324), 1e300, "an infinite ratio");
    }

    #[test]
    fn sensors_survive_a_snapshot_bit_for_bit() {
        let config = SensorsConfig {
            heading: SensorSpec {
                sample_rate: 10.0,
                noise_sigma: 1e-3,
                drift_sigma: 1e-4,
                bias: -0.0,
                quantum: 0.0,
            },
            yaw_rate: SensorSpec {
                bias: 1e-310,
                ..SensorSpec::IDEAL
            },
            rudder: SensorSpec {
                bias: 0.1 + 0.2,
                ..SensorSpec::IDEAL
            },
            seed: 42,
        };
        let mut sensors = Sensors::new(config, SensorFaults::NONE, 0.0).unwrap();
        let t = truth(0.2, 0.01);
        for _ in 0..37 {
            sensors.step(&t, 0.07).unwrap();
        }
        let text = serde_json::to_string(&sensors).unwrap();
        let mut back: Sensors = serde_json::from_str(&text).unwrap();
        assert_eq!(back, sensors);
        for _ in 0..20 {
            sensors.step(&t, 0.07).unwrap();
            back.step(&t, 0.07).unwrap();
            let bits = |m: Measurements| [m.heading, m.yaw_rate, m.rudder].map(f64::to_bits);
            assert_eq!(bits(back.measure(&t)), bits(sensors.measure(&t)));
        }
    }
}
