//! The simulation's working state: every particle's state in contiguous
//! arrays in a fixed order, and every element compiled to array indices.
//! Built from the components when the set of elements changes, refreshed
//! from them each tick, and written back after the tick.

use airtens_physics::Vec3;
use airtens_physics::attachment::AttachPoint;
use airtens_physics::foil::FoilAero;
use airtens_physics::implicit::RodSolver;
use airtens_physics::motor::MotorLimits;
use airtens_physics::rod::RodConstants;
use airtens_physics::spring::SpringParams;
use bevy::platform::collections::HashMap;
use bevy::prelude::*;

/// A rod compiled to a contiguous range of particles.
#[derive(Clone, Debug)]
pub(crate) struct RodRuntime {
    pub entity: Entity,
    pub first: usize,
    pub count: usize,
    pub constants: RodConstants,
    pub solver: RodSolver,
}

/// A cable compiled to attachment points.
#[derive(Clone, Debug)]
pub(crate) struct CableRuntime {
    pub entity: Entity,
    pub ends: [AttachPoint; 2],
    pub params: SpringParams,
    pub motor: Option<(MotorLimits, f64)>,
    pub tension: f64,
    pub length: f64,
}

/// A foil compiled to attachment points.
#[derive(Clone, Debug)]
pub(crate) struct FoilRuntime {
    pub entity: Entity,
    pub corners: [AttachPoint; 3],
    pub split_masses: Option<[f64; 3]>,
    pub aero: Option<FoilAero>,
}

/// A tether compiled to its anchor position and an attachment point.
#[derive(Clone, Debug)]
pub(crate) struct TetherRuntime {
    pub entity: Entity,
    pub anchor_entity: Entity,
    pub anchor: Vec3,
    pub end: AttachPoint,
    pub params: SpringParams,
    pub reel_rate: f64,
    pub limits: MotorLimits,
    pub tension: f64,
    pub length: f64,
}

/// The simulation's arrays. Custom force systems in [`crate::ForceSet`] may
/// read positions and velocities and add forces through its methods.
#[derive(Resource, Default, Debug)]
pub struct SimulationBuffers {
    pub(crate) entities: Vec<Entity>,
    pub(crate) index: HashMap<Entity, usize>,
    pub(crate) position: Vec<Vec3>,
    pub(crate) velocity: Vec<Vec3>,
    pub(crate) force: Vec<Vec3>,
    pub(crate) external: Vec<Vec3>,
    pub(crate) mass: Vec<f64>,
    pub(crate) inv_mass: Vec<f64>,
    pub(crate) radius: Vec<f64>,
    /// Structure (connected group) of each particle.
    pub(crate) group: Vec<usize>,
    /// First particle of each group (structures are contiguous), and the
    /// particle count at the end.
    pub(crate) group_start: Vec<usize>,
    /// Particles held still (frozen by the user or by an error).
    pub(crate) pinned: Vec<bool>,
    /// Human-readable name of each group, for error messages.
    pub(crate) group_names: Vec<String>,
    /// Groups frozen this tick because their state went non-finite.
    pub(crate) group_frozen: Vec<bool>,
    /// Positions at the start of the tick, restored into a group that goes non-finite.
    pub(crate) tick_start_position: Vec<Vec3>,
    pub(crate) rods: Vec<RodRuntime>,
    pub(crate) cables: Vec<CableRuntime>,
    pub(crate) foils: Vec<FoilRuntime>,
    pub(crate) tethers: Vec<TetherRuntime>,
    pub(crate) dt: f64,
    pub(crate) wind: Vec3,
    pub(crate) gravity: Vec3,
    pub(crate) air_density: f64,
    pub(crate) integrator: crate::settings::Integrator,
    /// Particles that are no rod's node (advanced explicitly by the implicit integrator).
    pub(crate) free: Vec<usize>,
    /// Per particle: the tether's and the foils' linearisation taken into
    /// the implicit step, refreshed when the rods' matrices are.
    pub(crate) coupling: Vec<airtens_physics::implicit::NodeCoupling>,
    /// Steps since the couplings were refreshed, and the step they were for.
    pub(crate) coupling_age: u32,
    pub(crate) coupling_dt: f64,
    /// The cables' implicit terms.
    pub(crate) cable_links: crate::cable_coupling::CableLinks,
    /// Scratch: this step's velocity change of every particle.
    pub(crate) dv: Vec<Vec3>,
    /// The rod each particle is a node of (`usize::MAX` for none).
    pub(crate) rod_of: Vec<usize>,
    /// Scratch: each rod's bounding box and largest node radius.
    pub(crate) rod_boxes: Vec<((Vec3, Vec3), f64)>,
    /// Scratch: rods sorted along the sweep axis, and the candidate pairs.
    pub(crate) rod_order: Vec<usize>,
    pub(crate) rod_pairs: Vec<(usize, usize)>,
}

impl SimulationBuffers {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// The array index of a particle entity.
    pub fn index_of(&self, entity: Entity) -> Option<usize> {
        self.index.get(&entity).copied()
    }

    /// Position of particle `i`, m.
    pub fn position(&self, i: usize) -> Vec3 {
        self.position[i]
    }

    /// Velocity of particle `i`, m/s.
    pub fn velocity(&self, i: usize) -> Vec3 {
        self.velocity[i]
    }

    /// Adds a force to particle `i` for this substep, N.
    pub fn add_force(&mut self, i: usize, force: Vec3) {
        self.force[i] += force;
    }

    /// The physics step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The wind sampled for this substep, m/s.
    pub fn wind(&self) -> Vec3 {
        self.wind
    }
}
