//! Kite designs through Bevy's asset system: a game loads one with the
//! asset server and spawns it; a bad file, a missing one or a refused
//! request is logged and sent as a message, and the game goes on.

mod common;

use airtens::prelude::*;
use bevy::prelude::*;
use common::asset_app as game;

/// Updates until `done` or about five wall seconds.
fn update_until(app: &mut App, mut done: impl FnMut(&mut App) -> bool) -> bool {
    for _ in 0..500 {
        app.update();
        if done(app) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    false
}

#[test]
fn a_design_file_loads_through_the_asset_server_and_spawns_a_kite() {
    let mut app = game();
    let handle = app
        .world()
        .resource::<AssetServer>()
        .load::<KiteDesignAsset>("assets/kites/reference.kite.ron");
    let root = app.world_mut().spawn(SpawnKite::new(handle.clone())).id();
    // A second kite of the same design: smaller, placed by its Transform
    // 25 m across the wind.
    let small = app
        .world_mut()
        .spawn((
            SpawnKite::new(handle).with_size(2.9).with_nodes(5),
            Transform::from_xyz(0.0, 0.0, 25.0),
        ))
        .id();
    let spawned = update_until(&mut app, |app| {
        app.world().get::<Kite>(root).is_some() && app.world().get::<Kite>(small).is_some()
    });
    assert!(spawned, "the kites spawned");
    let other = app.world().get::<Kite>(small).unwrap().clone();
    assert_eq!((other.size, other.spine_nodes.len()), (2.9, 5));
    let anchor = app.world().get::<GroundAnchor>(other.anchor).unwrap();
    assert_eq!(anchor.position, DVec3::new(0.0, 0.0, 25.0));
    app.world_mut().entity_mut(small).despawn();
    let kite = app.world().get::<Kite>(root).unwrap().clone();
    assert_eq!(kite.design, "reference");
    assert_eq!(kite.spine_nodes.len(), 10);
    assert_eq!(kite.steering.len(), 4);
    let mass: f64 = kite
        .particles
        .iter()
        .map(|&e| common::particle(&app, e).mass)
        .sum();
    assert!((mass - 1.2).abs() < 1e-9, "{mass}");
    // Despawning the root removes every part.
    app.world_mut().entity_mut(root).despawn();
    app.update();
    let mut q = app.world_mut().query::<&Particle>();
    assert_eq!(q.iter(app.world()).count(), 0);
}

#[test]
fn a_bad_design_file_is_refused_and_the_game_keeps_running() {
    let mut app = game();
    let handle = app
        .world()
        .resource::<AssetServer>()
        .load::<KiteDesignAsset>("tests/data/bad.kite.ron");
    let root = app.world_mut().spawn(SpawnKite::new(handle.clone())).id();
    let given_up = update_until(&mut app, |app| app.world().get::<SpawnKite>(root).is_none());
    assert!(given_up, "the request was dropped");
    assert!(app.world().get::<Kite>(root).is_none());
    let state = app
        .world()
        .resource::<AssetServer>()
        .get_load_state(&handle);
    match state {
        Some(bevy::asset::LoadState::Failed(e)) => {
            let text = e.to_string();
            assert!(text.contains("bad.kite.ron"), "{text}");
            assert!(
                text.contains("rod 'spar'") && text.contains("`mass`"),
                "{text}"
            );
        }
        other => panic!("expected a failed load, got {other:?}"),
    }
    // The game hears of it: the entity, the file, the line and the field.
    let failed = failures(&mut app);
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert_eq!(failed[0].entity, root);
    let error = &failed[0].error;
    assert!(error.file.contains("bad.kite.ron"), "{error}");
    assert!(error.position.is_some(), "{error}");
    assert_eq!(error.field.as_deref(), Some("mass"), "{error}");
    // Still running.
    for _ in 0..10 {
        app.update();
    }
    assert!(failures(&mut app).is_empty(), "reported once");
}

/// The [`KiteSpawnFailed`] messages sent since the last call.
fn failures(app: &mut App) -> Vec<KiteSpawnFailed> {
    app.world_mut()
        .resource_mut::<Messages<KiteSpawnFailed>>()
        .drain()
        .collect()
}

#[test]
fn a_missing_design_file_and_a_refused_request_are_messages() {
    let mut app = game();
    let server = app.world().resource::<AssetServer>().clone();
    let missing = app
        .world_mut()
        .spawn(SpawnKite::new(server.load("tests/data/no-such.kite.ron")))
        .id();
    let given_up = update_until(&mut app, |app| {
        app.world().get::<SpawnKite>(missing).is_none()
    });
    assert!(given_up, "the request was dropped");
    let failed = failures(&mut app);
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert_eq!(failed[0].entity, missing);
    assert!(
        failed[0].error.file.contains("no-such.kite.ron"),
        "{}",
        failed[0].error
    );
    // A request on an entity that is a kite already is refused: the kite
    // stays as it was.
    let handle = server.load::<KiteDesignAsset>("assets/kites/reference.kite.ron");
    let kite = app.world_mut().spawn(SpawnKite::new(handle.clone())).id();
    assert!(update_until(&mut app, |app| app
        .world()
        .get::<Kite>(kite)
        .is_some()));
    let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
    app.world_mut()
        .entity_mut(kite)
        .insert(SpawnKite::new(handle).with_size(2.0));
    app.update();
    let failed = failures(&mut app);
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert_eq!(failed[0].entity, kite);
    assert!(
        failed[0].error.message.contains("a structure already"),
        "{}",
        failed[0].error
    );
    assert!(app.world().get::<SpawnKite>(kite).is_none());
    assert_eq!(app.world().get::<Kite>(kite).unwrap().particles, parts);
}
