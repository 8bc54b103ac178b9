//! The simulation's settings.

use crate::convert::to_core;
use airtens_physics::sim::{Settings, StepRule};
use bevy::math::DVec3;
use bevy::prelude::*;

/// How long the physics step is, set every fixed tick.
#[derive(Reflect, Clone, Copy, Debug, PartialEq)]
pub enum StepMode {
    /// Chosen by the rule (the default): the fewest steps per tick that keep
    /// the step within the rule's fraction of the engine's stable step
    /// (`Simulation::stable_step`, taken again every quarter second of
    /// simulated time, and for a spawned structure after its first tick) and under its accuracy cap
    /// (1 ms in the report's per-step noise). For the reference kite at
    /// Bevy's 64 Hz that is one step per tick. The choice and what set it
    /// are in [`crate::SimulationClock`].
    Auto(#[reflect(remote = crate::reflect_remote::StepRuleReflect)] StepRule),
    /// This many steps per tick: `dt = tick / substeps`.
    Substeps(u32),
    /// Steps of this length, s: as many per tick as fit, the remainder
    /// carried to the next tick.
    Fixed(f64),
}

impl Default for StepMode {
    fn default() -> Self {
        StepMode::Auto(StepRule::default())
    }
}

/// Settings read every fixed tick: how long the step is, the clock's
/// controls, and the engine's own [`Settings`], which this resource wraps
/// and derefs to (`settings.integrator`, `settings.gravity`,
/// `settings.ground_material`, `settings.islands`, ...).
#[derive(Resource, Reflect, Clone, Debug, PartialEq, Deref, DerefMut)]
#[reflect(Resource)]
pub struct PhysicsSettings {
    /// How long the physics step is (chosen by default; see [`StepMode`]).
    pub step: StepMode,
    /// Simulated seconds per fixed-tick second (0.1 to 10 in the examples).
    /// The step stays the same; more or fewer steps run per tick.
    pub time_scale: f64,
    /// When true no steps run (but see `single_step`).
    pub paused: bool,
    /// Set to run one tick's worth of steps while paused; cleared when done.
    pub single_step: bool,
    /// The engine's settings: the integrator, gravity (m/s^2), air density
    /// (kg/m^3), whether the ground `y = 0` exists and its material, rod
    /// contacts and their material, and whether structures far apart may
    /// step in parallel on Bevy's task pools (`islands`, with the
    /// `parallel` feature; the trajectory is the same either way, bit for
    /// bit). Its `dt` is set every tick from `step`.
    #[deref]
    #[reflect(remote = crate::reflect_remote::SettingsReflect)]
    pub engine: Settings,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            step: StepMode::default(),
            time_scale: 1.0,
            paused: false,
            single_step: false,
            engine: Settings::default(),
        }
    }
}

impl PhysicsSettings {
    /// These settings with `substeps` steps per fixed tick.
    pub fn with_substeps(self, substeps: u32) -> Self {
        PhysicsSettings {
            step: StepMode::Substeps(substeps),
            ..self
        }
    }

    /// Sets gravity (`Vec3` or `DVec3`), m/s^2.
    pub fn set_gravity(&mut self, gravity: impl Into<DVec3>) {
        self.engine.gravity = to_core(gravity.into());
    }

    /// The engine's settings for a step of `dt`.
    pub fn engine_settings(&self, dt: f64) -> Settings {
        Settings {
            dt,
            ..self.engine.clone()
        }
    }
}

/// The slowest and fastest simulation speed the controls reach.
pub const SPEED_RANGE: (f64, f64) = (0.1, 10.0);

/// The speed after one halving (`faster == false`) or doubling, kept in
/// [`SPEED_RANGE`].
pub fn next_speed(speed: f64, faster: bool) -> f64 {
    let next = if faster { speed * 2.0 } else { speed / 2.0 };
    next.clamp(SPEED_RANGE.0, SPEED_RANGE.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_halves_and_doubles_within_range() {
        assert_eq!(next_speed(1.0, true), 2.0);
        assert_eq!(next_speed(1.0, false), 0.5);
        assert_eq!(next_speed(8.0, true), 10.0);
        assert_eq!(next_speed(0.125, false), 0.1);
    }
}
