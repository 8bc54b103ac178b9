//! Reflection of the core's parameter types that components and resources
//! hold (the core never depends on Bevy, so they are reflected from here).

use airtens_physics::contact::ground::GroundMaterial;
use airtens_physics::contact::obstacle::Shape;
use airtens_physics::forces::bending::{BendingLaw, TorsionScaling};
use airtens_physics::forces::foil::FoilModel;
use airtens_physics::sim::{FlightState, Integrator, KiteSample, Settings, StepLimit, StepRule};
use airtens_physics::structure::rod::RodSpec;
use airtens_physics::wind::{Shear, WindModel};
use bevy::reflect::reflect_remote;

/// Reflection of [`FlightState`].
#[reflect_remote(FlightState)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FlightStateReflect {
    /// Nothing touches the ground.
    #[default]
    Flying,
    /// Touching the ground since this simulated time, s.
    Touching {
        /// When the touch began, s.
        since: f64,
    },
    /// Touching an obstacle, off the ground, since this simulated time, s.
    Snagged {
        /// When the touch began, s.
        since: f64,
    },
    /// Held off the ground by an obstacle since the touch that began then, s.
    Caught {
        /// When the touch began, s.
        since: f64,
    },
    /// Crashed at this simulated time, s.
    Crashed {
        /// When it crashed, s.
        at: f64,
    },
    /// Every particle held still since this simulated time, s.
    Frozen {
        /// When it was first found frozen, s.
        at: f64,
    },
}

/// Reflection of [`TorsionScaling`].
#[reflect_remote(TorsionScaling)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TorsionScalingReflect {
    /// `k = K (N - 1)`.
    #[default]
    Uniform,
    /// `k = K (N - 2)`, the report's rule.
    Report,
}

/// Reflection of [`BendingLaw`].
#[reflect_remote(BendingLaw)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BendingLawReflect {
    /// The report's undamped torsion spring.
    ReportTorsion,
    /// The damped discrete-curvature law.
    Curvature {
        /// Rod bending damping, N m s / rad.
        damping: f64,
    },
}

/// Reflection of [`RodSpec`].
#[reflect_remote(RodSpec)]
#[derive(Clone, Debug, PartialEq)]
pub struct RodSpecReflect {
    /// Number of nodes `N >= 3`.
    pub nodes: usize,
    /// Total mass `M`, kg.
    pub mass: f64,
    /// Rest length `L`, m.
    pub length: f64,
    /// Axial stiffness `C`, N/m.
    pub stiffness: f64,
    /// Axial damping `D`, N s/m.
    pub damping: f64,
    /// Bending stiffness `K`, N m / rad.
    pub bending: f64,
    /// How the per-triple torsion stiffness follows from `K`.
    #[reflect(remote = TorsionScalingReflect)]
    pub torsion_scaling: TorsionScaling,
    /// The bending law.
    #[reflect(remote = BendingLawReflect)]
    pub bending_law: BendingLaw,
    /// The end-to-end damper, N s/m.
    pub end_damping: f64,
    /// Radius of the node spheres, m.
    pub node_radius: f64,
}

/// Reflection of [`WindModel`].
#[reflect_remote(WindModel)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WindModelReflect {
    /// No variation.
    Steady,
    /// The report's speed noise, redrawn every step.
    UniformSpeed {
        /// Lowest speed, m/s.
        min: f64,
        /// Highest speed, m/s.
        max: f64,
    },
    /// Correlated gusts in speed and direction.
    Gusts {
        /// Standard deviation of the speed, m/s.
        speed_sigma: f64,
        /// Standard deviation of the direction, rad.
        direction_sigma: f64,
        /// Correlation time, s.
        time_scale: f64,
    },
}

/// Reflection of [`Integrator`].
#[reflect_remote(Integrator)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IntegratorReflect {
    /// Rods implicit.
    #[default]
    ImplicitRods,
    /// The report's symplectic Euler.
    SymplecticEuler,
}

/// Reflection of [`GroundMaterial`].
#[reflect_remote(GroundMaterial)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundMaterialReflect {
    /// Fraction of the normal approach speed returned, in `[0, 1]`.
    pub restitution: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Approach speed below which an impact does not bounce, m/s.
    pub rest_speed: f64,
}

/// Reflection of [`Settings`] (gravity, a core vector, is not reflected).
#[reflect_remote(Settings)]
#[derive(Clone, Debug, PartialEq)]
pub struct SettingsReflect {
    /// The physics step (one substep), s.
    pub dt: f64,
    /// How the step advances particles.
    #[reflect(remote = IntegratorReflect)]
    pub integrator: Integrator,
    /// Gravity, m/s^2.
    #[reflect(ignore)]
    pub gravity: airtens_physics::Vector3,
    /// Air density, kg/m^3.
    pub air_density: f64,
    /// Whether the ground plane `y = 0` exists.
    pub ground: bool,
    /// Restitution, friction and rest speed of ground contacts.
    #[reflect(remote = GroundMaterialReflect)]
    pub ground_material: GroundMaterial,
    /// Whether rods collide with each other.
    pub rod_collisions: bool,
    /// Restitution of rod-rod contacts.
    pub rod_restitution: f64,
    /// Friction coefficient of rod-rod contacts.
    pub rod_friction: f64,
    /// Whether structures far apart may step in parallel.
    pub islands: bool,
}

/// Reflection of [`Shear`].
#[reflect_remote(Shear)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum ShearReflect {
    /// The same wind at every height.
    #[default]
    Uniform,
    /// The power law.
    PowerLaw {
        /// The exponent.
        exponent: f64,
        /// Height where the factor is 1, m.
        reference_height: f64,
    },
    /// The log law.
    LogLaw {
        /// Roughness length, m.
        roughness: f64,
        /// Height where the factor is 1, m.
        reference_height: f64,
    },
}

/// Reflection of [`FoilModel`].
#[reflect_remote(FoilModel)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FoilModelReflect {
    /// The report's coefficients.
    #[default]
    Report,
    /// A low-aspect-ratio flat plate that stalls.
    FlatPlate,
}

/// Reflection of [`StepRule`].
#[reflect_remote(StepRule)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRuleReflect {
    /// The fraction of the stable step the step stays within (implicit rods).
    pub fraction: f64,
    /// The same with the explicit integrator.
    pub explicit_fraction: f64,
    /// The longest step, s.
    pub accuracy_cap: f64,
    /// The longest step in the report's per-step noise, s.
    pub noise_cap: f64,
    /// The most steps per tick.
    pub max_substeps: u32,
}

/// Reflection of [`StepLimit`].
#[reflect_remote(StepLimit)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StepLimitReflect {
    /// One step per tick.
    #[default]
    Tick,
    /// The stable step.
    Stability,
    /// The accuracy cap.
    Accuracy,
    /// The cap of the report's per-step noise.
    ReportNoise,
    /// The most steps per tick.
    MostSubsteps,
    /// Given, not chosen.
    Given,
}

/// Reflection of [`KiteSample`] (its vectors, core vectors, and its margins
/// are not reflected: the plugin's sample gives the vectors in Bevy's types).
#[reflect_remote(KiteSample)]
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KiteSampleReflect {
    /// Simulated time, s.
    pub time: f64,
    /// Centre of mass, m.
    #[reflect(ignore)]
    pub centre_of_mass: airtens_physics::Vector3,
    /// Velocity of the centre of mass, m/s.
    #[reflect(ignore)]
    pub velocity: airtens_physics::Vector3,
    /// The apparent wind at the centre of mass, m/s.
    #[reflect(ignore)]
    pub apparent_wind: airtens_physics::Vector3,
    /// From the anchor to the tether's end, m.
    #[reflect(ignore)]
    pub tether: airtens_physics::Vector3,
    /// Tether tension, N.
    pub tether_tension: f64,
    /// Tether elevation, degrees.
    pub elevation: f64,
    /// Steering angle, degrees.
    pub steering_angle: f64,
    /// The report's oscillation measure, m.
    pub oscillation: f64,
    /// Steering input in force, in `[-1, 1]`.
    pub steering_input: f64,
    /// Depower input in force, in `[0, 1]`.
    pub depower_input: f64,
    /// Every cable's tension, N.
    pub cable_tensions: Vec<f64>,
    /// The kite's windward normal.
    #[reflect(ignore)]
    pub normal: airtens_physics::Vector3,
    /// Each member with a stated limit: its load against it.
    #[reflect(ignore)]
    pub margins: Vec<airtens_physics::sim::margins::Margin>,
    /// Flight state.
    #[reflect(remote = FlightStateReflect)]
    pub state: FlightState,
}

/// Reflection of [`Shape`] (a box's half extents and a half space's
/// normal, core vectors, are not reflected).
#[reflect_remote(Shape)]
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeReflect {
    /// Everything below the plane through the origin with this normal.
    HalfSpace {
        /// Outward normal.
        #[reflect(ignore)]
        normal: airtens_physics::Vector3,
    },
    /// A box centred on the origin.
    Cuboid {
        /// Half its size along each axis, m.
        #[reflect(ignore)]
        half_extents: airtens_physics::Vector3,
    },
    /// A ball centred on the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A capsule along Y.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the length of its axis, m.
        half_length: f64,
    },
    /// A cylinder along Y.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half its height, m.
        half_length: f64,
    },
    /// Terrain: heights on a grid.
    HeightField {
        /// Heights, row by row, m.
        heights: Vec<f64>,
        /// Samples along Z.
        rows: usize,
        /// Samples along X.
        columns: usize,
        /// Distance between samples, m.
        spacing: f64,
    },
}
