//! The speed benchmark: time per step through the plugin and as a tight
//! loop over the kernels, the largest stable step, and the accuracy each
//! configuration reaches, for the reference kite and the `bench-kite.md`
//! workload, at several rod resolutions and with either integrator.

use crate::flight::{Flight, turn};
use airtens_physics::design::KiteDesign;
use airtens_physics::presets::{BenchVariant, bench_kite};
use airtens_physics::wind::{WindModel, WindSpec};
use bevy::ecs::world::CommandQueue;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_airtens::prelude::*;
use std::time::{Duration, Instant};

/// Physics steps per fixed tick in every benchmark app.
pub const SUBSTEPS: u32 = 16;

/// What is timed.
#[derive(Clone, Debug)]
pub enum Workload {
    /// A kite design (the reference kite), full right input from launch.
    Design(Box<KiteDesign>),
    /// The `bench-kite.md` structure with the given constants.
    Bench(BenchVariant),
}

impl Workload {
    /// A short name for tables.
    pub fn name(&self) -> String {
        match self {
            Workload::Design(d) => d.name.clone(),
            Workload::Bench(v) => format!("bench {}", format!("{v:?}").to_lowercase()),
        }
    }
}

/// A headless app (`MinimalPlugins`, single-threaded substeps) flying
/// `workload` at `nodes` per rod with step `dt`, ready to tick. The first
/// update has run (it only starts the clock).
pub fn bench_app(workload: &Workload, nodes: usize, integrator: Integrator, dt: f64) -> App {
    match workload {
        Workload::Design(design) => {
            let mut f = Flight::new(design.with_nodes(nodes), 0.0);
            f.dt = dt;
            f.substeps = SUBSTEPS;
            f.integrator = integrator;
            let (mut app, kite) = f.app();
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
            app
        }
        Workload::Bench(variant) => {
            let mut app = App::new();
            app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
                .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
                .insert_resource(Time::<Fixed>::from_duration(Duration::from_secs_f64(
                    dt * f64::from(SUBSTEPS),
                )))
                .insert_resource(Wind::new(
                    WindSpec {
                        model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
                        ..Default::default()
                    },
                    12345,
                ));
            crate::flight::single_threaded_schedules(&mut app);
            {
                let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
                // The bench's ground is out of reach (z = -50 m).
                s.ground = false;
                s.substeps = SUBSTEPS;
                s.integrator = integrator;
            }
            app.update();
            let mut queue = CommandQueue::default();
            spawn_blueprint(
                &mut Commands::new(&mut queue, app.world()),
                &bench_kite(nodes, *variant),
            );
            queue.apply(app.world_mut());
            app
        }
    }
}

/// Wall microseconds per step through the plugin over `steps` steps.
pub fn plugin_step_cost(app: &mut App, steps: usize) -> f64 {
    let ticks = steps.div_ceil(SUBSTEPS as usize).max(1);
    let start = Instant::now();
    for _ in 0..ticks {
        app.update();
    }
    start.elapsed().as_secs_f64() * 1e6 / (ticks * SUBSTEPS as usize) as f64
}

/// Wall microseconds per step of the same substep called directly on the
/// arrays (no scheduler, no component copies), over `steps` steps.
pub fn kernel_step_cost(app: &mut App, steps: usize) -> f64 {
    let world = app.world_mut();
    let mut buffers = world.remove_resource::<SimulationBuffers>().unwrap();
    let mut wind = world.remove_resource::<Wind>().unwrap();
    let settings = world.resource::<PhysicsSettings>().clone();
    let mut contacts = Default::default();
    let start = Instant::now();
    for _ in 0..steps {
        buffers.substep_kernels(&mut wind, &settings, &mut contacts);
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
    world.insert_resource(buffers);
    world.insert_resource(wind);
    us
}

/// Whether the app's state is sane: nothing frozen by a non-finite state,
/// every particle finite and slower than 100 m/s.
pub fn healthy(app: &mut App) -> bool {
    let world = app.world_mut();
    let mut particles = world.query::<&Particle>();
    particles.iter(world).all(|p| {
        !p.frozen && p.position.is_finite() && p.velocity.is_finite() && p.velocity.length() < 100.0
    })
}

/// Flies `seconds` at `dt` and says whether it stayed healthy throughout.
pub fn stable_at(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    seconds: f64,
) -> bool {
    let mut app = bench_app(workload, nodes, integrator, dt);
    let ticks = (seconds / (dt * f64::from(SUBSTEPS))).ceil() as usize;
    for i in 0..ticks {
        app.update();
        if (i % 64 == 0 || i + 1 == ticks) && !healthy(&mut app) {
            return false;
        }
    }
    true
}

/// The largest step that flies `seconds` healthily, by bisection in log(dt)
/// between `low` (assumed stable) and `high`, to a ratio of `1.05`; `high`
/// itself if it is stable.
pub fn largest_stable_dt(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    (low, high): (f64, f64),
    seconds: f64,
) -> f64 {
    if stable_at(workload, nodes, integrator, high, seconds) {
        return high;
    }
    let (mut lo, mut hi) = (low, high);
    while hi / lo > 1.05 {
        let mid = (lo * hi).sqrt();
        if stable_at(workload, nodes, integrator, mid, seconds) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The steady result of a turn: the mean steering angle over the last two
/// seconds and the tether tension at the end, after `seconds` of full right
/// input from launch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// Steering angle, degrees.
    pub angle: f64,
    /// Tether tension, N.
    pub tension: f64,
}

/// Flies `design` at `nodes` with full right input for `seconds` and
/// returns its steady angle and tension, or `None` if it crashed or failed.
pub fn steady_turn(
    design: &KiteDesign,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    seconds: f64,
) -> Option<Steady> {
    let mut f = Flight::new(design.with_nodes(nodes), seconds);
    f.dt = dt;
    f.substeps = SUBSTEPS;
    f.integrator = integrator;
    f.steering = turn(0.0, f64::INFINITY, 1.0);
    f.record_every = 8;
    let r = f.run();
    if r.crashed_at.is_some() || !r.errors.is_empty() {
        return None;
    }
    let tail: Vec<&KiteSample> = r
        .samples
        .iter()
        .filter(|s| s.time >= seconds - 2.0)
        .collect();
    let end = tail.last()?;
    Some(Steady {
        angle: tail.iter().map(|s| s.steering_angle).sum::<f64>() / tail.len() as f64,
        tension: end.tether_tension,
    })
}

/// Median of `values`.
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// One row of the step table.
#[derive(Clone, Debug)]
pub struct StepRow {
    /// Workload name.
    pub kite: String,
    /// Integrator.
    pub integrator: Integrator,
    /// Nodes per rod.
    pub nodes: usize,
    /// Step used, s.
    pub dt: f64,
    /// The plugin's stability estimate, s.
    pub estimate: f64,
    /// Largest stable step measured, s (`None` if not measured).
    pub largest_stable: Option<f64>,
    /// Median wall microseconds per step through the plugin.
    pub plugin_us: f64,
    /// Median wall microseconds per step of the bare kernels.
    pub kernels_us: f64,
    /// Steady turn, if measured.
    pub steady: Option<Steady>,
    /// Whether every timing run stayed healthy to its end.
    pub healthy: bool,
}

/// What the benchmark measures.
#[derive(Clone, Debug)]
pub struct BenchPlan {
    /// The reference kite design.
    pub design: KiteDesign,
    /// Nodes per rod to time.
    pub resolutions: Vec<usize>,
    /// The implicit integrator's step, s (the same at every N).
    pub implicit_dt: f64,
    /// Explicit rows run at this fraction of the plugin's stability estimate.
    pub explicit_fraction: f64,
    /// Steps per timing run.
    pub steps: usize,
    /// Timing runs per row (the median is kept).
    pub repeats: usize,
    /// Measure the largest stable step (bisection, 10 s flights).
    pub search_stability: bool,
    /// Seconds of full right input for the accuracy flights (0: skip).
    pub accuracy_seconds: f64,
}

/// The plugin's explicit stability estimate for a workload, s.
pub fn stability_estimate(workload: &Workload, nodes: usize, integrator: Integrator) -> f64 {
    let mut app = bench_app(workload, nodes, integrator, 1e-4);
    app.update();
    app.world().resource::<SimulationClock>().stable_dt
}

/// Times one configuration: medians of `repeats` runs of `steps` steps,
/// through the plugin and as bare kernels, after a warm-up tick; and
/// whether every run stayed healthy.
pub fn time_configuration(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    steps: usize,
    repeats: usize,
) -> (f64, f64, bool) {
    let mut plugin = Vec::new();
    let mut kernels = Vec::new();
    let mut all_healthy = true;
    for _ in 0..repeats {
        let mut app = bench_app(workload, nodes, integrator, dt);
        app.update();
        plugin.push(plugin_step_cost(&mut app, steps));
        all_healthy &= healthy(&mut app);
        kernels.push(kernel_step_cost(&mut app, steps));
        all_healthy &= healthy(&mut app);
    }
    (median(plugin), median(kernels), all_healthy)
}

/// Runs the step table: the reference kite and the `spec` bench kite with
/// both integrators at every resolution.
pub fn step_table(plan: &BenchPlan, mut progress: impl FnMut(&str)) -> Vec<StepRow> {
    let workloads = [
        Workload::Design(Box::new(plan.design.clone())),
        Workload::Bench(BenchVariant::Spec),
    ];
    let mut rows = Vec::new();
    for workload in &workloads {
        for integrator in [Integrator::ImplicitRods, Integrator::SymplecticEuler] {
            for &n in &plan.resolutions {
                progress(&format!("{} {integrator:?} N = {n}", workload.name()));
                let estimate = stability_estimate(workload, n, integrator);
                // Explicit instability is a fast mode (seconds show it);
                // the implicit step's limit comes from the flight, so it is
                // searched over a minute.
                let largest_stable = plan.search_stability.then(|| match integrator {
                    Integrator::ImplicitRods => {
                        largest_stable_dt(workload, n, integrator, (1e-3, 5e-2), 60.0)
                    }
                    Integrator::SymplecticEuler => largest_stable_dt(
                        workload,
                        n,
                        integrator,
                        (0.5 * estimate, 4.0 * estimate),
                        10.0,
                    ),
                });
                // The implicit rows fly the planned step unless their
                // measured limit is below it (then 0.8 of the limit).
                let dt = match (integrator, largest_stable) {
                    (Integrator::ImplicitRods, Some(limit)) => plan.implicit_dt.min(0.8 * limit),
                    (Integrator::ImplicitRods, None) => plan.implicit_dt,
                    (Integrator::SymplecticEuler, _) => plan.explicit_fraction * estimate,
                };
                let (plugin_us, kernels_us, healthy) =
                    time_configuration(workload, n, integrator, dt, plan.steps, plan.repeats);
                let steady = match workload {
                    Workload::Design(d) if plan.accuracy_seconds > 0.0 => {
                        steady_turn(d, n, integrator, dt, plan.accuracy_seconds)
                    }
                    _ => None,
                };
                rows.push(StepRow {
                    kite: workload.name(),
                    integrator,
                    nodes: n,
                    dt,
                    estimate,
                    largest_stable,
                    plugin_us,
                    kernels_us,
                    steady,
                    healthy,
                });
            }
        }
    }
    rows
}

/// The step table as markdown, with each steady turn against `reference`.
pub fn step_table_markdown(rows: &[StepRow], reference: Option<(usize, f64, Steady)>) -> String {
    let mut md = String::from(
        "| kite | integrator | N | dt (ms) | largest stable dt (ms) | plugin us/step | plugin RTF | kernels us/step | kernels RTF | steering angle (deg) | tether tension (N) |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let integrator = match r.integrator {
            Integrator::ImplicitRods => "implicit rods",
            Integrator::SymplecticEuler => "explicit",
        };
        let stable = r
            .largest_stable
            .map_or("-".to_owned(), |s| format!("{:.4}", s * 1e3));
        let (angle, tension) = match (r.steady, reference) {
            (Some(s), Some((_, _, reference))) => (
                format!("{:.3} ({:+.3})", s.angle, s.angle - reference.angle),
                format!(
                    "{:.2} ({:+.2}%)",
                    s.tension,
                    100.0 * (s.tension / reference.tension - 1.0)
                ),
            ),
            (Some(s), None) => (format!("{:.3}", s.angle), format!("{:.2}", s.tension)),
            (None, _) => ("-".to_owned(), "-".to_owned()),
        };
        md += &format!(
            "| {} | {integrator} | {} | {:.4}{} | {stable} | {:.2} | {:.0}x | {:.2} | {:.0}x | {angle} | {tension} |\n",
            r.kite,
            r.nodes,
            r.dt * 1e3,
            if r.healthy { "" } else { " (went unhealthy)" },
            r.plugin_us,
            r.dt * 1e6 / r.plugin_us,
            r.kernels_us,
            r.dt * 1e6 / r.kernels_us,
        );
    }
    if let Some((n, dt, s)) = reference {
        md += &format!(
            "\nReference for the steady turn: N = {n}, explicit, dt = {:.4} ms: {:.3} deg, {:.2} N (in brackets: each row's difference).\n",
            dt * 1e3,
            s.angle,
            s.tension
        );
    }
    md
}

/// One row of the scaling table.
#[derive(Clone, Debug)]
pub struct ScalingRow {
    /// Kites in the world.
    pub kites: usize,
    /// Median wall microseconds per step per kite, all kites on one thread.
    pub us_per_kite: f64,
    /// The same with islands (kites stepped in parallel), and the islands used.
    pub us_per_kite_islands: f64,
    /// Islands the last measured tick used (0: it did not split).
    pub islands: usize,
    /// Live heap bytes of the whole app with its kites (if a counter is given).
    pub app_bytes: Option<usize>,
}

/// A headless app with `count` copies of `design` at `nodes`, anchored 20 m
/// apart across the wind, all steering right.
pub fn many_kites_app(
    design: &KiteDesign,
    nodes: usize,
    count: usize,
    integrator: Integrator,
    dt: f64,
) -> App {
    let mut f = Flight::new(design.with_nodes(nodes), 0.0);
    f.dt = dt;
    f.substeps = SUBSTEPS;
    f.integrator = integrator;
    let (mut app, first) = f.app();
    app.world_mut()
        .get_mut::<KiteSteering>(first)
        .unwrap()
        .input = 1.0;
    let design = design.with_nodes(nodes);
    let world = app.world_mut();
    let mut queue = CommandQueue::default();
    {
        let mut commands = Commands::new(&mut queue, world);
        for i in 1..count {
            let anchor = airtens_physics::Vec3::new(0.0, 0.0, 20.0 * i as f64);
            let kite =
                spawn_kite_design(&mut commands, &design, anchor, airtens_physics::Vec3::x())
                    .expect("the design builds");
            commands.entity(kite).insert(KiteSteering { input: 1.0 });
        }
    }
    queue.apply(world);
    app
}

/// Time per step per kite as kites are added (and, with `live_bytes`, the
/// heap each kite holds).
pub fn scaling_table(
    design: &KiteDesign,
    nodes: usize,
    counts: &[usize],
    dt: f64,
    steps: usize,
    repeats: usize,
    live_bytes: Option<&dyn Fn() -> usize>,
) -> Vec<ScalingRow> {
    counts
        .iter()
        .map(|&count| {
            let before = live_bytes.map(|f| f());
            let mut app = many_kites_app(design, nodes, count, Integrator::ImplicitRods, dt);
            app.update();
            let bytes = match (before, live_bytes) {
                (Some(b), Some(f)) => Some(f().saturating_sub(b)),
                _ => None,
            };
            let per_run = (steps / count).max(SUBSTEPS as usize);
            // One thread and islands alternate run by run, so that the
            // machine's noise falls on both alike.
            let (mut one, mut islands) = (Vec::new(), Vec::new());
            for _ in 0..repeats {
                for (parallel, out) in [(false, &mut one), (true, &mut islands)] {
                    app.world_mut().resource_mut::<PhysicsSettings>().parallel = parallel;
                    out.push(plugin_step_cost(&mut app, per_run) / count as f64);
                }
            }
            let (us, us_islands) = (median(one), median(islands));
            ScalingRow {
                kites: count,
                us_per_kite: us,
                us_per_kite_islands: us_islands,
                islands: app.world().resource::<SimulationClock>().islands,
                app_bytes: bytes,
            }
        })
        .collect()
}

/// The scaling table as markdown: time per step per kite against one kite,
/// and the heap each added kite takes (`(bytes(k) - bytes(1)) / (k - 1)`).
pub fn scaling_markdown(rows: &[ScalingRow]) -> String {
    let mut md = String::from(
        "| kites | us/step per kite, one thread | vs 1 kite | islands | us/step per kite, islands | speed-up | heap per added kite (KiB) |\n|---|---|---|---|---|---|---|\n",
    );
    let one = rows.iter().find(|r| r.kites == 1);
    for r in rows {
        let ratio = one.map_or("-".to_owned(), |o| {
            format!("{:.2}", r.us_per_kite / o.us_per_kite)
        });
        let heap = match (one.and_then(|o| o.app_bytes), r.app_bytes) {
            (Some(b1), Some(b)) if r.kites > 1 => {
                format!(
                    "{:.1}",
                    (b as f64 - b1 as f64) / (r.kites - 1) as f64 / 1024.0
                )
            }
            _ => "-".to_owned(),
        };
        md += &format!(
            "| {} | {:.2} | {ratio} | {} | {:.2} | {:.2} | {heap} |\n",
            r.kites,
            r.us_per_kite,
            r.islands,
            r.us_per_kite_islands,
            r.us_per_kite / r.us_per_kite_islands
        );
    }
    md
}
