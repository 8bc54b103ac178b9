//! Transform where a game expects it: the parts of a kite that follow the
//! engine (with `SyncTransform`, or something attached) have world-space
//! `GlobalTransform`s however its root is moved or turned (and the physics
//! does not notice the root at all), the others keep theirs untouched, and
//! an anchor moved by its `Transform` moves, with the move's velocity.

mod common;

use airtens::prelude::*;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use common::*;

/// A headless app with Bevy's transform propagation, one 64 Hz tick per
/// update, and the reference kite anchored at the origin, every part of it
/// following the engine (its `Transform`, and a particle's state).
fn kite_app() -> (App, Entity) {
    let (mut app, root) = plain_kite_app();
    let parts: Vec<Entity> = app
        .world_mut()
        .query_filtered::<Entity, With<BlueprintPart>>()
        .iter(app.world())
        .collect();
    assert!(parts.len() > 20, "{} parts", parts.len());
    for part in parts {
        app.world_mut().entity_mut(part).insert(SyncTransform);
    }
    sync_particles(&mut app);
    (app, root)
}

/// [`kite_app`] with no part marked.
fn plain_kite_app() -> (App, Entity) {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin, AirtensPlugin::default()))
        .insert_resource(Time::<Fixed>::from_hz(64.0))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    app.update();
    let root = app
        .world_mut()
        .spawn_kite_design(&reference_design(), DVec3::ZERO, DVec3::X)
        .unwrap();
    (app, root)
}

/// Every part's world translation (particles, rods, foils, anchors), by
/// entity, and the physics' state bits.
fn world_placement(app: &mut App) -> (Vec<(Entity, Vec3)>, Vec<[u64; 6]>) {
    let mut q = app.world_mut().query_filtered::<(Entity, &GlobalTransform), Or<(
        With<Particle>,
        With<Rod>,
        With<Foil>,
        With<GroundAnchor>,
    )>>();
    let mut placed: Vec<(Entity, Vec3)> = q
        .iter(app.world())
        .map(|(e, g)| (e, g.translation()))
        .collect();
    placed.sort_by_key(|p| p.0);
    (placed, state_bits(app))
}

#[test]
fn parts_are_placed_in_the_world_under_a_moved_and_turned_root() {
    let (mut still, _) = kite_app();
    let (mut moved, root) = kite_app();
    run(&mut still, 20);
    run(&mut moved, 10);
    *moved.world_mut().get_mut::<Transform>(root).unwrap() = Transform::from_xyz(7.0, 1.0, -3.0)
        .with_rotation(Quat::from_euler(EulerRot::YXZ, 0.7, 0.2, -0.1));
    run(&mut moved, 10);
    let (a, bits_a) = world_placement(&mut still);
    let (b, bits_b) = world_placement(&mut moved);
    assert_eq!(bits_a, bits_b, "the physics does not see the root");
    assert_eq!(a.len(), b.len());
    for ((e, x), (_, y)) in a.iter().zip(&b) {
        assert!(x.distance(*y) < 1e-3, "{e}: {x} against {y}");
    }
    // Each particle where its state says, each rod at its nodes' centroid.
    let mut particles = moved.world_mut().query::<(&Particle, &GlobalTransform)>();
    for (p, g) in particles.iter(moved.world()) {
        assert!(g.translation().distance(p.position.as_vec3()) < 1e-3);
    }
    let world = moved.world();
    let kite = world.get::<Kite>(root).unwrap();
    let nodes = &kite.spine_nodes;
    let centre = nodes
        .iter()
        .map(|&n| world.get::<Particle>(n).unwrap().position)
        .sum::<DVec3>()
        / nodes.len() as f64;
    let spine = world.get::<GlobalTransform>(kite.spine).unwrap();
    assert!(spine.translation().distance(centre.as_vec3()) < 1e-3);
    let along = (world
        .get::<Particle>(nodes[nodes.len() - 1])
        .unwrap()
        .position
        - world.get::<Particle>(nodes[0]).unwrap().position)
        .normalize()
        .as_vec3();
    assert!(
        spine.up().dot(along) > 0.9999,
        "the spine's Y runs along it"
    );
}

#[test]
fn an_anchor_moved_by_its_transform_moves_with_that_velocity() {
    let (mut app, root) = kite_app();
    run(&mut app, 5);
    let anchor = app.world().get::<Kite>(root).unwrap().anchor;
    app.world_mut()
        .get_mut::<Transform>(anchor)
        .unwrap()
        .translation = Vec3::new(0.5, 0.0, 0.0);
    run(&mut app, 1);
    let a = app.world().get::<GroundAnchor>(anchor).unwrap().clone();
    assert_eq!(a.position, DVec3::new(0.5, 0.0, 0.0));
    assert!(
        (a.velocity - DVec3::new(32.0, 0.0, 0.0)).length() < 1e-9,
        "{a:?}"
    );
    // Left alone, it rests where it was put.
    run(&mut app, 2);
    let a = app.world().get::<GroundAnchor>(anchor).unwrap().clone();
    assert_eq!(
        (a.position, a.velocity),
        (DVec3::new(0.5, 0.0, 0.0), DVec3::ZERO)
    );
    let engine = app.world().resource::<PhysicsEngine>();
    let (_, t) = engine.simulation().tethers().next().unwrap();
    assert_eq!(t.anchor.x, 0.5, "the engine has it");
}

#[test]
fn only_the_parts_that_follow_the_engine_are_placed() {
    let (mut app, root) = plain_kite_app();
    let world = app.world();
    let kite = world.get::<Kite>(root).unwrap();
    let (synced, attached, left) = (
        kite.spine_nodes[2],
        kite.spine_nodes[5],
        kite.spine_nodes[8],
    );
    let spar = kite.spar;
    let spawned = world.get::<Particle>(left).unwrap().clone();
    app.world_mut().entity_mut(synced).insert(SyncTransform);
    // Something attached to a particle: a light on the wing tip, say.
    app.world_mut()
        .spawn((Transform::default(), ChildOf(attached)));
    run(&mut app, 20);
    let world = app.world();
    let at = |e: Entity| world.get::<GlobalTransform>(e).unwrap().translation();
    let engine = world.resource::<PhysicsEngine>();
    let state = |e: Entity| engine.particle(e).unwrap().position.as_vec3();
    for followed in [synced, attached] {
        assert!(at(followed).distance(state(followed)) < 1e-3, "{followed}");
    }
    // The rest keep the Transform they were spawned with, and (without
    // SyncParticle) the state they were spawned with; the engine has theirs.
    assert_eq!(world.get::<Transform>(left).unwrap(), &Transform::default());
    assert!(state(left).length() > 5.0, "the kite flew: {}", state(left));
    assert_eq!(world.get::<Particle>(left).unwrap(), &spawned);
    let moved = spawned.position.as_vec3().distance(state(left));
    assert!(moved > 1e-2, "it moved {moved} m");
    assert_eq!(world.get::<Transform>(spar).unwrap(), &Transform::default());
    assert!(world.get::<BlueprintPart>(left).is_some());
}
