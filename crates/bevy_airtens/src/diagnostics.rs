//! Errors the simulation reports instead of panicking or going NaN.

use bevy::prelude::*;

/// Something went wrong with a structure. Sent as a message and logged.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct SimulationError {
    /// The element (particle, rod, cable, foil or tether) at fault.
    pub entity: Entity,
    /// Simulated time, s.
    pub time: f64,
    /// What happened, naming the structure and element.
    pub message: String,
}
