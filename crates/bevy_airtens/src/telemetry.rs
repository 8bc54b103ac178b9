//! What the engine measures of every kite after each fixed tick, in Bevy's
//! types: on the kite entity ([`KiteSample`], [`FlightState`]), in the
//! [`KiteTelemetry`] resource, as messages, and as CSV rows.

use crate::convert::to_bevy;
use airtens_physics::sim;
/// One member's load against its limit: the engine's
/// [`sim::margins::Margin`].
pub use airtens_physics::sim::margins::{Margin as MemberMargin, MarginKind};
use bevy::math::DVec3;
use bevy::prelude::*;

/// Seconds on the ground after which a kite that is not flipped counts as crashed.
pub const CRASH_HOLD: f64 = sim::CRASH_HOLD;

/// Whether a kite is flying, touching the ground, snagged or caught on an
/// obstacle, crashed or frozen: the engine's [`sim::FlightState`] (see there
/// for the rules), itself.
pub use airtens_physics::sim::FlightState;

/// The kite entity's [`FlightState`], kept by the engine after every fixed
/// tick (changed only when the state changes, so `Changed<KiteFlight>`
/// sees a kite land, crash or freeze). A game may set it (a respawned kite
/// flying again); the engine goes on from what it is given.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct KiteFlight(
    #[reflect(remote = crate::reflect_remote::FlightStateReflect)] pub FlightState,
);

/// One kite's state after a fixed tick: the engine's sample
/// ([`sim::KiteSample`]: its time, tensions, angles, margins and state
/// through `Deref`) with the kite's entity, and its vectors in Bevy's types
/// ([`KiteSample::centre_of_mass`], [`KiteSample::velocity`],
/// [`KiteSample::tether`], [`KiteSample::normal`]). On the kite entity (the
/// latest), in [`KiteTelemetry`], and sent as a message every tick.
#[derive(Component, Message, Reflect, Clone, Debug, PartialEq, Deref)]
#[reflect(Component)]
pub struct KiteSample {
    /// The kite's root entity.
    pub kite: Entity,
    /// What the engine measured.
    #[deref]
    #[reflect(remote = crate::reflect_remote::KiteSampleReflect)]
    pub engine: sim::KiteSample,
}

impl Default for KiteSample {
    fn default() -> Self {
        KiteSample {
            kite: Entity::PLACEHOLDER,
            engine: sim::KiteSample::default(),
        }
    }
}

impl KiteSample {
    /// The engine's sample of `kite`.
    pub fn from_engine(kite: Entity, s: &sim::KiteSample) -> Self {
        KiteSample {
            kite,
            engine: s.clone(),
        }
    }

    /// Centre of mass, m.
    pub fn centre_of_mass(&self) -> DVec3 {
        to_bevy(&self.engine.centre_of_mass)
    }

    /// Velocity of the centre of mass, m/s.
    pub fn velocity(&self) -> DVec3 {
        to_bevy(&self.engine.velocity)
    }

    /// The apparent wind at the centre of mass (the wind there minus its
    /// velocity), m/s.
    pub fn apparent_wind(&self) -> DVec3 {
        to_bevy(&self.engine.apparent_wind)
    }

    /// The kite's airspeed: the apparent wind's length, m/s.
    pub fn airspeed(&self) -> f64 {
        self.engine.apparent_wind.norm()
    }

    /// From the anchor to the tether's end, m.
    pub fn tether(&self) -> DVec3 {
        to_bevy(&self.engine.tether)
    }

    /// The kite's windward normal (unit, or zero if its rods are degenerate).
    pub fn normal(&self) -> DVec3 {
        to_bevy(&self.engine.normal)
    }

    /// The member nearest its limit (`None` if no member states one); a
    /// margin that is not a number counts as the smallest
    /// ([`sim::margins::smallest`]).
    pub fn smallest_margin(&self) -> Option<&MemberMargin> {
        sim::margins::smallest(&self.engine.margins)
    }
}

/// The latest sample of every kite, in the order the kites were spawned.
#[derive(Resource, Reflect, Clone, Debug, Default)]
#[reflect(Resource)]
pub struct KiteTelemetry {
    /// One sample per kite.
    pub samples: Vec<KiteSample>,
}

impl KiteTelemetry {
    /// The latest sample of `kite`.
    pub fn get(&self, kite: Entity) -> Option<&KiteSample> {
        self.samples.iter().find(|s| s.kite == kite)
    }
}

/// A kite crashed (sent once, on the tick it happened).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct KiteCrashed {
    /// The kite's root entity.
    pub kite: Entity,
    /// Simulated time, s.
    pub time: f64,
    /// Its centre of mass then, m.
    pub position: DVec3,
    /// Whether it lay flipped.
    pub flipped: bool,
}
