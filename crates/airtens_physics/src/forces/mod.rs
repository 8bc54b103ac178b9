//! The force laws, each a plain function of positions and velocities with a
//! test against a value worked out by hand or by an independent method:
//!
//! - [`spring`]: linear spring-dampers and tension-only cables (report eq. A1);
//! - [`bending`]: the report's torsion spring and a damped discrete-curvature law;
//! - [`rod_forces`]: a rod's own forces on its nodes (segments, bending, end-to-end damper);
//! - [`foil`]: flat triangular foil aerodynamics, the centre of pressure and the
//!   split of the force onto the three anchors;
//! - [`line`](mod@line): a tether segment's cross-flow drag.

pub mod bending;
pub mod foil;
pub mod line;
pub mod rod_forces;
pub mod spring;
