//! Ground contact: particles stay above `y = 0`; each contact is reported.

use crate::buffers::SimulationBuffers;
use crate::settings::PhysicsSettings;
use airtens_physics::ground::{GroundHit, GroundMaterial, resolve_ground};
use bevy::prelude::*;

/// A particle touched the ground during a fixed tick (one message per
/// particle per tick).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct GroundContact {
    /// The particle.
    pub entity: Entity,
    /// Deepest penetration this tick before it was resolved, m.
    pub depth: f64,
    /// Largest normal velocity change this tick, m/s.
    pub speed_change: f64,
}

/// The contacts of the last fixed tick.
#[derive(Resource, Clone, Debug, Default)]
pub struct GroundContacts {
    /// One entry per particle that touched.
    pub contacts: Vec<GroundContact>,
}

/// Resolves ground contact after integration (runs every substep).
pub(crate) fn ground_contacts(
    mut buffers: ResMut<SimulationBuffers>,
    settings: Res<PhysicsSettings>,
    mut contacts: ResMut<GroundContacts>,
) {
    ground_contacts_step(&mut buffers, &settings, &mut contacts);
}

/// One substep's ground contacts, recorded into `contacts`.
pub(crate) fn ground_contacts_step(
    buffers: &mut SimulationBuffers,
    settings: &PhysicsSettings,
    contacts: &mut GroundContacts,
) {
    if !settings.ground {
        return;
    }
    let ground = GroundMaterial {
        restitution: settings.ground_restitution,
        friction: settings.ground_friction,
        rest_speed: settings.ground_rest_speed,
    };
    buffers.resolve_ground_contacts(&ground, |entity, hit| {
        match contacts.contacts.iter_mut().find(|c| c.entity == entity) {
            Some(c) => {
                c.depth = c.depth.max(hit.depth);
                c.speed_change = c.speed_change.max(hit.normal_speed_change);
            }
            None => contacts.contacts.push(GroundContact {
                entity,
                depth: hit.depth,
                speed_change: hit.normal_speed_change,
            }),
        }
    });
}

impl SimulationBuffers {
    /// Keeps every free particle above the ground, calling `on_hit` for each contact.
    pub(crate) fn resolve_ground_contacts(
        &mut self,
        ground: &GroundMaterial,
        mut on_hit: impl FnMut(Entity, GroundHit),
    ) {
        for i in 0..self.position.len() {
            if self.pinned[i] {
                continue;
            }
            if let Some(hit) = resolve_ground(
                &mut self.position[i],
                &mut self.velocity[i],
                self.radius[i],
                ground,
            ) {
                on_hit(self.entities[i], hit);
            }
        }
    }
}
