//! # airtens_physics
//!
//! The Bevy-free physics core of airtens, a simulator of tensegrity kites.
//! Everything here is a plain function over plain data, in SI units and
//! `f64`, with Y up and the ground at `y = 0`:
//!
//! - [`spring`]: linear spring-dampers and tension-only cables;
//! - [`bending`]: the report's torsion spring and a damped discrete-curvature law;
//! - [`rod`]: a rod of N point masses from its six parameters, per-node constants;
//! - [`parabola`]: the initial bowed shape of a rod (Newton on the parabola);
//! - [`foil`]: flat triangular foil aerodynamics, centre of pressure and the split
//!   of the force onto the three anchors;
//! - [`attachment`]: points that sit between two particles (positions along a rod);
//! - [`wind`]: steady and stochastic wind from a seeded, portable generator;
//! - [`ground`]: contact of a sphere with the ground plane, with friction;
//! - [`collide`]: contact of a rod node with another rod's segment (capsule);
//! - [`obstacle`]: shapes kites can touch (half-space, box, sphere, capsule,
//!   cylinder, height field), their distances and contacts;
//! - [`integrator`]: the symplectic Euler kernel and its stability limit;
//! - [`line`]: a tether segment's cross-flow drag;
//! - [`motor`]: a length actuator with a speed limit and end stops;
//! - [`blueprint`]: a named, validated description of a structure;
//! - [`design`]: kite designs as data (RON files), checked, placed and scaled;
//! - [`telemetry`]: the report's flight measures (elevation, steering angle,
//!   oscillation) and a CSV writer;
//! - [`presets`]: ready-made structures (the bench kite).
//!
//! - [`analysis`]: trim (the steady flight state, by a nonlinear solve) and
//!   linear stability (eigenvalues and named mode shapes) of a simulation;
//! - [`sim`]: the engine. A [`sim::Simulation`] owns the elements (by handle),
//!   the wind and the settings and runs the whole step, islands included, with
//!   no Bevy: the Bevy plugin (`bevy_airtens`) only maps entities to its
//!   handles and copies components in and out.

#![warn(missing_docs)]

pub mod analysis;
pub mod attachment;
pub mod bending;
pub mod blueprint;
pub mod chain;
pub mod collide;
pub mod control;
pub mod design;
pub mod foil;
pub mod ground;
pub mod guidance;
pub mod implicit;
pub mod integrator;
pub mod line;
pub mod material;
pub mod motor;
pub mod obstacle;
pub mod parabola;
pub mod presets;
pub mod rod;
pub mod rod_forces;
pub mod sim;
pub mod spring;
pub mod telemetry;
pub mod wind;

/// A 3-D vector in metres, metres per second or newtons.
pub type Vector3 = nalgebra::Vector3<f64>;
