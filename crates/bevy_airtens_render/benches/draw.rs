//! The per-frame draw preparation of a crowd, headless: how long
//! [`prepare_batched_drawing`] takes to refill the batched rods' and sails'
//! meshes at 1,000 and 10,000 reference kites (N = 10), laid out as the
//! `festival` example lays them out, at the positions of their first tick.
//! No renderer and no window: the systems run on a headless app's world.
//!
//! ```text
//! cargo bench -p bevy_airtens_render --bench draw [-- KITES,KITES,...]
//! ```

use airtens_harness::{DEFAULT_TICK, stepped_app};
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use bevy_airtens::{ParticleHandle, PhysicsEngine};
use bevy_airtens_render::{
    BatchedLayout, InterpolatedPosition, MemberWarnings, RenderAssets, RenderSettings,
    prepare_batched_drawing,
};
use std::time::Instant;

/// Timed frames per crowd.
const FRAMES: usize = 30;

fn main() {
    let kites: Vec<usize> = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .map(|list| {
            list.split(',')
                .map(|k| k.parse().expect("a list of kite counts, as 1000,10000"))
                .collect()
        })
        .unwrap_or(vec![1000, 10000]);
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
    .with_nodes(10);
    println!(
        "| kites | vertices | triangles | prepare a frame, ms (median of {FRAMES}) | per kite, us |"
    );
    println!("|---|---|---|---|---|");
    for count in kites {
        let (ms, vertices, triangles) = prepare_crowd(&design, count);
        println!(
            "| {count} | {vertices} | {triangles} | {ms:.2} | {:.2} |",
            ms * 1e3 / count as f64
        );
    }
}

/// A headless app with `count` kites after their first tick, the render
/// plugin's resources beside them, and the median wall milliseconds of
/// [`prepare_batched_drawing`] over [`FRAMES`] frames; with the meshes'
/// vertices and triangles.
fn prepare_crowd(design: &KiteDesign, count: usize) -> (f64, usize, usize) {
    let mut app = stepped_app(DEFAULT_TICK, StepMode::default());
    let world = app.world_mut();
    for i in 0..count {
        let anchor = DVec3::new(45.0 * (i / 50) as f64, 0.0, 15.0 * (i % 50) as f64);
        world
            .spawn_kite_design(design, anchor, DVec3::X)
            .expect("the design builds");
    }
    app.update();
    let world = app.world_mut();
    // What the render plugin adds: each particle's drawn position, the
    // settings, warnings and shared assets (handles to nothing here).
    let handles: Vec<(Entity, ParticleHandle)> = world
        .query::<(Entity, &ParticleHandle)>()
        .iter(world)
        .map(|(e, h)| (e, *h))
        .collect();
    let engine = world.resource::<PhysicsEngine>();
    let drawn: Vec<(Entity, InterpolatedPosition)> = handles
        .iter()
        .filter_map(|(e, h)| Some((*e, InterpolatedPosition::at(engine.particle_position(h)?))))
        .collect();
    for (entity, position) in drawn {
        world.entity_mut(entity).insert(position);
    }
    world.init_resource::<Assets<Mesh>>();
    world.init_resource::<RenderSettings>();
    world.init_resource::<MemberWarnings>();
    world.init_resource::<BatchedLayout>();
    world.insert_resource(RenderAssets {
        tube: default(),
        ball: default(),
        anchor: default(),
        rod: default(),
        batched_rod: default(),
        rod_warnings: default(),
        foil: default(),
        anchor_material: default(),
    });
    let prepare = world.register_system(prepare_batched_drawing);
    // The first frame makes the meshes and lays them out.
    world.run_system(prepare).expect("the preparation runs");
    let mut times: Vec<f64> = (0..FRAMES)
        .map(|_| {
            let start = Instant::now();
            world.run_system(prepare).expect("the preparation runs");
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let meshes = world.resource::<Assets<Mesh>>();
    let (vertices, triangles) = meshes.iter().fold((0, 0), |(v, t), (_, mesh)| {
        (
            v + mesh.count_vertices(),
            t + mesh.indices().map_or(0, |i| i.len() / 3),
        )
    });
    (times[FRAMES / 2], vertices, triangles)
}
