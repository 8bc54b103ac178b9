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

/// One kite's state after a fixed tick: on the kite entity (the latest), in
/// [`KiteTelemetry`], and sent as a message every tick.
#[derive(Component, Message, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
pub struct KiteSample {
    /// The kite's root entity.
    pub kite: Entity,
    /// Simulated time, s.
    pub time: f64,
    /// Centre of mass, m.
    pub centre_of_mass: DVec3,
    /// Velocity of the centre of mass, m/s.
    pub velocity: DVec3,
    /// From the anchor to the tether's end, m.
    pub tether: DVec3,
    /// Tether tension, N.
    pub tether_tension: f64,
    /// Tether elevation, degrees.
    pub elevation: f64,
    /// Steering angle (tether against mean wind on the ground; positive to
    /// the right seen from the anchor facing downwind), degrees.
    pub steering_angle: f64,
    /// The report's oscillation measure: horizontal distance of the centre of
    /// mass from the line through the anchor along the mean wind (positive to
    /// the right), m.
    pub oscillation: f64,
    /// Steering input in force, in `[-1, 1]`.
    pub steering_input: f64,
    /// Every cable's tension, N, in the order of [`crate::Kite::cable_names`].
    pub cable_tensions: Vec<f64>,
    /// The kite's windward normal (unit).
    pub normal: DVec3,
    /// Each member with a stated limit (a rod given as a tube, a cable with
    /// a breaking strength): its load against it (the engine's margins, not
    /// reflected).
    #[reflect(ignore)]
    pub margins: Vec<MemberMargin>,
    /// Flight state.
    #[reflect(remote = crate::reflect_remote::FlightStateReflect)]
    pub state: FlightState,
}

impl KiteSample {
    /// The member nearest its limit (`None` if no member states one); a
    /// margin that is not a number counts as the smallest
    /// ([`sim::margins::smallest`]).
    pub fn smallest_margin(&self) -> Option<&MemberMargin> {
        sim::margins::smallest(&self.margins)
    }
}

impl Default for KiteSample {
    fn default() -> Self {
        KiteSample {
            kite: Entity::PLACEHOLDER,
            time: 0.0,
            centre_of_mass: DVec3::ZERO,
            velocity: DVec3::ZERO,
            tether: DVec3::ZERO,
            tether_tension: 0.0,
            elevation: 0.0,
            steering_angle: 0.0,
            oscillation: 0.0,
            steering_input: 0.0,
            cable_tensions: Vec::new(),
            normal: DVec3::ZERO,
            margins: Vec::new(),
            state: FlightState::Flying,
        }
    }
}

impl KiteSample {
    /// The engine's sample of `kite`, in Bevy's types.
    pub fn from_engine(kite: Entity, s: &sim::KiteSample) -> Self {
        KiteSample {
            kite,
            time: s.time,
            centre_of_mass: to_bevy(&s.centre_of_mass),
            velocity: to_bevy(&s.velocity),
            tether: to_bevy(&s.tether),
            tether_tension: s.tether_tension,
            elevation: s.elevation,
            steering_angle: s.steering_angle,
            oscillation: s.oscillation,
            steering_input: s.steering_input,
            cable_tensions: s.cable_tensions.clone(),
            normal: to_bevy(&s.normal),
            margins: s.margins.clone(),
            state: s.state,
        }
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
