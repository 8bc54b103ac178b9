//! # airtens
//!
//! A simulator of tensegrity kites, shipped as a Bevy plugin: bending rods,
//! tension cables, triangular foils, a tether and stochastic wind, after
//! *Design, Control, and Simulation of Tensegrity Based Kites*.
//!
//! This facade re-exports the engine ([`physics`]: force laws, designs and
//! `physics::sim::Simulation`, which runs the whole step, no Bevy) and the
//! plugin ([`plugin`]: the sync layer that maps entities to the engine's
//! handles, copies components in and state out, and schedules). Most apps
//! only need the [`prelude`]:
//!
//! ```
//! use airtens::prelude::*;
//! use bevy::prelude::*;
//!
//! App::new()
//!     .add_plugins((MinimalPlugins, AirtensPlugins.build().disable::<KiteAssetPlugin>()))
//!     .update();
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

/// The book's chapters with Rust snippets, compiled as doc tests (the
/// book is `docs/book`; `tests/book.rs` checks its links).
#[cfg(doctest)]
pub mod book {
    /// Your game.
    #[doc = include_str!("../docs/book/src/your-game.md")]
    pub struct YourGame;
    /// The game's world.
    #[doc = include_str!("../docs/book/src/world.md")]
    pub struct World;
    /// Controllers.
    #[doc = include_str!("../docs/book/src/control.md")]
    pub struct Control;
    /// Forces of your own.
    #[doc = include_str!("../docs/book/src/forces.md")]
    pub struct Forces;
    /// The engine without Bevy.
    #[doc = include_str!("../docs/book/src/engine.md")]
    pub struct Engine;
}
