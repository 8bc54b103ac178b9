//! `bench --changes`: what a change to the world costs through the plugin.
//! Worlds of reference kites at the plugin's default (chosen) step on one
//! core; in each, one kite and one obstacle are spawned and despawned, and
//! the tick each change lands in is timed against the world's plain tick
//! (the plugin's systems, the engine's step included). Also the plugin's
//! systems against the engine's own step in a plain tick. And `bench
//! --churn`: a world flown for an hour while kites and obstacles come and go.

use crate::bench::median;
use airtens_harness::{SUBSTEPS, many_kites_app, single_threaded_schedules};
use airtens_physics::design::KiteDesign;
use airtens_physics::sim::Integrator;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens::PhysicsTimings;
use bevy_airtens::prelude::*;

/// One world's row.
#[derive(Clone, Debug)]
pub struct ChangeRow {
    /// Kites in the world.
    pub kites: usize,
    /// The plugin's systems in a plain tick, ms (median).
    pub tick_ms: f64,
    /// The engine's step in a plain tick, ms (median).
    pub engine_ms: f64,
    /// The plugin's systems over the engine's step in the same plain tick
    /// (median: a tick's two times see the same machine, whose speed drifts
    /// between ticks).
    pub plugin_over_engine: f64,
    /// Extra time of the tick a kite is spawned in, of the tick it is
    /// despawned in, and the same for an obstacle, ms (medians).
    pub extra_ms: [f64; 4],
}

/// `count` kites of `design` at N = `nodes`, 20 m apart, at full right
/// input, at the plugin's default step per 64 Hz tick, on one core.
fn world_of(design: &KiteDesign, nodes: usize, count: usize) -> App {
    // (The workload's tick is SUBSTEPS of its dt: a 64 Hz tick.)
    let dt = 1.0 / 64.0 / f64::from(SUBSTEPS);
    let mut app = many_kites_app(design, nodes, count, Integrator::ImplicitRods, dt);
    single_threaded_schedules(&mut app);
    let mut settings = app.world_mut().resource_mut::<PhysicsSettings>();
    settings.islands = false;
    settings.step = StepMode::default();
    app
}

/// The plugin's systems' time of the next tick, ms.
fn tick(app: &mut App) -> f64 {
    app.update();
    app.world().resource::<PhysicsTimings>().plugin_seconds * 1e3
}

/// Rows for worlds of `counts` kites of `design` at N = `nodes`, each change
/// made `repeats` times (`progress` hears of each world).
pub fn change_table(
    design: &KiteDesign,
    nodes: usize,
    counts: &[usize],
    repeats: usize,
    mut progress: impl FnMut(&str),
) -> Vec<ChangeRow> {
    let mut rows = Vec::new();
    for &count in counts {
        progress(&format!("{count} kites"));
        let mut app = world_of(design, nodes, count);
        for _ in 0..32 {
            app.update();
        }
        let (mut plain, mut engine, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
        let mut extra: [Vec<f64>; 4] = Default::default();
        let new_kite = design.with_nodes(nodes);
        for r in 0..repeats.max(1) {
            for _ in 0..5 {
                let t = tick(&mut app);
                let e = app.world().resource::<PhysicsTimings>().step_seconds * 1e3;
                plain.push(t);
                engine.push(e);
                ratio.push(t / e);
            }
            let base = median(plain.clone());
            let anchor = DVec3::new(0.0, 0.0, -20.0 * (r + 1) as f64);
            let kite = app
                .world_mut()
                .spawn_kite_design(&new_kite, anchor, DVec3::X)
                .expect("the design builds");
            extra[0].push(tick(&mut app) - base);
            tick(&mut app);
            app.world_mut().entity_mut(kite).despawn();
            extra[1].push(tick(&mut app) - base);
            let pole = app
                .world_mut()
                .spawn((
                    Obstacle::new(ObstacleShape::cylinder(0.1, 2.0)),
                    Transform::from_xyz(-10.0, 2.0, -10.0),
                ))
                .id();
            extra[2].push(tick(&mut app) - base);
            tick(&mut app);
            app.world_mut().entity_mut(pole).despawn();
            extra[3].push(tick(&mut app) - base);
        }
        rows.push(ChangeRow {
            kites: count,
            tick_ms: median(plain),
            engine_ms: median(engine),
            plugin_over_engine: median(ratio),
            extra_ms: extra.map(median),
        });
    }
    rows
}

/// The table as markdown.
pub fn change_markdown(rows: &[ChangeRow]) -> String {
    let mut md = String::from(
        "| kites | plugin ms/tick | engine ms/tick | plugin / engine | + kite spawned (ms) | + kite despawned (ms) | + obstacle spawned (ms) | + obstacle despawned (ms) | kite spawned / tick |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let [a, b, c, d] = r.extra_ms;
        md += &format!(
            "| {} | {:.3} | {:.3} | {:.2} | {a:.2} | {b:.2} | {c:.2} | {d:.2} | {:.2} |\n",
            r.kites,
            r.tick_ms,
            r.engine_ms,
            r.plugin_over_engine,
            a / r.tick_ms
        );
    }
    md
}

/// What a churn soak saw.
#[derive(Clone, Debug)]
pub struct ChurnReport {
    /// Kites flying throughout.
    pub kites: usize,
    /// Simulated seconds.
    pub seconds: f64,
    /// Kites (and as many obstacles) spawned and despawned.
    pub churned: usize,
    /// Simulation errors and failed spawns sent (none expected).
    pub errors: Vec<String>,
    /// Whether every particle was finite at every check (each simulated
    /// second).
    pub finite: bool,
    /// Live heap after the first simulated minute, half way and at the end,
    /// bytes.
    pub heap: Option<[usize; 3]>,
    /// Wall seconds.
    pub wall_seconds: f64,
}

impl ChurnReport {
    /// Whether the heap stayed flat over the second half of the soak (at
    /// most 1% and 256 KiB above its size half way: the first half may
    /// still grow the world's buffers to their high-water mark).
    pub fn heap_flat(&self) -> bool {
        self.heap
            .is_none_or(|[_, half, end]| end as f64 <= half as f64 * 1.01 + 262_144.0)
    }

    /// Whether the soak passed: no error, nothing non-finite, a flat heap.
    pub fn passed(&self) -> bool {
        self.errors.is_empty() && self.finite && self.heap_flat()
    }
}

/// `kites` reference kites fly for `seconds` of simulated time at the
/// default step on one core while, every simulated second, one more kite and
/// one obstacle are spawned and the previous ones despawned. `live_bytes`
/// reads the heap; `progress` hears of each simulated minute.
pub fn churn_soak(
    design: &KiteDesign,
    nodes: usize,
    kites: usize,
    seconds: f64,
    live_bytes: Option<&dyn Fn() -> usize>,
    mut progress: impl FnMut(&str),
) -> ChurnReport {
    let start = std::time::Instant::now();
    let mut app = world_of(design, nodes, kites);
    let new_kite = design.with_nodes(nodes);
    let ticks = (seconds * 64.0).round() as usize;
    let (mut errors, mut finite, mut churned) = (Vec::new(), true, 0);
    let (mut heap_start, mut heap_half) = (None, None);
    let mut current: Option<(Entity, Entity)> = None;
    for tick in 0..ticks {
        if tick % 64 == 0 {
            if let Some((kite, pole)) = current.take() {
                app.world_mut().entity_mut(kite).despawn();
                app.world_mut().entity_mut(pole).despawn();
            }
            let side = if churned % 2 == 0 { -20.0 } else { -40.0 };
            let world = app.world_mut();
            let kite = world
                .spawn_kite_design(&new_kite, DVec3::new(0.0, 0.0, side), DVec3::X)
                .expect("the design builds");
            world.entity_mut(kite).insert(KiteSteering::new(0.5));
            let pole = world
                .spawn((
                    Obstacle::new(ObstacleShape::cylinder(0.1, 2.0)),
                    Transform::from_xyz(-10.0, 2.0, side as f32),
                ))
                .id();
            current = Some((kite, pole));
            churned += 1;
            let engine = app.world().resource::<PhysicsEngine>();
            finite &= engine.simulation().particles().all(|(_, p)| {
                p.position
                    .iter()
                    .chain(p.velocity.iter())
                    .all(|x| x.is_finite())
            });
        }
        app.update();
        let world = app.world_mut();
        for e in world
            .resource_mut::<Messages<bevy_airtens::SimulationError>>()
            .drain()
        {
            errors.push(e.message);
        }
        if tick == 64 * 60 {
            heap_start = live_bytes.map(|f| f());
        }
        if tick == ticks / 2 {
            heap_half = live_bytes.map(|f| f());
        }
        if tick % (64 * 60) == 0 {
            progress(&format!(
                "{} of {} simulated minutes",
                tick / (64 * 60),
                ticks / (64 * 60)
            ));
        }
    }
    let heap_end = live_bytes.map(|f| f());
    ChurnReport {
        kites,
        seconds,
        churned,
        errors,
        finite,
        heap: match (heap_start, heap_half, heap_end) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        },
        wall_seconds: start.elapsed().as_secs_f64(),
    }
}
