//! The simulation's settings.

use airtens_physics::ground::GroundMaterial;
use bevy::math::DVec3;
use bevy::prelude::*;

/// How particles are advanced each step.
#[derive(Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Rods by the linearly implicit Euler step (their axial, bending and
    /// end-damper forces implicit, see [`airtens_physics::implicit`]), every
    /// other particle by symplectic Euler: the step is set by the flight,
    /// not by the rods' highest modes.
    #[default]
    ImplicitRods,
    /// The report's scheme: symplectic Euler for everything; the stable step
    /// falls as `1 / N^2` with the rods' resolution.
    SymplecticEuler,
}

/// Settings read every fixed tick.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct PhysicsSettings {
    /// Physics steps per fixed tick: `dt = tick / substeps`.
    pub substeps: u32,
    /// How the step advances particles.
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
    /// the same either way).
    pub parallel: bool,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        let g = GroundMaterial::default();
        PhysicsSettings {
            substeps: 16,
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
