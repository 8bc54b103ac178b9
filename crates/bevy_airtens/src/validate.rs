//! `SubstepSet::Validate`: a structure whose state went NaN or infinite is
//! put back to its state at the start of the tick and frozen, and an error
//! names it. Nothing non-finite is ever written back.

use crate::buffers::SimulationBuffers;
use crate::clock::SimulationClock;
use crate::diagnostics::SimulationError;
use bevy::prelude::*;

fn finite(v: &airtens_physics::Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// Freezes every structure that has a non-finite particle.
pub(crate) fn check_finite(
    mut buffers: ResMut<SimulationBuffers>,
    clock: Res<SimulationClock>,
    names: Query<&Name>,
    mut errors: MessageWriter<SimulationError>,
) {
    let b = &mut *buffers;
    for i in 0..b.entities.len() {
        let g = b.group[i];
        if b.group_frozen[g] || (finite(&b.position[i]) && finite(&b.velocity[i]) && finite(&b.force[i])) {
            continue;
        }
        b.group_frozen[g] = true;
        let mut frozen = 0;
        for k in 0..b.entities.len() {
            if b.group[k] == g {
                b.position[k] = b.tick_start_position[k];
                b.velocity[k] = airtens_physics::Vec3::zeros();
                b.pinned[k] = true;
                b.inv_mass[k] = 0.0;
                frozen += 1;
            }
        }
        let entity = b.entities[i];
        let particle = match names.get(entity) {
            Ok(n) => format!("'{n}' ({entity})"),
            Err(_) => format!("{entity}"),
        };
        let message = format!(
            "{}: particle {particle} became non-finite at t = {:.4} s; froze its {frozen} particles at their state \
             at the start of the tick (check stiffness, time step and inputs)",
            b.group_names[g], clock.time
        );
        error!("{message}");
        errors.write(SimulationError { entity, time: clock.time, message });
    }
}
