//! # airtens_lab
//!
//! The report's experiments as code: an [`airtens_harness::Flight`] runs one
//! kite headless through the Bevy plugin and records its telemetry; the
//! commands of the `airtens_lab` binary run sets of flights and write CSV
//! and plots.

#![warn(missing_docs)]

pub mod bench;
pub mod changes;
pub mod checked;
pub mod crowd;
pub mod eights;
pub mod envelope;
pub mod experiments;
pub mod foil_curves;
pub mod impact;
pub mod line;
pub mod parallel;
pub mod plot;
pub mod power;
pub mod pumping_cost;
pub mod smallest;
pub mod stats;
pub mod summary;
pub mod sweep;
pub mod track;
pub mod turbulence;
pub mod world;
