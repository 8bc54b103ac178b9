//! Headless apps whose every `update()` runs exactly one fixed tick.

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_airtens::prelude::*;
use std::time::Duration;

/// A headless app (`MinimalPlugins` and [`AirtensPlugin`]) whose every
/// `update()` runs exactly one fixed tick of `tick` seconds with `substeps`
/// steps (Bevy's 250 ms cap on a frame's time is raised to the tick, so a
/// long tick is not skipped). The first update has run: it only starts the
/// clock.
pub fn headless_app(tick: f64, substeps: u32) -> App {
    stepped_app(tick, StepMode::Substeps(substeps))
}

/// [`headless_app`] with the step set by `step` (`StepMode::default()`: the
/// plugin's default, chosen from the engine's stable step).
pub fn stepped_app(tick: f64, step: StepMode) -> App {
    let mut app = App::new();
    let tick = Duration::from_secs_f64(tick);
    app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
        .insert_resource(Time::<Fixed>::from_duration(tick))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    let mut virtual_time = app.world_mut().resource_mut::<Time<Virtual>>();
    let cap = virtual_time.max_delta().max(tick);
    virtual_time.set_max_delta(cap);
    app.world_mut().resource_mut::<PhysicsSettings>().step = step;
    app.update();
    app
}

/// Runs `ticks` fixed ticks.
pub fn run(app: &mut App, ticks: usize) {
    for _ in 0..ticks {
        app.update();
    }
}

/// Runs every schedule of `app` on the calling thread. The lab runs many
/// flights at once, one per thread, and times the plugin on one core; the
/// physics may still split a tick into islands on Bevy's task pools.
pub fn single_threaded_schedules(app: &mut App) {
    let mut schedules = app.world_mut().resource_mut::<Schedules>();
    for (_, schedule) in schedules.iter_mut() {
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
}

/// Every particle's position and velocity as bits, sorted: equal for two
/// apps exactly when their states are equal bit for bit.
pub fn state_bits(app: &mut App) -> Vec<[u64; 6]> {
    let engine = app.world().resource::<PhysicsEngine>();
    let mut out: Vec<[u64; 6]> = engine
        .simulation()
        .particles()
        .map(|(_, p)| {
            let (x, v) = (p.position, p.velocity);
            [x.x, x.y, x.z, v.x, v.y, v.z].map(f64::to_bits)
        })
        .collect();
    out.sort_unstable();
    out
}

/// A hash of every particle's state bits in the app's engine (see
/// [`airtens_physics::sim::Simulation::state_hash`]).
pub fn state_hash(app: &App) -> u64 {
    app.world()
        .resource::<PhysicsEngine>()
        .simulation()
        .state_hash()
}
