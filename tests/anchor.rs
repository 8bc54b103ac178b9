//! A player holds the line: an anchor that follows an entity moves with it,
//! and the tethers' pull on it is published after every tick.

mod common;

use airtens::prelude::*;
use bevy::prelude::*;
use common::Flight;

#[test]
fn an_anchor_follows_its_holder_and_feels_the_pull() {
    let mut f = Flight::new(common::reference_design(), 1.0);
    f.set_steps(4e-3, 4);
    let (mut app, kite) = f.app();
    let anchor = app.world().get::<Kite>(kite).unwrap().anchor;
    let tether = app.world().get::<Kite>(kite).unwrap().tether;
    let player = app
        .world_mut()
        .spawn(Transform::from_xyz(0.0, 0.0, 0.0))
        .id();
    app.world_mut().entity_mut(anchor).insert(AnchorFollows {
        target: player,
        offset: DVec3::new(0.0, 1.0, 0.0),
    });
    // Fly 10 s, then walk downwind at 1 m/s for 5 s.
    let tick = f.tick;
    for _ in 0..(10.0 / tick) as usize {
        app.update();
    }
    let still = *app.world().get::<AnchorPull>(anchor).unwrap();
    for k in 0..(5.0 / tick) as usize {
        let x = (k + 1) as f32 * tick as f32;
        app.world_mut()
            .get_mut::<Transform>(player)
            .unwrap()
            .translation
            .x = x;
        app.update();
    }
    let a = app.world().get::<GroundAnchor>(anchor).unwrap().clone();
    assert!(
        (a.position - DVec3::new(5.0, 1.0, 0.0)).length() < 0.05,
        "{:?}",
        a.position
    );
    assert!((a.velocity.x - 1.0).abs() < 1e-3, "{:?}", a.velocity);
    // The pull is the tether's tension, toward the kite.
    let pull = *app.world().get::<AnchorPull>(anchor).unwrap();
    let t = app.world().get::<Tether>(tether).unwrap().clone();
    assert!(pull.tension > 50.0 && (pull.tension - t.tension).abs() < 1e-9);
    assert!((pull.force.length() - t.tension).abs() < 1e-6 * t.tension);
    let sample = app.world().get::<KiteSample>(kite).unwrap().clone();
    assert!(pull.force.normalize().dot(sample.tether().normalize()) > 0.999);
    // Walking downwind takes wind off the kite: less pull than standing.
    assert!(
        pull.tension < still.tension,
        "{} walking, {} still",
        pull.tension,
        still.tension
    );
}
