//! The step's solvers, private to the engine (the feature `internals` makes
//! them public for the kernels benchmark; they are not a stable API):
//!
//! - [`implicit`]: the linearly implicit Euler step of the rods (banded
//!   Cholesky with the cables coupled in);
//! - [`chain`]: the same for a tether's chain of segments (block-tridiagonal);
//! - [`integrator`]: the symplectic Euler step and its stability limit.

pub mod chain;
pub mod implicit;
pub mod integrator;
