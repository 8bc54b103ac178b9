//! Only what the game changed goes into the engine: a tick with no change
//! takes no particle in, a change made anywhere in the frame (before the
//! physics or after its copy out) is taken in at the next tick, and touching
//! every particle without changing it gives the same trajectory bit for bit
//! (nothing the engine needs is left out of the copy out).

mod common;

use airtens::physics::structure::presets::{BenchVariant, bench_kite};
use airtens::plugin::PhysicsTimings;
use airtens::prelude::*;
use bevy::math::DVec3;
use bevy::prelude::*;
use common::*;

/// The bench kite (N = 10) at one substep per 64 Hz tick, and one of its
/// particles, its state written back ([`SyncParticle`]).
fn kite_app() -> (App, Entity) {
    let (mut app, node) = unsynced_kite_app();
    app.world_mut().entity_mut(node).insert(SyncParticle);
    (app, node)
}

/// The same, the particle's state not written back (a blueprint part's
/// default).
fn unsynced_kite_app() -> (App, Entity) {
    let mut app = headless_app(64.0, 1);
    spawn(&mut app, &bench_kite(10, BenchVariant::Spec));
    let mut q = app.world_mut().query::<(Entity, &Name, &Particle)>();
    let node = q
        .iter(app.world())
        .find(|(_, n, _)| n.as_str() == "spine[4]")
        .map(|(e, _, _)| e)
        .unwrap();
    (app, node)
}

#[test]
fn a_part_without_sync_particle_keeps_its_spawn_state_and_takes_only_what_the_game_wrote() {
    let (mut app, node) = unsynced_kite_app();
    let spawned = app.world().get::<Particle>(node).unwrap().clone();
    run(&mut app, 20);
    // The engine moved on; the component kept its spawn state.
    let live = particle(&app, node);
    assert!((live.position - spawned.position).length() > 1e-3);
    assert_eq!(app.world().get::<Particle>(node).unwrap(), &spawned);
    // A push written into the stale component is taken in without taking
    // the stale position, velocity or frozen flag back with it.
    let (mut alone, _) = unsynced_kite_app();
    run(&mut alone, 20);
    app.world_mut()
        .get_mut::<Particle>(node)
        .unwrap()
        .external_force
        .y = 1e-9;
    run(&mut app, 1);
    run(&mut alone, 1);
    assert_eq!(taken_in(&app), 1);
    let apart = (particle(&app, node).position - particle(&alone, node).position).length();
    assert!(
        apart < 1e-6,
        "teleported back to its spawn state: {apart} m"
    );
    // A position written into it teleports it (5 cm up, against the twin).
    let to = particle(&app, node).position + DVec3::new(0.0, 0.05, 0.0);
    app.world_mut().get_mut::<Particle>(node).unwrap().position = to;
    run(&mut app, 1);
    run(&mut alone, 1);
    let up = particle(&app, node).position.y - particle(&alone, node).position.y;
    // (Its rod pulls it most of the way back within the tick; not taken in,
    // it would be within a micrometre of its twin, as above.)
    assert!(up > 5e-3, "not taken in: {up} m above its twin");
    // With SyncParticle its component follows the engine again.
    app.world_mut().entity_mut(node).insert(SyncParticle);
    run(&mut app, 1);
    assert_eq!(
        app.world().get::<Particle>(node).unwrap().position,
        particle(&app, node).position
    );
}

fn taken_in(app: &App) -> usize {
    app.world().resource::<PhysicsTimings>().particles_taken_in
}

#[test]
fn a_world_laid_out_whole_again_carries_the_parts_state_over() {
    let (mut app, node) = unsynced_kite_app();
    let (mut alone, _) = unsynced_kite_app();
    run(&mut app, 20);
    run(&mut alone, 20);
    let spawned = app.world().get::<Particle>(node).unwrap().position;
    // A cable inserted again over itself lays the world out whole from the
    // components, whose particle states are stale.
    let world = app.world_mut();
    let (cable, c) = world
        .query::<(Entity, &Cable)>()
        .iter(world)
        .map(|(e, c)| (e, c.clone()))
        .next()
        .unwrap();
    world.entity_mut(cable).insert(c);
    run(&mut app, 1);
    run(&mut alone, 1);
    let (here, there) = (
        particle(&app, node).position,
        particle(&alone, node).position,
    );
    assert!(
        (here - there).length() < 1e-6,
        "{here} against {there} (spawned at {spawned})"
    );
    assert!((here - spawned).length() > 1e-2);
}

#[test]
fn a_tick_takes_in_only_the_particles_the_game_changed() {
    let (mut app, node) = kite_app();
    run(&mut app, 3);
    assert_eq!(taken_in(&app), 0, "nothing changed");
    // Changed between frames (as from `Update`), against the same kite
    // left alone.
    let (mut alone, _) = kite_app();
    run(&mut alone, 4);
    app.world_mut()
        .get_mut::<Particle>(node)
        .unwrap()
        .velocity
        .y += 2.0;
    run(&mut app, 1);
    assert_eq!(taken_in(&app), 1);
    let moved = particle(&app, node).position.y - particle(&alone, node).position.y;
    assert!(moved > 1e-3, "the kick was taken in: {moved}");
    run(&mut app, 1);
    assert_eq!(taken_in(&app), 0);
    // Changed by a system after the copy out, every tick.
    app.add_systems(
        FixedUpdate,
        (move |mut q: Query<&mut Particle>| {
            q.get_mut(node).unwrap().external_force.y = 0.5;
        })
        .after(AirtensSystems::Writeback),
    );
    run(&mut app, 2);
    assert_eq!(taken_in(&app), 1);
}

#[test]
fn touching_every_particle_changes_nothing() {
    let bits = |touch: bool| {
        let (mut app, _) = kite_app();
        if touch {
            app.add_systems(
                FixedUpdate,
                (|mut q: Query<&mut Particle>| {
                    for mut p in &mut q {
                        p.set_changed();
                    }
                })
                .before(AirtensSystems::Prepare),
            );
        }
        run(&mut app, 200);
        let n = app.world().resource::<PhysicsTimings>().particles;
        assert_eq!(taken_in(&app), if touch { n } else { 0 });
        state_bits(&mut app)
    };
    assert_eq!(bits(true), bits(false));
}
