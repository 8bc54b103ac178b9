//! The engine follows the world's changes: kites added one at a time give
//! the same world, bit for bit, as all of them built at once from every
//! component; a despawned kite leaves the others flying; a removal that
//! leaves an element naming what went is refused as before.

mod common;

use airtens::plugin::PhysicsTimings;
use airtens::prelude::*;
use bevy::math::DVec3;
use bevy::prelude::*;
use common::*;

/// A paused headless app (one substep per 64 Hz tick, one thread).
fn paused_app() -> App {
    let mut app = headless_app(64.0, 1);
    let mut settings = app.world_mut().resource_mut::<PhysicsSettings>();
    settings.paused = true;
    settings.islands = false;
    app
}

/// Spawns kite `i` (anchored `20 i` m across the wind) and a pole beside it.
fn spawn_kite(app: &mut App, i: usize) -> Entity {
    let anchor = DVec3::new(0.0, 0.0, 20.0 * i as f64);
    let world = app.world_mut();
    world.spawn((
        Obstacle::new(ObstacleShape::cylinder(0.1, 2.0)),
        Transform::from_xyz(-5.0, 2.0, 20.0 * i as f32),
    ));
    let kite = world
        .spawn_kite_design(&reference_design().with_nodes(8), anchor, DVec3::X)
        .unwrap();
    world.get_mut::<KiteSteering>(kite).unwrap().set(0.5);
    kite
}

fn unpause_and_fly(app: &mut App, ticks: usize) -> Vec<[u64; 6]> {
    app.world_mut().resource_mut::<PhysicsSettings>().paused = false;
    run(app, ticks);
    state_bits(app)
}

#[test]
fn kites_added_one_at_a_time_equal_a_world_built_at_once() {
    let mut one_by_one = paused_app();
    for i in 0..3 {
        spawn_kite(&mut one_by_one, i);
        run(&mut one_by_one, 1);
    }
    let mut at_once = paused_app();
    let kites: Vec<Entity> = (0..3).map(|i| spawn_kite(&mut at_once, i)).collect();
    run(&mut at_once, 1);
    // Insert a rod over itself: the engine is built again from every
    // component.
    let spine = at_once.world().get::<Kite>(kites[1]).unwrap().spine;
    let rod = at_once.world().get::<Rod>(spine).unwrap().clone();
    at_once.world_mut().entity_mut(spine).insert(rod);
    run(&mut at_once, 1);
    assert_eq!(
        unpause_and_fly(&mut one_by_one, 120),
        unpause_and_fly(&mut at_once, 120)
    );
}

#[test]
fn a_despawned_kite_leaves_the_others_flying() {
    let mut app = paused_app();
    let kites: Vec<Entity> = (0..3).map(|i| spawn_kite(&mut app, i)).collect();
    app.world_mut().resource_mut::<PhysicsSettings>().paused = false;
    run(&mut app, 60);
    let all = app.world().resource::<PhysicsTimings>().particles;
    app.world_mut().entity_mut(kites[1]).despawn();
    run(&mut app, 60);
    let left = app.world().resource::<PhysicsTimings>().particles;
    assert_eq!(left * 3, all * 2, "one kite's particles went");
    assert!(messages::<SimulationError>(&app).is_empty());
    for &k in [kites[0], kites[2]].iter() {
        let sample = app.world().get::<KiteSample>(k).unwrap();
        assert!(
            sample.time > 1.8 && sample.tether_tension > 0.0,
            "{sample:?}"
        );
    }
    // And one added after it flies too.
    let late = spawn_kite(&mut app, 5);
    run(&mut app, 60);
    assert!(app.world().get::<KiteSample>(late).unwrap().tether_tension > 0.0);
}

#[test]
fn removing_a_particle_a_rod_still_names_refuses_the_rod() {
    let mut app = paused_app();
    let kite = spawn_kite(&mut app, 0);
    run(&mut app, 1);
    let node = app.world().get::<Kite>(kite).unwrap().spar_nodes[2];
    app.world_mut().entity_mut(node).remove::<Particle>();
    run(&mut app, 1);
    let errors = messages::<SimulationError>(&app);
    assert!(
        errors
            .iter()
            .any(|e| e.kind == ErrorKind::MissingReference && e.message.contains("spar")),
        "{errors:?}"
    );
}
