//! The point mass every other element acts on.

use crate::placement::BlueprintPart;
use crate::registry::{Change, Kind, track};
use airtens_physics::sim::ParticleId;
use bevy::math::DVec3;
use bevy::prelude::*;

/// A point mass with its own physics state (f64, SI). The state (`position`,
/// `velocity`, `force`, `frozen`) is written back after each fixed tick for
/// a particle you spawn yourself and for a blueprint's part with
/// [`SyncParticle`]; a blueprint's other parts keep the state they were
/// spawned with (read theirs through [`crate::PhysicsEngine::particle`]).
/// The simulation copies its position into its `Transform` too when it
/// follows the engine (a particle you spawn yourself, or a blueprint's with
/// children or [`crate::SyncTransform`]); it never reads `Transform`.
///
/// Write `mass`, `external_force` or `radius` and the engine takes them in.
/// Write `position`, `velocity` or `frozen` to teleport or pin it: a field
/// is taken in when it differs from what the component last held (the last
/// state written back, or the state it was spawned with). Give a
/// blueprint's part [`SyncParticle`] before you set its state, so that a
/// value equal to its spawn state (a velocity of zero, say) is taken too.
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

/// Keeps a [`crate::BlueprintPart`] particle's [`Particle`] state written
/// back every tick (a particle you spawn yourself always is). A kite's
/// hundreds of particles are drawn and measured from the engine's own state;
/// writing each of them into its component every tick cost a twentieth of
/// the engine's step. Insert it on the parts whose state you read or set.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Component, Default)]
pub struct SyncParticle;

/// The particles whose [`Particle`] state the copy out writes every tick:
/// all but the [`crate::BlueprintPart`]s without [`SyncParticle`].
pub type StateFollowsEngine = Or<(Without<BlueprintPart>, With<SyncParticle>)>;

/// The engine's handle of a particle entity, set by the plugin when the
/// engine takes the particle in (`None` before that): the plugin copies
/// state in and out through it without looking the entity up.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct ParticleHandle(
    #[reflect(ignore)] pub(crate) Option<ParticleId>,
    /// The state the component last held as the plugin saw it.
    #[reflect(ignore)]
    pub(crate) Held,
);

/// The state a [`Particle`] component held when the plugin last wrote it or
/// took it in: the copy in takes a state field the game wrote only when it
/// differs from this (the component of a part that is not written back
/// keeps a stale state, which must not teleport the particle back).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Held {
    pub position: DVec3,
    pub velocity: DVec3,
    pub frozen: bool,
}

impl Held {
    /// What `p` holds now.
    pub fn of(p: &Particle) -> Self {
        Held {
            position: p.position,
            velocity: p.velocity,
            frozen: p.frozen,
        }
    }
}

impl ParticleHandle {
    /// The engine's handle, once the engine has the particle.
    pub fn id(&self) -> Option<ParticleId> {
        self.0
    }
}
