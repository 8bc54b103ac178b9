//! Controllers as components: each reads its kite's telemetry (the last
//! tick's [`KiteSample`]) and writes its [`KiteSteering`] input in
//! [`ControlSystems`], a set in the physics' schedule that runs before
//! [`AirtensSystems::Prepare`]. A controller of your own is a system in the
//! same set that does the same:
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_airtens::prelude::*;
//!
//! /// Steers toward the middle of the wind window, harder the further out.
//! fn centre(mut kites: Query<(&KiteSample, &mut KiteSteering)>) {
//!     for (sample, mut steering) in &mut kites {
//!         steering.input = (-sample.steering_angle / 10.0).clamp(-1.0, 1.0);
//!     }
//! }
//!
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
//!     .add_systems(FixedUpdate, centre.in_set(ControlSystems));
//! app.update();
//! ```

use crate::clock::SimulationClock;
use crate::convert::to_core;
use crate::kite::{Kite, KiteSteering};
use crate::telemetry::KiteSample;
use crate::tether::Tether;
use crate::winch::TetherWinch;
use crate::wind::Wind;
use airtens_physics::control::guidance::{FigureEight, FigureEightGuidance};
use airtens_physics::control::pid::AngleHold;
use airtens_physics::control::pumping::{PumpingCycle, PumpingInput, PumpingPlan};
use airtens_physics::structure::winch::WinchMachine;
use bevy::prelude::*;

/// Where controllers run: in the physics' schedule, before
/// [`crate::AirtensSystems::Prepare`] reads the steering inputs.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ControlSystems;

/// Holds the kite's steering angle (the telemetry's, degrees) at a target:
/// a PID with limits and anti-windup whose output is the steering input
/// ([`airtens_physics::control::pid::AngleHold`]). Set `0.target` to move it.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(opaque)]
#[reflect(Component, Debug, PartialEq, Clone)]
pub struct SteeringAngleHold(pub AngleHold);

impl SteeringAngleHold {
    /// Holds `target` degrees, tuned for a kite whose full input moves its
    /// steady angle by `authority` degrees after a dead time of `delay` s
    /// and with a time constant of `lag` s ([`AngleHold::tuned`]).
    pub fn tuned(
        target: impl Into<f64>,
        authority: impl Into<f64>,
        delay: impl Into<f64>,
        lag: impl Into<f64>,
    ) -> Self {
        SteeringAngleHold(AngleHold::tuned(
            target.into(),
            authority.into(),
            delay.into(),
            lag.into(),
        ))
    }
}

/// The simulated seconds since the last call (`last` keeps the time), if
/// the clock moved forward: a paused or rewound clock gives `None`.
fn since_last_tick(clock: &SimulationClock, last: &mut Option<f64>) -> Option<f64> {
    let dt = last.map_or(0.0, |t| clock.time - t);
    *last = Some(clock.time);
    (dt > 0.0).then_some(dt)
}

/// Each angle hold writes its kite's steering input from the last sample,
/// over the simulated time since the last tick (a faster or paused
/// simulation changes nothing in the loop).
pub(crate) fn hold_steering_angles(
    clock: Res<SimulationClock>,
    mut last: Local<Option<f64>>,
    mut kites: Query<(&mut SteeringAngleHold, &KiteSample, &mut KiteSteering)>,
) {
    let Some(dt) = since_last_tick(&clock, &mut last) else {
        return;
    };
    for (mut hold, sample, mut steering) in &mut kites {
        // Before the first tick's sample there is nothing to hold.
        if sample.time <= 0.0 {
            continue;
        }
        steering.input = hold.0.input(sample.steering_angle, dt);
    }
}

/// Flies the kite along a figure-eight on the wind window: the core's
/// [`FigureEightGuidance`] (a look-ahead target on the path and a follower
/// that steers for it: by course, or by azimuth with an angle hold) writes
/// the steering input from the last sample's tether and velocity and the
/// wind's mean direction. Read `0.target()` for the point it steers for and
/// `0.loops()` for its progress. One controller per kite: on a kite that
/// also has a [`SteeringAngleHold`], the pilot runs after it and its input
/// is the one that counts.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(opaque)]
#[reflect(Component, Debug, PartialEq, Clone)]
pub struct FigureEightPilot(pub FigureEightGuidance);

impl FigureEightPilot {
    /// Follows `path` by course ([`FigureEightGuidance::turning`]): what
    /// flies the shipped kites round.
    pub fn turning(path: FigureEight) -> Self {
        FigureEightPilot(FigureEightGuidance::turning(path))
    }

    /// Follows `path` by azimuth, for a kite whose input only sets where it
    /// hangs: a target that goes round every `period` seconds,
    /// `look_ahead` loops ahead, held by `hold`
    /// ([`FigureEightGuidance::banking`]).
    pub fn banking(
        path: FigureEight,
        hold: AngleHold,
        period: impl Into<f64>,
        look_ahead: impl Into<f64>,
    ) -> Self {
        FigureEightPilot(FigureEightGuidance::banking(
            path,
            hold,
            period.into(),
            look_ahead.into(),
        ))
    }
}

/// Each figure-eight pilot writes its kite's steering input from the last
/// sample, over the simulated time since the last tick.
pub(crate) fn fly_figure_eights(
    clock: Res<SimulationClock>,
    wind: Res<Wind>,
    mut last: Local<Option<f64>>,
    mut kites: Query<(&mut FigureEightPilot, &KiteSample, &mut KiteSteering)>,
) {
    let Some(dt) = since_last_tick(&clock, &mut last) else {
        return;
    };
    let wind = to_core(wind.direction);
    for (mut pilot, sample, mut steering) in &mut kites {
        if sample.time <= 0.0 {
            continue;
        }
        steering.input = pilot.0.input(&sample.tether, &sample.velocity, &wind, dt);
    }
}

/// Flies pumping cycles ([`airtens_physics::control::pumping`]): reel-out in
/// figure-eights with the winch holding the line at a force, depowered
/// reel-in, and again. It writes its kite's steering and depower inputs and
/// sets the [`TetherWinch`] on the kite's tether (inserting one of its
/// machine if the tether has none). `0.phase()` and `0.cycles()` say where
/// it is and what each finished cycle delivered.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(opaque)]
#[reflect(Component, Debug, PartialEq, Clone)]
pub struct PumpingPilot {
    /// The cycle.
    pub cycle: PumpingCycle,
    /// The winch it puts on a tether that has none.
    pub machine: WinchMachine,
}

impl PumpingPilot {
    /// Flies `plan` on a winch of `machine`, or says what is wrong with the
    /// plan.
    pub fn new(plan: PumpingPlan, machine: WinchMachine) -> Result<Self, String> {
        Ok(PumpingPilot {
            cycle: PumpingCycle::new(plan)?,
            machine,
        })
    }
}

/// Each pumping pilot writes its kite's inputs and its winch's torque from
/// the last sample and the winch's state, over the simulated time since the
/// last tick.
pub(crate) fn fly_pumping_cycles(
    mut commands: Commands,
    clock: Res<SimulationClock>,
    wind: Res<Wind>,
    mut last: Local<Option<f64>>,
    mut kites: Query<(&mut PumpingPilot, &Kite, &KiteSample, &mut KiteSteering)>,
    mut tethers: Query<(&Tether, Option<&mut TetherWinch>)>,
) {
    let Some(dt) = since_last_tick(&clock, &mut last) else {
        return;
    };
    let wind = to_core(wind.direction);
    for (mut pilot, kite, sample, mut steering) in &mut kites {
        let Ok((tether, winch)) = tethers.get_mut(kite.tether) else {
            continue;
        };
        let Some(mut winch) = winch else {
            commands
                .entity(kite.tether)
                .insert(TetherWinch::new(pilot.machine));
            continue;
        };
        if sample.time <= 0.0 {
            continue;
        }
        let input = PumpingInput {
            tether: sample.tether,
            velocity: sample.velocity,
            wind,
            length: tether.rest_length,
            force: winch.0.force,
            energy: winch.0.energy,
        };
        let command = pilot.cycle.update(&input, dt);
        steering.input = command.steering;
        steering.depower = command.depower;
        winch.hold_force(command.winch_force);
    }
}
