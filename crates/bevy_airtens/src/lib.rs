//! # bevy_airtens
//!
//! A Bevy plugin that simulates tensegrity structures (point masses, bending
//! rods, tension cables, triangular foils in the wind, tethers to ground
//! anchors) and kites made of them. The engine is the Bevy-free
//! [`airtens_physics::sim::Simulation`]; this crate is the sync layer around it:
//!
//! - Components ([`Particle`], [`Rod`], [`Cable`], [`CableActuator`], [`Foil`],
//!   [`Tether`], [`GroundAnchor`], [`Kite`]) describe what is simulated; they
//!   are the source of truth. Each fixed tick, in [`AirtensSystems`]
//!   `Prepare -> Step -> Writeback`, they are copied into the engine, the
//!   engine steps, and its state is copied back (positions into `Transform`).
//!   The engine's elements are rebuilt, in the order the components were
//!   added, whenever elements are added or removed.
//! - Resources: [`PhysicsSettings`], [`Wind`], [`SimulationClock`],
//!   [`KiteTelemetry`], [`PhysicsEngine`] (the engine and the entity map;
//!   forces of your own with [`PhysicsEngine::add_force_law`]),
//!   [`PhysicsTimings`].
//! - Messages: [`SimulationError`] (a structure went non-finite, or an element
//!   names something that is not there), [`StructureFrozen`] (which
//!   structure), [`KiteSpawnFailed`] (a design that failed to load or build, a
//!   refused request), [`GroundContact`], [`RodContact`], [`KiteSample`],
//!   [`KiteCrashed`].
//! - Kites: [`spawn_kite_design`] / [`spawn_kite`] (or a [`SpawnKite`] with
//!   [`KiteAssetPlugin`], or [`AirtensWorldExt`] on a `World`); the
//!   [`KiteSteering`] input drives the actuator; [`KiteSample`] and
//!   [`KiteFlight`] on the kite entity say how it flies.
//! - [`AirtensPlugins`]: the simulation, the asset loader, the keyboard
//!   controls (feature `keyboard`) and the diagnostics (opt-in).
//! - The plugin's API takes Bevy's math types (`DVec3`, and `Vec3` or `f32`
//!   wherever a builder or an input takes a vector or a number); the engine's
//!   are converted at the boundary.

#![warn(missing_docs)]

mod asset;
mod attachment;
#[cfg(feature = "avian")]
pub mod avian;
mod cable;
mod clock;
mod controller;
#[cfg(feature = "keyboard")]
mod controls;
mod convert;
mod diagnostics;
mod engine;
mod foil;
mod kite;
mod messages;
mod obstacle;
mod particle;
pub mod placement;
mod plugin;
mod reflect_remote;
mod registry;
mod rod;
mod settings;
mod spawn;
mod step;
mod telemetry;
mod tether;
mod winch;
mod wind;
mod writeback;

pub use asset::{KiteAssetPlugin, KiteDesignAsset, KiteDesignLoader, KiteSpawnFailed, SpawnKite};
pub use attachment::Attachment;
pub use cable::{Cable, CableActuator, CableHandle};
pub use clock::SimulationClock;
pub use controller::{ControlSystems, FigureEightPilot, PumpingPilot, SteeringAngleHold};
#[cfg(feature = "keyboard")]
pub use controls::{KeyBindings, KeyboardSteered, KiteKeyboardPlugin, held_steering};
pub use diagnostics::{
    AirtensDiagnosticsPlugin, ISLANDS, PARTICLES, REAL_TIME_FACTOR, STABLE_STEP, STEP, STEP_TIME,
    SUBSTEPS,
};
pub use engine::{KiteAnalysis, PhysicsEngine};
pub use foil::{Foil, FoilHandle, FoilState};
pub use kite::{Kite, KiteSteering, SteeredCable, spawn_kite, spawn_kite_design};
pub use messages::{GroundContact, RodContact, SimulationError, StructureFrozen};
pub use obstacle::{Obstacle, ObstacleContact, ObstacleMotion, ObstacleShape, ObstacleShapes};
pub use particle::{Particle, ParticleHandle, StateFollowsEngine, SyncParticle};
pub use placement::{BlueprintPart, SyncTransform};
pub use plugin::{AirtensAppExt, AirtensPlugin, AirtensPlugins, AirtensSystems};
pub use reflect_remote::{
    BendingLawReflect, IntegratorReflect, RodSpecReflect, StepLimitReflect, StepRuleReflect,
    TorsionScalingReflect, WindModelReflect,
};
pub use rod::Rod;
pub use settings::{PhysicsSettings, SPEED_RANGE, StepMode, next_speed};
pub use spawn::{AirtensWorldExt, Structure, spawn_blueprint};
pub use step::PhysicsTimings;
pub use step::work_pool;
pub use telemetry::{
    CRASH_HOLD, FlightState, KiteCrashed, KiteFlight, KiteSample, KiteTelemetry, MarginKind,
    MemberMargin,
};
pub use tether::{AnchorFollows, AnchorPull, GroundAnchor, Tether};
pub use winch::TetherWinch;
pub use wind::Wind;

/// Re-export of the physics core.
pub use airtens_physics;
pub use airtens_physics::sim::{
    ErrorKind, ForceContext, ForceLaw, Integrator, StepLimit, StepRule,
};

/// Registers every public component and resource for reflection.
fn register_types(app: &mut bevy::prelude::App) {
    app.register_type::<Particle>()
        .register_type::<BlueprintPart>()
        .register_type::<SyncTransform>()
        .register_type::<SyncParticle>()
        .register_type::<Rod>()
        .register_type::<Cable>()
        .register_type::<CableActuator>()
        .register_type::<Foil>()
        .register_type::<Tether>()
        .register_type::<GroundAnchor>()
        .register_type::<AnchorPull>()
        .register_type::<AnchorFollows>()
        .register_type::<Obstacle>()
        .register_type::<ObstacleMotion>()
        .register_type::<Structure>()
        .register_type::<Kite>()
        .register_type::<KiteSteering>()
        .register_type::<KiteFlight>()
        .register_type::<KiteSample>()
        .register_type::<SteeringAngleHold>()
        .register_type::<FigureEightPilot>()
        .register_type::<PumpingPilot>()
        .register_type::<TetherWinch>()
        .register_type::<KiteTelemetry>()
        .register_type::<PhysicsSettings>()
        .register_type::<StepMode>()
        .register_type::<SimulationClock>()
        .register_type::<Wind>()
        .register_type::<PhysicsEngine>()
        .register_type::<PhysicsTimings>();
}

/// Everything a user of the plugin usually needs.
pub mod prelude {
    pub use crate::{
        AirtensAppExt, AirtensDiagnosticsPlugin, AirtensPlugin, AirtensPlugins, AirtensSystems,
        AirtensWorldExt, AnchorFollows, AnchorPull, Attachment, BlueprintPart, Cable,
        CableActuator, ControlSystems, ErrorKind, FigureEightPilot, FlightState, Foil, FoilState,
        ForceContext, ForceLaw, GroundAnchor, GroundContact, Integrator, Kite, KiteAssetPlugin,
        KiteCrashed, KiteDesignAsset, KiteFlight, KiteSample, KiteSpawnFailed, KiteSteering,
        KiteTelemetry, MarginKind, MemberMargin, Obstacle, ObstacleContact, ObstacleShape,
        ObstacleShapes, Particle, PhysicsEngine, PhysicsSettings, PumpingPilot, Rod, RodContact,
        SimulationClock, SimulationError, SpawnKite, SteeringAngleHold, StepLimit, StepMode,
        StepRule, Structure, StructureFrozen, SyncParticle, SyncTransform, Tether, TetherWinch,
        Wind, spawn_blueprint, spawn_kite, spawn_kite_design,
    };
    #[cfg(feature = "keyboard")]
    pub use crate::{KeyBindings, KeyboardSteered, KiteKeyboardPlugin};
    pub use airtens_physics::control::guidance::{FigureEight, WindowPoint};
    pub use airtens_physics::control::pumping::{PumpingPhase, PumpingPlan};
    pub use airtens_physics::design::{DesignError, KiteBlueprint, KiteDesign, KitePose};
    pub use airtens_physics::forces::foil::FoilModel;
    pub use airtens_physics::structure::blueprint::{
        Blueprint, BuildError, CableEntry, FoilEntry, PointRef, RestLength, StructureBuilder,
        TetherEntry,
    };
    pub use airtens_physics::structure::rod::{RodPlacement, RodSpec};
    pub use airtens_physics::structure::winch::{Winch, WinchMachine};
    pub use airtens_physics::wind::{Intensity, Shear, TurbulenceSpec, WindModel};
    pub use bevy::math::DVec3;
}
