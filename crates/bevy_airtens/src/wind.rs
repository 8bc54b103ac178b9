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
    seed: u64,
    sampler: WindSampler,
}

impl Wind {
    /// Wind following `spec`, its noise seeded with `seed`.
    pub fn new(spec: WindSpec, seed: u64) -> Self {
        Wind {
            spec,
            current: DVec3::ZERO,
            seed,
            sampler: WindSampler::new(seed),
        }
    }

    /// Restarts the noise sequence from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.seed = seed;
        self.sampler = WindSampler::new(seed);
    }

    /// The seed of the noise sequence.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Draws the next sample for a step of `dt`.
    pub(crate) fn sample(&mut self, dt: f64) -> airtens_physics::Vec3 {
        let w = self.sampler.sample(&self.spec, dt);
        self.current = DVec3::new(w.x, w.y, w.z);
        w
    }
}

impl Default for Wind {
    fn default() -> Self {
        Wind::new(WindSpec::default(), 0)
    }
}
