//! What a structure is made of and how it is described before it flies:
//!
//! - [`rod`]: a rod of N point masses from its six parameters, per-node constants;
//! - [`parabola`]: a rod's initial bowed shape (Newton on the parabola);
//! - [`material`]: rods as a builder buys them (a tube of a material);
//! - [`attachment`]: points that sit between two particles (positions along a rod);
//! - [`motor`]: a length actuator with a speed limit and end stops;
//! - [`winch`]: a torque-controlled drum the tether pays out from;
//! - [`blueprint`]: a named, validated description of a structure;
//! - [`presets`]: ready-made structures (the bench kite).

pub mod attachment;
pub mod blueprint;
pub mod material;
pub mod motor;
pub mod parabola;
pub mod presets;
pub mod rod;
pub mod winch;
