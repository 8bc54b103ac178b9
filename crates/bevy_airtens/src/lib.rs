//! # bevy_airtens
//!
//! A Bevy plugin that simulates tensegrity structures: point masses, bending
//! rods, tension cables, triangular foils in the wind, and tethers to ground
//! anchors. The force laws live in [`airtens_physics`]; this crate puts them
//! into the ECS.
//!
//! - Components ([`Particle`], [`Rod`], [`Cable`], [`CableActuator`], [`Foil`],
//!   [`Tether`], [`GroundAnchor`]) describe what is simulated. A [`Particle`]'s
//!   physics state is its own (f64); it is copied to `Transform` for rendering.
//! - Resources: [`PhysicsSettings`] (substeps, gravity, air density, time scale,
//!   pause, single step, ground), [`Wind`], [`SimulationClock`].
//! - Systems run in `FixedUpdate` (or the schedule given to [`AirtensPlugin`]) in the
//!   chained sets [`PhysicsSet`]: `Prepare -> Step -> Writeback`. `Step` runs the
//!   [`PhysicsSubstep`] schedule once per substep, whose chained sets are
//!   [`SubstepSet`]: `Actuate -> Wind -> Forces -> Integrate -> Contacts -> Validate`,
//!   with the forces in the chained [`ForceSet`]s
//!   `Clear -> Gravity -> Springs -> Bending -> Aero -> Tether`.
//! - Kites: [`spawn_kite_design`] / [`spawn_kite`] (or a [`SpawnKite`] component
//!   with [`KiteAssetPlugin`]) spawn a [`Kite`] from a design; its
//!   [`KiteSteering`] input drives the actuator; [`KiteTelemetry`] and
//!   [`KiteSample`] messages report each tick; [`KiteCrashed`] reports a crash.
//! - A steering system goes before [`PhysicsSet::Prepare`] and sets
//!   [`CableActuator::target_length`] or [`Tether::reel_rate`].
//! - [`KiteKeyboardPlugin`]: keyboard steering, reeling, pause, step and speed,
//!   read before the fixed loop; app-level requests come as [`ControlAction`]s.
//! - Elements are simulated in the order they were added (not by entity
//!   index), so two identical apps give bit-identical results.
//! - A non-finite state freezes the structure it appeared in and sends a
//!   [`SimulationError`] message; nothing non-finite reaches `Transform`.

#![warn(missing_docs)]

mod asset;
mod attachment;
mod buffers;
mod cable;
mod cable_coupling;
mod clock;
mod contacts;
mod controls;
mod convert;
mod diagnostics;
mod flight;
mod foil;
mod forces;
mod gather;
mod islands;
mod kite;
mod particle;
mod plugin;
mod registry;
mod rod;
mod rod_contacts;
mod schedule;
mod settings;
mod spawn;
mod telemetry;
mod tether;
mod validate;
mod wind;
mod writeback;

pub use asset::{KiteAssetPlugin, KiteDesignAsset, KiteDesignLoader, SpawnKite};
pub use attachment::Attachment;
pub use buffers::SimulationBuffers;
pub use cable::{Cable, CableActuator};
pub use clock::SimulationClock;
pub use contacts::{GroundContact, GroundContacts};
pub use controls::{
    ControlAction, KeyBindings, KeyboardSteered, KiteKeyboardPlugin, SPEED_RANGE, held_steering,
    next_speed,
};
pub use diagnostics::SimulationError;
pub use flight::{CRASH_HOLD, FlightState, KiteCrashed};
pub use foil::{Foil, FoilState};
pub use kite::{Kite, KiteSteering, SteeredCable, spawn_kite, spawn_kite_design};
pub use particle::Particle;
pub use plugin::AirtensPlugin;
pub use rod::Rod;
pub use rod_contacts::{RodContact, RodContacts};
pub use schedule::{ForceSet, PhysicsSet, PhysicsSubstep, SubstepSet};
pub use settings::{Integrator, PhysicsSettings};
pub use spawn::{Structure, spawn_blueprint};
pub use telemetry::{KiteSample, KiteTelemetry};
pub use tether::{GroundAnchor, Tether};
pub use wind::Wind;

/// Re-export of the physics core.
pub use airtens_physics;

/// Everything a user of the plugin usually needs.
pub mod prelude {
    pub use crate::{
        AirtensPlugin, Attachment, Cable, CableActuator, ControlAction, FlightState, Foil,
        FoilState, ForceSet, GroundAnchor, GroundContact, GroundContacts, Integrator,
        KeyboardSteered, Kite, KiteAssetPlugin, KiteCrashed, KiteDesignAsset, KiteKeyboardPlugin,
        KiteSample, KiteSteering, KiteTelemetry, Particle, PhysicsSet, PhysicsSettings,
        PhysicsSubstep, Rod, RodContact, RodContacts, SimulationBuffers, SimulationClock,
        SimulationError, SpawnKite, Structure, SubstepSet, Tether, Wind, spawn_blueprint,
        spawn_kite, spawn_kite_design,
    };
    pub use airtens_physics::blueprint::{
        Blueprint, BuildError, CableEntry, FoilEntry, PointRef, RestLength, StructureBuilder,
        TetherEntry,
    };
    pub use airtens_physics::design::{DesignError, KiteBlueprint, KiteDesign, KitePose};
    pub use airtens_physics::rod::{RodPlacement, RodSpec};
    pub use airtens_physics::wind::{WindModel, WindSpec};
}
