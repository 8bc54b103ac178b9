//! Only what the game changed goes into the engine: a tick with no change
//! takes no particle in, a change made anywhere in the frame (before the
//! physics or after its copy out) is taken in at the next tick, and touching
//! every particle without changing it gives the same trajectory bit for bit
//! (nothing the engine needs is left out of the copy out).

mod common;

use airtens::physics::structure::presets::{BenchVariant, bench_kite};
use airtens::plugin::PhysicsTimings;
use airtens::prelude::*;
use bevy::prelude::*;
use common::*;

/// The bench kite (N = 10) at one substep per 64 Hz tick, and one of its
/// particles.
fn kite_app() -> (App, Entity) {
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

fn taken_in(app: &App) -> usize {
    app.world().resource::<PhysicsTimings>().particles_taken_in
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
