//! Obstacles in the game's world, through the plugin: any entity with an
//! `Obstacle` and a `Transform` is something the kites touch, contacts come
//! out as messages naming both, and a bad shape is refused naming the
//! entity and the field while everything else simulates on.

mod common;

use airtens::physics::wind::WindSpec;
use airtens::prelude::*;
use bevy::prelude::*;
use common::Flight;

fn still_air_flight() -> Flight {
    let mut f = Flight::new(common::reference_design(), 1.0);
    f.set_steps(2e-3, 8);
    f.wind = WindSpec {
        speed: 0.0,
        ..Default::default()
    };
    f
}

#[test]
fn a_kite_falls_onto_a_box_entity_and_rests_on_it() {
    let (mut app, kite) = still_air_flight().app();
    app.update();
    let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
    let lowest = parts
        .iter()
        .map(|p| common::particle(&app, *p).position.y)
        .fold(f64::MAX, f64::min);
    // A 40 x 2 x 40 m box whose top is 3 m below the kite's lowest point.
    let top = lowest - 3.0;
    let block = app
        .world_mut()
        .spawn((
            Name::new("crate"),
            Obstacle::new(ObstacleShape::cuboid(DVec3::new(20.0, 1.0, 20.0))),
            Transform::from_xyz(20.0, (top - 1.0) as f32, 0.0),
        ))
        .id();
    let tick = 2e-3 * 8.0;
    let mut contacts = 0;
    for _ in 0..(10.0 / tick) as usize {
        app.update();
        let messages = common::messages::<ObstacleContact>(&app);
        contacts += messages.iter().filter(|c| c.obstacle == block).count();
        assert!(common::messages::<SimulationError>(&app).is_empty());
    }
    assert!(contacts > 0, "no contact with the box");
    for p in &parts {
        let p = common::particle(&app, *p);
        assert!(
            p.position.y > top - 0.1,
            "sank into the box: {:?}",
            p.position
        );
        assert!(p.velocity.length() < 0.1, "still moving: {:?}", p.velocity);
    }
}

#[test]
fn a_bad_obstacle_is_refused_naming_the_entity_and_the_field() {
    let (mut app, kite) = still_air_flight().app();
    let bad = app
        .world_mut()
        .spawn((
            Name::new("broken pole"),
            Obstacle::new(ObstacleShape::Cylinder {
                radius: -0.05,
                half_length: 3.0,
            }),
            Transform::from_xyz(10.0, 3.0, 0.0),
        ))
        .id();
    app.update();
    let errors = common::messages::<SimulationError>(&app);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidObstacle);
    assert_eq!(errors[0].entity, bad);
    assert!(
        errors[0].message.contains("broken pole") && errors[0].message.contains("radius"),
        "{}",
        errors[0].message
    );
    for _ in 0..30 {
        app.update();
        assert!(common::messages::<SimulationError>(&app).is_empty());
    }
    // The kite fell on, finite.
    let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
    assert!(parts.iter().all(|p| {
        let p = common::particle(&app, *p);
        p.position.is_finite() && p.velocity.y.abs() > 0.0
    }));
}
