//! The simulation's settings.

use crate::convert::to_core;
use airtens_physics::ground::GroundMaterial;
use airtens_physics::sim::{Integrator, Settings, StepRule};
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

/// Settings read every fixed tick.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct PhysicsSettings {
    /// How long the physics step is (chosen by default; see [`StepMode`]).
    pub step: StepMode,
    /// How the step advances particles.
    #[reflect(remote = crate::reflect_remote::IntegratorReflect)]
    pub integrator: Integrator,
    /// Gravity, m/s^2.
    pub gravity: DVec3,
    /// Air density, kg/m^3.
    pub air_density: f64,
    /// Simulated seconds per fixed-tick second (0.1 to 10 in the examples).
    /// The step stays the same; more or fewer steps run per tick.
    pub time_scale: f64,
    /// When true no steps run (but see `single_step`).
    pub paused: bool,
    /// Set to run one tick's worth of steps while paused; cleared when done.
    pub single_step: bool,
    /// Whether the ground plane `y = 0` exists.
    pub ground: bool,
    /// Restitution of the ground, in `[0, 1]`.
    pub ground_restitution: f64,
    /// Friction coefficient of the ground.
    pub ground_friction: f64,
    /// Approach speed below which ground impacts do not bounce, m/s.
    pub ground_rest_speed: f64,
    /// Whether rods collide with each other (node spheres against segments).
    pub rod_collisions: bool,
    /// Restitution of rod-rod contacts, in `[0, 1]`.
    pub rod_restitution: f64,
    /// Friction coefficient of rod-rod contacts.
    pub rod_friction: f64,
    /// Whether structures far apart may be stepped in parallel on Bevy's
    /// compute task pool (with the `parallel` feature; the trajectory is
    /// the same either way, bit for bit).
    pub parallel: bool,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        let g = GroundMaterial::default();
        PhysicsSettings {
            step: StepMode::default(),
            integrator: Integrator::default(),
            gravity: DVec3::new(0.0, -9.81, 0.0),
            air_density: 1.225,
            time_scale: 1.0,
            paused: false,
            single_step: false,
            ground: true,
            ground_restitution: g.restitution,
            ground_friction: g.friction,
            ground_rest_speed: g.rest_speed,
            rod_collisions: true,
            rod_restitution: 0.2,
            rod_friction: 0.3,
            parallel: true,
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

    /// The engine's settings for a step of `dt`.
    pub fn engine_settings(&self, dt: f64) -> Settings {
        Settings {
            dt,
            integrator: self.integrator,
            gravity: to_core(self.gravity),
            air_density: self.air_density,
            ground: self.ground,
            ground_material: GroundMaterial {
                restitution: self.ground_restitution,
                friction: self.ground_friction,
                rest_speed: self.ground_rest_speed,
            },
            rod_collisions: self.rod_collisions,
            rod_restitution: self.rod_restitution,
            rod_friction: self.rod_friction,
            islands: self.parallel,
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
