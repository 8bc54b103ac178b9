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
    rod_contacts_step(&mut buffers, &settings, &mut contacts);
}

/// One substep's rod-rod contacts, recorded into `contacts`.
pub(crate) fn rod_contacts_step(
    buffers: &mut SimulationBuffers,
    settings: &PhysicsSettings,
    contacts: &mut RodContacts,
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
        let largest = |r: &[f64]| r.iter().copied().fold(0.0, f64::max);
        // Each rod's box and largest node radius, once per substep (in a
        // buffer kept between substeps: no allocation).
        let mut boxes = std::mem::take(&mut self.rod_boxes);
        boxes.clear();
        boxes.extend(self.rods.iter().map(|r| {
            let range = r.first..r.first + r.count;
            (
                bounds(&self.position[range.clone()]),
                largest(&self.radius[range]),
            )
        }));
        // Sweep and prune along the axis the rods spread most: sort the rods
        // by their boxes' low end, and pair only rods whose boxes overlap
        // there (each pair is resolved both ways, node of one against the
        // other's segments, in the order of the rods' indices).
        let axis = spread_axis(&boxes);
        let mut order = std::mem::take(&mut self.rod_order);
        order.clear();
        // A rod whose state went non-finite touches nothing (validation
        // freezes its structure after this substep; it must not spread).
        order.extend((0..rods).filter(|&r| {
            let ((lo, hi), radius) = boxes[r];
            (lo.x + lo.y + lo.z + hi.x + hi.y + hi.z + radius).is_finite()
        }));
        order.sort_by(|&a, &b| {
            boxes[a].0.0[axis]
                .total_cmp(&boxes[b].0.0[axis])
                .then(a.cmp(&b))
        });
        let mut pairs = std::mem::take(&mut self.rod_pairs);
        pairs.clear();
        for (k, &ra) in order.iter().enumerate() {
            let ((_, a_hi), a_radius) = boxes[ra];
            for &rb in &order[k + 1..] {
                let ((b_lo, _), b_radius) = boxes[rb];
                if b_lo[axis] > a_hi[axis] + a_radius + b_radius {
                    break;
                }
                pairs.push((ra.min(rb), ra.max(rb)));
                pairs.push((ra.max(rb), ra.min(rb)));
            }
        }
        pairs.sort_unstable();
        for &(ra, rb) in &pairs {
            {
                let (a, b) = (&self.rods[ra], &self.rods[rb]);
                let (ia, na) = (a.first, a.count);
                let (ib, nb) = (b.first, b.count);
                let ((a_box, a_radius), (b_box, b_radius)) = (boxes[ra], boxes[rb]);
                let reach = a_radius + b_radius;
                if !boxes_overlap(a_box, b_box, reach) {
                    continue;
                }
                let rod_entity = b.entity;
                for p in ia..ia + na {
                    // Only nodes near the other rod's box can touch it: for
                    // two crossing rods that is the few nodes at the crossing.
                    let x = self.position[p];
                    if !(0..3).all(|k| x[k] >= b_box.0[k] - reach && x[k] <= b_box.1[k] + reach) {
                        continue;
                    }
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
        self.rod_boxes = boxes;
        self.rod_order = order;
        self.rod_pairs = pairs;
    }
}

/// The bounding box (lowest and highest corner) of a node set.
pub(crate) fn bounds(x: &[Vec3]) -> (Vec3, Vec3) {
    x.iter().fold(
        (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// The axis (0, 1, 2) along which the boxes' centres spread most.
fn spread_axis(boxes: &[((Vec3, Vec3), f64)]) -> usize {
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for ((a, b), _) in boxes {
        let c = (a + b) / 2.0;
        lo = lo.inf(&c);
        hi = hi.sup(&c);
    }
    let spread = hi - lo;
    (0..3).fold(0, |best, k| if spread[k] > spread[best] { k } else { best })
}

/// Whether two bounding boxes, grown by `margin`, overlap (a NaN corner
/// counts as overlapping: on the safe side).
pub(crate) fn boxes_overlap(
    (alo, ahi): (Vec3, Vec3),
    (blo, bhi): (Vec3, Vec3),
    margin: f64,
) -> bool {
    (0..3).all(|k| !(alo[k] - margin > bhi[k] || blo[k] - margin > ahi[k]))
}
