//! What a kite touches:
//!
//! - [`ground`]: a sphere on the ground plane, with friction;
//! - [`collide`]: a rod node against another rod's segment (a capsule);
//! - [`obstacle`]: shapes in the world (half-space, box, sphere, capsule,
//!   cylinder, height field), their distances and contacts.

pub mod collide;
pub mod ground;
pub mod obstacle;
