//! Controllers as components: each reads its kite's telemetry (the last
//! tick's [`KiteSample`]) and writes its [`KiteSteering`] input in
//! [`ControlSystems`], a set in the physics' schedule that runs before
//! [`PhysicsSystems::Prepare`]. A controller of your own is a system in the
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
use crate::kite::KiteSteering;
use crate::telemetry::KiteSample;
use airtens_physics::control::AngleHold;
use bevy::prelude::*;

/// Where controllers run: in the physics' schedule, before
/// [`crate::PhysicsSystems::Prepare`] reads the steering inputs.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ControlSystems;

/// Holds the kite's steering angle (the telemetry's, degrees) at a target:
/// a PID with limits and anti-windup whose output is the steering input
/// ([`airtens_physics::control::AngleHold`]). Set `0.target` to move it.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(opaque)]
#[reflect(Component, Debug, PartialEq, Clone)]
pub struct SteeringAngleHold(pub AngleHold);

impl SteeringAngleHold {
    /// Holds `target` degrees, tuned for a kite whose full input moves its
    /// steady angle by `authority` degrees after a dead time of `delay` s
    /// and with a time constant of `lag` s ([`AngleHold::tuned`]).
    pub fn tuned(target: f64, authority: f64, delay: f64, lag: f64) -> Self {
        SteeringAngleHold(AngleHold::tuned(target, authority, delay, lag))
    }
}

/// Each angle hold writes its kite's steering input from the last sample,
/// over the simulated time since the last tick (a faster or paused
/// simulation changes nothing in the loop).
pub(crate) fn hold_steering_angles(
    clock: Res<SimulationClock>,
    mut last: Local<Option<f64>>,
    mut kites: Query<(&mut SteeringAngleHold, &KiteSample, &mut KiteSteering)>,
) {
    let dt = last.map_or(0.0, |t| clock.time - t);
    *last = Some(clock.time);
    if dt.is_nan() || dt <= 0.0 {
        return;
    }
    for (mut hold, sample, mut steering) in &mut kites {
        // Before the first tick's sample there is nothing to hold.
        if sample.time <= 0.0 {
            continue;
        }
        steering.input = hold.0.input(sample.steering_angle, dt);
    }
}
