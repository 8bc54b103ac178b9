//! A pumping cycle for airborne wind energy, without Bevy (the plugin runs
//! it as the `PumpingPilot` component): the kite reels out in figure-eights
//! while the winch holds the line at a force, is depowered and parks high
//! in the window, is reeled in, is powered up again, and repeats. In the
//! manner of KiteControllers.jl's state machine, with fewer states (no
//! parking before the first cycle, no separate reel-in steering law).
//!
//! The phases and what switches them:
//!
//! | phase | steering | depower | winch force set point | ends when |
//! |---|---|---|---|---|
//! | [`PumpingPhase::ReelOut`] | the figure-eight guidance (by course) | 0 | `reel_out_force`, at most the line's | the line is `long` and the kite climbs (its course within 90 degrees of up), or the line is `long` + 10% |
//! | [`PumpingPhase::ToReelIn`] | for the park ([`ParkSteering`]) | 1 | between `reel_in_force` and `reel_out_force`, the line's if it is between | the elevation reaches `park_elevation`, or `transition_in_limit` s passed |
//! | [`PumpingPhase::ReelIn`] | for the park | 1 | `reel_in_force`, the line's up to `reel_out_force` | the line is `short` |
//! | [`PumpingPhase::ToReelOut`] | the figure-eight guidance, joined afresh | 0 | between `reel_in_force` and `reel_out_force`, the line's if it is between | `transition_out` s passed |
//!
//! The winch is torque controlled: its motor's torque is the set point
//! times the drum's radius, so the drum pays the line out while the line
//! pulls harder than the set point and reels it in while it pulls less; the
//! reel speed settles where the tension meets the set point. Powered, the
//! set point is never above the line's force (its last measure), so the
//! drum does not reel in a kite that pulls less than `reel_out_force`; it
//! holds it (friction stalls it). Depowered, it is never below the line's
//! force up to `reel_out_force`, so the drum does not pay out a kite that
//! still pulls harder than `reel_in_force`, unless it pulls harder than
//! `reel_out_force`: that is the line's force limit in every phase (a kite
//! depowered at the end of a fast crosswind pass still pulls hard for a
//! few seconds; the drum gives line rather than let the force spike).
//! Powering up again, the drum also takes line in while the kite pulls
//! less than `reel_in_force`: a kite reeled in high in the window may have
//! overflown its line, and a slack line would let it fall.
//!
//! Depowered, the kite is steered up the window toward the park's azimuth
//! (0, straight downwind; [`ParkSteering`]), always turning back up through
//! its own side, never on through a dive; a kite whose depowered trim is
//! stable there climbs to it and hangs (the power kite's is: 60 degrees
//! straight downwind in 6 m/s). Reel-out ends only on a
//! climbing leg of the eight, so the kite leaves it heading up, not in a
//! dive toward the ground.
//!
//! A cycle runs from the start of one reel-out to the start of the next;
//! [`PumpingCycle::cycles`] records each finished one: its duration, the
//! energy the line delivered at the drum, the times and mean speeds of its
//! reel-out and reel-in, and its peak force.

use super::guidance::{FigureEight, FigureEightGuidance, WindowPoint, course};
use super::park::ParkSteering;
use crate::Vector3;

/// Where a pumping cycle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PumpingPhase {
    /// Reeling out in figure-eights, powered.
    ReelOut,
    /// Depowering and climbing to the park.
    ToReelIn,
    /// Reeling in, depowered.
    ReelIn,
    /// Powering up and diving into the eight (the drum pays out as soon
    /// as the line pulls harder than the reel-out force).
    ToReelOut,
}

impl PumpingPhase {
    /// Its name in tables and panels.
    pub fn name(self) -> &'static str {
        match self {
            PumpingPhase::ReelOut => "reel-out",
            PumpingPhase::ToReelIn => "to reel-in",
            PumpingPhase::ReelIn => "reel-in",
            PumpingPhase::ToReelOut => "to reel-out",
        }
    }
}

/// What a pumping cycle flies and where it switches (see the
/// [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpingPlan {
    /// The figure-eight flown powered.
    pub eight: FigureEight,
    /// The line's force the winch holds while reeling out, N; the line's
    /// force limit in every phase (the drum pays out above it).
    pub reel_out_force: f64,
    /// The line's force the winch holds while reeling in (less than the
    /// depowered kite's pull at rest reels it in), N.
    pub reel_in_force: f64,
    /// Reel-out ends at this line length, m.
    pub long: f64,
    /// Reel-in ends at this line length, m.
    pub short: f64,
    /// The transition to reel-in ends at this elevation, degrees.
    pub park_elevation: f64,
    /// ... or after this long, s.
    pub transition_in_limit: f64,
    /// The transition to reel-out lasts this long, s.
    pub transition_out: f64,
}

impl PumpingPlan {
    /// A plan for the power kite (`assets/kites/power.kite.ron`, 300 m of
    /// line) in 6 m/s: eights at 30 degrees, 50 wide and 16 high, reeled
    /// out from 300 to 400 m at 250 N and in at 50 N.
    pub fn power_kite() -> Self {
        PumpingPlan {
            eight: FigureEight {
                centre: WindowPoint {
                    azimuth: 0.0,
                    elevation: 30.0,
                },
                width: 50.0,
                height: 16.0,
            },
            reel_out_force: 250.0,
            reel_in_force: 50.0,
            long: 400.0,
            short: 300.0,
            park_elevation: 50.0,
            transition_in_limit: 40.0,
            transition_out: 20.0,
        }
    }

    /// The plan moved to start reeling out from a line of `length` m: `short`
    /// is `length` and `long` as far beyond it as before (for a kite whose
    /// line is not the power kite's 300 m).
    pub fn starting_at(self, length: f64) -> Self {
        PumpingPlan {
            short: length,
            long: length + (self.long - self.short),
            ..self
        }
    }

    /// Checks the plan, naming the field: a path that is not flyable,
    /// forces that are not positive and finite or that cross, lengths that
    /// cross, a park
    /// outside the window, times that are not positive.
    pub fn check(&self) -> Result<(), String> {
        self.eight.check()?;
        for (name, v) in [
            ("reel_out_force", self.reel_out_force),
            ("reel_in_force", self.reel_in_force),
            ("long", self.long),
            ("short", self.short),
            ("transition_in_limit", self.transition_in_limit),
            ("transition_out", self.transition_out),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "pumping plan {name} must be positive and finite, got {v}"
                ));
            }
        }
        if self.reel_in_force >= self.reel_out_force {
            return Err(format!(
                "pumping plan forces cross: reel_in_force ({} N) must be less than reel_out_force ({} N)",
                self.reel_in_force, self.reel_out_force
            ));
        }
        if self.short >= self.long {
            return Err(format!(
                "pumping plan lengths cross: short ({} m) must be less than long ({} m)",
                self.short, self.long
            ));
        }
        if !(self.park_elevation > 0.0 && self.park_elevation < 90.0) {
            return Err(format!(
                "pumping plan park_elevation must be between 0 and 90 degrees, got {}",
                self.park_elevation
            ));
        }
        Ok(())
    }
}

/// Reel-out ends at `long` times this even if the kite is not climbing.
pub const OVERRUN: f64 = 1.1;

impl Default for PumpingPlan {
    /// [`PumpingPlan::power_kite`].
    fn default() -> Self {
        PumpingPlan::power_kite()
    }
}

/// What the cycle measures of its kite each call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpingInput {
    /// From the anchor to the tether's end, m.
    pub tether: Vector3,
    /// The kite's velocity, m/s.
    pub velocity: Vector3,
    /// The mean wind (its direction sets the window), m/s.
    pub wind: Vector3,
    /// The paid-out line length, m.
    pub length: f64,
    /// The line's force at the drum, N.
    pub force: f64,
    /// The energy the line has delivered at the drum so far, J.
    pub energy: f64,
}

/// The cycle's set points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpingCommand {
    /// Steering input, in `[-1, 1]`.
    pub steering: f64,
    /// Depower input, in `[0, 1]`.
    pub depower: f64,
    /// The line force the winch is to hold, N (its torque is this times the
    /// drum's radius).
    pub winch_force: f64,
}

/// One finished cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CycleRecord {
    /// When it started (its reel-out), s since the cycle's first call.
    pub start: f64,
    /// How long it took, s.
    pub duration: f64,
    /// Energy the line delivered at the drum over it, J.
    pub energy: f64,
    /// Seconds reeling out.
    pub reel_out_time: f64,
    /// Seconds reeling in.
    pub reel_in_time: f64,
    /// Line paid out over the reel-out, m.
    pub reeled_out: f64,
    /// Line taken in over the reel-in, m.
    pub reeled_in: f64,
    /// The largest force at the drum, N.
    pub peak_force: f64,
}

impl CycleRecord {
    /// Mean mechanical power over the cycle, W.
    pub fn mean_power(&self) -> f64 {
        self.energy / self.duration
    }

    /// Mean reel-out speed, m/s.
    pub fn reel_out_speed(&self) -> f64 {
        self.reeled_out / self.reel_out_time
    }

    /// Mean reel-in speed, m/s (positive).
    pub fn reel_in_speed(&self) -> f64 {
        self.reeled_in / self.reel_in_time
    }

    /// The share of the cycle spent reeling out.
    pub fn duty_cycle(&self) -> f64 {
        self.reel_out_time / self.duration
    }
}

/// A pumping cycle running (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct PumpingCycle {
    plan: PumpingPlan,
    guidance: FigureEightGuidance,
    park: ParkSteering,
    phase: PumpingPhase,
    time: f64,
    since: f64,
    current: Option<CycleRecord>,
    start_energy: f64,
    phase_length: f64,
    cycles: Vec<CycleRecord>,
}

impl PumpingCycle {
    /// A cycle that starts reeling out, or the plan's problem.
    pub fn new(plan: PumpingPlan) -> Result<Self, String> {
        plan.check()?;
        Ok(PumpingCycle {
            plan,
            guidance: FigureEightGuidance::turning(plan.eight),
            // The park is straight downwind.
            park: ParkSteering::new(0.0),
            phase: PumpingPhase::ReelOut,
            time: 0.0,
            since: 0.0,
            current: None,
            start_energy: 0.0,
            phase_length: f64::NAN,
            cycles: Vec::new(),
        })
    }

    /// The plan.
    pub fn plan(&self) -> &PumpingPlan {
        &self.plan
    }

    /// The phase now.
    pub fn phase(&self) -> PumpingPhase {
        self.phase
    }

    /// Seconds in the phase so far.
    pub fn in_phase(&self) -> f64 {
        self.since
    }

    /// The figure-eight guidance (its target, its loops).
    pub fn guidance(&self) -> &FigureEightGuidance {
        &self.guidance
    }

    /// Every finished cycle, oldest first.
    pub fn cycles(&self) -> &[CycleRecord] {
        &self.cycles
    }

    /// The mean power over the finished cycles (their energy over their
    /// time), W; `None` before the first is finished.
    pub fn mean_power(&self) -> Option<f64> {
        let (e, t) = self
            .cycles
            .iter()
            .fold((0.0, 0.0), |(e, t), c| (e + c.energy, t + c.duration));
        (t > 0.0).then(|| e / t)
    }

    /// The set points for a kite measured as `m`, `dt` seconds after the
    /// last call. A `dt` that is not positive and finite, or measures that
    /// are not finite, move nothing on (the set points stay the phase's).
    pub fn update(&mut self, m: &PumpingInput, dt: f64) -> PumpingCommand {
        let good = dt.is_finite()
            && dt > 0.0
            && m.length.is_finite()
            && m.force.is_finite()
            && m.energy.is_finite();
        if good {
            self.time += dt;
            self.since += dt;
            self.account(m, dt);
            self.switch(m);
        }
        self.command(m, dt)
    }

    /// The phase's set points.
    fn command(&mut self, m: &PumpingInput, dt: f64) -> PumpingCommand {
        let p = &self.plan;
        let line = if m.force.is_finite() && m.force >= 0.0 {
            m.force
        } else {
            0.0
        };
        let steering = match self.phase {
            PumpingPhase::ReelOut | PumpingPhase::ToReelOut => {
                let u = self.guidance.input(&m.tether, &m.velocity, &m.wind, dt);
                if u.is_finite() {
                    u.clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            }
            PumpingPhase::ToReelIn | PumpingPhase::ReelIn => {
                self.park.input(&m.tether, &m.velocity, &m.wind, dt)
            }
        };
        let (depower, winch_force) = match self.phase {
            PumpingPhase::ReelOut => (0.0, p.reel_out_force.min(line)),
            PumpingPhase::ToReelOut => (0.0, line.clamp(p.reel_in_force, p.reel_out_force)),
            PumpingPhase::ToReelIn | PumpingPhase::ReelIn => {
                (1.0, line.clamp(p.reel_in_force, p.reel_out_force))
            }
        };
        PumpingCommand {
            steering,
            depower,
            winch_force,
        }
    }

    /// Adds this call to the running cycle's record.
    fn account(&mut self, m: &PumpingInput, dt: f64) {
        if self.phase_length.is_nan() {
            self.phase_length = m.length;
        }
        let Some(c) = &mut self.current else {
            // The first reel-out starts the first cycle.
            self.current = Some(CycleRecord {
                start: self.time - dt,
                ..CycleRecord::default()
            });
            self.start_energy = m.energy;
            return;
        };
        c.peak_force = c.peak_force.max(m.force);
        match self.phase {
            PumpingPhase::ReelOut => c.reel_out_time += dt,
            PumpingPhase::ReelIn => c.reel_in_time += dt,
            _ => {}
        }
    }

    /// Moves to the next phase when this one's end is met.
    fn switch(&mut self, m: &PumpingInput) {
        let p = self.plan;
        let elevation = crate::telemetry::elevation(&m.tether);
        // Its course, taken only at the end of a reel-out.
        let climbing = || course(&m.tether, &m.velocity, &m.wind, 1.0).abs() <= 90.0;
        let next = match self.phase {
            PumpingPhase::ReelOut
                if m.length >= p.long && climbing() || m.length >= p.long * OVERRUN =>
            {
                Some(PumpingPhase::ToReelIn)
            }
            PumpingPhase::ToReelIn
                if elevation >= p.park_elevation || self.since >= p.transition_in_limit =>
            {
                Some(PumpingPhase::ReelIn)
            }
            PumpingPhase::ReelIn if m.length <= p.short => Some(PumpingPhase::ToReelOut),
            PumpingPhase::ToReelOut if self.since >= p.transition_out => {
                Some(PumpingPhase::ReelOut)
            }
            _ => None,
        };
        let Some(next) = next else { return };
        let moved = m.length - self.phase_length;
        if let Some(c) = &mut self.current {
            match self.phase {
                PumpingPhase::ReelOut => c.reeled_out += moved,
                PumpingPhase::ReelIn => c.reeled_in -= moved,
                _ => {}
            }
        }
        if next == PumpingPhase::ToReelOut {
            // Join the eight afresh from wherever the reel-in left the kite.
            self.guidance.reset();
        }
        if next == PumpingPhase::ToReelIn {
            self.park.reset();
        }
        if next == PumpingPhase::ReelOut
            && let Some(mut c) = self.current.take()
        {
            c.duration = self.time - c.start;
            c.energy = m.energy - self.start_energy;
            self.cycles.push(c);
            self.current = Some(CycleRecord {
                start: self.time,
                ..CycleRecord::default()
            });
            self.start_energy = m.energy;
        }
        self.phase = next;
        self.since = 0.0;
        self.phase_length = m.length;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(length: f64, force: f64, energy: f64, elevation: f64) -> PumpingInput {
        let e = elevation.to_radians();
        PumpingInput {
            tether: Vector3::new(e.cos(), e.sin(), 0.0) * length,
            velocity: Vector3::zeros(),
            wind: Vector3::x() * 6.0,
            length,
            force,
            energy,
        }
    }

    /// A scripted kite: the line pays out at 2 m/s under 100 N while
    /// reeling out and comes in at 4 m/s under 20 N; it climbs to the park
    /// in 10 s. The phases follow each other at the lengths, elevation and
    /// times of the plan, with the set points of the table, and each cycle
    /// records its energy, times, speeds and peak force.
    #[test]
    fn the_phases_switch_where_the_plan_says_and_a_cycle_is_accounted() {
        let plan = PumpingPlan {
            long: 320.0,
            short: 300.0,
            ..PumpingPlan::power_kite()
        };
        let mut cycle = PumpingCycle::new(plan).unwrap();
        let dt = 0.1;
        let (mut length, mut energy, mut elevation) = (300.0, 0.0, 30.0);
        let mut phases = vec![(cycle.phase(), 0.0)];
        let mut t = 0.0;
        while t < 200.0 {
            let (speed, force) = match cycle.phase() {
                PumpingPhase::ReelOut => (2.0, 100.0),
                PumpingPhase::ReelIn => (-4.0, 20.0),
                PumpingPhase::ToReelIn => {
                    elevation += 2.0 * dt;
                    (0.0, 30.0)
                }
                PumpingPhase::ToReelOut => {
                    elevation = 30.0;
                    (0.0, 80.0)
                }
            };
            length += speed * dt;
            energy += force * speed * dt;
            t += dt;
            let command = cycle.update(&input(length, force, energy, elevation), dt);
            let expected = match cycle.phase() {
                PumpingPhase::ReelOut => (0.0, plan.reel_out_force.min(force)),
                PumpingPhase::ToReelOut => {
                    (0.0, force.clamp(plan.reel_in_force, plan.reel_out_force))
                }
                PumpingPhase::ToReelIn | PumpingPhase::ReelIn => {
                    (1.0, force.clamp(plan.reel_in_force, plan.reel_out_force))
                }
            };
            assert_eq!((command.depower, command.winch_force), expected);
            if phases.last().unwrap().0 != cycle.phase() {
                phases.push((cycle.phase(), t));
            }
        }
        // Reel-out 20 m at 2 m/s: 10 s; to reel-in: 30 -> 50 deg at 2 deg/s:
        // 10 s; reel-in 20 m at 4 m/s: 5 s; to reel-out: 20 s. A cycle: 45 s.
        let at = |k: usize| phases[k].1;
        assert_eq!(phases[1].0, PumpingPhase::ToReelIn);
        assert!((at(1) - 10.0).abs() < 0.15, "{phases:?}");
        assert_eq!(phases[2].0, PumpingPhase::ReelIn);
        assert!((at(2) - 20.0).abs() < 0.25, "{phases:?}");
        assert_eq!(phases[3].0, PumpingPhase::ToReelOut);
        assert!((at(3) - 25.0).abs() < 0.35, "{phases:?}");
        assert_eq!(phases[4].0, PumpingPhase::ReelOut);
        assert!((at(4) - 45.0).abs() < 0.45, "{phases:?}");
        let c = cycle.cycles()[0];
        assert!((c.duration - 45.0).abs() < 0.5, "{c:?}");
        // 2000 J out, 400 J in.
        assert!((c.energy - 1600.0).abs() < 30.0, "{c:?}");
        assert!((c.reel_out_speed() - 2.0).abs() < 0.05, "{c:?}");
        assert!((c.reel_in_speed() - 4.0).abs() < 0.1, "{c:?}");
        assert_eq!(c.peak_force, 100.0);
        assert!((c.duty_cycle() - 10.0 / 45.0).abs() < 0.01, "{c:?}");
        let mean = cycle.mean_power().unwrap();
        assert!((mean - 1600.0 / 45.0).abs() < 1.0, "{mean}");
        assert!(cycle.cycles().len() >= 4);
    }

    /// Reel-out ends at `long` only on a climbing leg: a kite diving there
    /// reels on until it climbs, or until `long` times [`OVERRUN`].
    #[test]
    fn reel_out_ends_climbing_or_at_the_overrun() {
        let plan = PumpingPlan::power_kite();
        let diving = |length: f64| PumpingInput {
            velocity: Vector3::new(0.0, -10.0, 0.0),
            ..input(length, 300.0, 0.0, 30.0)
        };
        let mut cycle = PumpingCycle::new(plan).unwrap();
        cycle.update(&diving(plan.long + 1.0), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ReelOut);
        cycle.update(&input(plan.long + 2.0, 300.0, 0.0, 30.0), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ToReelIn);
        let mut cycle = PumpingCycle::new(plan).unwrap();
        cycle.update(&diving(plan.long * OVERRUN - 0.5), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ReelOut);
        cycle.update(&diving(plan.long * OVERRUN), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ToReelIn);
    }

    /// `reel_out_force` limits the line in every phase: depowered, a kite
    /// that pulls harder is given line at that force; powering up, a kite
    /// that pulls less than `reel_in_force` is taken in at that force.
    #[test]
    fn the_set_points_keep_the_line_between_the_two_forces() {
        let plan = PumpingPlan::power_kite();
        let mut cycle = PumpingCycle::new(plan).unwrap();
        // To reel-in: at the end of the reel-out, climbing.
        cycle.update(&input(plan.long, 800.0, 0.0, 30.0), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ToReelIn);
        let c = cycle.update(&input(plan.long, 800.0, 0.0, 30.0), 0.1);
        assert_eq!(c.winch_force, plan.reel_out_force);
        let c = cycle.update(&input(plan.long, 120.0, 0.0, 30.0), 0.1);
        assert_eq!(c.winch_force, 120.0);
        let c = cycle.update(&input(plan.long, 10.0, 0.0, 30.0), 0.1);
        assert_eq!(c.winch_force, plan.reel_in_force);
        // To reel-out: after the reel-in.
        cycle.update(&input(plan.long, 10.0, 0.0, 60.0), 0.1);
        cycle.update(&input(plan.short, 10.0, 0.0, 60.0), 0.1);
        assert_eq!(cycle.phase(), PumpingPhase::ToReelOut);
        let c = cycle.update(&input(plan.short, 0.0, 0.0, 60.0), 0.1);
        assert_eq!((c.depower, c.winch_force), (0.0, plan.reel_in_force));
        let c = cycle.update(&input(plan.short, 900.0, 0.0, 60.0), 0.1);
        assert_eq!(c.winch_force, plan.reel_out_force);
    }

    /// The transition to reel-in gives up waiting for the park after its
    /// limit.
    #[test]
    fn a_kite_that_never_climbs_is_reeled_in_after_the_limit() {
        let plan = PumpingPlan {
            long: 301.0,
            ..PumpingPlan::power_kite()
        };
        let mut cycle = PumpingCycle::new(plan).unwrap();
        let dt = 0.5;
        let mut t = 0.0;
        let mut reel_in_at = None;
        while t < 100.0 && reel_in_at.is_none() {
            t += dt;
            cycle.update(&input(301.5, 50.0, 0.0, 20.0), dt);
            if cycle.phase() == PumpingPhase::ReelIn {
                reel_in_at = Some(t);
            }
        }
        let at = reel_in_at.expect("reeled in");
        assert!((at - (dt + plan.transition_in_limit)).abs() <= dt, "{at}");
    }

    #[test]
    fn a_plan_that_cannot_work_is_refused_by_name() {
        let good = PumpingPlan::power_kite();
        for (plan, says) in [
            (
                PumpingPlan {
                    short: 400.0,
                    ..good
                },
                "lengths cross",
            ),
            (
                PumpingPlan {
                    reel_out_force: f64::NAN,
                    ..good
                },
                "reel_out_force",
            ),
            (
                PumpingPlan {
                    park_elevation: 95.0,
                    ..good
                },
                "park_elevation",
            ),
            (
                PumpingPlan {
                    eight: FigureEight {
                        height: 0.0,
                        ..good.eight
                    },
                    ..good
                },
                "height",
            ),
        ] {
            let e = PumpingCycle::new(plan).unwrap_err();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn a_plan_moved_to_another_line_keeps_its_stroke() {
        let plan = PumpingPlan::power_kite().starting_at(40.0);
        assert_eq!((plan.short, plan.long), (40.0, 140.0));
        assert!(plan.check().is_ok());
    }

    /// Non-finite measures and a bad `dt` move nothing on.
    #[test]
    fn bad_measures_move_nothing_on() {
        let mut cycle = PumpingCycle::new(PumpingPlan::power_kite()).unwrap();
        cycle.update(&input(300.0, 50.0, 0.0, 30.0), 0.1);
        let before = cycle.clone();
        cycle.update(&input(f64::NAN, 50.0, 0.0, 30.0), 0.1);
        cycle.update(&input(500.0, 50.0, 0.0, 30.0), f64::NAN);
        assert_eq!(cycle.phase(), PumpingPhase::ReelOut);
        assert_eq!(cycle.in_phase(), before.in_phase());
    }
}
