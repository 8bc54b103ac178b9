//! Times one physics step of the bench kite (`bench-kite.md`): through the
//! plugin in a headless app (`MinimalPlugins`, single-threaded), and as a tight
//! loop over the same force kernels without the ECS (the floor that shows what
//! the scheduler and the component copies cost).
//!
//! Run: `cargo bench --bench step`. Prints a markdown table; medians of 5 runs.

use airtens::physics::presets::{BenchVariant, bench_kite};
use airtens::physics::wind::{WindModel, WindSpec};
use airtens::prelude::*;
use bevy::ecs::world::CommandQueue;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use std::time::Instant;

const SUBSTEPS: u32 = 16;
const REPEATS: usize = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// A headless app with the bench kite whose fixed tick is `SUBSTEPS * dt`.
fn app_with_kite(n: usize, variant: BenchVariant, dt: Option<f64>) -> (App, f64) {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
        .insert_resource(Wind::new(
            WindSpec {
                model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
                ..Default::default()
            },
            12345,
        ));
    {
        let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
        s.ground = false;
        s.substeps = SUBSTEPS;
    }
    let mut queue = CommandQueue::default();
    spawn_blueprint(
        &mut Commands::new(&mut queue, app.world()),
        &bench_kite(n, variant),
    );
    queue.apply(app.world_mut());
    app.update();
    app.update();
    let stable = app.world().resource::<SimulationClock>().stable_dt;
    let dt = dt.unwrap_or(0.9 * stable);
    app.insert_resource(Time::<Fixed>::from_seconds(dt * SUBSTEPS as f64));
    app.update();
    (app, stable)
}

fn time_plugin(app: &mut App, steps: usize) -> f64 {
    let ticks = steps / SUBSTEPS as usize;
    let start = Instant::now();
    for _ in 0..ticks {
        app.update();
    }
    start.elapsed().as_secs_f64() * 1e6 / (ticks * SUBSTEPS as usize) as f64
}

fn time_kernels(app: &mut App, steps: usize) -> f64 {
    let mut buffers = app
        .world_mut()
        .remove_resource::<SimulationBuffers>()
        .unwrap();
    let mut wind = app.world_mut().remove_resource::<Wind>().unwrap();
    let start = Instant::now();
    for _ in 0..steps {
        buffers.substep_kernels(&mut wind, None);
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
    app.insert_resource(buffers);
    app.insert_resource(wind);
    us
}

fn main() {
    println!(
        "| constants | N | dt (ms) | stable dt estimate (ms) | plugin us/step | plugin RTF | kernels us/step | kernels RTF | plugin / kernels |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (variant, fixed_dt) in [(BenchVariant::Spec, None), (BenchVariant::Soft, Some(1e-3))] {
        for n in [10, 20, 40] {
            let (mut app, stable) = app_with_kite(n, variant, fixed_dt);
            let dt = app.world().resource::<SimulationClock>().dt;
            let steps = ((20_000.0 / n as f64) as usize * 20).max(SUBSTEPS as usize * 100);
            let plugin = median((0..REPEATS).map(|_| time_plugin(&mut app, steps)).collect());
            let kernels = median(
                (0..REPEATS)
                    .map(|_| time_kernels(&mut app, steps))
                    .collect(),
            );
            let frozen = app.world().resource::<Messages<SimulationError>>().len();
            let name = format!("{variant:?}").to_lowercase();
            println!(
                "| {name} | {n} | {:.4} | {:.4} | {plugin:.2} | {:.0}x | {kernels:.2} | {:.0}x | {:.2} |{}",
                dt * 1e3,
                stable * 1e3,
                dt * 1e6 / plugin,
                dt * 1e6 / kernels,
                plugin / kernels,
                if frozen > 0 { " (went non-finite)" } else { "" }
            );
        }
    }
}
