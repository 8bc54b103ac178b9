//! Kites: a structure spawned from a [`KiteDesign`], its parts by role, and
//! the steering input that drives its actuator.

use crate::convert::to_core;
use crate::registry::{Change, Kind, track};
use crate::spawn::{Built, spawn_built};
use crate::telemetry::{KiteFlight, KiteSample};
use airtens_physics::design::{DesignError, KiteBlueprint, KiteDesign, KitePose};
use airtens_physics::sim::margins::MemberLimits;
use bevy::math::DVec3;
use bevy::prelude::*;

/// A kite spawned from a design: its parts by role. Despawning the entity
/// removes the whole kite. The engine measures it after every fixed tick
/// into its [`KiteSample`] and [`KiteFlight`].
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(KiteSteering, KiteFlight, KiteSample)]
#[component(
    on_add = track(Kind::Kite, Change::Added),
    on_insert = track(Kind::Kite, Change::Inserted),
    on_remove = track(Kind::Kite, Change::Removed)
)]
pub struct Kite {
    /// The design's name.
    pub design: String,
    /// Size (spine length), m.
    pub size: f64,
    /// The spine rod.
    pub spine: Entity,
    /// The spar rod.
    pub spar: Entity,
    /// Every rod (the spine and the spar among them), in design order.
    pub rods: Vec<Entity>,
    /// Spine nodes, nose first.
    pub spine_nodes: Vec<Entity>,
    /// Spar nodes, right tip first.
    pub spar_nodes: Vec<Entity>,
    /// Every particle of the kite.
    pub particles: Vec<Entity>,
    /// Every cable, in design order.
    pub cables: Vec<Entity>,
    /// Their names.
    pub cable_names: Vec<String>,
    /// Every foil.
    pub foils: Vec<Entity>,
    /// The tether.
    pub tether: Entity,
    /// Its ground anchor.
    pub anchor: Entity,
    /// The cables the steering actuator drives.
    pub steering: Vec<SteeredCable>,
    /// Change of rest length at full input and gain 1, m.
    pub stroke: f64,
    /// The cables the depower actuator drives (none without one).
    pub depower: Vec<SteeredCable>,
    /// Change of rest length at full depower and gain 1, m.
    pub depower_stroke: f64,
    /// What the rods (in `rods`' order) and the cables (in `cables`' order)
    /// can take, from the design.
    #[reflect(ignore)]
    pub limits: MemberLimits,
}

/// A cable the steering or the depower actuator drives.
#[derive(Reflect, Clone, Copy, Debug, PartialEq)]
pub struct SteeredCable {
    /// The cable.
    pub cable: Entity,
    /// Its gain (rest-length change per unit input, in strokes).
    pub gain: f64,
    /// Its rest length at zero input, m.
    pub rest_length: f64,
}

/// The steering input of a kite, in `[-1, 1]` (clamped), and its depower
/// input, in `[0, 1]`. Positive steering moves the kite to the right as seen
/// from the anchor facing downwind. Set them before
/// the physics runs (in `Update`, or before [`crate::AirtensSystems::Prepare`]);
/// the actuator's motor ramps the cables at its limited speed.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct KiteSteering {
    /// Steering input in `[-1, 1]`.
    pub input: f64,
    /// Depower input in `[0, 1]` (clamped): 0 flies the design's trim, 1
    /// lets the depower cables out by their stroke. Nothing for a kite
    /// without a depower actuator.
    pub depower: f64,
}

impl KiteSteering {
    /// An input of `input` (`f32` or `f64`).
    pub fn new(input: impl Into<f64>) -> Self {
        KiteSteering {
            input: input.into(),
            depower: 0.0,
        }
    }

    /// Sets the steering input (`f32` or `f64`), as from a game's axis.
    pub fn set(&mut self, input: impl Into<f64>) {
        self.input = input.into();
    }
}

/// Spawns a built kite and returns its root entity (which carries [`Kite`]).
pub fn spawn_kite(commands: &mut Commands, kite: &KiteBlueprint) -> Entity {
    let root = commands.spawn_empty().id();
    spawn_kite_into(commands, root, kite);
    root
}

/// Spawns `design` at its launch attitude, tether anchored at `anchor`, in
/// a wind blowing along `downwind`. Returns the root, or the design's error.
pub fn spawn_kite_design(
    commands: &mut Commands,
    design: &KiteDesign,
    anchor: DVec3,
    downwind: DVec3,
) -> Result<Entity, DesignError> {
    let (anchor, downwind) = (to_core(anchor), to_core(downwind));
    let pose = KitePose::launch(design, anchor, downwind);
    let kite = design.build(&pose, anchor)?;
    Ok(spawn_kite(commands, &kite))
}

/// Spawns a built kite's parts under `root` and makes `root` the [`Kite`]
/// (the engine adds it, and the parts are spawned from what it returns).
pub(crate) fn spawn_kite_into(commands: &mut Commands, root: Entity, kite: &KiteBlueprint) {
    let kite = kite.clone();
    commands.queue(move |world: &mut World| spawn_built(world, root, Built::Kite(&kite)));
}
