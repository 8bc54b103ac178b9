//! # airtens
//!
//! A simulator of tensegrity kites, shipped as a Bevy plugin: bending rods,
//! tension cables, triangular foils, a tether and stochastic wind, after
//! *Design, Control, and Simulation of Tensegrity Based Kites*.
//!
//! This facade re-exports the physics core ([`physics`], no Bevy) and the
//! plugin ([`plugin`]). Most apps only need the [`prelude`]:
//!
//! ```
//! use airtens::prelude::*;
//! use bevy::prelude::*;
//!
//! App::new().add_plugins((MinimalPlugins, AirtensPlugin::default())).update();
//! ```

#![warn(missing_docs)]

pub use airtens_physics as physics;
pub use bevy_airtens as plugin;

/// The plugin, its components and resources, and the blueprint builder.
pub mod prelude {
    pub use bevy_airtens::prelude::*;
}

/// The README's code blocks, compiled as doc tests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
