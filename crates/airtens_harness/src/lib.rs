//! # airtens_harness
//!
//! What the tests, the lab and the headless example share: headless apps
//! (`MinimalPlugins` and the simulation, one fixed tick per update), a
//! recorded kite flight, and the benchmark's workloads built both as apps
//! and as bare engines. No renderer, no command line.

#![warn(missing_docs)]

mod app;
mod flight;
mod workload;

pub use app::{headless_app, run, single_threaded_schedules, state_bits, state_hash, stepped_app};
pub use flight::{
    DEFAULT_TICK, Flight, FlightRecord, GIVEN_SUBSTEPS, Steady, SteeringProgram, StepsTaken,
    healthy, steady_turn, turn,
};
pub use workload::{
    SUBSTEPS, Workload, bench_app, bench_engine, many_kites_app, spawn_steering_right,
};
