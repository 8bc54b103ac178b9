//! Simulated time, and the step it is taken in.

use airtens_physics::sim::{FoilId, StepLimit};
use bevy::prelude::*;

/// How far the simulation has run, with what step, and why that step.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct SimulationClock {
    /// Simulated time, s.
    pub time: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// The physics step in use, s.
    pub dt: f64,
    /// Steps per fixed tick at a time scale of 1 (fractional for a
    /// [`crate::StepMode::Fixed`] step that does not divide the tick).
    pub steps_per_tick: f64,
    /// What set the step: the tick, the stable step, the accuracy cap, the
    /// report's noise, the most substeps, or `Given` (a fixed step or
    /// substep count).
    #[reflect(remote = crate::reflect_remote::StepLimitReflect)]
    pub step_limit: StepLimit,
    /// The engine's estimate of its longest stable step, s (see
    /// `Simulation::stable_step`; infinite while nothing limits it).
    pub stable_dt: f64,
    /// The foil whose aerodynamic damping sets the stable step, if a foil
    /// does (with the explicit integrator the rods and cables may instead).
    pub stable_foil: Option<Entity>,
    /// Islands the last tick was stepped in: 0 when it ran on the shared
    /// arrays, 2 or more when runs of structures were stepped in parallel.
    pub islands: usize,
    /// Fractional steps carried to the next tick when `time_scale` is not whole.
    pub(crate) pending_steps: f64,
    /// The (step, estimate) pair last warned about.
    pub(crate) warned_for: (f64, f64),
    /// The steps per tick the rule chose last (kept while fewer only just fit).
    pub(crate) chosen: Option<u32>,
    /// The foil handle `stable_foil` was looked up for.
    #[reflect(ignore)]
    pub(crate) stable_foil_id: Option<FoilId>,
}

impl Default for SimulationClock {
    fn default() -> Self {
        SimulationClock {
            time: 0.0,
            steps: 0,
            dt: 0.0,
            steps_per_tick: 0.0,
            step_limit: StepLimit::default(),
            stable_dt: f64::INFINITY,
            stable_foil: None,
            islands: 0,
            pending_steps: 0.0,
            warned_for: (0.0, 0.0),
            chosen: None,
            stable_foil_id: None,
        }
    }
}

impl SimulationClock {
    /// The step in words, for panels and logs: "15.62 ms, 1 per tick (one
    /// step per tick; stable step 22.7 ms)".
    pub fn step_words(&self) -> String {
        let per_tick = if self.steps_per_tick.fract() == 0.0 {
            format!("{:.0}", self.steps_per_tick)
        } else {
            format!("{:.2}", self.steps_per_tick)
        };
        let stable = if self.stable_dt.is_finite() {
            format!("; stable step {:.1} ms", self.stable_dt * 1e3)
        } else {
            "; no stable-step limit yet".to_owned()
        };
        format!(
            "{:.2} ms, {per_tick} per tick ({}{stable})",
            self.dt * 1e3,
            self.step_limit.words()
        )
    }
}
