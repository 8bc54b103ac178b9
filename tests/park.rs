//! The `park` example's world without a window (`MinimalPlugins`), driven by
//! injected key presses: the player walks where the keys say, over the
//! rolling ground, the kite's anchor goes with the hand, and walking away
//! from the kite pulls harder on the line and draws the kite after it.

#[path = "../examples/support/mod.rs"]
mod support;

use airtens::prelude::*;
use bevy::prelude::*;
use support::park::{self, ParkPlugin, Player, Terrain};

/// The park's tick; the step is the plugin's default (chosen).
const TICK: f64 = park::TICK;

struct Park {
    app: App,
    kite: Entity,
    player: Entity,
}

fn park_app() -> Park {
    let design = park::park_design(support::chosen_design(
        &support::Options::default(),
        "allround",
    ));
    let mut app = airtens_harness::stepped_app(TICK, StepMode::default());
    app.add_plugins(ParkPlugin)
        .insert_resource(support::wind(&design, false));
    let terrain = app.world().resource::<Terrain>().clone();
    let world = app.world_mut();
    let mut commands = world.commands();
    park::spawn_park(&mut commands, &terrain);
    let player = park::spawn_player(&mut commands, &terrain);
    let at = park::standing_at(&terrain, park::START.x, park::START.z);
    let kite = park::spawn_held_kite(&mut commands, &design, player, at);
    world.flush();
    Park { app, kite, player }
}

fn fly(park: &mut Park, seconds: f64, held: &[KeyCode]) {
    {
        let mut keys = park.app.world_mut().resource_mut::<ButtonInput<KeyCode>>();
        keys.release_all();
        for &key in held {
            keys.press(key);
        }
    }
    for _ in 0..(seconds / TICK).round() as usize {
        park.app.update();
    }
}

fn player_at(park: &Park) -> DVec3 {
    let world = park.app.world();
    world
        .get::<Transform>(park.player)
        .unwrap()
        .translation
        .as_dvec3()
}

fn anchor(park: &Park) -> (GroundAnchor, AnchorPull) {
    let world = park.app.world();
    let kite = world.get::<Kite>(park.kite).expect("the kite");
    (
        world.get::<GroundAnchor>(kite.anchor).unwrap().clone(),
        *world.get::<AnchorPull>(kite.anchor).unwrap(),
    )
}

fn kite_centre(park: &mut Park) -> DVec3 {
    let kite = park.app.world().get::<Kite>(park.kite).unwrap().clone();
    let world = park.app.world();
    let points: Vec<DVec3> = kite
        .particles
        .iter()
        .map(|&p| {
            world
                .resource::<PhysicsEngine>()
                .particle(p)
                .unwrap()
                .position
        })
        .collect();
    points.iter().sum::<DVec3>() / points.len() as f64
}

fn flight_state(park: &Park) -> FlightState {
    **park.app.world().get::<KiteFlight>(park.kite).unwrap()
}

#[test]
fn walking_carries_the_anchor_and_drags_the_kite() {
    let mut park = park_app();
    // Stand while the wind ramps up and the kite climbs.
    fly(&mut park, 8.0, &[]);
    assert_eq!(flight_state(&park), FlightState::Flying);
    let start = player_at(&park);
    let (held, standing_pull) = anchor(&park);
    assert!(
        (held.position - (start + park::HAND)).length() < 1e-9,
        "the anchor is in the hand: {:?} against {:?}",
        held.position,
        start + park::HAND
    );
    assert!(
        standing_pull.tension > 20.0,
        "the kite pulls: {standing_pull:?}"
    );
    let facing = park.app.world().get::<Player>(park.player).unwrap().facing;
    assert!(
        facing.x > 0.9,
        "the player faces downwind, at the kite: {facing:?}"
    );
    let kite_before = kite_centre(&mut park);

    // Walk away from the kite (S) for 3 s.
    let seconds = 3.0;
    fly(&mut park, seconds, &[KeyCode::KeyS]);
    let walked = player_at(&park) - start;
    let along = -walked.dot(facing);
    assert!(
        along > 0.9 * park::WALK_SPEED * seconds && along < 1.1 * park::WALK_SPEED * seconds,
        "walked {along:.2} m upwind in {seconds} s at {} m/s",
        park::WALK_SPEED
    );
    let terrain = park.app.world().resource::<Terrain>().clone();
    let now = player_at(&park);
    assert!(
        (now.y - park::standing_at(&terrain, now.x, now.z).y).abs() < 1e-4,
        "the player stands on the ground"
    );
    let (held, walking_pull) = anchor(&park);
    assert!(
        (held.position - (now + park::HAND)).length() < 1e-4,
        "the anchor went with the hand: {:?} against {:?}",
        held.position,
        now + park::HAND
    );
    assert!(
        held.velocity.dot(facing) < -0.8 * park::WALK_SPEED,
        "the anchor moves upwind: {:?}",
        held.velocity
    );
    assert!(
        walking_pull.tension > standing_pull.tension,
        "walking away pulls harder: {:.1} N against {:.1} N standing",
        walking_pull.tension,
        standing_pull.tension
    );
    let kite_after = kite_centre(&mut park);
    assert!(
        (kite_after - kite_before).dot(facing) < -1.0,
        "the kite was drawn upwind after the player: moved {:?}",
        kite_after - kite_before
    );

    // Keys released: the player stops; D walks to the right (+Z here).
    fly(&mut park, 0.5, &[]);
    let stopped = player_at(&park);
    fly(&mut park, 0.5, &[]);
    assert!((player_at(&park) - stopped).length() < 0.05);
    fly(&mut park, 1.0, &[KeyCode::KeyD]);
    let side = player_at(&park) - stopped;
    assert!(
        side.dot(facing.cross(DVec3::Y)) > 2.0,
        "D walks to the right: {side:?}"
    );
}

#[test]
fn reeled_in_under_a_tree_the_kite_is_caught_in_its_crown() {
    let mut park = park_app();
    park.app.add_plugins(KiteKeyboardPlugin);
    let crown = {
        let world = park.app.world_mut();
        let mut crowns = world.query::<(Entity, &park::Crown)>();
        crowns
            .iter(world)
            .find(|(_, c)| c.0 == 0)
            .map(|(e, _)| e)
            .expect("the tree downwind of the start")
    };
    let mut touched_crown = false;
    let mut errors = Vec::new();
    let mut watch = |park: &mut Park, seconds: f64, held: &[KeyCode]| {
        for _ in 0..(seconds / TICK).round() as usize {
            fly(park, TICK, held);
            let world = park.app.world_mut();
            errors.extend(
                world
                    .resource_mut::<Messages<SimulationError>>()
                    .drain()
                    .map(|e| e.message),
            );
            touched_crown |= world
                .resource_mut::<Messages<ObstacleContact>>()
                .drain()
                .any(|c| c.obstacle == crown);
        }
    };
    // Fly, walk toward the kite until the tree is just downwind, then reel
    // the line in to its shortest (Up) and hold it there.
    watch(&mut park, 8.0, &[]);
    watch(&mut park, 4.8, &[KeyCode::KeyW]);
    watch(&mut park, 26.0, &[KeyCode::ArrowUp]);
    watch(&mut park, 10.0, &[]);
    assert!(errors.is_empty(), "{errors:?}");
    assert!(touched_crown, "the kite came down into the crown");
    let state = flight_state(&park);
    assert!(state.caught(), "held in the tree: {state:?}");
    let centre = kite_centre(&mut park);
    let tree = park::TREES[0];
    let terrain = park.app.world().resource::<Terrain>().clone();
    let crown_at = DVec3::new(
        tree.x,
        terrain.height_at(tree.x, tree.z) + tree.height,
        tree.z,
    );
    assert!(
        (centre - crown_at).length() < tree.crown_radius + 2.0,
        "the kite is at the crown: {centre:?} against {crown_at:?}"
    );
    let engine = park.app.world().resource::<PhysicsEngine>();
    assert!(engine.simulation().particles().all(|(_, p)| {
        p.position
            .iter()
            .chain(p.velocity.iter())
            .all(|x| x.is_finite())
    }));
}
