//! The plugins: the simulation ([`AirtensPlugin`]), the group of all of them
//! ([`AirtensPlugins`]), and the order of the simulation's systems.

use crate::clock::SimulationClock;
use crate::engine::{PhysicsEngine, rebuild, sync_in};
use crate::messages::{GroundContact, RodContact, SimulationError, StructureFrozen};
use crate::registry::Registry;
use crate::settings::PhysicsSettings;
use crate::step::{PhysicsTimings, step};
use crate::telemetry::{KiteCrashed, KiteSample, KiteTelemetry};
use crate::wind::Wind;
use crate::writeback::{publish, write_back};
use airtens_physics::sim::{ForceLaw, ForceLawId};
use bevy::app::PluginGroupBuilder;
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// The simulation's system sets in its fixed schedule, chained in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AirtensSystems {
    /// Rebuild the engine's elements if elements changed; copy the
    /// components, the kites' steering and the wind into it. Steering and
    /// other input systems go before this set.
    Prepare,
    /// Run this tick's substeps in the engine.
    Step,
    /// Copy the engine's state back into components and `Transform`; send
    /// the messages; update the kites' samples and flight states.
    Writeback,
}

/// Adds the simulation to an app: components, resources, messages and the
/// fixed-timestep systems that step the engine. By default it runs in
/// `FixedUpdate`; [`AirtensPlugin::in_schedule`] picks another schedule.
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
            .init_resource::<PhysicsEngine>()
            .init_resource::<crate::engine::WrittenBack>()
            .init_resource::<PhysicsTimings>()
            .init_resource::<crate::step::TickStart>()
            .init_resource::<Wind>()
            .init_resource::<KiteTelemetry>()
            .add_message::<SimulationError>()
            .add_message::<StructureFrozen>()
            .add_message::<GroundContact>()
            .add_message::<RodContact>()
            .add_message::<crate::obstacle::ObstacleContact>()
            .add_message::<KiteSample>()
            .add_message::<KiteCrashed>();
        crate::register_types(app);
        app.register_type::<Registry>()
            .register_type::<crate::engine::WrittenBack>()
            .register_type::<crate::particle::ParticleHandle>()
            .register_type::<crate::cable::CableHandle>()
            .register_type::<crate::foil::FoilHandle>()
            .register_type::<crate::step::TickStart>();
        app.configure_sets(
            self.schedule,
            (
                AirtensSystems::Prepare,
                AirtensSystems::Step,
                AirtensSystems::Writeback,
            )
                .chain(),
        )
        .configure_sets(
            self.schedule,
            crate::controller::ControlSystems.before(AirtensSystems::Prepare),
        )
        .add_systems(
            self.schedule,
            (
                crate::step::start_tick_clock
                    .before(crate::controller::ControlSystems)
                    .before(AirtensSystems::Prepare),
                crate::step::stop_tick_clock.after(AirtensSystems::Writeback),
            ),
        )
        .add_systems(
            self.schedule,
            (
                crate::controller::hold_steering_angles,
                crate::controller::fly_figure_eights,
                crate::controller::fly_pumping_cycles,
            )
                .chain()
                .in_set(crate::controller::ControlSystems),
        )
        .add_systems(
            self.schedule,
            (
                (
                    crate::tether::follow_targets,
                    crate::tether::anchors_follow_their_transforms,
                    crate::obstacle::track_obstacles,
                    rebuild,
                    sync_in,
                )
                    .chain()
                    .in_set(AirtensSystems::Prepare),
                step.in_set(AirtensSystems::Step),
                (write_back, crate::writeback::place_parts, publish)
                    .chain()
                    .in_set(AirtensSystems::Writeback),
            ),
        );
    }
}

/// Every airtens plugin: the simulation ([`AirtensPlugin`]), kite designs
/// as assets ([`crate::KiteAssetPlugin`], which needs Bevy's `AssetPlugin`),
/// the keyboard controls ([`crate::KiteKeyboardPlugin`], feature
/// `keyboard`) and the diagnostics ([`crate::AirtensDiagnosticsPlugin`],
/// off unless enabled), all in `FixedUpdate`. Disable a part as with any
/// plugin group:
///
/// ```
/// use bevy::prelude::*;
/// use bevy_airtens::prelude::*;
///
/// let mut app = App::new();
/// app.add_plugins((
///     MinimalPlugins,
///     AirtensPlugins
///         .build()
///         .disable::<KiteAssetPlugin>()
///         .enable::<AirtensDiagnosticsPlugin>(),
/// ));
/// app.update();
/// ```
pub struct AirtensPlugins;

impl PluginGroup for AirtensPlugins {
    fn build(self) -> PluginGroupBuilder {
        let group = PluginGroupBuilder::start::<Self>()
            .add(AirtensPlugin::default())
            .add(crate::KiteAssetPlugin);
        #[cfg(feature = "keyboard")]
        let group = group.add(crate::KiteKeyboardPlugin);
        group
            .add(crate::AirtensDiagnosticsPlugin::default())
            .disable::<crate::AirtensDiagnosticsPlugin>()
    }
}

/// Forces of your own on the app (see [`PhysicsEngine::add_force_law`]).
pub trait AirtensAppExt {
    /// Registers a force law, run in every substep after the built-in
    /// forces, on every island.
    fn add_force_law(&mut self, law: impl ForceLaw) -> ForceLawId;
}

impl AirtensAppExt for App {
    fn add_force_law(&mut self, law: impl ForceLaw) -> ForceLawId {
        self.world_mut()
            .resource_mut::<PhysicsEngine>()
            .add_force_law(law)
    }
}
