//! Wind: a field of velocity in space and time. Once per physics step the
//! wind of the whole world is drawn: a mean velocity plus a stochastic part
//! from a seeded, portable generator (ChaCha8; the same seed gives the same
//! sequence on every machine), and an IEC gust event if there is one. Where
//! the air meets the kite (each foil's centroid) that is multiplied by the
//! height profile ([`Shear`]) and frozen turbulence carried by the mean wind
//! is added ([`TurbulenceField`]); or a field of your own ([`WindField`])
//! gives the velocity at every point.
//!
//! - [`WindModel::Steady`]: the mean wind, unchanged.
//! - [`WindModel::UniformSpeed`]: the report's noise. Each physics step the speed
//!   is drawn uniformly from `[min, max]`, along the mean direction, one draw
//!   for the whole world. It is white noise: its effect on the kite shrinks as
//!   the step shrinks (NOTES.md).
//! - [`WindModel::Gusts`]: speed and direction each follow an Ornstein-Uhlenbeck
//!   process with its own time scale, sampled exactly, so the statistics do not
//!   depend on the step.
//!
//! With no shear, no turbulence and no field of your own the wind is the same
//! everywhere and each foil feels the step's sample itself, bit for bit as
//! before the field existed.

mod field;
pub mod iec;
mod shear;
pub mod turbulence;

pub use field::{Air, WindField};
pub use shear::Shear;
pub use turbulence::{Intensity, TurbulenceField, TurbulenceGrid, TurbulenceSpec};

use crate::Vector3;
use iec::GustEvent;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt;
use std::sync::Arc;

/// What is wrong with a wind.
#[derive(Clone, Debug, PartialEq)]
pub enum WindError {
    /// A parameter out of its range.
    Invalid {
        /// Which part of the wind (`shear`, `turbulence`, `gust`).
        what: &'static str,
        /// Which field.
        field: &'static str,
        /// What it must be.
        must_be: &'static str,
        /// What it is.
        value: f64,
    },
}

impl fmt::Display for WindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WindError::Invalid {
                what,
                field,
                must_be,
                value,
            } => write!(f, "wind {what}: {field} must be {must_be}, got {value}"),
        }
    }
}

impl std::error::Error for WindError {}

/// The longest step the report's per-step noise ([`WindModel::UniformSpeed`])
/// is flown at, s: a speed redrawn every step is white noise whose effect on
/// the kite shrinks as the step shrinks, so its runs compare only at small,
/// equal steps (the report's figures are reproduced at steps up to this).
pub const REPORT_NOISE_MAX_STEP: f64 = 1e-3;

/// How the wind varies about its mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WindModel {
    /// No variation.
    Steady,
    /// The report's model: speed uniform in `[min, max]`, redrawn every step.
    UniformSpeed {
        /// Lowest speed, m/s.
        min: f64,
        /// Highest speed, m/s.
        max: f64,
    },
    /// Correlated gusts: speed and horizontal direction offsets that relax
    /// toward zero over `time_scale` seconds with the given standard deviations.
    Gusts {
        /// Standard deviation of the speed, m/s.
        speed_sigma: f64,
        /// Standard deviation of the direction, rad (about the vertical).
        direction_sigma: f64,
        /// Correlation time, s.
        time_scale: f64,
    },
}

/// The wind field: mean speed and direction and how it varies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindSpec {
    /// Mean speed, m/s.
    pub speed: f64,
    /// Direction the wind blows toward (normalised when used). Default +X.
    pub direction: Vector3,
    /// The variation about the mean.
    pub model: WindModel,
}

impl Default for WindSpec {
    fn default() -> Self {
        WindSpec {
            speed: 6.0,
            direction: Vector3::x(),
            model: WindModel::Steady,
        }
    }
}

impl WindModel {
    /// Whether its effect depends on the step (the report's per-step noise:
    /// flown at steps of at most [`REPORT_NOISE_MAX_STEP`]).
    pub fn depends_on_step(&self) -> bool {
        matches!(self, WindModel::UniformSpeed { .. })
    }
}

impl WindSpec {
    /// The mean wind velocity.
    pub fn mean(&self) -> Vector3 {
        unit_or_x(&self.direction) * self.speed
    }

    /// The half-width of the report's uniform speed noise about the mean, if
    /// that is the model.
    pub fn uniform_noise(&self) -> Option<f64> {
        match self.model {
            WindModel::UniformSpeed { min, max } => Some((max - min) / 2.0),
            _ => None,
        }
    }

    /// Switches to the report's uniform noise, `speed ± half_range` (kept
    /// non-negative), or to steady wind with `None`.
    pub fn set_uniform_noise(&mut self, half_range: Option<f64>) {
        self.model = match half_range {
            Some(h) => WindModel::UniformSpeed {
                min: (self.speed - h.abs()).max(0.0),
                max: self.speed + h.abs(),
            },
            None => WindModel::Steady,
        };
    }

    /// Sets the mean speed, moving a uniform noise band with it (under the
    /// report's noise the band, not `speed`, is what is drawn).
    pub fn set_mean_speed(&mut self, speed: f64) {
        let noise = self.uniform_noise();
        self.speed = speed.max(0.0);
        if noise.is_some() {
            self.set_uniform_noise(noise);
        }
    }
}

fn unit_or_x(v: &Vector3) -> Vector3 {
    v.try_normalize(1e-12).unwrap_or_else(Vector3::x)
}

/// Draws wind samples; holds the generator and the gust state.
#[derive(Clone, Debug)]
pub struct WindSampler {
    rng: ChaCha8Rng,
    gust_speed: f64,
    gust_angle: f64,
}

impl WindSampler {
    /// A sampler seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        WindSampler {
            rng: ChaCha8Rng::seed_from_u64(seed),
            gust_speed: 0.0,
            gust_angle: 0.0,
        }
    }

    /// A standard normal sample (Box-Muller).
    fn normal(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// The wind velocity for the next step of length `dt`.
    pub fn sample(&mut self, spec: &WindSpec, dt: f64) -> Vector3 {
        let dir = unit_or_x(&spec.direction);
        match spec.model {
            WindModel::Steady => dir * spec.speed,
            WindModel::UniformSpeed { min, max } => {
                let u: f64 = self.rng.random::<f64>();
                dir * (min + (max - min) * u)
            }
            WindModel::Gusts {
                speed_sigma,
                direction_sigma,
                time_scale,
            } => {
                let decay = (-dt / time_scale.max(f64::MIN_POSITIVE)).exp();
                let spread = (1.0 - decay * decay).max(0.0).sqrt();
                let (ns, na) = (self.normal(), self.normal());
                self.gust_speed = self.gust_speed * decay + speed_sigma * spread * ns;
                self.gust_angle = self.gust_angle * decay + direction_sigma * spread * na;
                let turned =
                    nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), self.gust_angle) * dir;
                turned * (spec.speed + self.gust_speed).max(0.0)
            }
        }
    }
}

/// The wind a simulation's foils feel: a [`WindSpec`], its noise generator
/// (seeded) and a linear rise from zero over `ramp_up` seconds after the
/// start or a reseed, sampled once per physics step; and where the air meets
/// the kite, the height profile, frozen turbulence, or a field of your own.
#[derive(Clone)]
pub struct WindState {
    /// Mean speed, direction and model.
    pub spec: WindSpec,
    /// Seconds over which the wind rises linearly from zero (0 for full
    /// strength at once).
    pub ramp_up: f64,
    /// The height profile.
    pub shear: Shear,
    /// An IEC gust event in the wind's own time (seconds since the start or
    /// the reseed).
    pub gust: Option<GustEvent>,
    turbulence: Option<(Intensity, Arc<TurbulenceField>)>,
    field: Option<Arc<dyn WindField>>,
    elapsed: f64,
    advected: f64,
    seed: u64,
    sampler: WindSampler,
    last: WindSample,
}

impl fmt::Debug for WindState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("WindState")
            .field("spec", &self.spec)
            .field("ramp_up", &self.ramp_up)
            .field("shear", &self.shear)
            .field("gust", &self.gust)
            .field("turbulence", &self.turbulence.as_ref().map(|t| t.1.spec()))
            .field("field", &self.field.is_some())
            .field("seed", &self.seed)
            .finish()
    }
}

impl Default for WindState {
    fn default() -> Self {
        WindState::new(WindSpec::default(), 0)
    }
}

impl WindState {
    /// Wind following `spec`, its noise seeded with `seed`, the same at every
    /// height, with no turbulence.
    pub fn new(spec: WindSpec, seed: u64) -> Self {
        WindState {
            spec,
            ramp_up: 0.0,
            shear: Shear::Uniform,
            gust: None,
            turbulence: None,
            field: None,
            elapsed: 0.0,
            advected: 0.0,
            seed,
            sampler: WindSampler::new(seed),
            last: WindSample::default(),
        }
    }

    /// This wind's mean: the same speed, direction, shear and field of your
    /// own, with no noise, gust, turbulence or ramp (the wind a trim is
    /// found in).
    pub fn mean_part(&self) -> WindState {
        let mut spec = self.spec;
        spec.model = WindModel::Steady;
        let mut mean = WindState::new(spec, self.seed).with_shear(self.shear);
        mean.field = self.field.clone();
        mean
    }

    /// The step sample of the mean wind at full strength.
    pub fn mean_sample(&self) -> WindSample {
        WindSample {
            velocity: self.spec.mean(),
            ramp: 1.0,
            advected: 0.0,
        }
    }

    /// The same wind rising from zero over `seconds`.
    pub fn with_ramp_up(mut self, seconds: f64) -> Self {
        self.ramp_up = seconds;
        self
    }

    /// The same wind with a height profile.
    pub fn with_shear(mut self, shear: Shear) -> Self {
        self.shear = shear;
        self
    }

    /// The same wind with frozen turbulence of `intensity` (the field is in
    /// units of `sigma_1`; see [`TurbulenceField`]).
    pub fn with_turbulence(mut self, intensity: Intensity, field: Arc<TurbulenceField>) -> Self {
        self.turbulence = Some((intensity, field));
        self
    }

    /// Sets or removes the turbulence.
    pub fn set_turbulence(&mut self, turbulence: Option<(Intensity, Arc<TurbulenceField>)>) {
        self.turbulence = turbulence;
    }

    /// The turbulence, if any.
    pub fn turbulence(&self) -> Option<&(Intensity, Arc<TurbulenceField>)> {
        self.turbulence.as_ref()
    }

    /// Replaces everything above by a field of your own (`None` goes back
    /// to the model): the velocity at a point is then the field's, times the
    /// ramp.
    pub fn set_field(&mut self, field: Option<Arc<dyn WindField>>) {
        self.field = field;
    }

    /// The same wind with an IEC gust event.
    pub fn with_gust(mut self, gust: GustEvent) -> Self {
        self.gust = Some(gust);
        self
    }

    /// Checks the shear, the turbulence and the gust.
    pub fn validate(&self) -> Result<(), WindError> {
        self.shear.validate()?;
        if let Some((intensity, field)) = &self.turbulence {
            let mut spec = *field.spec();
            spec.intensity = *intensity;
            spec.validate()?;
        }
        if let Some(g) = &self.gust
            && !g.is_finite()
        {
            return Err(WindError::Invalid {
                what: "gust",
                field: "start",
                must_be: "finite",
                value: f64::NAN,
            });
        }
        Ok(())
    }

    /// Restarts the noise sequence (and the ramp, the gust clock and the
    /// turbulence's travel) from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.seed = seed;
        self.sampler = WindSampler::new(seed);
        self.elapsed = 0.0;
        self.advected = 0.0;
    }

    /// The seed of the noise sequence.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The last sample, m/s.
    pub fn current(&self) -> Vector3 {
        self.last.velocity
    }

    /// The last step's draw (what [`WindState::at`] takes).
    pub fn last_sample(&self) -> WindSample {
        self.last
    }

    /// Seconds of wind sampled since the start or the last reseed.
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Whether the wind is the same everywhere (no shear, turbulence or
    /// field of your own): each foil then feels the step's sample itself.
    pub fn is_uniform(&self) -> bool {
        self.shear == Shear::Uniform && self.turbulence.is_none() && self.field.is_none()
    }

    /// Draws the whole world's sample for the next step of `dt`, m/s.
    pub fn sample(&mut self, dt: f64) -> Vector3 {
        self.step(dt).velocity
    }

    /// Draws the next step's sample and what turns it into the wind at a
    /// point (see [`WindState::air`]).
    pub fn step(&mut self, dt: f64) -> WindSample {
        self.elapsed += dt;
        self.advected += self.spec.speed * dt;
        let ramp = if self.ramp_up > 0.0 {
            (self.elapsed / self.ramp_up).min(1.0)
        } else {
            1.0
        };
        let mut w = self.sampler.sample(&self.spec, dt);
        if let Some(g) = &self.gust {
            let (speed, turn) = g.at(self.elapsed);
            let dir = unit_or_x(&self.spec.direction);
            w = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), -turn) * (w + dir * speed);
        }
        self.last = WindSample {
            velocity: w * ramp,
            ramp,
            advected: self.advected,
        };
        self.last
    }

    /// The view of a step's wind a substep samples its foils with, at
    /// simulated `time`.
    pub fn air(&self, sample: WindSample, time: f64) -> Air<'_> {
        Air {
            sample,
            time,
            state: (!self.is_uniform()).then_some(self),
            frame: self.turbulence_frame(&sample),
        }
    }

    /// The turbulence's axes and scale in the step of `sample` (none
    /// without turbulence).
    fn turbulence_frame(&self, sample: &WindSample) -> Option<TurbulenceFrame> {
        let (intensity, _) = self.turbulence.as_ref()?;
        let along = unit_or_x(&self.spec.direction);
        Some(TurbulenceFrame {
            along,
            across: along.cross(&Vector3::y()),
            sigma: intensity.sigma_1(self.spec.speed) * sample.ramp,
        })
    }

    /// The velocity at `position` (m) in the step of `sample` at simulated
    /// `time`, m/s.
    pub fn at(&self, sample: &WindSample, position: &Vector3, time: f64) -> Vector3 {
        self.at_in(
            sample,
            self.turbulence_frame(sample).as_ref(),
            position,
            time,
        )
    }

    /// [`Self::at`] with the step's turbulence frame worked out already
    /// (the same arithmetic).
    pub(crate) fn at_in(
        &self,
        sample: &WindSample,
        frame: Option<&TurbulenceFrame>,
        position: &Vector3,
        time: f64,
    ) -> Vector3 {
        if let Some(field) = &self.field {
            return field.velocity(position, time) * sample.ramp;
        }
        let mut w = sample.velocity;
        if let (Some((_, field)), Some(f)) = (&self.turbulence, frame) {
            let [u, v, up] = field.sample(
                position.dot(&f.along) - sample.advected,
                position.dot(&f.across),
                position.y,
            );
            w += (f.along * u + f.across * v + Vector3::y() * up) * f.sigma;
        }
        w * self.shear.factor(position.y)
    }
}

/// The frozen turbulence's frame in one step: the wind's direction, the
/// horizontal direction across it, and `sigma_1` times the ramp, m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TurbulenceFrame {
    along: Vector3,
    across: Vector3,
    sigma: f64,
}

/// One step's draw of the wind: the whole world's velocity (m/s, the wind
/// everywhere when the wind is uniform), the ramp then, and how far the
/// frozen turbulence has travelled (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindSample {
    /// The world's velocity, ramp included, m/s.
    pub velocity: Vector3,
    /// The ramp factor, in `[0, 1]`.
    pub ramp: f64,
    /// Distance the turbulence has been carried along the wind, m.
    pub advected: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_band_follows_the_mean() {
        let mut wind = WindSpec::default();
        assert_eq!(wind.uniform_noise(), None);
        wind.set_uniform_noise(Some(1.0));
        assert_eq!(wind.model, WindModel::UniformSpeed { min: 5.0, max: 7.0 });
        wind.set_mean_speed(8.0);
        assert_eq!(wind.model, WindModel::UniformSpeed { min: 7.0, max: 9.0 });
        assert_eq!(wind.uniform_noise(), Some(1.0));
        wind.set_uniform_noise(None);
        assert_eq!(wind.model, WindModel::Steady);
        wind.set_mean_speed(-2.0);
        assert_eq!(wind.speed, 0.0);
    }

    #[test]
    fn the_wind_ramps_up_and_a_reseed_starts_over() {
        let mut w = WindState::new(
            WindSpec {
                model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
                ..Default::default()
            },
            4,
        )
        .with_ramp_up(1.0);
        let first: Vec<Vector3> = (0..10).map(|_| w.sample(0.25)).collect();
        assert!(first[0].x < 7.0 * 0.25 + 1e-12 && first[0].x >= 5.0 * 0.25);
        assert!(first[3].x >= 5.0 && w.elapsed() == 2.5);
        assert_eq!(w.current(), first[9]);
        w.reseed(4);
        let again: Vec<Vector3> = (0..10).map(|_| w.sample(0.25)).collect();
        assert_eq!(first, again);
    }

    #[test]
    fn uniform_noise_stays_in_range_with_mean_in_the_middle() {
        let spec = WindSpec {
            model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
            ..Default::default()
        };
        let mut s = WindSampler::new(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let w = s.sample(&spec, 1e-3);
            assert!(w.x >= 5.0 && w.x <= 7.0 && w.y == 0.0 && w.z == 0.0);
            sum += w.x;
        }
        // Standard error of the mean is (2/sqrt 12)/sqrt(n) ~ 0.0018.
        assert!((sum / n as f64 - 6.0).abs() < 0.01);
    }

    #[test]
    fn same_seed_same_sequence_other_seed_other_sequence() {
        let spec = WindSpec {
            model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
            ..Default::default()
        };
        let draw = |seed| {
            let mut s = WindSampler::new(seed);
            (0..1000).map(|_| s.sample(&spec, 1e-3)).collect::<Vec<_>>()
        };
        assert_eq!(draw(42), draw(42));
        assert_ne!(draw(42), draw(43));
    }

    #[test]
    fn portable_sequence_is_pinned() {
        // ChaCha8 seeded from 1: the first draw is fixed across machines. If
        // this changes, a dependency changed the generator and every seeded
        // result with it.
        let spec = WindSpec {
            model: WindModel::UniformSpeed { min: 0.0, max: 1.0 },
            ..Default::default()
        };
        let mut a = WindSampler::new(1);
        let first = a.sample(&spec, 1e-3).x;
        assert_eq!(first.to_bits(), 0x3fd9_c253_3aa3_2902, "{first}");
    }

    #[test]
    fn gusts_have_the_stated_spread_whatever_the_step() {
        let spec = WindSpec {
            model: WindModel::Gusts {
                speed_sigma: 1.0,
                direction_sigma: 0.1,
                time_scale: 2.0,
            },
            ..Default::default()
        };
        for dt in [1e-3, 1e-2] {
            let mut s = WindSampler::new(3);
            let steps = (2000.0 / dt) as usize;
            let (mut sum, mut sum2) = (0.0, 0.0);
            let mut count = 0.0;
            for k in 0..steps {
                let w = s.sample(&spec, dt);
                if k % ((0.5 / dt) as usize) == 0 {
                    let speed = w.norm() - 6.0;
                    sum += speed;
                    sum2 += speed * speed;
                    count += 1.0;
                }
            }
            let mean = sum / count;
            let sd = (sum2 / count - mean * mean).sqrt();
            assert!(mean.abs() < 0.2, "dt {dt}: mean {mean}");
            assert!((sd - 1.0).abs() < 0.15, "dt {dt}: sd {sd}");
        }
    }
}
