//! A torque-controlled winch on a tether: the engine's
//! [`airtens_physics::structure::winch::Winch`] as a component.

use airtens_physics::structure::winch::{Winch, WinchMachine};
use bevy::prelude::*;

/// A winch on the [`crate::Tether`] entity it sits on: the line pays out as
/// the drum turns under its tension against the motor's torque (the
/// tether's length follows the drum, within its shortest and longest
/// lengths). Set `0.torque` (N m, positive holds the line back) and the
/// machine; the drum's speed, the force at it, the power and the energies
/// are the engine's, written back after every tick. Inserted, it starts from
/// the state it holds; removed, the tether goes back to its reel rate. A
/// machine that is not physical is taken off by the engine with an error
/// naming the field.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(opaque)]
#[reflect(Component, Debug, PartialEq, Clone)]
pub struct TetherWinch(pub Winch);

impl TetherWinch {
    /// A winch of `machine` at rest, with no torque set.
    pub fn new(machine: WinchMachine) -> Self {
        TetherWinch(Winch::new(machine))
    }

    /// Sets the motor's torque to hold the line at `force` N (the torque is
    /// the force times the drum's radius).
    pub fn hold_force(&mut self, force: f64) {
        self.0.torque = force * self.0.machine.radius;
    }
}
