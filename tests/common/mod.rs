//! Helpers shared by the headless integration tests: the harness's apps
//! and flights, and a few readers.
#![allow(dead_code)]

use airtens::prelude::*;
#[allow(unused_imports)]
pub use airtens_harness::{
    Flight, FlightRecord, Workload, bench_app, healthy, many_kites_app, run, spawn_steering_right,
    state_bits, state_hash, steady_turn, turn,
};
use bevy::prelude::*;

/// A headless app whose every `update()` runs one fixed tick of `1 / hz`
/// seconds with `substeps` substeps.
pub fn headless_app(hz: f64, substeps: u32) -> App {
    airtens_harness::headless_app(1.0 / hz, substeps)
}

/// The particle of `entity` with its live state, as the engine has it (a
/// blueprint's part without `SyncParticle` keeps only its spawn state in its
/// component); before the engine has it, its component.
pub fn particle(app: &App, entity: Entity) -> Particle {
    app.world()
        .resource::<PhysicsEngine>()
        .particle(entity)
        .or_else(|| app.world().get::<Particle>(entity).cloned())
        .expect("particle")
}

/// Gives every blueprint part's particle [`SyncParticle`]: their components
/// follow the engine from the next tick.
pub fn sync_particles(app: &mut App) {
    let world = app.world_mut();
    let parts: Vec<Entity> = world
        .query_filtered::<Entity, (With<Particle>, With<BlueprintPart>)>()
        .iter(world)
        .collect();
    for e in parts {
        world.entity_mut(e).insert(SyncParticle);
    }
}

/// Spawns a blueprint.
pub fn spawn(app: &mut App, blueprint: &Blueprint) -> Entity {
    app.world_mut().spawn_blueprint(blueprint)
}

/// Messages of type `M` sent so far that are still buffered.
pub fn messages<M: Message + Clone>(app: &App) -> Vec<M> {
    let m = app.world().resource::<Messages<M>>();
    m.iter_current_update_messages().cloned().collect()
}

/// Every particle of the app, in spawn order, with its name and its live
/// state (see [`particle`]).
pub fn named_particles(app: &mut App) -> Vec<(String, Particle)> {
    let mut q = app
        .world_mut()
        .query_filtered::<(Entity, &Name), With<Particle>>();
    let named: Vec<(Entity, String)> = q
        .iter(app.world())
        .map(|(e, n)| (e, n.to_string()))
        .collect();
    named
        .into_iter()
        .map(|(e, n)| (n, particle(app, e)))
        .collect()
}

/// The reference kite design from `assets/kites/`.
pub fn reference_design() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}

/// The components and resources of our crates in `app`'s world (all that
/// have been used so far) that are not registered for reflection with their
/// `ReflectComponent` or `ReflectResource`. Start the app with an empty
/// `AppTypeRegistry` so that only explicit registrations count (Bevy's
/// `reflect_auto_register` would register every `Reflect` type).
pub fn unregistered_types(app: &App) -> (usize, Vec<String>) {
    use bevy::ecs::reflect::{ReflectComponent, ReflectResource};
    let world = app.world();
    let registry = world.resource::<AppTypeRegistry>().read();
    let ours = ["bevy_airtens::", "bevy_airtens_render::", "airtens::"];
    let mut seen = 0;
    let missing = world
        .components()
        .iter_registered()
        .filter_map(|info| {
            let name = info.name().to_string();
            if !ours.iter().any(|p| name.starts_with(p)) {
                return None;
            }
            seen += 1;
            let registered = info
                .type_id()
                .and_then(|t| registry.get(t))
                .is_some_and(|r| {
                    r.data::<ReflectComponent>().is_some() || r.data::<ReflectResource>().is_some()
                });
            (!registered).then_some(name)
        })
        .collect();
    (seen, missing)
}

/// The examples' `DefaultPlugins` with the window, winit and the GPU off (so
/// it runs in a test), the simulation and the render plugin, one fixed tick
/// per update, built and finished. Its type registry starts empty (see
/// [`unregistered_types`]).
pub fn default_plugins_app() -> App {
    use bevy::render::RenderPlugin;
    use bevy::render::settings::WgpuSettings;
    use bevy::window::ExitCondition;
    use bevy::winit::WinitPlugin;
    let mut app = App::new();
    app.insert_resource(AppTypeRegistry::default());
    app.add_plugins((
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                ..default()
            })
            .set(RenderPlugin {
                render_creation: WgpuSettings {
                    backends: None,
                    ..default()
                }
                .into(),
                ..default()
            })
            .disable::<WinitPlugin>()
            .disable::<bevy::log::LogPlugin>(),
        AirtensPlugin::default(),
        bevy_airtens_render::AirtensRenderPlugin::default(),
        bevy_airtens_render::KiteCameraPlugin,
    ))
    .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1));
    while app.plugins_state() == bevy::app::PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
    app
}

/// A game's app: `MinimalPlugins`, an asset server rooted at the repository,
/// the simulation and the kite design assets; one fixed tick per update.
pub fn asset_app() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        bevy::asset::AssetPlugin {
            file_path: env!("CARGO_MANIFEST_DIR").to_string(),
            ..Default::default()
        },
        AirtensPlugin::default(),
        KiteAssetPlugin,
    ))
    .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1));
    app
}
