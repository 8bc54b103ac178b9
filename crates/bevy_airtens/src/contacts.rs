//! Ground contact: particles stay above `y = 0`; each contact is reported.

use crate::buffers::SimulationBuffers;
use crate::settings::PhysicsSettings;
use airtens_physics::ground::{GroundMaterial, resolve_ground};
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
    if !settings.ground {
        return;
    }
    let ground = GroundMaterial {
        restitution: settings.ground_restitution,
        friction: settings.ground_friction,
        rest_speed: settings.ground_rest_speed,
    };
    let b = &mut *buffers;
    for i in 0..b.position.len() {
        if b.pinned[i] {
            continue;
        }
        if let Some(hit) =
            resolve_ground(&mut b.position[i], &mut b.velocity[i], b.radius[i], &ground)
        {
            let entity = b.entities[i];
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
        }
    }
}
