//! The elements a [`crate::sim::Simulation`] holds, as the user gives them:
//! parameters and state that the user may change between steps, and what the
//! step writes back (forces, tensions, foil aerodynamics).
//!
//! What an element is attached to (a rod's nodes, a cable's ends, a foil's
//! corners, a tether's end) is fixed when it is added; to rewire one, remove
//! it and add it again.

use super::ids::Id;
use crate::Vector3;
use crate::forces::foil::{FoilAero, FoilModel};
use crate::forces::spring::SpringParams;
use crate::structure::motor::MotorLimits;
use crate::structure::rod::RodSpec;

/// A handle to a [`Particle`].
pub type ParticleId = Id<Particle>;
/// A handle to a [`Rod`].
pub type RodId = Id<Rod>;
/// A handle to a [`Cable`].
pub type CableId = Id<Cable>;
/// A handle to a [`Foil`].
pub type FoilId = Id<Foil>;
/// A handle to a [`Tether`].
pub type TetherId = Id<Tether>;
/// A handle to an [`Obstacle`].
pub type ObstacleId = Id<Obstacle>;

/// Where a cable end, a foil corner or a tether attaches: a particle, or a
/// point along a rod at a fraction of its rest length from node 0,
/// interpolated between the two nearest nodes (the same point at any N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    /// Exactly on this particle.
    Particle(ParticleId),
    /// Along this rod, `fraction` in `[0, 1]` of its length from node 0.
    OnRod {
        /// The rod.
        rod: RodId,
        /// Fraction of its length.
        fraction: f64,
    },
}

/// A point mass with its state (f64, SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct Particle {
    /// Mass, kg.
    pub mass: f64,
    /// Position, m.
    pub position: Vector3,
    /// Velocity, m/s.
    pub velocity: Vector3,
    /// A force applied in every substep, N.
    pub external_force: Vector3,
    /// Sphere radius for contacts, m.
    pub radius: f64,
    /// Held still: set by the simulation when its structure went
    /// non-finite, or by the user to pin it.
    pub frozen: bool,
    /// Total force of the last substep, N (written by the step).
    pub force: Vector3,
    /// How messages name it.
    pub label: String,
    /// The name of the structure it belongs to, for messages (`None`: the
    /// structure is named after its first particle).
    pub structure: Option<String>,
    /// Free for the user (the Bevy plugin keeps the entity here).
    pub user_data: u64,
}

impl Particle {
    /// A particle of `mass` at rest at `position`.
    pub fn new(mass: f64, position: Vector3) -> Self {
        Particle {
            mass,
            position,
            velocity: Vector3::zeros(),
            external_force: Vector3::zeros(),
            radius: 0.0,
            frozen: false,
            force: Vector3::zeros(),
            label: String::new(),
            structure: None,
            user_data: 0,
        }
    }

    /// With a contact radius.
    pub fn with_radius(mut self, radius: f64) -> Self {
        self.radius = radius;
        self
    }

    /// With a velocity.
    pub fn with_velocity(mut self, velocity: Vector3) -> Self {
        self.velocity = velocity;
        self
    }

    /// With a label for messages.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }
}

/// A bending rod over particles (node 0 first). Its per-node constants follow
/// from `spec`, read every step; the node masses are the particles' own.
#[derive(Clone, Debug, PartialEq)]
pub struct Rod {
    nodes: Vec<ParticleId>,
    /// The rod's parameters.
    pub spec: RodSpec,
    /// How messages name it.
    pub label: String,
    /// Free for the user.
    pub user_data: u64,
}

impl Rod {
    /// A rod over `nodes`.
    pub fn new(nodes: Vec<ParticleId>, spec: RodSpec) -> Self {
        Rod {
            nodes,
            spec,
            label: String::new(),
            user_data: 0,
        }
    }

    /// The node particles, node 0 first.
    pub fn nodes(&self) -> &[ParticleId] {
        &self.nodes
    }
}

/// A length motor on a cable: drives its rest length toward `target_length`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableMotor {
    /// Speed limit and end stops.
    pub limits: MotorLimits,
    /// Where the motor drives the rest length, m.
    pub target_length: f64,
}

/// A tension-only cable between two points.
#[derive(Clone, Debug, PartialEq)]
pub struct Cable {
    ends: [Point; 2],
    /// Rest length (moved by the motor), stiffness and damping.
    pub spring: SpringParams,
    /// A motor on its rest length.
    pub motor: Option<CableMotor>,
    /// Tension in the last substep, N (written by the step).
    pub tension: f64,
    /// Length in the last substep, m (written by the step).
    pub length: f64,
    /// How messages name it.
    pub label: String,
    /// Free for the user.
    pub user_data: u64,
}

impl Cable {
    /// A cable from `a` to `b`.
    pub fn new(a: Point, b: Point, spring: SpringParams) -> Self {
        Cable {
            ends: [a, b],
            spring,
            motor: None,
            tension: 0.0,
            length: 0.0,
            label: String::new(),
            user_data: 0,
        }
    }

    /// Its two ends.
    pub fn ends(&self) -> [Point; 2] {
        self.ends
    }
}

/// A flat triangular sail on three points.
#[derive(Clone, Debug, PartialEq)]
pub struct Foil {
    corners: [Point; 3],
    /// Masses for splitting the force onto the corners, kg (`None`: the
    /// corners' interpolated particle masses, which change with a rod's N).
    pub split_masses: Option<[f64; 3]>,
    /// Its lift and drag coefficients.
    pub model: FoilModel,
    /// Aerodynamics of the last substep (written by the step; `None` when
    /// edge-on or degenerate).
    pub aero: Option<FoilAero>,
    /// The wind it felt at its centroid in the last substep, m/s.
    pub wind: Vector3,
    /// How messages name it.
    pub label: String,
    /// Free for the user.
    pub user_data: u64,
}

impl Foil {
    /// A foil on three corners.
    pub fn new(corners: [Point; 3]) -> Self {
        Foil {
            corners,
            split_masses: None,
            model: FoilModel::Report,
            aero: None,
            wind: Vector3::zeros(),
            label: String::new(),
            user_data: 0,
        }
    }

    /// Its corners.
    pub fn corners(&self) -> [Point; 3] {
        self.corners
    }
}

/// A tension-only line from a fixed anchor to a point of a structure:
/// one straight segment, or a chain of segments through the points `via`
/// (usually free particles carrying the line's mass, which then sags, drags
/// and collides). The spring is the whole line's: each of the `n` segments
/// has a rest length `rest_length / n`, stiffness `n k` and damping `n c`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tether {
    end: Point,
    via: Vec<Point>,
    /// The anchor, m (may be moved between steps).
    pub anchor: Vector3,
    /// The anchor's velocity, m/s (an anchor a player carries): the
    /// tether's damping acts on its end's speed relative to the anchor.
    pub anchor_velocity: Vector3,
    /// Paid-out length (its rest length), stiffness and damping.
    pub spring: SpringParams,
    /// Reel speed, m/s (positive pays out), clamped to the reel's speed.
    pub reel_rate: f64,
    /// Reel speed limit and length limits.
    pub reel: MotorLimits,
    /// A winch the line pays out from (`None`: it reels at `reel_rate`):
    /// the drum turns under the line's tension against its motor's torque
    /// set point, and the paid-out length follows it (within the length
    /// limits; `reel_rate` is then unused). Its speed, force, power and
    /// energies are written by the step.
    pub winch: Option<crate::structure::winch::Winch>,
    /// The line's cross-flow drag (each segment in the wind at its middle).
    pub drag: crate::forces::line::LineDrag,
    /// Tension at the held end in the last substep, N (written by the
    /// step; the pull on the anchor is [`Tether::pull`]).
    pub tension: f64,
    /// Length along the line, anchor to end, in the last substep, m
    /// (written by the step).
    pub length: f64,
    /// The tether's pull on its anchor in the last substep, N (written by
    /// the step; zero when slack).
    pub pull: Vector3,
    /// How messages name it.
    pub label: String,
    /// Free for the user.
    pub user_data: u64,
}

impl Tether {
    /// A tether from `anchor` to `end`.
    pub fn new(anchor: Vector3, end: Point, spring: SpringParams, reel: MotorLimits) -> Self {
        Tether {
            end,
            via: Vec::new(),
            anchor,
            anchor_velocity: Vector3::zeros(),
            spring,
            reel_rate: 0.0,
            reel,
            winch: None,
            drag: crate::forces::line::LineDrag::NONE,
            tension: 0.0,
            length: 0.0,
            pull: Vector3::zeros(),
            label: String::new(),
            user_data: 0,
        }
    }

    /// The same line through the points `via`, from the anchor's side.
    pub fn through(mut self, via: Vec<Point>) -> Self {
        self.via = via;
        self
    }

    /// The point it holds.
    pub fn end(&self) -> Point {
        self.end
    }

    /// The points the line runs through between the anchor and its end.
    pub fn via(&self) -> &[Point] {
        &self.via
    }

    /// How many straight segments it has.
    pub fn segments(&self) -> usize {
        self.via.len() + 1
    }
}

/// Something in the world every structure collides with (see
/// [`crate::contact::obstacle`]): a shape, where it is and how it moves, and its
/// surface. Move it between advances with `Simulation::obstacle_mut`.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Its shape in its own frame.
    pub shape: crate::contact::obstacle::Shape,
    /// Where it is and how it moves.
    pub placement: crate::contact::obstacle::Placement,
    /// Restitution and friction of its surface.
    pub material: crate::contact::ground::GroundMaterial,
    /// How messages name it.
    pub label: String,
    /// Free for the user.
    pub user_data: u64,
}

impl Obstacle {
    /// `shape` placed at `placement`, with the ground's default surface.
    pub fn new(
        shape: crate::contact::obstacle::Shape,
        placement: crate::contact::obstacle::Placement,
    ) -> Self {
        Obstacle {
            shape,
            placement,
            material: crate::contact::ground::GroundMaterial::default(),
            label: String::new(),
            user_data: 0,
        }
    }
}
