//! Simulated time.

use bevy::prelude::*;

/// How far the simulation has run, and with what step.
#[derive(Resource, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Resource)]
pub struct SimulationClock {
    /// Simulated time, s.
    pub time: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// The physics step in use, s.
    pub dt: f64,
    /// Largest step the explicit integrator is estimated to tolerate, s
    /// (Gershgorin bound over the current structures); infinite with
    /// [`crate::Integrator::ImplicitRods`], whose matrices take the stiff
    /// parts in.
    pub stable_dt: f64,
    /// Islands the last tick was stepped in: 0 when it ran on the shared
    /// arrays, 2 or more when runs of structures were stepped in parallel.
    pub islands: usize,
    /// Fractional steps carried to the next tick when `time_scale` is not whole.
    pub(crate) pending_steps: f64,
    /// The (step, estimate) pair last warned about.
    pub(crate) warned_for: (f64, f64),
}
