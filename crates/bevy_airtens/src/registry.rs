//! Keeps every simulated element in the order it was added, through
//! component hooks, so the simulation order never depends on entity indices
//! or archetype moves. Any insert or removal marks the engine's elements for
//! a rebuild.

use bevy::ecs::lifecycle::HookContext;
use bevy::ecs::world::DeferredWorld;
use bevy::prelude::*;

/// Which list an element belongs to.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Kind {
    Particle,
    Rod,
    Cable,
    Foil,
    Tether,
    Kite,
    Obstacle,
    /// Anchors have no list; a change only marks the rebuild.
    Anchor,
}

/// Elements in insertion order.
#[derive(Resource, Reflect, Default, Debug)]
#[reflect(Resource)]
pub(crate) struct Registry {
    pub particles: Vec<Entity>,
    pub rods: Vec<Entity>,
    pub cables: Vec<Entity>,
    pub foils: Vec<Entity>,
    pub tethers: Vec<Entity>,
    pub kites: Vec<Entity>,
    pub obstacles: Vec<Entity>,
    /// Set when anything was added, replaced or removed.
    pub dirty: bool,
}

impl Registry {
    fn list(&mut self, kind: Kind) -> Option<&mut Vec<Entity>> {
        match kind {
            Kind::Particle => Some(&mut self.particles),
            Kind::Rod => Some(&mut self.rods),
            Kind::Cable => Some(&mut self.cables),
            Kind::Foil => Some(&mut self.foils),
            Kind::Tether => Some(&mut self.tethers),
            Kind::Kite => Some(&mut self.kites),
            Kind::Obstacle => Some(&mut self.obstacles),
            Kind::Anchor => None,
        }
    }
}

/// What a hook does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Change {
    /// First added to the entity: appended to its list.
    Added,
    /// Inserted (new or replacing): the wiring may have changed.
    Inserted,
    /// Removed (or despawned): taken off its list.
    Removed,
}

/// A component hook that records a change of an element of `kind`.
pub(crate) fn track(kind: Kind, change: Change) -> impl Fn(DeferredWorld, HookContext) {
    move |mut world: DeferredWorld, ctx: HookContext| {
        let Some(mut registry) = world.get_resource_mut::<Registry>() else {
            return;
        };
        registry.dirty = true;
        if let Some(list) = registry.list(kind) {
            match change {
                Change::Added => list.push(ctx.entity),
                Change::Removed => list.retain(|&e| e != ctx.entity),
                Change::Inserted => {}
            }
        }
    }
}
