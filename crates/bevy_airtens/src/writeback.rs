//! `PhysicsSet::Writeback`: the arrays back into the components, positions
//! into `Transform`, and the tick's contacts out as messages.

use crate::buffers::SimulationBuffers;
use crate::cable::Cable;
use crate::contacts::{GroundContact, GroundContacts};
use crate::convert::to_dvec;
use crate::foil::{Foil, FoilState};
use crate::particle::Particle;
use crate::tether::{GroundAnchor, Tether};
use bevy::prelude::*;

/// Copies state and outputs back into the components.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_back(
    buffers: Res<SimulationBuffers>,
    contacts: Res<GroundContacts>,
    mut particles: Query<(&mut Particle, &mut Transform)>,
    mut cables: Query<&mut Cable>,
    mut foils: Query<&mut Foil>,
    mut tethers: Query<&mut Tether>,
    mut anchors: Query<(&GroundAnchor, &mut Transform), Without<Particle>>,
    mut messages: MessageWriter<GroundContact>,
    (rod_contacts, mut rod_messages): (Res<crate::RodContacts>, MessageWriter<crate::RodContact>),
) {
    rod_messages.write_batch(rod_contacts.contacts.iter().copied());
    let b = &*buffers;
    for i in 0..b.entities.len() {
        let Ok((mut p, mut transform)) = particles.get_mut(b.entities[i]) else {
            continue;
        };
        p.position = to_dvec(&b.position[i]);
        p.velocity = to_dvec(&b.velocity[i]);
        p.force = to_dvec(&b.force[i]);
        p.frozen = p.frozen || b.group_frozen[b.group[i]];
        let t = p.position.as_vec3();
        if t.is_finite() {
            transform.translation = t;
        }
    }
    for c in &b.cables {
        if let Ok(mut cable) = cables.get_mut(c.entity) {
            cable.rest_length = c.params.rest_length;
            cable.tension = c.tension;
            cable.length = c.length;
        }
    }
    for f in &b.foils {
        if let Ok(mut foil) = foils.get_mut(f.entity) {
            foil.state = match &f.aero {
                Some(a) => FoilState {
                    force: to_dvec(&a.force),
                    lift: to_dvec(&a.lift),
                    drag: to_dvec(&a.drag),
                    centre_of_pressure: to_dvec(&a.centre_of_pressure),
                    normal: to_dvec(&a.frame.normal),
                    alpha: a.alpha,
                    area: a.area,
                },
                None => FoilState::default(),
            };
        }
    }
    for t in &b.tethers {
        if let Ok(mut tether) = tethers.get_mut(t.entity) {
            tether.rest_length = t.params.rest_length;
            tether.tension = t.tension;
            tether.length = t.length;
        }
    }
    for (anchor, mut transform) in &mut anchors {
        transform.translation = anchor.position.as_vec3();
    }
    messages.write_batch(contacts.contacts.iter().copied());
}
