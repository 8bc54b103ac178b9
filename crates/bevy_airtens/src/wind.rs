//! The wind resource.

use airtens_physics::wind::{WindModel, WindSampler, WindSpec};
use bevy::math::DVec3;
use bevy::prelude::*;

/// The wind every foil feels: a mean and a stochastic model from the core,
/// sampled once per physics step from a generator seeded with `seed`.
#[derive(Resource, Clone, Debug)]
pub struct Wind {
    /// Mean speed, direction and model.
    pub spec: WindSpec,
    /// The last sample, m/s (an output).
    pub current: DVec3,
    /// Seconds over which the wind rises linearly from zero after the
    /// wind is created or reseeded (0 for full strength at once).
    pub ramp_up: f64,
    elapsed: f64,
    seed: u64,
    sampler: WindSampler,
}

impl Wind {
    /// Wind following `spec`, its noise seeded with `seed`.
    pub fn new(spec: WindSpec, seed: u64) -> Self {
        Wind {
            spec,
            current: DVec3::ZERO,
            ramp_up: 0.0,
            elapsed: 0.0,
            seed,
            sampler: WindSampler::new(seed),
        }
    }

    /// Restarts the noise sequence from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.seed = seed;
        self.sampler = WindSampler::new(seed);
        self.elapsed = 0.0;
    }

    /// The same wind rising from zero over `seconds`.
    pub fn with_ramp_up(mut self, seconds: f64) -> Self {
        self.ramp_up = seconds;
        self
    }

    /// The seed of the noise sequence.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The half-width of the report's uniform speed noise about the mean, if
    /// that is the model.
    pub fn uniform_noise(&self) -> Option<f64> {
        match self.spec.model {
            WindModel::UniformSpeed { min, max } => Some((max - min) / 2.0),
            _ => None,
        }
    }

    /// Switches to the report's uniform noise, `speed ± half_range` (kept
    /// non-negative), or to steady wind with `None`.
    pub fn set_uniform_noise(&mut self, half_range: Option<f64>) {
        self.spec.model = match half_range {
            Some(h) => WindModel::UniformSpeed {
                min: (self.spec.speed - h.abs()).max(0.0),
                max: self.spec.speed + h.abs(),
            },
            None => WindModel::Steady,
        };
    }

    /// Steady wind if noisy, else the report's uniform noise of `half_range`.
    pub fn toggle_uniform_noise(&mut self, half_range: f64) {
        let next = match self.uniform_noise() {
            Some(_) => None,
            None => Some(half_range),
        };
        self.set_uniform_noise(next);
    }

    /// Sets the mean speed, moving a uniform noise band with it.
    pub fn set_mean_speed(&mut self, speed: f64) {
        let noise = self.uniform_noise();
        self.spec.speed = speed.max(0.0);
        if noise.is_some() {
            self.set_uniform_noise(noise);
        }
    }

    /// Draws the next sample for a step of `dt`.
    pub(crate) fn sample(&mut self, dt: f64) -> airtens_physics::Vec3 {
        self.elapsed += dt;
        let ramp = if self.ramp_up > 0.0 {
            (self.elapsed / self.ramp_up).min(1.0)
        } else {
            1.0
        };
        let w = self.sampler.sample(&self.spec, dt) * ramp;
        self.current = DVec3::new(w.x, w.y, w.z);
        w
    }
}

impl Default for Wind {
    fn default() -> Self {
        Wind::new(WindSpec::default(), 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_band_follows_the_mean() {
        let mut wind = Wind::default();
        wind.set_mean_speed(6.0);
        assert_eq!(wind.uniform_noise(), None);
        wind.set_uniform_noise(Some(1.0));
        assert_eq!(
            wind.spec.model,
            WindModel::UniformSpeed { min: 5.0, max: 7.0 }
        );
        wind.set_mean_speed(8.0);
        assert_eq!(
            wind.spec.model,
            WindModel::UniformSpeed { min: 7.0, max: 9.0 }
        );
        assert_eq!(wind.uniform_noise(), Some(1.0));
        wind.toggle_uniform_noise(0.5);
        assert_eq!(wind.spec.model, WindModel::Steady);
        wind.toggle_uniform_noise(0.5);
        assert_eq!(wind.uniform_noise(), Some(0.5));
        wind.set_uniform_noise(None);
        assert_eq!(wind.spec.model, WindModel::Steady);
        assert_eq!(wind.spec.speed, 8.0);
    }
}
