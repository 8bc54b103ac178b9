//! avian3d interop (the plugin's feature `avian`, on for every test), headless: a kite falling onto an avian
//! static collider rests on it with no component of ours on the collider,
//! and a crate on avian's floor tied to a flying kite is dragged downwind.

mod common;

use airtens::physics::wind::WindSpec;
use airtens::plugin::avian::{AirtensAvianPlugin, AvianObstacle};
use airtens::prelude::*;
use avian3d::prelude::{Collider, Friction, Mass, PhysicsPlugins, RigidBody};
use bevy::prelude::*;
use common::Flight;

/// The flight's headless app with avian's plugins and ours: every update
/// one fixed tick (avian steps in `FixedPostUpdate` after our tick).
fn with_avian(flight: &Flight) -> (App, Entity) {
    let tick = std::time::Duration::from_secs_f64(flight.tick);
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        AirtensPlugin::default(),
        PhysicsPlugins::default(),
        AirtensAvianPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_duration(tick))
    .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1))
    .insert_resource(
        Wind::from_spec(&flight.wind, flight.seed).with_ramp_up(flight.design.launch.wind_ramp),
    );
    let mut virtual_time = app.world_mut().resource_mut::<Time<Virtual>>();
    let cap = virtual_time.max_delta().max(tick);
    virtual_time.set_max_delta(cap);
    app.world_mut().resource_mut::<PhysicsSettings>().step = flight.step;
    // Tests drive `update` themselves: finish the plugins as `run` would
    // (avian sets up its diagnostics there).
    app.finish();
    app.cleanup();
    app.update();
    let kite = app
        .world_mut()
        .spawn_kite_design(&flight.design, DVec3::ZERO, DVec3::X)
        .expect("the reference design builds");
    (app, kite)
}

#[test]
fn a_kite_falls_onto_an_avian_static_collider_and_rests_on_it() {
    let mut f = Flight::new(common::reference_design(), 1.0);
    f.set_steps(2e-3, 8);
    f.wind = WindSpec {
        speed: 0.0,
        ..Default::default()
    };
    let (mut app, kite) = with_avian(&f);
    app.update();
    let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
    let lowest = parts
        .iter()
        .map(|p| common::particle(&app, *p).position.y)
        .fold(f64::MAX, f64::min);
    // A 40 x 2 x 40 m slab whose top is 3 m below the kite: only avian's
    // components.
    let top = lowest - 3.0;
    let slab = app
        .world_mut()
        .spawn((
            RigidBody::Static,
            Collider::cuboid(40.0, 2.0, 40.0),
            Transform::from_xyz(20.0, (top - 1.0) as f32, 0.0),
        ))
        .id();
    let tick = 2e-3 * 8.0;
    let mut contacts = 0;
    for _ in 0..(10.0 / tick) as usize {
        app.update();
        let messages = common::messages::<ObstacleContact>(&app);
        contacts += messages.iter().filter(|c| c.obstacle == slab).count();
        assert!(common::messages::<SimulationError>(&app).is_empty());
    }
    assert!(app.world().get::<AvianObstacle>(slab).is_some());
    assert!(contacts > 0, "no contact with the slab");
    for p in &parts {
        let p = common::particle(&app, *p);
        assert!(p.position.y > top - 0.1, "sank into it: {:?}", p.position);
        assert!(p.velocity.length() < 0.05, "still moving: {:?}", p.velocity);
    }
    let state = **app.world().get::<KiteFlight>(kite).unwrap();
    assert!(state.caught(), "held off the ground by the slab: {state:?}");
}

#[test]
fn a_crate_tied_to_the_kite_is_dragged_downwind_across_avian_floor() {
    let f = Flight::new(common::reference_design(), 1.0);
    let (mut app, kite) = with_avian(&f);
    // avian's floor and a 50 kg crate on it, slippery enough to slide under
    // the kite's pull (about 240 N at 56 degrees).
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::half_space(Vec3::Y),
        Friction::new(0.2),
        Transform::default(),
    ));
    let crate_ = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::cuboid(0.6, 0.6, 0.6),
            Mass(50.0),
            Friction::new(0.2),
            Transform::from_xyz(0.0, 0.3, 0.0),
        ))
        .id();
    let anchor = app.world().get::<Kite>(kite).unwrap().anchor;
    app.world_mut().entity_mut(anchor).insert(AnchorFollows {
        target: crate_,
        offset: DVec3::new(0.0, 0.3, 0.0),
    });
    let tick = f.tick;
    let mut pulled = 0.0f64;
    for _ in 0..(12.0 / tick) as usize {
        app.update();
        pulled = pulled.max(app.world().get::<AnchorPull>(anchor).unwrap().tension);
    }
    let at = app.world().get::<Transform>(crate_).unwrap().translation;
    assert!(pulled > 100.0, "the kite never pulled: {pulled} N");
    assert!(at.x > 0.5, "the crate did not slide downwind: {at:?}");
    assert!(at.y < 1.0, "the crate left the floor: {at:?}");
    // The anchor went with it.
    let a = app.world().get::<GroundAnchor>(anchor).unwrap().position;
    assert!((a.x - at.x as f64).abs() < 0.2, "{a:?} against {at:?}");
}
