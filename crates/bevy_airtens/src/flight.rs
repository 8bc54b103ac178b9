//! Whether a kite is flying, touching the ground, or has crashed.
//!
//! A kite that touches the ground (any of its particles in contact) and
//! either lies flipped (its windward normal pointing up) or stays on the
//! ground for [`CRASH_HOLD`] seconds has crashed: its flight is over (the
//! report's Figure 3 ends such flights). A touch that it flies away from is
//! only a touch.

use bevy::math::DVec3;
use bevy::prelude::*;

/// Seconds on the ground after which a kite that is not flipped counts as crashed.
pub const CRASH_HOLD: f64 = 1.0;

/// The flight state of a kite.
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
    /// Crashed at this simulated time, s (final until the kite is respawned).
    Crashed {
        /// When it crashed, s.
        at: f64,
    },
}

impl FlightState {
    /// Whether the kite has crashed.
    pub fn crashed(&self) -> bool {
        matches!(self, FlightState::Crashed { .. })
    }

    /// The next state after a tick at `time` with the kite touching the
    /// ground or not, and its windward normal `normal`.
    pub fn next(self, time: f64, touching: bool, normal: DVec3) -> FlightState {
        match self {
            FlightState::Crashed { .. } => self,
            _ if !touching => FlightState::Flying,
            FlightState::Flying if normal.y > 0.0 => FlightState::Crashed { at: time },
            FlightState::Flying => FlightState::Touching { since: time },
            FlightState::Touching { since } if normal.y > 0.0 || time - since >= CRASH_HOLD => {
                FlightState::Crashed { at: time }
            }
            touching @ FlightState::Touching { .. } => touching,
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_touch_is_not_a_crash_but_flipped_or_staying_down_is() {
        let down = DVec3::new(-0.2, -1.0, 0.0);
        let up = DVec3::new(0.0, 1.0, 0.0);
        let s = FlightState::Flying.next(1.0, true, down);
        assert_eq!(s, FlightState::Touching { since: 1.0 });
        assert_eq!(s.next(1.5, false, down), FlightState::Flying);
        assert_eq!(s.next(1.5, true, down), s);
        assert_eq!(
            s.next(1.0 + CRASH_HOLD, true, down),
            FlightState::Crashed {
                at: 1.0 + CRASH_HOLD
            }
        );
        assert_eq!(s.next(1.2, true, up), FlightState::Crashed { at: 1.2 });
        let crashed = FlightState::Flying.next(3.0, true, up);
        assert!(crashed.crashed());
        assert_eq!(crashed.next(9.0, false, down), crashed);
    }
}
