//! Ground contact, actuators, the tether reel and the simulation controls.

mod common;

use airtens::prelude::*;
use bevy::math::DVec3;
use common::*;

#[test]
fn dropped_particle_stays_above_the_ground_and_is_reported() {
    let mut app = headless_app(64.0, 16);
    let radius = 0.05;
    let ball = app
        .world_mut()
        .spawn(
            Particle::new(0.2, DVec3::new(0.0, 2.0, 0.0))
                .with_radius(radius)
                .with_velocity(DVec3::new(3.0, -4.0, 0.0)),
        )
        .id();
    let mut touched = 0;
    for _ in 0..64 * 3 {
        run(&mut app, 1);
        let p = particle(&app, ball);
        assert!(
            p.position.y >= radius - 1e-12,
            "below the ground: {}",
            p.position.y
        );
        touched += messages::<GroundContact>(&app)
            .iter()
            .filter(|c| c.entity == ball)
            .count();
    }
    assert!(touched > 0, "contacts are reported");
    let p = particle(&app, ball);
    // Friction stopped the slide; restitution 0.2 let it settle.
    assert!(p.velocity.length() < 1e-6, "at rest: {:?}", p.velocity);
    assert!((p.position.y - radius).abs() < 1e-9);
    assert!(
        p.position.x > 0.0 && p.position.x < 4.0,
        "slid a little: {}",
        p.position.x
    );
}

#[test]
fn cable_actuator_moves_at_its_speed_limit_and_stops_at_its_limit() {
    let mut app = headless_app(50.0, 10);
    {
        let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
        s.set_gravity(DVec3::ZERO);
    }
    let world = app.world_mut();
    let a = world
        .spawn(Particle {
            frozen: true,
            ..Particle::new(1.0, DVec3::new(0.0, 5.0, 0.0))
        })
        .id();
    let b = world
        .spawn(Particle {
            frozen: true,
            ..Particle::new(1.0, DVec3::new(2.0, 5.0, 0.0))
        })
        .id();
    let cable = world
        .spawn((
            Cable::new(
                Attachment::Particle(a),
                Attachment::Particle(b),
                2.0,
                100.0,
                0.0,
            ),
            CableActuator {
                target_length: 1.0,
                max_speed: 0.1,
                min_length: 1.5,
                max_length: 2.5,
            },
        ))
        .id();
    run(&mut app, 50); // 1 s at 0.1 m/s
    let c = app.world().get::<Cable>(cable).unwrap().clone();
    assert!((c.rest_length - 1.9).abs() < 1e-9, "{}", c.rest_length);
    assert!(
        (c.tension - 100.0 * 0.1).abs() < 1e-6,
        "tension {}",
        c.tension
    );
    run(&mut app, 50 * 10);
    assert_eq!(
        app.world().get::<Cable>(cable).unwrap().rest_length,
        1.5,
        "held at the limit"
    );
}

#[test]
fn tether_reels_in_and_out_and_never_pushes() {
    let mut app = headless_app(50.0, 10);
    app.world_mut()
        .resource_mut::<PhysicsSettings>()
        .set_gravity(DVec3::ZERO);
    let world = app.world_mut();
    let anchor = world.spawn(GroundAnchor::at(DVec3::ZERO)).id();
    let kite = world
        .spawn(Particle::new(1.0, DVec3::new(10.0, 0.5, 0.0)))
        .id();
    let tether = world
        .spawn(Tether {
            anchor,
            end: Attachment::Particle(kite),
            via: Vec::new(),
            diameter: 0.0,
            drag_coefficient: 1.2,
            rest_length: 12.0,
            stiffness: 1000.0,
            damping: 5.0,
            reel_rate: 0.0,
            max_reel_speed: 1.0,
            min_length: 5.0,
            max_length: 30.0,
            tension: 0.0,
            length: 0.0,
        })
        .id();
    run(&mut app, 10);
    assert_eq!(
        app.world().get::<Tether>(tether).unwrap().tension,
        0.0,
        "slack tether does not push"
    );
    assert_eq!(particle(&app, kite).velocity, DVec3::ZERO);
    // Reel in at 5 m/s (clamped to 1 m/s) for 4 s: 8 m paid out, and the line goes taut.
    app.world_mut().get_mut::<Tether>(tether).unwrap().reel_rate = -5.0;
    run(&mut app, 200);
    let t = app.world().get::<Tether>(tether).unwrap().clone();
    assert!((t.rest_length - 8.0).abs() < 1e-9, "{}", t.rest_length);
    assert!(
        particle(&app, kite).position.length() < 10.0,
        "pulled toward the anchor"
    );
}

#[test]
fn pause_single_step_and_time_scale() {
    let mut app = headless_app(50.0, 4);
    app.world_mut()
        .spawn(Particle::new(1.0, DVec3::new(0.0, 100.0, 0.0)));
    run(&mut app, 50);
    let clock = |app: &bevy::prelude::App| app.world().resource::<SimulationClock>().clone();
    assert_eq!(clock(&app).steps, 200);
    assert!((clock(&app).time - 1.0).abs() < 1e-12);
    app.world_mut().resource_mut::<PhysicsSettings>().paused = true;
    run(&mut app, 10);
    assert_eq!(clock(&app).steps, 200, "paused");
    app.world_mut()
        .resource_mut::<PhysicsSettings>()
        .single_step = true;
    run(&mut app, 3);
    assert_eq!(clock(&app).steps, 204, "one tick's worth of steps");
    assert!(
        !app.world().resource::<PhysicsSettings>().single_step,
        "request consumed"
    );
    {
        let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
        s.paused = false;
        s.time_scale = 0.5;
    }
    run(&mut app, 10);
    assert_eq!(clock(&app).steps, 224, "half speed: 2 steps per tick");
    app.world_mut().resource_mut::<PhysicsSettings>().time_scale = 2.5;
    run(&mut app, 10);
    assert_eq!(clock(&app).steps, 324, "2.5x: 10 steps per tick");
    assert!(
        (clock(&app).dt - 0.005).abs() < 1e-15,
        "the step itself never changes"
    );
}
