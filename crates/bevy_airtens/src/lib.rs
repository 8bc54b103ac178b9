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
//! - A steering system goes before [`PhysicsSet::Prepare`] and sets
//!   [`CableActuator::target_length`] or [`Tether::reel_rate`].
//! - Elements are simulated in the order they were added (not by entity
//!   index), so two identical apps give bit-identical results.
//! - A non-finite state freezes the structure it appeared in and sends a
//!   [`SimulationError`] message; nothing non-finite reaches `Transform`.

#![warn(missing_docs)]

mod attachment;
mod buffers;
mod cable;
mod clock;
mod contacts;
mod convert;
mod diagnostics;
mod foil;
mod forces;
mod gather;
mod particle;
mod plugin;
mod registry;
mod rod;
mod schedule;
mod settings;
mod spawn;
mod tether;
mod validate;
mod wind;
mod writeback;

pub use attachment::Attachment;
pub use buffers::SimulationBuffers;
pub use cable::{Cable, CableActuator};
pub use clock::SimulationClock;
pub use contacts::{GroundContact, GroundContacts};
pub use diagnostics::SimulationError;
pub use foil::{Foil, FoilState};
pub use particle::Particle;
pub use plugin::AirtensPlugin;
pub use rod::Rod;
pub use schedule::{ForceSet, PhysicsSet, PhysicsSubstep, SubstepSet};
pub use settings::PhysicsSettings;
pub use spawn::{Structure, spawn_blueprint};
pub use tether::{GroundAnchor, Tether};
pub use wind::Wind;

/// Re-export of the physics core.
pub use airtens_physics;

/// Everything a user of the plugin usually needs.
pub mod prelude {
    pub use crate::{
        AirtensPlugin, Attachment, Cable, CableActuator, Foil, FoilState, ForceSet, GroundAnchor,
        GroundContact, GroundContacts, Particle, PhysicsSet, PhysicsSettings, PhysicsSubstep, Rod,
        SimulationBuffers, SimulationClock, SimulationError, Structure, SubstepSet, Tether, Wind,
        spawn_blueprint,
    };
    pub use airtens_physics::blueprint::{
        Blueprint, BuildError, CableEntry, FoilEntry, PointRef, RestLength, StructureBuilder,
        TetherEntry,
    };
    pub use airtens_physics::rod::{RodPlacement, RodSpec};
    pub use airtens_physics::wind::{WindModel, WindSpec};
}
