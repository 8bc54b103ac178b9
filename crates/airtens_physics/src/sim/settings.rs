//! What a simulation's step does: its length, the integrator, the air and
//! the ground, contacts, and whether structures far apart may step in
//! parallel.

use crate::Vector3;
use crate::contact::ground::GroundMaterial;

/// How particles are advanced each step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Rods by the linearly implicit Euler step (their axial, bending and
    /// end-damper forces, the taut cables and tethers and the foils' damping
    /// in its matrices, the `sim::solvers::implicit` module); every other force explicit.
    /// The step is set by the flight, not by the rods' highest modes.
    #[default]
    ImplicitRods,
    /// The report's scheme: symplectic Euler for everything; the stable step
    /// falls as `1 / N^2` with the rods' resolution.
    SymplecticEuler,
}

/// The settings read at every [`crate::sim::Simulation::advance`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The physics step (one substep), s.
    pub dt: f64,
    /// How the step advances particles.
    pub integrator: Integrator,
    /// Gravity, m/s^2.
    pub gravity: Vector3,
    /// Air density, kg/m^3.
    pub air_density: f64,
    /// Whether the ground plane `y = 0` exists.
    pub ground: bool,
    /// Restitution, friction and rest speed of ground contacts (the rest
    /// speed also applies to rod contacts).
    pub ground_material: GroundMaterial,
    /// Whether rods collide with each other (node spheres against segments).
    pub rod_collisions: bool,
    /// Restitution of rod-rod contacts, in `[0, 1]`.
    pub rod_restitution: f64,
    /// Friction coefficient of rod-rod contacts.
    pub rod_friction: f64,
    /// Whether structures far apart may step in parallel (islands) when the
    /// pool given to `advance` has more than one thread. The trajectory is
    /// the same either way, bit for bit.
    pub islands: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            dt: 1e-3,
            integrator: Integrator::default(),
            gravity: Vector3::new(0.0, -9.81, 0.0),
            air_density: 1.225,
            ground: true,
            ground_material: GroundMaterial::default(),
            rod_collisions: true,
            rod_restitution: 0.2,
            rod_friction: 0.3,
            islands: true,
        }
    }
}

impl Settings {
    /// The material of rod-rod contacts.
    pub fn rod_material(&self) -> GroundMaterial {
        GroundMaterial {
            restitution: self.rod_restitution,
            friction: self.rod_friction,
            rest_speed: self.ground_material.rest_speed,
        }
    }
}
