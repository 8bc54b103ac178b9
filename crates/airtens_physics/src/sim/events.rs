//! What one `advance` reports: contacts, errors (instead of a panic or a NaN),
//! crashes and warnings.

use super::elements::{CableId, FoilId, ParticleId, RodId, TetherId};
use super::kite::KiteId;
use crate::Vector3;

/// A particle touched the ground during an advance (one per particle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundContact {
    /// The particle.
    pub particle: ParticleId,
    /// Deepest penetration before it was resolved, m.
    pub depth: f64,
    /// Largest normal velocity change, m/s.
    pub speed_change: f64,
}

/// A node of one rod touched another rod during an advance (one per node and rod).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodContact {
    /// The node.
    pub node: ParticleId,
    /// The rod it touched.
    pub rod: RodId,
    /// Deepest overlap before it was resolved, m.
    pub depth: f64,
}

/// An element of a simulation, of any kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementId {
    /// A particle.
    Particle(ParticleId),
    /// A rod.
    Rod(RodId),
    /// A cable.
    Cable(CableId),
    /// A foil.
    Foil(FoilId),
    /// A tether.
    Tether(TetherId),
    /// A kite.
    Kite(KiteId),
    /// An obstacle.
    Obstacle(super::elements::ObstacleId),
    /// Nothing in particular: the world (its wind).
    World,
}

macro_rules! element_id_from {
    ($($id:ty => $variant:ident),*) => {$(
        impl From<$id> for ElementId {
            fn from(id: $id) -> Self {
                ElementId::$variant(id)
            }
        }
    )*};
}
element_id_from!(
    ParticleId => Particle,
    RodId => Rod,
    CableId => Cable,
    FoilId => Foil,
    TetherId => Tether,
    super::elements::ObstacleId => Obstacle
);

/// A particle (or a rod segment, through its nearer node) touched an
/// obstacle during an advance: the strongest contact of the advance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleContact {
    /// The particle.
    pub particle: ParticleId,
    /// The obstacle.
    pub obstacle: super::elements::ObstacleId,
    /// Where, m.
    pub point: crate::Vector3,
    /// The obstacle's outward normal there.
    pub normal: crate::Vector3,
    /// The normal impulse on the particle, N s.
    pub impulse: f64,
    /// The impulse over the step: the contact force's peak, N.
    pub peak_force: f64,
}

/// What kind of problem a [`SimulationError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// A structure's state became NaN or infinite during a step: it was put
    /// back to its state at the start of the advance and frozen.
    BecameNonFinite,
    /// A state handed in (position, velocity, force or mass) was NaN or
    /// infinite: its structure was frozen.
    GivenNonFinite,
    /// A rod cannot be simulated (too few nodes, nodes shared with another
    /// rod, parameters out of range).
    InvalidRod,
    /// An element names a particle, rod, anchor or part that does not exist
    /// or is not simulated.
    MissingReference,
    /// An element names the same point twice.
    RepeatedPoint,
    /// A value is out of its range (a fraction along a rod outside `[0, 1]`).
    OutOfRange,
    /// The wind (a field of your own) gave a NaN or infinite velocity at a
    /// foil: the foil's structure was frozen.
    NonFiniteWind,
    /// The wind cannot be used (bad shear or turbulence parameters, a
    /// turbulence grid too small for a structure): the wind is uniform until
    /// it is fixed.
    InvalidWind,
    /// A tether cannot be simulated: a point of its line is a rod's node,
    /// the line's end, or a point another line also runs through (a line's
    /// points are particles of their own).
    InvalidTether,
    /// An obstacle cannot be used (a size that is not positive and finite,
    /// a height field with a NaN or fewer than 2 x 2 samples): it is left
    /// out until it is fixed.
    InvalidObstacle,
}

/// Something went wrong with an element; the rest of the simulation goes on.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationError {
    /// What kind of problem.
    pub kind: ErrorKind,
    /// The element at fault (for a frozen structure, the particle found
    /// non-finite).
    pub element: ElementId,
    /// Simulated time, s.
    pub time: f64,
    /// What happened, naming the structure and element.
    pub message: String,
}

/// A kite crashed (reported once, in the advance it happened).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KiteCrash {
    /// The kite.
    pub kite: KiteId,
    /// Simulated time, s.
    pub time: f64,
    /// Its centre of mass then, m.
    pub position: Vector3,
    /// Whether it lay flipped (windward side up).
    pub flipped: bool,
}

/// Something worth a warning that did not stop anything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Warning {
    /// Structures stepped in parallel came within contact range of each
    /// other during an advance: contacts between them were not resolved in
    /// it (reported once per simulation).
    IslandsMet,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::IslandsMet => write!(
                f,
                "structures stepped in parallel came within contact range of each other during \
                 an advance; contacts between them were not resolved in it"
            ),
        }
    }
}

/// What the last [`crate::sim::Simulation::advance`] reported.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Events {
    /// Ground contacts, one per particle.
    pub ground_contacts: Vec<GroundContact>,
    /// Rod-rod contacts, one per node and rod.
    pub rod_contacts: Vec<RodContact>,
    /// Obstacle contacts, the strongest per particle and obstacle.
    pub obstacle_contacts: Vec<ObstacleContact>,
    /// Errors, in the order they happened.
    pub errors: Vec<SimulationError>,
    /// Kites that crashed.
    pub crashes: Vec<KiteCrash>,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

impl Events {
    /// Forgets everything (keeping the storage).
    pub fn clear(&mut self) {
        self.ground_contacts.clear();
        self.rod_contacts.clear();
        self.obstacle_contacts.clear();
        self.errors.clear();
        self.crashes.clear();
        self.warnings.clear();
    }

    /// Records an obstacle contact, keeping the strongest per particle and
    /// obstacle.
    pub(crate) fn obstacle(&mut self, contact: ObstacleContact) {
        match self
            .obstacle_contacts
            .iter_mut()
            .find(|c| c.particle == contact.particle && c.obstacle == contact.obstacle)
        {
            Some(c) if c.impulse < contact.impulse => *c = contact,
            Some(_) => {}
            None => self.obstacle_contacts.push(contact),
        }
    }

    /// Records a ground contact, keeping the deepest per particle.
    pub(crate) fn ground(&mut self, particle: ParticleId, hit: crate::contact::ground::GroundHit) {
        match self
            .ground_contacts
            .iter_mut()
            .find(|c| c.particle == particle)
        {
            Some(c) => {
                c.depth = c.depth.max(hit.depth);
                c.speed_change = c.speed_change.max(hit.normal_speed_change);
            }
            None => self.ground_contacts.push(GroundContact {
                particle,
                depth: hit.depth,
                speed_change: hit.normal_speed_change,
            }),
        }
    }

    /// Records a rod contact, keeping the deepest per node and rod.
    pub(crate) fn rod(&mut self, node: ParticleId, rod: RodId, depth: f64) {
        match self
            .rod_contacts
            .iter_mut()
            .find(|c| c.node == node && c.rod == rod)
        {
            Some(c) => c.depth = c.depth.max(depth),
            None => self.rod_contacts.push(RodContact { node, rod, depth }),
        }
    }
}
