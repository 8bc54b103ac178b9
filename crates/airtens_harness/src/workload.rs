//! The benchmark's workloads: the reference kite steering right, the
//! `bench-kite.md` structure, and many kites in one world, each as a
//! headless app and (for the engine's own timing) as a bare engine.

use crate::app::{headless_app, single_threaded_schedules};
use crate::flight::Flight;
use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Integrator, Settings, Simulation};
use airtens_physics::structure::presets::{BenchVariant, bench_kite};
use airtens_physics::wind::{WindModel, WindSpec, WindState};
use bevy::prelude::*;
use bevy_airtens::prelude::*;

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

    /// The wind it flies in: steady for a design, the bench's uniform noise
    /// (seed 12345) for the bench kite.
    fn wind(&self) -> (WindSpec, u64) {
        match self {
            Workload::Design(_) => (WindSpec::default(), 0),
            Workload::Bench(_) => (
                WindSpec {
                    model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
                    ..Default::default()
                },
                12345,
            ),
        }
    }
}

/// The core's vector as a `DVec3`.
pub(crate) fn dvec(v: Vector3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// A headless app (`MinimalPlugins`, single-threaded schedules) flying
/// `workload` at `nodes` per rod with step `dt` and [`SUBSTEPS`] per tick,
/// ready to tick.
pub fn bench_app(workload: &Workload, nodes: usize, integrator: Integrator, dt: f64) -> App {
    match workload {
        Workload::Design(design) => {
            let mut f = Flight::new(design.with_nodes(nodes), 0.0);
            f.tick = dt * f64::from(SUBSTEPS);
            f.step = StepMode::Substeps(SUBSTEPS);
            f.integrator = integrator;
            let (mut app, kite) = f.app();
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
            app
        }
        Workload::Bench(variant) => {
            let mut app = headless_app(dt * f64::from(SUBSTEPS), SUBSTEPS);
            let (spec, seed) = workload.wind();
            app.insert_resource(Wind::from_spec(&spec, seed));
            single_threaded_schedules(&mut app);
            {
                let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
                // The bench's ground is out of reach (z = -50 m).
                s.ground = false;
                s.integrator = integrator;
            }
            app.world_mut()
                .spawn_blueprint(&bench_kite(nodes, *variant));
            app
        }
    }
}

/// The same flight as [`bench_app`] on a bare engine (no app): steps of
/// `dt`, advanced [`SUBSTEPS`] at a time by the caller.
pub fn bench_engine(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
) -> Simulation {
    let (spec, seed) = workload.wind();
    let mut sim = Simulation::new(Settings {
        dt,
        integrator,
        ..Default::default()
    });
    match workload {
        Workload::Design(design) => {
            let design = design.with_nodes(nodes);
            sim.set_wind(WindState::new(spec, seed).with_ramp_up(design.launch.wind_ramp));
            let pose = KitePose::launch(&design, Vector3::zeros(), spec.direction);
            let kite = design
                .build(&pose, Vector3::zeros())
                .expect("the design builds");
            let id = sim.add_kite(&kite);
            sim.kite_mut(id).expect("just added").input = 1.0;
        }
        Workload::Bench(variant) => {
            sim.settings_mut().ground = false;
            sim.set_wind(WindState::new(spec, seed));
            sim.add_blueprint(&bench_kite(nodes, *variant));
        }
    }
    sim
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
    f.tick = dt * f64::from(SUBSTEPS);
    f.step = StepMode::Substeps(SUBSTEPS);
    f.integrator = integrator;
    let (mut app, first) = f.app();
    app.world_mut()
        .get_mut::<KiteSteering>(first)
        .unwrap()
        .input = 1.0;
    let design = design.with_nodes(nodes);
    for i in 1..count {
        spawn_steering_right(&mut app, &design, DVec3::new(0.0, 0.0, 20.0 * i as f64));
    }
    app
}

/// Spawns `design` anchored at `anchor` in the wind along +x, steering
/// right (full input).
pub fn spawn_steering_right(app: &mut App, design: &KiteDesign, anchor: DVec3) -> Entity {
    let world = app.world_mut();
    let kite = world
        .spawn_kite_design(design, anchor, DVec3::X)
        .expect("the design builds");
    world.entity_mut(kite).insert(KiteSteering::new(1.0));
    kite
}
