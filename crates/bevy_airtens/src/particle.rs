//! The point mass every other element acts on.

use crate::registry::{Change, Kind, track};
use airtens_physics::sim::ParticleId;
use bevy::math::DVec3;
use bevy::prelude::*;

/// A point mass with its own physics state (f64, SI), written back after
/// each fixed tick. The simulation copies its position into its `Transform`
/// too when it follows the engine (a particle you spawn yourself, or a
/// blueprint's with children or [`crate::SyncTransform`]); it never reads
/// `Transform`. Write `position` or `velocity` to teleport it.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(Transform, ParticleHandle)]
#[component(
    on_add = track(Kind::Particle, Change::Added),
    on_insert = track(Kind::Particle, Change::Inserted),
    on_remove = track(Kind::Particle, Change::Removed)
)]
pub struct Particle {
    /// Mass, kg (positive).
    pub mass: f64,
    /// Position, m.
    pub position: DVec3,
    /// Velocity, m/s.
    pub velocity: DVec3,
    /// Total force of the last substep, N (an output).
    pub force: DVec3,
    /// A force the user applies every substep, N.
    pub external_force: DVec3,
    /// Sphere radius for ground contact, m.
    pub radius: f64,
    /// Held still: set by the simulation when its structure went non-finite,
    /// or by the user to pin it.
    pub frozen: bool,
}

impl Particle {
    /// A particle of `mass` at rest at `position`.
    pub fn new(mass: impl Into<f64>, position: impl Into<DVec3>) -> Self {
        Particle {
            mass: mass.into(),
            position: position.into(),
            velocity: DVec3::ZERO,
            force: DVec3::ZERO,
            external_force: DVec3::ZERO,
            radius: 0.0,
            frozen: false,
        }
    }

    /// With a contact radius.
    pub fn with_radius(mut self, radius: impl Into<f64>) -> Self {
        self.radius = radius.into();
        self
    }

    /// With an initial velocity.
    pub fn with_velocity(mut self, velocity: impl Into<DVec3>) -> Self {
        self.velocity = velocity.into();
        self
    }
}

/// The engine's handle of a particle entity, set by the plugin when the
/// engine takes the particle in (`None` before that): the plugin copies
/// state in and out through it without looking the entity up.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct ParticleHandle(#[reflect(ignore)] pub(crate) Option<ParticleId>);

impl ParticleHandle {
    /// The engine's handle, once the engine has the particle.
    pub fn id(&self) -> Option<ParticleId> {
        self.0
    }
}
