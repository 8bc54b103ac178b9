//! The physics' timings in Bevy's `DiagnosticsStore` (opt-in: add
//! [`AirtensDiagnosticsPlugin`], or enable it in [`crate::AirtensPlugins`]).

use crate::plugin::AirtensSystems;
use crate::step::PhysicsTimings;
use bevy::diagnostic::{Diagnostic, DiagnosticPath, Diagnostics, RegisterDiagnostic};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// Wall time of the engine's step per fixed tick, ms.
pub const STEP_TIME: DiagnosticPath = DiagnosticPath::const_new("airtens/step_time");
/// Physics steps the fixed tick ran.
pub const SUBSTEPS: DiagnosticPath = DiagnosticPath::const_new("airtens/substeps");
/// The physics step, ms (chosen from the stable step unless given).
pub const STEP: DiagnosticPath = DiagnosticPath::const_new("airtens/step");
/// The engine's stable step estimate, ms.
pub const STABLE_STEP: DiagnosticPath = DiagnosticPath::const_new("airtens/stable_step");
/// Islands the tick was stepped in (0: the shared arrays).
pub const ISLANDS: DiagnosticPath = DiagnosticPath::const_new("airtens/islands");
/// Particles simulated.
pub const PARTICLES: DiagnosticPath = DiagnosticPath::const_new("airtens/particles");
/// Simulated seconds per wall second of the engine's step.
pub const REAL_TIME_FACTOR: DiagnosticPath = DiagnosticPath::const_new("airtens/real_time_factor");

/// Reports the step time, substeps, the step and the stable step, islands,
/// particles and real-time factor
/// of every fixed tick into Bevy's `DiagnosticsStore` (the simulation
/// measures them anyway, in [`crate::PhysicsTimings`]). The default runs in
/// `FixedUpdate`, like [`crate::AirtensPlugin`]'s default.
pub struct AirtensDiagnosticsPlugin {
    schedule: Interned<dyn ScheduleLabel>,
}

impl Default for AirtensDiagnosticsPlugin {
    fn default() -> Self {
        AirtensDiagnosticsPlugin::in_schedule(FixedUpdate)
    }
}

impl AirtensDiagnosticsPlugin {
    /// For a simulation that runs in `schedule`.
    pub fn in_schedule(schedule: impl ScheduleLabel) -> Self {
        AirtensDiagnosticsPlugin {
            schedule: schedule.intern(),
        }
    }
}

impl Plugin for AirtensDiagnosticsPlugin {
    fn build(&self, app: &mut App) {
        let schedule = self.schedule;
        app.register_diagnostic(Diagnostic::new(STEP_TIME).with_suffix("ms"))
            .register_diagnostic(Diagnostic::new(SUBSTEPS))
            .register_diagnostic(Diagnostic::new(STEP).with_suffix("ms"))
            .register_diagnostic(Diagnostic::new(STABLE_STEP).with_suffix("ms"))
            .register_diagnostic(Diagnostic::new(ISLANDS))
            .register_diagnostic(Diagnostic::new(PARTICLES))
            .register_diagnostic(Diagnostic::new(REAL_TIME_FACTOR).with_suffix("x"))
            .add_systems(schedule, measure.after(AirtensSystems::Step));
    }
}

fn measure(
    timings: Res<PhysicsTimings>,
    clock: Res<crate::SimulationClock>,
    mut diagnostics: Diagnostics,
) {
    let t = &*timings;
    diagnostics.add_measurement(&STEP_TIME, || t.step_seconds * 1e3);
    diagnostics.add_measurement(&SUBSTEPS, || t.substeps as f64);
    diagnostics.add_measurement(&STEP, || clock.dt * 1e3);
    if clock.stable_dt.is_finite() {
        diagnostics.add_measurement(&STABLE_STEP, || clock.stable_dt * 1e3);
    }
    diagnostics.add_measurement(&ISLANDS, || t.islands as f64);
    diagnostics.add_measurement(&PARTICLES, || t.particles as f64);
    if t.step_seconds > 0.0 && t.substeps > 0 {
        let simulated = t.substeps as f64 * clock.dt;
        diagnostics.add_measurement(&REAL_TIME_FACTOR, || simulated / t.step_seconds);
    }
}
