//! Keeps every simulated element in the order it was added, through
//! component hooks, so the simulation order never depends on entity indices
//! or archetype moves. Any change marks the layout for a rebuild.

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
    Anchor,
}

/// Elements in insertion order.
#[derive(Resource, Default, Debug)]
pub(crate) struct Registry {
    pub particles: Vec<Entity>,
    pub rods: Vec<Entity>,
    pub cables: Vec<Entity>,
    pub foils: Vec<Entity>,
    pub tethers: Vec<Entity>,
    /// Set when anything was added or removed (or an element changed its wiring).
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
            Kind::Anchor => None,
        }
    }
}

/// A hook that records (`added`) or forgets an element of `kind`.
pub(crate) fn track(kind: Kind, added: bool) -> impl Fn(DeferredWorld, HookContext) {
    move |mut world: DeferredWorld, ctx: HookContext| {
        let Some(mut registry) = world.get_resource_mut::<Registry>() else {
            return;
        };
        registry.dirty = true;
        if let Some(list) = registry.list(kind) {
            if added {
                list.push(ctx.entity);
            } else {
                list.retain(|&e| e != ctx.entity);
            }
        }
    }
}
