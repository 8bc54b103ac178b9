//! One spawn path: a kite spawned through the plugin is the kite the engine
//! builds. The engine adds the design (`Simulation::add_kite`) and the
//! plugin spawns an entity for every element it returns, so a design with a
//! third rod has that rod as a part of the kite, and its margins, bit for
//! bit the same as the engine's alone.

mod common;

use airtens::physics::design::KitePose;
use airtens::physics::sim::Simulation;
use airtens::plugin::ParticleHandle;
use airtens::prelude::*;
use bevy::prelude::*;
use common::*;

/// The carbon kite (tube rods, so every rod has limits) with a third tube
/// rod, a keel, hung from nothing: it only has to be a part of the kite.
fn three_rod_design() -> KiteDesign {
    let mut design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/carbon.kite.ron"
    ))
    .expect("carbon.kite.ron loads")
    .with_nodes(6);
    let mut keel = design
        .rods
        .iter()
        .find(|r| r.name == "spar")
        .unwrap()
        .clone();
    keel.name = "keel".into();
    keel.length = 1.0;
    keel.centre = [0.3, 0.0, -0.4];
    keel.axis = [0.0, 0.0, 1.0];
    keel.bow = [1.0, 0.0, 0.0];
    keel.sagitta = 0.02;
    design.rods.push(keel);
    design
}

#[test]
fn a_three_rod_kite_through_the_plugin_has_the_engines_parts_and_margins() {
    let design = three_rod_design();
    let (anchor, downwind) = (DVec3::ZERO, DVec3::X);
    let mut app = headless_app(64.0, 1);
    app.world_mut().resource_mut::<PhysicsSettings>().paused = true;
    app.world_mut().resource_mut::<PhysicsSettings>().islands = false;
    let kite = app
        .world_mut()
        .spawn_kite_design(&design, anchor, downwind)
        .expect("the three-rod design builds");
    app.update();

    // The kite entity names every rod, the keel among them.
    let component = app.world().get::<Kite>(kite).unwrap().clone();
    let rod_names: Vec<String> = component
        .rods
        .iter()
        .map(|&r| app.world().get::<Name>(r).unwrap().to_string())
        .collect();
    assert_eq!(rod_names, ["spine", "spar", "keel"]);
    assert_eq!(component.limits.rods.len(), 3);

    // The same kite built by the engine alone, with the app's settings and wind.
    let core = |v: DVec3| airtens::physics::Vector3::new(v.x, v.y, v.z);
    let pose = KitePose::launch(&design, core(anchor), core(downwind));
    let built = design.build(&pose, core(anchor)).unwrap();
    let engine = app.world().resource::<PhysicsEngine>().simulation();
    let mut alone = Simulation::new(engine.settings().clone());
    alone.set_wind(engine.wind().clone());
    let id = alone.add_kite(&built);
    let (_, in_app) = engine
        .kites()
        .next()
        .expect("the app's engine has the kite");
    assert_eq!(
        in_app.parts().limits,
        alone.kite(id).unwrap().parts().limits
    );
    assert_eq!(in_app.parts().rods.len(), 3);

    // Flown for a second, both give the same margins, bit for bit.
    app.world_mut().resource_mut::<PhysicsSettings>().paused = false;
    let ticks = 64;
    run(&mut app, ticks);
    alone.settings_mut().dt = 1.0 / 64.0;
    alone.advance(ticks as u64);
    let through_plugin = app.world().get::<KiteSample>(kite).unwrap().margins.clone();
    let by_engine = alone.kite(id).unwrap().sample().unwrap().margins.clone();
    assert!(
        through_plugin
            .iter()
            .any(|m| m.member == "keel" && m.load > 0.0),
        "{through_plugin:?}"
    );
    assert_eq!(through_plugin.len(), by_engine.len());
    for (p, e) in through_plugin.iter().zip(&by_engine) {
        assert_eq!(
            (&p.member, p.kind, p.load.to_bits(), p.limit.to_bits()),
            (&e.member, e.kind, e.load.to_bits(), e.limit.to_bits()),
            "{p:?} against {e:?}"
        );
    }
}

#[test]
fn a_blueprint_spawned_through_the_plugin_is_bound_to_the_engines_elements() {
    let design = reference_design().with_nodes(5);
    let pose = KitePose::launch(
        &design,
        airtens::physics::Vector3::zeros(),
        airtens::physics::Vector3::x(),
    );
    let built = design
        .build(&pose, airtens::physics::Vector3::zeros())
        .unwrap();
    let mut app = headless_app(64.0, 1);
    let root = spawn(&mut app, &built.blueprint);
    // Spawned and bound at once: every particle has its handle before any tick.
    let mut particles = app
        .world_mut()
        .query::<(&ChildOf, &Particle, &ParticleHandle)>();
    let world = app.world();
    let engine = world.resource::<PhysicsEngine>().simulation();
    let mut count = 0;
    for (parent, p, handle) in particles.iter(world) {
        assert_eq!(parent.parent(), root);
        let id = handle.id().expect("bound to the engine's particle");
        let q = engine.particle(id).unwrap();
        assert_eq!((q.mass, q.position.x), (p.mass, p.position.x));
        count += 1;
    }
    assert_eq!(count, engine.particles().count());
    assert!(count > 10);
    // It flies as a structure of the engine: nothing refused.
    run(&mut app, 8);
    assert!(messages::<SimulationError>(&app).is_empty());
}
