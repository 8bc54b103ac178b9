//! Helpers shared by the headless integration tests.
#![allow(dead_code)]

use airtens::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

/// A headless app (`MinimalPlugins` and the plugin) whose every `update()`
/// runs exactly one fixed tick of `1 / hz` seconds with `substeps` substeps.
pub fn headless_app(hz: f64, substeps: u32) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
        .insert_resource(Time::<Fixed>::from_hz(hz))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    app.world_mut().resource_mut::<PhysicsSettings>().substeps = substeps;
    // The first update only initialises time; it runs no fixed tick.
    app.update();
    app
}

/// Runs `ticks` fixed ticks.
pub fn run(app: &mut App, ticks: usize) {
    for _ in 0..ticks {
        app.update();
    }
}

/// The particle of `entity`.
pub fn particle(app: &App, entity: Entity) -> Particle {
    app.world()
        .get::<Particle>(entity)
        .expect("particle")
        .clone()
}

/// Spawns a blueprint and applies the commands.
pub fn spawn(app: &mut App, blueprint: &Blueprint) -> Entity {
    let world = app.world_mut();
    let mut queue = bevy::ecs::world::CommandQueue::default();
    let root = {
        let mut commands = Commands::new(&mut queue, world);
        spawn_blueprint(&mut commands, blueprint)
    };
    queue.apply(world);
    root
}

/// Messages of type `M` sent so far that are still buffered.
pub fn messages<M: Message + Clone>(app: &App) -> Vec<M> {
    let m = app.world().resource::<Messages<M>>();
    m.iter_current_update_messages().cloned().collect()
}

/// Every particle of the app, in spawn order, with its name.
pub fn named_particles(app: &mut App) -> Vec<(String, Particle)> {
    let mut q = app.world_mut().query::<(&Name, &Particle)>();
    q.iter(app.world())
        .map(|(n, p)| (n.to_string(), p.clone()))
        .collect()
}

/// Every particle's position and velocity as bits, sorted: equal for two
/// apps exactly when their states are equal bit for bit.
pub fn state_bits(app: &mut App) -> Vec<[u64; 6]> {
    let world = app.world_mut();
    let mut q = world.query::<&Particle>();
    let mut out: Vec<[u64; 6]> = q
        .iter(world)
        .map(|p| {
            let (x, v) = (p.position, p.velocity);
            [x.x, x.y, x.z, v.x, v.y, v.z].map(f64::to_bits)
        })
        .collect();
    out.sort_unstable();
    out
}

/// The reference kite design from `assets/kites/`.
pub fn reference_design() -> airtens::physics::design::KiteDesign {
    airtens::physics::design::KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}
