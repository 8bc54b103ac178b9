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

/// Whether a kite is flying, touching the ground, caught on an obstacle, or
/// has crashed (the engine's [`sim::FlightState`] on the kite entity). A kite
/// that touches the ground and either lies flipped (windward side up) or
/// stays down for [`CRASH_HOLD`] seconds has crashed; its flight is over. A
/// kite touching an obstacle (an [`crate::Obstacle`]) off the ground is
/// snagged, and caught once held there for [`CRASH_HOLD`] seconds.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub enum FlightState {
    /// Nothing touches the ground.
    #[default]
    Flying,
    /// Touching the ground since this simulated time, s.
    Touching {
        /// When the touch began, s.
        since: f64,
    },
    /// Touching an obstacle, off the ground, since this simulated time, s.
    Snagged {
        /// When the touch began, s.
        since: f64,
    },
    /// Held off the ground by an obstacle (in a tree) since the touch that
    /// began at this simulated time, s.
    Caught {
        /// When the touch began, s.
        since: f64,
    },
    /// Crashed at this simulated time, s (final until the kite is respawned).
    Crashed {
        /// When it crashed, s.
        at: f64,
    },
    /// Every particle held still since this simulated time, s: the engine
    /// froze it when its state went non-finite (a [`crate::SimulationError`]
    /// said so), or you froze its particles.
    Frozen {
        /// When it was first found frozen, s.
        at: f64,
    },
}

impl FlightState {
    /// Whether the kite has crashed.
    pub fn crashed(&self) -> bool {
        matches!(self, FlightState::Crashed { .. })
    }

    /// Whether an obstacle holds it.
    pub fn caught(&self) -> bool {
        matches!(self, FlightState::Caught { .. })
    }

    /// Whether it is held still.
    pub fn frozen(&self) -> bool {
        matches!(self, FlightState::Frozen { .. })
    }
}

impl From<sim::FlightState> for FlightState {
    fn from(s: sim::FlightState) -> Self {
        match s {
            sim::FlightState::Flying => FlightState::Flying,
            sim::FlightState::Touching { since } => FlightState::Touching { since },
            sim::FlightState::Snagged { since } => FlightState::Snagged { since },
            sim::FlightState::Caught { since } => FlightState::Caught { since },
            sim::FlightState::Crashed { at } => FlightState::Crashed { at },
            sim::FlightState::Frozen { at } => FlightState::Frozen { at },
        }
    }
}

impl From<FlightState> for sim::FlightState {
    fn from(s: FlightState) -> Self {
        match s {
            FlightState::Flying => sim::FlightState::Flying,
            FlightState::Touching { since } => sim::FlightState::Touching { since },
            FlightState::Snagged { since } => sim::FlightState::Snagged { since },
            FlightState::Caught { since } => sim::FlightState::Caught { since },
            FlightState::Crashed { at } => sim::FlightState::Crashed { at },
            FlightState::Frozen { at } => sim::FlightState::Frozen { at },
        }
    }
}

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
            state: s.state.into(),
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
