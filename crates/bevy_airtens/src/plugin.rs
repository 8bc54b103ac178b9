//! The plugin: resources, messages, schedule and system order.

use crate::buffers::SimulationBuffers;
use crate::clock::SimulationClock;
use crate::contacts::{GroundContact, GroundContacts, ground_contacts};
use crate::diagnostics::SimulationError;
use crate::forces::{
    aero_forces, apply_gravity, bending_forces, clear_forces, drive_actuators, integrate,
    sample_wind, spring_forces, tether_forces,
};
use crate::gather::{gather_state, rebuild_layout};
use crate::registry::Registry;
use crate::schedule::{ForceSet, PhysicsSet, PhysicsSubstep, SubstepSet, run_substeps};
use crate::settings::PhysicsSettings;
use crate::validate::check_finite;
use crate::wind::Wind;
use crate::writeback::write_back;
use crate::{Cable, CableActuator, Foil, GroundAnchor, Particle, Tether};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;

/// Adds the simulation to an app. By default it runs in `FixedUpdate`;
/// [`AirtensPlugin::in_schedule`] picks another schedule.
///
/// ```
/// use bevy::prelude::*;
/// use bevy_airtens::prelude::*;
///
/// let mut app = App::new();
/// app.add_plugins((MinimalPlugins, AirtensPlugin::default()));
/// app.update();
/// ```
pub struct AirtensPlugin {
    schedule: Interned<dyn ScheduleLabel>,
}

impl Default for AirtensPlugin {
    fn default() -> Self {
        AirtensPlugin::in_schedule(FixedUpdate)
    }
}

impl AirtensPlugin {
    /// Runs the simulation in `schedule` (whose `Time` delta is the tick).
    pub fn in_schedule(schedule: impl ScheduleLabel) -> Self {
        AirtensPlugin {
            schedule: schedule.intern(),
        }
    }
}

impl Plugin for AirtensPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Registry>()
            .init_resource::<PhysicsSettings>()
            .init_resource::<SimulationClock>()
            .init_resource::<SimulationBuffers>()
            .init_resource::<crate::islands::Islands>()
            .init_resource::<GroundContacts>()
            .init_resource::<Wind>()
            .add_message::<SimulationError>()
            .add_message::<GroundContact>()
            .add_message::<crate::RodContact>()
            .init_resource::<crate::RodContacts>()
            .add_message::<crate::KiteSample>()
            .add_message::<crate::KiteCrashed>()
            .init_resource::<crate::KiteTelemetry>()
            .register_type::<crate::KiteSteering>()
            .register_type::<crate::FlightState>()
            .register_type::<Particle>()
            .register_type::<Cable>()
            .register_type::<CableActuator>()
            .register_type::<Foil>()
            .register_type::<Tether>()
            .register_type::<GroundAnchor>()
            .register_type::<PhysicsSettings>()
            .register_type::<SimulationClock>()
            .register_type::<crate::Structure>();

        let mut substep = Schedule::new(PhysicsSubstep);
        substep.set_executor(SingleThreadedExecutor::default());
        substep
            .configure_sets(
                (
                    SubstepSet::Actuate,
                    SubstepSet::Wind,
                    SubstepSet::Forces,
                    SubstepSet::Integrate,
                    SubstepSet::Contacts,
                    SubstepSet::Validate,
                )
                    .chain(),
            )
            .configure_sets(
                (
                    ForceSet::Clear,
                    ForceSet::Gravity,
                    ForceSet::Springs,
                    ForceSet::Bending,
                    ForceSet::Aero,
                    ForceSet::Tether,
                )
                    .chain()
                    .in_set(SubstepSet::Forces),
            )
            .add_systems((
                drive_actuators.in_set(SubstepSet::Actuate),
                sample_wind.in_set(SubstepSet::Wind),
                clear_forces.in_set(ForceSet::Clear),
                apply_gravity.in_set(ForceSet::Gravity),
                spring_forces.in_set(ForceSet::Springs),
                bending_forces.in_set(ForceSet::Bending),
                aero_forces.in_set(ForceSet::Aero),
                tether_forces.in_set(ForceSet::Tether),
                integrate.in_set(SubstepSet::Integrate),
                (ground_contacts, crate::rod_contacts::rod_contacts)
                    .chain()
                    .in_set(SubstepSet::Contacts),
                check_finite.in_set(SubstepSet::Validate),
            ));
        app.insert_resource(crate::schedule::BuiltinSubsteps(substep.systems_len()));
        app.add_schedule(substep);

        app.configure_sets(
            self.schedule,
            (PhysicsSet::Prepare, PhysicsSet::Step, PhysicsSet::Writeback).chain(),
        )
        .add_systems(
            self.schedule,
            (
                (rebuild_layout, gather_state)
                    .chain()
                    .in_set(PhysicsSet::Prepare),
                run_substeps.in_set(PhysicsSet::Step),
                write_back.in_set(PhysicsSet::Writeback),
                crate::kite::steer_kites.before(PhysicsSet::Prepare),
                crate::telemetry::record_telemetry.after(PhysicsSet::Writeback),
            ),
        );
    }
}
