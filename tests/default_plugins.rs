//! The plugins run inside Bevy's `DefaultPlugins` (the examples' feature
//! set, with the window, winit and the GPU switched off so it runs in a
//! test), not only `MinimalPlugins`: the physics steps, and the render
//! plugin builds its visuals for whatever is spawned and removes them with it.

mod common;

use airtens::physics::structure::presets::{BenchVariant, bench_kite};
use airtens::prelude::*;
use bevy::prelude::*;
use bevy_airtens_render::{
    FoilVisual, InterpolatedPosition, RodNodeVisual, RodSegmentVisual, VisualOf, segment_transform,
};

#[test]
fn plugins_step_and_draw_a_kite_inside_default_plugins() {
    let mut app = common::default_plugins_app();
    app.add_systems(Startup, |mut commands: Commands| {
        spawn_blueprint(&mut commands, &bench_kite(10, BenchVariant::Soft));
    });
    app.world_mut().resource_mut::<PhysicsSettings>().ground = false;
    // The first update only starts the clock (and spawns the kite); one of
    // its particles is then marked to follow the engine with its Transform.
    app.update();
    let mut parts = app
        .world_mut()
        .query_filtered::<Entity, (With<Particle>, With<BlueprintPart>)>();
    let first = parts.iter(app.world()).next().expect("a particle");
    app.world_mut().entity_mut(first).insert(SyncTransform);
    for _ in 0..64 {
        app.update();
    }
    let clock = app.world().resource::<SimulationClock>();
    assert!(
        (clock.time - 1.0).abs() < 1e-9,
        "one simulated second: {}",
        clock.time
    );

    // The drawn positions follow the (interpolated) physics. The Transforms
    // of the parts that follow the engine (here the one marked
    // SyncTransform) are the drawn positions, and Bevy's propagation gives
    // the same in GlobalTransform; the other parts' stay where they were
    // spawned.
    let world = app.world_mut();
    let mut q = world.query_filtered::<(
        Entity,
        &InterpolatedPosition,
        &Transform,
        &GlobalTransform,
        Has<SyncTransform>,
    ), With<Particle>>();
    let (mut count, mut followed) = (0, 0);
    let engine = world.resource::<PhysicsEngine>();
    for (e, i, t, g, synced) in q.iter(world) {
        assert!(i.ready);
        let p = engine.particle(e).expect("in the engine");
        assert!((i.current - p.position).length() < 1e-9);
        if synced {
            assert!((t.translation - i.drawn).length() < 1e-6);
            assert!(
                (g.translation() - t.translation).length() < 1e-3,
                "root at the origin"
            );
            followed += 1;
        } else {
            assert_eq!(*t, Transform::default());
        }
        count += 1;
    }
    assert_eq!((count, followed), (20, 1));

    // One tube per rod segment and one ball per node, on the nodes; one
    // triangle per foil.
    let rods: Vec<(Entity, Rod)> = world
        .query::<(Entity, &Rod)>()
        .iter(world)
        .map(|(e, r)| (e, r.clone()))
        .collect();
    let segments: Vec<(RodSegmentVisual, Transform)> = world
        .query::<(&RodSegmentVisual, &Transform)>()
        .iter(world)
        .map(|(s, t)| (*s, *t))
        .collect();
    let expected: usize = rods.iter().map(|(_, r)| r.nodes.len() - 1).sum();
    assert_eq!(segments.len(), expected);
    let balls = world.query::<&RodNodeVisual>().iter(world).count();
    assert_eq!(
        balls,
        rods.iter().map(|(_, r)| r.nodes.len()).sum::<usize>()
    );
    let radius = app
        .world()
        .resource::<bevy_airtens_render::RenderSettings>()
        .rod_radius;
    for (segment, transform) in &segments {
        let rod = &rods.iter().find(|(e, _)| *e == segment.rod).unwrap().1;
        let drawn = |k: usize| {
            app.world()
                .get::<InterpolatedPosition>(rod.nodes[k])
                .unwrap()
                .drawn
        };
        let want = segment_transform(drawn(segment.index), drawn(segment.index + 1), radius);
        assert!((transform.translation - want.translation).length() < 1e-5);
        assert!((transform.scale - want.scale).length() < 1e-5);
    }
    let world = app.world_mut();
    let foils = world.query::<&Foil>().iter(world).count();
    assert!(foils > 0);
    assert_eq!(world.query::<&FoilVisual>().iter(world).count(), foils);

    // Every component and resource of ours seen so far (the render crate's
    // too) is registered for reflection.
    let (seen, missing) = common::unregistered_types(&app);
    assert!(
        missing.is_empty(),
        "not registered for reflection: {missing:#?}"
    );
    assert!(seen >= 15, "the walk saw only {seen} of our types");
    let world = app.world_mut();

    // Despawning the structure removes every visual.
    let root = world
        .query_filtered::<Entity, With<Structure>>()
        .single(world)
        .unwrap();
    world.entity_mut(root).despawn();
    app.update();
    let world = app.world_mut();
    assert_eq!(world.query::<&VisualOf>().iter(world).count(), 0);
}

#[test]
fn the_mode_viewer_draws_the_kite_along_its_mode_and_gives_it_back() {
    use bevy_airtens_render::ModeViewer;
    let mut app = common::default_plugins_app();
    // Flown at 16 steps per 64 Hz tick (the plugin's default before the
    // step was chosen; the first second of flight, which the mode's
    // displacement is measured from, depends a little on the step).
    app.world_mut().resource_mut::<PhysicsSettings>().step = StepMode::Substeps(16);
    app.add_systems(Startup, |mut commands: Commands| {
        spawn_kite_design(
            &mut commands,
            &common::reference_design(),
            DVec3::ZERO,
            DVec3::X,
        )
        .unwrap();
    });
    for _ in 0..65 {
        app.update();
    }
    let offsets = |app: &mut App| -> f64 {
        let world = app.world_mut();
        let mut q = world.query::<(Entity, &InterpolatedPosition)>();
        let engine = world.resource::<PhysicsEngine>();
        q.iter(world)
            .filter_map(|(e, i)| Some((i.drawn.as_dvec3() - engine.particle(e)?.position).length()))
            .fold(0.0, f64::max)
    };
    assert!(offsets(&mut app) < 0.05, "drawn where it flies");
    app.world_mut().resource_mut::<ModeViewer>().toggle(None);
    // It opens after that frame's tick, and the physics stays paused.
    app.update();
    let clock = app.world().resource::<SimulationClock>().time;
    for _ in 0..10 {
        app.update();
    }
    let viewer = app.world().resource::<ModeViewer>();
    let shown = viewer
        .shown
        .as_ref()
        .unwrap_or_else(|| panic!("{:?}", viewer.message));
    assert!(
        shown.growth_rate < 0.0 && shown.frequency < 20.0,
        "{}",
        shown.describe()
    );
    assert!(app.world().resource::<PhysicsSettings>().paused);
    assert_eq!(
        app.world().resource::<SimulationClock>().time,
        clock,
        "paused"
    );
    // Drawn at the trim displaced along the mode, up to 0.4 m: not where the
    // simulation has the kite.
    let off = offsets(&mut app);
    assert!(off > 0.01 && off < 3.0, "drawn {off} m from the flight");
    app.world_mut().resource_mut::<ModeViewer>().toggle(None);
    app.update();
    assert!(!app.world().resource::<ModeViewer>().is_open());
    assert!(!app.world().resource::<PhysicsSettings>().paused);
    assert!(offsets(&mut app) < 0.05, "drawn where it flies again");
}

/// The vertex positions of a batched mesh.
fn mesh_positions(app: &mut App, kind: bevy_airtens_render::BatchedMesh) -> Vec<Vec3> {
    use bevy::mesh::VertexAttributeValues;
    let world = app.world_mut();
    let handle = world
        .query::<(&bevy_airtens_render::BatchedMesh, &Mesh3d)>()
        .iter(world)
        .find(|(k, _)| **k == kind)
        .map(|(_, mesh)| mesh.0.clone())
        .expect("the batched mesh");
    let meshes = world.resource::<Assets<Mesh>>();
    match meshes
        .get(&handle)
        .unwrap()
        .attribute(Mesh::ATTRIBUTE_POSITION)
    {
        Some(VertexAttributeValues::Float32x3(p)) => {
            p.iter().map(|&v| Vec3::from_array(v)).collect()
        }
        other => panic!("positions: {other:?}"),
    }
}

#[test]
fn a_crowd_is_drawn_batched_and_back_by_entities_when_it_thins() {
    use bevy_airtens_render::{BatchedLayout, BatchedMesh, DrawStyle, RenderSettings, TUBE_SIDES};
    let mut app = common::default_plugins_app();
    app.world_mut()
        .resource_mut::<RenderSettings>()
        .batch_above_kites = 2;
    let design = common::reference_design().with_nodes(5);
    let kites: Vec<Entity> = (0..3)
        .map(|i| {
            app.world_mut()
                .spawn_kite_design(&design, DVec3::new(0.0, 0.0, 20.0 * i as f64), DVec3::X)
                .unwrap()
        })
        .collect();
    for _ in 0..10 {
        app.update();
    }
    let count = |app: &mut App| {
        let world = app.world_mut();
        (
            world.query::<&RodSegmentVisual>().iter(world).count(),
            world.query::<&FoilVisual>().iter(world).count(),
            world.query::<&BatchedMesh>().iter(world).count(),
        )
    };
    // Three kites, more than two: batched, no visual per element.
    assert_eq!(*app.world().resource::<DrawStyle>(), DrawStyle::Batched);
    assert_eq!(count(&mut app), (0, 0, 2));

    // Every rod's tube: a ring of TUBE_SIDES around each drawn node, in the
    // layout's order; every sail: its drawn corners.
    let check = |app: &mut App| {
        let rods = mesh_positions(app, BatchedMesh::Rods);
        let sails = mesh_positions(app, BatchedMesh::Sails);
        let world = app.world();
        let layout = world.resource::<BatchedLayout>();
        let drawn = |e: Entity| world.get::<InterpolatedPosition>(e).unwrap().drawn;
        let mut vertex = 0;
        for &(rod, nodes) in &layout.rods {
            let rod = world.get::<Rod>(rod).unwrap();
            assert_eq!(rod.nodes.len(), nodes);
            for &node in &rod.nodes {
                let ring = &rods[vertex..vertex + TUBE_SIDES];
                let centre = ring.iter().sum::<Vec3>() / TUBE_SIDES as f32;
                assert!(
                    (centre - drawn(node)).length() < 1e-5,
                    "a ring around its node"
                );
                vertex += TUBE_SIDES;
            }
        }
        assert_eq!(vertex, rods.len());
        assert_eq!(layout.foils.len() * 3, sails.len());
        for (k, &foil) in layout.foils.iter().enumerate() {
            let foil = world.get::<Foil>(foil).unwrap();
            for (c, corner) in foil.corners.iter().enumerate() {
                let Attachment::Particle(p) = *corner else {
                    continue;
                };
                assert!(
                    (sails[3 * k + c] - drawn(p)).length() < 1e-6,
                    "a sail's corner"
                );
            }
        }
        layout.rods.len()
    };
    assert_eq!(check(&mut app), 3 * design.rods.len());
    // Every cable's line: its ends where the entity style finds them.
    let lines = |app: &mut App| {
        use bevy::ecs::system::RunSystemOnce;
        app.world_mut()
            .run_system_once(
                |layout: Res<BatchedLayout>,
                 cables: Query<&Cable>,
                 positions: Query<&InterpolatedPosition>,
                 rods: Query<&Rod>| {
                    let mut count = 0;
                    for (entity, a, b, tension) in layout.cable_lines(&cables, &positions) {
                        let cable = cables.get(entity).unwrap();
                        let end = |e| bevy_airtens_render::drawn_point(e, &positions, &rods);
                        assert!(
                            (a - end(&cable.a).unwrap()).length() < 1e-5,
                            "a cable's end"
                        );
                        assert!(
                            (b - end(&cable.b).unwrap()).length() < 1e-5,
                            "a cable's end"
                        );
                        assert_eq!(tension, cable.tension);
                        count += 1;
                    }
                    assert_eq!(count, cables.iter().len(), "every cable drawn");
                    count
                },
            )
            .unwrap()
    };
    assert_eq!(lines(&mut app), 3 * design.cables.len());

    // A kite fewer: the meshes are laid out again for two kites, which is
    // not more than two: drawn by entities again, each element's visuals
    // spawned afresh and the batched meshes hidden.
    app.world_mut().entity_mut(kites[0]).despawn();
    app.update();
    app.update();
    assert_eq!(*app.world().resource::<DrawStyle>(), DrawStyle::Entities);
    let world = app.world_mut();
    let segments: usize = world
        .query::<&Rod>()
        .iter(world)
        .map(|r| r.nodes.len() - 1)
        .sum();
    let foils = world.query::<&Foil>().iter(world).count();
    assert_eq!(count(&mut app), (segments, foils, 2));
    let world = app.world_mut();
    assert!(
        world
            .query_filtered::<&Visibility, With<BatchedMesh>>()
            .iter(world)
            .all(|v| *v == Visibility::Hidden)
    );

    // And batched again, on the two kites left.
    app.world_mut()
        .resource_mut::<RenderSettings>()
        .batch_above_kites = 0;
    app.update();
    app.update();
    assert_eq!(count(&mut app), (0, 0, 2));
    assert_eq!(check(&mut app), 2 * design.rods.len());
    assert_eq!(lines(&mut app), 2 * design.cables.len());
}
