//! Determinism, non-finite states, bad references and despawning.

mod common;

use airtens::physics::structure::presets::{BenchVariant, bench_kite};
use airtens::prelude::*;
use bevy::math::DVec3;
use bevy::prelude::*;
use common::*;

/// The bench kite (N = 10, spec constants) in the report's noisy wind.
fn kite_app(seed: u64) -> (App, Entity) {
    let mut app = headless_app(64.0, 40);
    app.world_mut().resource_mut::<PhysicsSettings>().ground = false;
    app.insert_resource(
        Wind::default()
            .with_model(WindModel::UniformSpeed { min: 5.0, max: 7.0 })
            .with_seed(seed),
    );
    let root = spawn(&mut app, &bench_kite(10, BenchVariant::Spec));
    (app, root)
}

fn positions(app: &mut App) -> Vec<[u64; 3]> {
    named_particles(app)
        .iter()
        .map(|(_, p)| p.position.to_array().map(f64::to_bits))
        .collect()
}

#[test]
fn two_identical_apps_give_bit_identical_trajectories() {
    let (mut a, _) = kite_app(11);
    let (mut b, _) = kite_app(11);
    // An unrelated entity spawned and despawned first shifts entity indices in
    // one app only; the simulation must not care.
    let junk = b.world_mut().spawn(Name::new("junk")).id();
    b.world_mut().despawn(junk);
    run(&mut a, 640);
    run(&mut b, 640);
    assert!((a.world().resource::<SimulationClock>().time - 10.0).abs() < 1e-9);
    let (pa, pb) = (positions(&mut a), positions(&mut b));
    assert_eq!(pa, pb);
    // A different seed gives a different flight.
    let (mut c, _) = kite_app(12);
    run(&mut c, 640);
    assert_ne!(pa, positions(&mut c));
    assert!(
        named_particles(&mut a)
            .iter()
            .all(|(_, p)| !p.frozen && p.position.is_finite())
    );
}

#[test]
fn non_finite_state_freezes_only_its_structure_and_names_it() {
    let (mut app, _) = kite_app(1);
    let ball = app
        .world_mut()
        .spawn((
            Name::new("ball"),
            Particle::new(1.0, DVec3::new(50.0, 10.0, 0.0)),
        ))
        .id();
    // (Every part's component follows the engine, to check the freeze
    // reaches them.)
    sync_particles(&mut app);
    run(&mut app, 10);
    let mut q = app.world_mut().query::<(Entity, &Name, &mut Particle)>();
    let victim = q
        .iter_mut(app.world_mut())
        .find(|(_, n, _)| n.as_str() == "spine[4]")
        .map(|(e, _, mut p)| {
            p.velocity.x = f64::NAN;
            e
        })
        .unwrap();
    run(&mut app, 1);
    let drained: Vec<SimulationError> = app
        .world_mut()
        .resource_mut::<Messages<SimulationError>>()
        .drain()
        .collect();
    assert_eq!(drained.len(), 1, "{drained:?}");
    assert_eq!(drained[0].entity, victim);
    // The same as a message about the structure: the kite's root entity.
    let frozen: Vec<StructureFrozen> = app
        .world_mut()
        .resource_mut::<Messages<StructureFrozen>>()
        .drain()
        .collect();
    assert_eq!(frozen.len(), 1, "{frozen:?}");
    let root = app.world().get::<ChildOf>(victim).unwrap().parent();
    assert!(app.world().get::<Structure>(root).is_some());
    assert_eq!((frozen[0].structure, frozen[0].particle), (root, victim));
    assert_eq!(frozen[0].kind, ErrorKind::GivenNonFinite);
    assert_eq!(frozen[0].message, drained[0].message);
    assert!(
        drained[0].message.contains("'bench kite'"),
        "{}",
        drained[0].message
    );
    assert!(
        drained[0].message.contains("spine[4]"),
        "{}",
        drained[0].message
    );
    run(&mut app, 5);
    assert!(
        app.world_mut()
            .resource_mut::<Messages<SimulationError>>()
            .drain()
            .next()
            .is_none(),
        "reported once"
    );
    // The kite is frozen and finite, in components and in Transform.
    let mut q = app.world_mut().query::<(&Name, &Particle, &Transform)>();
    for (name, p, t) in q.iter(app.world()) {
        assert!(p.position.is_finite() && p.velocity.is_finite(), "{name}");
        assert!(t.translation.is_finite(), "{name}");
        if name.as_str() != "ball" {
            assert!(p.frozen, "{name} frozen");
        }
    }
    // The unrelated ball keeps falling.
    let y0 = particle(&app, ball).position.y;
    run(&mut app, 5);
    assert!(particle(&app, ball).position.y < y0);
    assert!(!particle(&app, ball).frozen);
}

#[test]
fn element_with_a_missing_end_is_reported_and_skipped() {
    let mut app = headless_app(64.0, 4);
    let world = app.world_mut();
    let p = world
        .spawn(Particle::new(1.0, DVec3::new(0.0, 5.0, 0.0)))
        .id();
    let not_a_particle = world.spawn(Name::new("lamp post")).id();
    let cable = world
        .spawn((
            Name::new("guy"),
            Cable::new(
                Attachment::Particle(p),
                Attachment::Particle(not_a_particle),
                1.0,
                10.0,
                0.0,
            ),
        ))
        .id();
    run(&mut app, 2);
    let errors: Vec<SimulationError> = app
        .world_mut()
        .resource_mut::<Messages<SimulationError>>()
        .drain()
        .collect();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].entity, cable);
    assert!(
        errors[0].message.contains("'guy'") && errors[0].message.contains("'lamp post'"),
        "{}",
        errors[0].message
    );
    // The particle still falls.
    assert!(particle(&app, p).position.y < 5.0);
}

#[test]
fn despawning_a_structure_removes_all_its_parts() {
    let (mut app, root) = kite_app(3);
    run(&mut app, 5);
    let simulated = |app: &App| {
        app.world()
            .resource::<PhysicsEngine>()
            .simulation()
            .simulated_particles()
    };
    assert_eq!(simulated(&app), 20);
    app.world_mut().entity_mut(root).despawn();
    run(&mut app, 5);
    assert_eq!(simulated(&app), 0);
    let mut q = app.world_mut().query::<&Particle>();
    assert_eq!(q.iter(app.world()).count(), 0);
}
