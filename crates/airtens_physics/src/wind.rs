//! Wind: a mean velocity plus a stochastic part, drawn from a seeded,
//! portable generator (ChaCha8; the same seed gives the same sequence on
//! every machine).
//!
//! - [`WindModel::Steady`]: the mean wind, unchanged.
//! - [`WindModel::UniformSpeed`]: the report's noise. Each physics step the speed
//!   is drawn uniformly from `[min, max]`, along the mean direction. It is white
//!   noise: its effect on the kite shrinks as the step shrinks (NOTES.md).
//! - [`WindModel::Gusts`]: speed and direction each follow an Ornstein-Uhlenbeck
//!   process with its own time scale, sampled exactly, so the statistics do not
//!   depend on the step.

use crate::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
    pub direction: Vec3,
    /// The variation about the mean.
    pub model: WindModel,
}

impl Default for WindSpec {
    fn default() -> Self {
        WindSpec {
            speed: 6.0,
            direction: Vec3::x(),
            model: WindModel::Steady,
        }
    }
}

impl WindSpec {
    /// The mean wind velocity.
    pub fn mean(&self) -> Vec3 {
        unit_or_x(&self.direction) * self.speed
    }
}

fn unit_or_x(v: &Vec3) -> Vec3 {
    v.try_normalize(1e-12).unwrap_or_else(Vec3::x)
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
    pub fn sample(&mut self, spec: &WindSpec, dt: f64) -> Vec3 {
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
                    nalgebra::Rotation3::from_axis_angle(&Vec3::y_axis(), self.gust_angle) * dir;
                turned * (spec.speed + self.gust_speed).max(0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
