//! A bending rod: a chain of particles with axial springs, bending triples
//! and an optional end-to-end damper.

use crate::reflect_remote::RodSpecReflect;
use crate::registry::{Change, Kind, track};
use airtens_physics::structure::rod::RodSpec;
use bevy::prelude::*;

/// A rod over `nodes` (particles, in order from node 0). Its per-node
/// constants follow from `spec` (the report's six parameters and the bending
/// law); the node masses are the particles' own. `spec` is read every tick; a
/// change of `nodes` takes effect when the component is inserted again.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component, from_reflect = false)]
#[require(Transform)]
#[component(
    on_add = track(Kind::Rod, Change::Added),
    on_insert = track(Kind::Rod, Change::Inserted),
    on_remove = track(Kind::Rod, Change::Removed)
)]
pub struct Rod {
    /// The node particles, node 0 first.
    pub nodes: Vec<Entity>,
    /// The rod's parameters.
    #[reflect(remote = RodSpecReflect)]
    pub spec: RodSpec,
}
