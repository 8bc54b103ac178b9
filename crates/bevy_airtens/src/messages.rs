//! What the simulation reports each fixed tick, as messages: errors
//! (instead of a panic or a NaN), ground and rod contacts.

use airtens_physics::sim::ErrorKind;
use bevy::prelude::*;

/// Something went wrong with an element; the rest goes on. Sent as a
/// message and logged.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct SimulationError {
    /// What kind of problem.
    pub kind: ErrorKind,
    /// The element (particle, rod, cable, foil, tether or kite) at fault;
    /// for a frozen structure, the particle found non-finite.
    pub entity: Entity,
    /// Simulated time, s.
    pub time: f64,
    /// What happened, naming the structure and element.
    pub message: String,
}

/// A structure went non-finite (or was given a non-finite state) and was
/// frozen where it was at the start of the tick; the rest simulates on.
/// Sent with the [`SimulationError`] that says the same, so that a game can
/// react to the structure (respawn the kite, show a crash) without reading
/// error kinds.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct StructureFrozen {
    /// The structure's root (a spawned kite's or blueprint's entity; the
    /// particle itself when it has no parent).
    pub structure: Entity,
    /// The particle found non-finite.
    pub particle: Entity,
    /// Given a non-finite state, or became non-finite in the step.
    pub kind: ErrorKind,
    /// Simulated time, s.
    pub time: f64,
    /// What happened, naming the structure and the particle.
    pub message: String,
}

/// A particle touched the ground during a fixed tick (one message per
/// particle per tick).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct GroundContact {
    /// The particle.
    pub entity: Entity,
    /// Deepest penetration this tick before it was resolved, m.
    pub depth: f64,
    /// Largest normal velocity change this tick, m/s.
    pub speed_change: f64,
}

/// A node of one rod touched another rod during a fixed tick (one message
/// per node and rod per tick).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct RodContact {
    /// The node.
    pub node: Entity,
    /// The rod it touched.
    pub rod: Entity,
    /// Deepest overlap this tick before it was resolved, m.
    pub depth: f64,
}
