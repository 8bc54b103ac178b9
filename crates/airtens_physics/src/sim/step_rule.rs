//! How long a step to take: the fewest steps per tick (a game's fixed tick,
//! or any span a caller advances by at once) that keep the step at or under
//! a fraction of the engine's stable step ([`super::StableStep`]) and under
//! an accuracy cap.
//!
//! The two numbers were measured (`airtens_lab bench`, its step accuracy
//! and step tables):
//!
//! - [`STABLE_FRACTION`] is 1 with the implicit rods: their stable step is
//!   an estimate on the safe side (the foils' damping against the foils' own
//!   mass, not the whole kite's), and the largest steps measured to fly a
//!   minute healthily are 1.7 to 8 times it (the reference kite: estimate
//!   about 23 ms, flies at 60 ms; the bench kite: 2 to 5 ms, flies at 12
//!   ms). [`EXPLICIT_FRACTION`] is a half: the explicit scheme's bound is the
//!   classic one for its springs, sharp, and its largest stable steps were
//!   measured at 0.7 to 1.1 times it.
//! - [`ACCURACY_CAP`] is 40 ms: up to that step the reference kite's steady
//!   turn at N = 20 (its steering angle and tether tension after a minute of
//!   full input) stays within 0.1 degree and 0.5% of N = 40 with the explicit
//!   scheme at half its stability bound; at 50 ms the angle is 0.1 degree
//!   off.
//!
//! In the report's per-step noise the step is also kept at or under
//! [`REPORT_NOISE_MAX_STEP`]: that noise's effect depends on the step.

use super::settings::Integrator;
use crate::wind::REPORT_NOISE_MAX_STEP;

/// The fraction of the engine's stable step a chosen step stays within, with
/// the implicit rods.
pub const STABLE_FRACTION: f64 = 1.0;

/// The same with the explicit integrator.
pub const EXPLICIT_FRACTION: f64 = 0.5;

/// The longest step chosen, s (see the module's doc).
pub const ACCURACY_CAP: f64 = 0.04;

/// The most steps per tick chosen (a tick of 1024 steps already costs a
/// reference kite about 10 ms).
pub const MAX_SUBSTEPS: u32 = 1024;

/// A chosen step only gets longer again once the limit allows this much
/// more (so that an estimate that wavers about a boundary does not change
/// the step every tick: a new step refactorises the matrices).
pub const HYSTERESIS: f64 = 1.25;

/// The rule a step is chosen by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRule {
    /// The fraction of the stable step the step stays within (implicit rods).
    pub fraction: f64,
    /// The same with the explicit integrator.
    pub explicit_fraction: f64,
    /// The longest step, s.
    pub accuracy_cap: f64,
    /// The longest step in a wind whose effect depends on the step (the
    /// report's per-step noise), s.
    pub noise_cap: f64,
    /// The most steps per tick.
    pub max_substeps: u32,
}

impl Default for StepRule {
    fn default() -> Self {
        StepRule {
            fraction: STABLE_FRACTION,
            explicit_fraction: EXPLICIT_FRACTION,
            accuracy_cap: ACCURACY_CAP,
            noise_cap: REPORT_NOISE_MAX_STEP,
            max_substeps: MAX_SUBSTEPS,
        }
    }
}

/// What a step is chosen for: the engine's stable step, its integrator, and
/// whether the wind's effect depends on the step (the report's per-step
/// noise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepConditions {
    /// The stable step, s (see [`super::Simulation::stable_step`]).
    pub stable: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Whether the wind's effect depends on the step.
    pub per_step_noise: bool,
}

impl StepConditions {
    /// A simulation's: its stable step and integrator, and its wind's model.
    pub fn of(sim: &super::Simulation) -> StepConditions {
        StepConditions {
            stable: sim.stable_dt(),
            integrator: sim.settings().integrator,
            per_step_noise: sim.wind().spec.model.depends_on_step(),
        }
    }
}

/// What set a chosen step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StepLimit {
    /// One step per tick: the tick is within both limits.
    #[default]
    Tick,
    /// The stable step (times the rule's fraction).
    Stability,
    /// The accuracy cap.
    Accuracy,
    /// The cap of the report's per-step noise.
    ReportNoise,
    /// The most steps per tick (the limits asked for more).
    MostSubsteps,
    /// The step was given, not chosen.
    Given,
}

impl StepLimit {
    /// What set the step, in a few words ("one step per tick", "set by the
    /// stable step", ...).
    pub fn words(self) -> &'static str {
        match self {
            StepLimit::Tick => "one step per tick",
            StepLimit::Stability => "set by the stable step",
            StepLimit::Accuracy => "set by the accuracy cap",
            StepLimit::ReportNoise => "the report's per-step noise: at most 1 ms",
            StepLimit::MostSubsteps => "at the most steps per tick",
            StepLimit::Given => "given",
        }
    }
}

/// A chosen step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepChoice {
    /// Steps per tick.
    pub substeps: u32,
    /// The step, s (the tick over the steps).
    pub dt: f64,
    /// What set it.
    pub limit: StepLimit,
}

impl StepRule {
    /// The longest step the rule allows in `conditions`, s, and what sets it.
    pub fn longest(&self, conditions: &StepConditions) -> (f64, StepLimit) {
        let fraction = match conditions.integrator {
            Integrator::ImplicitRods => self.fraction,
            Integrator::SymplecticEuler => self.explicit_fraction,
        };
        let by_stability = fraction * conditions.stable;
        let (cap, why) = if conditions.per_step_noise && self.noise_cap < self.accuracy_cap {
            (self.noise_cap, StepLimit::ReportNoise)
        } else {
            (self.accuracy_cap, StepLimit::Accuracy)
        };
        if by_stability < cap {
            (by_stability, StepLimit::Stability)
        } else {
            (cap, why)
        }
    }

    /// The fewest steps per `tick` (s) within the rule in `conditions`;
    /// `previous`, the steps per tick chosen last, is kept while fewer would
    /// only just fit (see [`HYSTERESIS`]). A tick that is not positive and
    /// finite, or a stable step that is not positive, gives one step.
    pub fn choose(
        &self,
        tick: f64,
        conditions: &StepConditions,
        previous: Option<u32>,
    ) -> StepChoice {
        let most = self.max_substeps.max(1);
        let stable = conditions.stable;
        if !(tick > 0.0 && tick.is_finite()) || stable.is_nan() || stable <= 0.0 {
            return StepChoice {
                substeps: 1,
                dt: tick,
                limit: StepLimit::Tick,
            };
        }
        let (longest, why) = self.longest(conditions);
        let fewest = |room: f64| -> f64 { (tick / room * (1.0 - 1e-12)).ceil().max(1.0) };
        let needed = fewest(longest);
        let mut substeps = needed;
        if let Some(p) = previous.map(f64::from)
            && needed < p
            && fewest(longest / HYSTERESIS) >= p
        {
            substeps = p;
        }
        let (substeps, limit) = if substeps > f64::from(most) {
            (most, StepLimit::MostSubsteps)
        } else if substeps <= 1.0 {
            (1, StepLimit::Tick)
        } else {
            (substeps as u32, why)
        };
        StepChoice {
            substeps,
            dt: tick / f64::from(substeps),
            limit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TICK: f64 = 1.0 / 64.0;

    /// The implicit rods at a stable step of `stable`, s.
    fn at(stable: f64) -> StepConditions {
        StepConditions {
            stable,
            integrator: Integrator::ImplicitRods,
            per_step_noise: false,
        }
    }

    /// The same in the report's noise.
    fn noisy(stable: f64) -> StepConditions {
        StepConditions {
            per_step_noise: true,
            ..at(stable)
        }
    }

    #[test]
    fn a_tick_within_both_limits_is_one_step() {
        let c = StepRule::default().choose(TICK, &at(0.023), None);
        assert_eq!((c.substeps, c.limit), (1, StepLimit::Tick));
        assert_eq!(c.dt, TICK);
        // Nothing limits: still one step, and a tick far longer than the cap
        // is cut by it (100 ms into three steps of 33 ms).
        assert_eq!(
            StepRule::default()
                .choose(TICK, &at(f64::INFINITY), None)
                .substeps,
            1
        );
        let c = StepRule::default().choose(0.1, &at(f64::INFINITY), None);
        assert_eq!((c.substeps, c.limit), (3, StepLimit::Accuracy));
    }

    #[test]
    fn the_stable_step_sets_the_fewest_steps_that_fit() {
        // 15.6 ms over a 5 ms stable step: four steps of 3.9 ms, not three.
        let c = StepRule::default().choose(TICK, &at(0.005), None);
        assert_eq!((c.substeps, c.limit), (4, StepLimit::Stability));
        assert!(c.dt <= 0.005);
        // Exactly a whole number of steps fits without rounding up.
        assert_eq!(
            StepRule::default().choose(0.02, &at(0.005), None).substeps,
            4
        );
        // A fraction of the stable step.
        let half = StepRule {
            fraction: 0.5,
            ..StepRule::default()
        };
        assert_eq!(half.choose(TICK, &at(0.005), None).substeps, 7);
    }

    #[test]
    fn fewer_steps_wait_until_they_fit_with_room() {
        let rule = StepRule::default();
        // Two steps at a 10 ms stable step; at 16 ms one would just fit, but
        // not with a quarter to spare: two are kept.
        assert_eq!(rule.choose(TICK, &at(0.010), None).substeps, 2);
        assert_eq!(rule.choose(TICK, &at(0.016), Some(2)).substeps, 2);
        assert_eq!(rule.choose(TICK, &at(0.016), None).substeps, 1);
        assert_eq!(rule.choose(TICK, &at(0.020), Some(2)).substeps, 1);
        // More steps are taken at once.
        assert_eq!(rule.choose(TICK, &at(0.005), Some(1)).substeps, 4);
    }

    #[test]
    fn the_explicit_scheme_keeps_half_its_bound() {
        let explicit = StepConditions {
            integrator: Integrator::SymplecticEuler,
            ..at(1e-4)
        };
        let c = StepRule::default().choose(TICK, &explicit, None);
        assert_eq!((c.substeps, c.limit), (313, StepLimit::Stability));
        assert!(c.dt <= 0.5e-4);
    }

    #[test]
    fn the_reports_noise_keeps_its_millisecond() {
        let c = StepRule::default().choose(TICK, &noisy(0.023), None);
        assert_eq!((c.substeps, c.limit), (16, StepLimit::ReportNoise));
        // A stable step shorter still sets it.
        let c = StepRule::default().choose(TICK, &noisy(5e-4), None);
        assert_eq!((c.substeps, c.limit), (32, StepLimit::Stability));
    }

    #[test]
    fn the_steps_per_tick_are_capped_and_bad_inputs_give_one() {
        let c = StepRule::default().choose(TICK, &at(1e-9), None);
        assert_eq!(
            (c.substeps, c.limit),
            (MAX_SUBSTEPS, StepLimit::MostSubsteps)
        );
        for (tick, stable) in [(0.0, 0.01), (f64::NAN, 0.01), (TICK, f64::NAN), (TICK, 0.0)] {
            assert_eq!(
                StepRule::default().choose(tick, &at(stable), None).substeps,
                1
            );
        }
    }
}
