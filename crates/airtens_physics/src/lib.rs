//! # airtens_physics
//!
//! The Bevy-free physics core of airtens, a simulator of tensegrity kites.
//! Everything here is a plain function over plain data, in SI units and
//! `f64`, with Y up and the ground at `y = 0`. The crate in rooms:
//!
//! - [`forces`]: the force laws (springs and cables, bending, a rod's own
//!   forces, foil aerodynamics, line drag);
//! - [`structure`]: rods, their bowed shape and materials, attachment points,
//!   motors, blueprints (named, validated structures) and presets;
//! - [`contact`]: ground, rod-rod and obstacle contacts;
//! - [`control`]: a PID, the steering-angle hold and figure-eight guidance;
//! - [`design`]: kite designs as data (RON files), checked, placed and scaled;
//! - [`wind`]: steady and stochastic wind, shear, IEC turbulence, gusts, a
//!   field of your own;
//! - [`analysis`]: trim (the steady flight state, by a nonlinear solve) and
//!   linear stability (eigenvalues and named mode shapes) of a simulation;
//! - [`telemetry`]: the report's flight measures (elevation, steering angle,
//!   oscillation) and a CSV writer;
//! - [`sim`]: the engine. A [`sim::Simulation`] owns the elements (by handle),
//!   the wind and the settings and runs the whole step, islands included, with
//!   no Bevy: the Bevy plugin (`bevy_airtens`) only maps entities to its
//!   handles and copies components in and out. Its solvers (implicit rods,
//!   the tether chain, the explicit kernel) are private to it.

#![warn(missing_docs)]

pub mod analysis;
pub mod contact;
pub mod control;
pub mod design;
pub mod forces;
pub mod sim;
pub mod structure;
pub mod telemetry;
pub mod wind;

/// A 3-D vector in metres, metres per second or newtons.
pub type Vector3 = nalgebra::Vector3<f64>;

/// The crate's README, whose snippet is compiled as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
