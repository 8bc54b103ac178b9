//! Rods colliding with each other: every rod node is a sphere of its rod's
//! node radius, every segment a capsule of that radius; a node of one rod
//! that overlaps a segment of another is pushed out with restitution and
//! friction (see `airtens_physics::collide`). Each contact is reported.

use crate::buffers::SimulationBuffers;
use crate::settings::PhysicsSettings;
use airtens_physics::Vec3;
use airtens_physics::collide::{ContactBodies, resolve_segment_contact, sphere_segment};
use airtens_physics::ground::GroundMaterial;
use bevy::prelude::*;

/// A node of one rod touched another rod during a fixed tick (one message
/// per node and rod per tick).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct RodContact {
    /// The node.
    pub node: Entity,
    /// The rod it touched.
    pub rod: Entity,
    /// Deepest overlap this tick before it was resolved, m.
    pub depth: f64,
}

/// The rod-against-rod contacts of the last fixed tick.
#[derive(Resource, Clone, Debug, Default)]
pub struct RodContacts {
    /// One entry per node and rod that touched.
    pub contacts: Vec<RodContact>,
}

/// Resolves rod-rod contacts after integration (runs every substep).
pub(crate) fn rod_contacts(
    mut buffers: ResMut<SimulationBuffers>,
    settings: Res<PhysicsSettings>,
    mut contacts: ResMut<RodContacts>,
) {
    if !settings.rod_collisions {
        return;
    }
    let material = GroundMaterial {
        restitution: settings.rod_restitution,
        friction: settings.rod_friction,
        rest_speed: settings.ground_rest_speed,
    };
    buffers.resolve_rod_contacts(&material, |node, rod, depth| {
        match contacts
            .contacts
            .iter_mut()
            .find(|c| c.node == node && c.rod == rod)
        {
            Some(c) => c.depth = c.depth.max(depth),
            None => contacts.contacts.push(RodContact { node, rod, depth }),
        }
    });
}

impl SimulationBuffers {
    /// Pushes every rod node out of every other rod's segments, calling
    /// `on_hit(node, rod, depth)` for each contact.
    pub(crate) fn resolve_rod_contacts(
        &mut self,
        material: &GroundMaterial,
        mut on_hit: impl FnMut(Entity, Entity, f64),
    ) {
        let rods = self.rods.len();
        for ra in 0..rods {
            for rb in 0..rods {
                if ra == rb {
                    continue;
                }
                let (a, b) = (&self.rods[ra], &self.rods[rb]);
                let (ia, na) = (a.first, a.count);
                let (ib, nb) = (b.first, b.count);
                let (r_node, r_seg) = (self.radius[ia], self.radius[ib]);
                let reach = r_node + r_seg;
                if !boxes_overlap(
                    &self.position[ia..ia + na],
                    &self.position[ib..ib + nb],
                    reach,
                ) {
                    continue;
                }
                let rod_entity = b.entity;
                for p in ia..ia + na {
                    for s in ib..ib + nb - 1 {
                        let Some(contact) = sphere_segment(
                            &self.position[p],
                            self.radius[p],
                            &self.position[s],
                            &self.position[s + 1],
                            self.radius[s].max(self.radius[s + 1]),
                        ) else {
                            continue;
                        };
                        let inv = |i: usize| {
                            if self.pinned[i] {
                                0.0
                            } else {
                                self.inv_mass[i]
                            }
                        };
                        let inv_mass = [inv(p), inv(s), inv(s + 1)];
                        let (mut xp, mut xa, mut xb) =
                            (self.position[p], self.position[s], self.position[s + 1]);
                        let (mut vp, mut va, mut vb) =
                            (self.velocity[p], self.velocity[s], self.velocity[s + 1]);
                        resolve_segment_contact(
                            ContactBodies {
                                x: [&mut xp, &mut xa, &mut xb],
                                v: [&mut vp, &mut va, &mut vb],
                                inv_mass,
                            },
                            &contact,
                            material,
                        );
                        (self.position[p], self.position[s], self.position[s + 1]) = (xp, xa, xb);
                        (self.velocity[p], self.velocity[s], self.velocity[s + 1]) = (vp, va, vb);
                        on_hit(self.entities[p], rod_entity, contact.depth);
                    }
                }
            }
        }
    }
}

/// Whether the bounding boxes of two node sets, grown by `margin`, overlap.
fn boxes_overlap(a: &[Vec3], b: &[Vec3], margin: f64) -> bool {
    let bounds = |x: &[Vec3]| {
        x.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        )
    };
    let ((alo, ahi), (blo, bhi)) = (bounds(a), bounds(b));
    (0..3).all(|k| alo[k] - margin <= bhi[k] && blo[k] - margin <= ahi[k])
}
