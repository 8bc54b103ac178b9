//! Where a cable end, a foil corner or a tether attaches.

use bevy::prelude::*;

/// A point of a structure: a particle, or a position along a rod as a
/// fraction of its rest length from node 0, interpolated between the two
/// nearest nodes (so a design means the same point at any N).
#[derive(Clone, Copy, Debug, PartialEq, Reflect)]
pub enum Attachment {
    /// Exactly on this particle.
    Particle(Entity),
    /// Along this rod, `fraction` in `[0, 1]` of its length from node 0.
    OnRod {
        /// The rod entity.
        rod: Entity,
        /// Fraction of its length.
        fraction: f64,
    },
}

impl Attachment {
    /// The entity it is on: the particle, or the rod.
    pub fn entity(&self) -> Entity {
        match *self {
            Attachment::Particle(p) => p,
            Attachment::OnRod { rod, .. } => rod,
        }
    }
}
