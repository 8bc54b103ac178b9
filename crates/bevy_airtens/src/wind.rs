//! The wind resource.

use airtens_physics::wind::{WindSampler, WindSpec};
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
