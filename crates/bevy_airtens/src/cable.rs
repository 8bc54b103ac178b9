//! Tension-only cables and the motors that change their rest length.

use crate::attachment::Attachment;
use crate::registry::{Change, Kind, track};
use airtens_physics::sim::CableId;
use bevy::prelude::*;

/// A tension-only cable between two points: `T = c (x - l) + d xdot` when
/// taut, never negative. Its parameters are read every tick; a change of its
/// ends `a` or `b` takes effect when the component is inserted again.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(CableHandle)]
#[component(
    on_add = track(Kind::Cable, Change::Added),
    on_insert = track(Kind::Cable, Change::Inserted),
    on_remove = track(Kind::Cable, Change::Removed)
)]
pub struct Cable {
    /// First end.
    pub a: Attachment,
    /// Second end.
    pub b: Attachment,
    /// Rest length, m (changed by a [`CableActuator`] if there is one).
    pub rest_length: f64,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// Tension in the last substep, N (an output).
    pub tension: f64,
    /// Length in the last substep, m (an output).
    pub length: f64,
}

/// The engine's handle of a cable entity, set by the plugin when the engine
/// takes the cable in (`None` before that): the copy out goes through the
/// cables in order through it, without looking each entity up.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct CableHandle(#[reflect(ignore)] pub(crate) Option<CableId>);

impl CableHandle {
    /// The engine's handle, once the engine has the cable.
    pub fn id(&self) -> Option<CableId> {
        self.0
    }
}

impl Cable {
    /// A cable between `a` and `b`.
    pub fn new(
        a: Attachment,
        b: Attachment,
        rest_length: f64,
        stiffness: f64,
        damping: f64,
    ) -> Self {
        Cable {
            a,
            b,
            rest_length,
            stiffness,
            damping,
            tension: 0.0,
            length: 0.0,
        }
    }
}

/// A motor on a [`Cable`]'s entity that moves its rest length toward
/// `target_length` at no more than `max_speed`, between the end stops.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
pub struct CableActuator {
    /// Where the motor drives the rest length, m.
    pub target_length: f64,
    /// Speed limit, m/s.
    pub max_speed: f64,
    /// Shortest rest length, m.
    pub min_length: f64,
    /// Longest rest length, m.
    pub max_length: f64,
}
