//! `SubstepSet::Validate`: a structure whose state went NaN or infinite is
//! put back to its state at the start of the tick and frozen, and an error
//! names it. Nothing non-finite is ever written back. The same check runs on
//! the state the components hand in at the start of each tick.

use crate::buffers::SimulationBuffers;
use crate::clock::SimulationClock;
use crate::diagnostics::SimulationError;
use bevy::prelude::*;

fn finite(v: &airtens_physics::Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// A structure frozen by [`freeze_groups`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frozen {
    /// The particle found non-finite.
    pub entity: Entity,
    /// Its group.
    pub group: usize,
    /// How many particles were frozen.
    pub count: usize,
}

/// Freezes every structure with a non-finite particle: its particles go
/// back to their positions at the start of the tick, at rest and pinned.
/// Returns what it froze (empty, with no allocation, when all is finite).
pub(crate) fn freeze_groups(b: &mut SimulationBuffers) -> Vec<Frozen> {
    let mut frozen_now = Vec::new();
    for i in 0..b.entities.len() {
        let g = b.group[i];
        let ok = finite(&b.position[i])
            && finite(&b.velocity[i])
            && finite(&b.force[i])
            && b.mass[i].is_finite();
        if b.group_frozen[g] || ok {
            continue;
        }
        b.group_frozen[g] = true;
        let mut count = 0;
        for k in 0..b.entities.len() {
            if b.group[k] == g {
                let start = b.tick_start_position[k];
                b.position[k] = if finite(&start) {
                    start
                } else {
                    airtens_physics::Vec3::zeros()
                };
                b.velocity[k] = airtens_physics::Vec3::zeros();
                b.force[k] = airtens_physics::Vec3::zeros();
                b.pinned[k] = true;
                b.inv_mass[k] = 0.0;
                count += 1;
            }
        }
        frozen_now.push(Frozen {
            entity: b.entities[i],
            group: g,
            count,
        });
    }
    frozen_now
}

/// Logs and sends the error for a frozen structure; `what` says how its
/// particle got there (e.g. "became non-finite").
pub(crate) fn report_frozen(
    group_name: &str,
    frozen: Frozen,
    time: f64,
    what: &str,
    names: &Query<&Name>,
    errors: &mut MessageWriter<SimulationError>,
) {
    let entity = frozen.entity;
    let particle = match names.get(entity) {
        Ok(n) => format!("'{n}' ({entity})"),
        Err(_) => format!("{entity}"),
    };
    let message = format!(
        "{group_name}: particle {particle} {what} at t = {time:.4} s; froze its {} particles \
         (check stiffness, time step and inputs)",
        frozen.count
    );
    error!("{message}");
    errors.write(SimulationError {
        entity,
        time,
        message,
    });
}

/// Freezes every structure with a non-finite particle and reports each.
pub(crate) fn freeze_non_finite(
    b: &mut SimulationBuffers,
    time: f64,
    what: &str,
    names: &Query<&Name>,
    errors: &mut MessageWriter<SimulationError>,
) {
    for frozen in freeze_groups(b) {
        report_frozen(
            &b.group_names[frozen.group],
            frozen,
            time,
            what,
            names,
            errors,
        );
    }
}

/// Runs [`freeze_non_finite`] after each substep.
pub(crate) fn check_finite(
    mut buffers: ResMut<SimulationBuffers>,
    clock: Res<SimulationClock>,
    names: Query<&Name>,
    mut errors: MessageWriter<SimulationError>,
) {
    freeze_non_finite(
        &mut buffers,
        clock.time,
        "became non-finite",
        &names,
        &mut errors,
    );
}
