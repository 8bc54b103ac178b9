//! Keeps every simulated element in the order it was added, through
//! component hooks, so the simulation order never depends on entity indices
//! or archetype moves, and what was added and removed since the engine last
//! followed (it adds and removes only those; a replaced element rebuilds it
//! from every component).

use bevy::ecs::lifecycle::HookContext;
use bevy::ecs::world::DeferredWorld;
use bevy::prelude::*;

/// Which list an element belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

/// Elements in insertion order, and what changed since the engine last
/// followed them.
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
    /// What changed since the engine last followed.
    #[reflect(ignore)]
    pub changes: Changes,
}

/// The elements added and removed since the engine last followed, and
/// whether one was replaced (its wiring may have changed: the engine is
/// built again from every component).
#[derive(Default, Debug)]
pub(crate) struct Changes {
    /// Added, by kind, in order (particles, rods, cables, foils, tethers,
    /// kites, obstacles).
    pub added: [Vec<Entity>; 7],
    /// The entities added in this batch (a later insert is not a
    /// replacement).
    pub fresh: bevy::platform::collections::HashSet<Entity>,
    /// Removed, with their kinds.
    pub removed: Vec<(Kind, Entity)>,
    /// An element was inserted again over itself.
    pub replaced: bool,
    /// The entities whose element was inserted again over itself (a
    /// particle's state is then taken from its new component, not carried
    /// over from the engine).
    pub reinserted: bevy::platform::collections::HashSet<Entity>,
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

impl Kind {
    /// Its list's place in [`Changes::added`] (none for anchors).
    fn slot(self) -> Option<usize> {
        match self {
            Kind::Particle => Some(0),
            Kind::Rod => Some(1),
            Kind::Cable => Some(2),
            Kind::Foil => Some(3),
            Kind::Tether => Some(4),
            Kind::Kite => Some(5),
            Kind::Obstacle => Some(6),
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
        let e = ctx.entity;
        registry.dirty = true;
        let changes = &mut registry.changes;
        match change {
            Change::Added => {
                changes.fresh.insert(e);
                if let Some(k) = kind.slot() {
                    changes.added[k].push(e);
                }
            }
            // An anchor's position is copied every tick it changes: a new
            // one needs no rebuild.
            Change::Inserted if kind == Kind::Anchor => {}
            Change::Inserted if !changes.fresh.contains(&e) => {
                changes.replaced = true;
                changes.reinserted.insert(e);
            }
            Change::Inserted => {}
            Change::Removed => match kind.slot() {
                Some(k) if changes.fresh.contains(&e) => changes.added[k].retain(|&x| x != e),
                _ => changes.removed.push((kind, e)),
            },
        }
        if let Some(list) = registry.list(kind) {
            match change {
                Change::Added => list.push(e),
                Change::Removed => list.retain(|&x| x != e),
                Change::Inserted => {}
            }
        }
    }
}
