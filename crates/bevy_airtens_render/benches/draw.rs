//! The per-frame draw preparation of a crowd, headless: how long
//! [`prepare_batched_drawing`] takes to refill the batched rods' and sails'
//! meshes at 1,000 and 10,000 reference kites (N = 10), laid out as the
//! `festival` example lays them out, at the positions of their first tick;
//! and how long finding the cables' lines takes, batched
//! ([`BatchedLayout::cable_lines`]) and by looking each end's attachment up
//! ([`drawn_point`], as drawing by entities does). Gizmos' own cost of a
//! line is not in it. No renderer and no window: the systems run on a
//! headless app's world.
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
    BatchedLayout, InterpolatedPosition, MemberWarnings, RenderAssets, RenderSettings, drawn_point,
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
        "Medians of {FRAMES} frames; the meshes are filled on Bevy's compute task pool, the lines on one thread.\n"
    );
    println!(
        "| kites | vertices | triangles | batched meshes a frame (ms) | per kite (us) | cables | cables' lines, batched (ms) | by attachment lookups (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for count in kites {
        let c = prepare_crowd(&design, count);
        println!(
            "| {count} | {} | {} | {:.2} | {:.2} | {} | {:.2} | {:.2} |",
            c.vertices,
            c.triangles,
            c.prepare_ms,
            c.prepare_ms * 1e3 / count as f64,
            c.cables,
            c.batched_lines_ms,
            c.looked_up_lines_ms
        );
    }
}

/// What one crowd measured.
struct Crowd {
    vertices: usize,
    triangles: usize,
    prepare_ms: f64,
    cables: usize,
    batched_lines_ms: f64,
    looked_up_lines_ms: f64,
}

/// The median wall milliseconds of [`FRAMES`] runs of `frame`.
fn median_ms(mut frame: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..FRAMES)
        .map(|_| {
            let start = Instant::now();
            frame();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[FRAMES / 2]
}

/// A headless app with `count` kites after their first tick and the render
/// plugin's resources beside them; what [`prepare_batched_drawing`] and the
/// cables' lines cost a frame there.
fn prepare_crowd(design: &KiteDesign, count: usize) -> Crowd {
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
    let prepare_ms = median_ms(|| world.run_system(prepare).expect("the preparation runs"));
    // The cables' lines both ways, summed so that they are not optimised
    // away, and compared: the same lines.
    let batched = world.register_system(
        |layout: Res<BatchedLayout>,
         cables: Query<&Cable>,
         positions: Query<&InterpolatedPosition>| {
            let lines = layout.cable_lines(&cables, &positions);
            lines.fold((0, 0.0), |(n, l), (_, a, b, _)| (n + 1, l + a.distance(b)))
        },
    );
    let looked_up = world.register_system(
        |cables: Query<&Cable>, positions: Query<&InterpolatedPosition>, rods: Query<&Rod>| {
            cables.iter().fold((0, 0.0), |(n, l), c| {
                match (
                    drawn_point(&c.a, &positions, &rods),
                    drawn_point(&c.b, &positions, &rods),
                ) {
                    (Some(a), Some(b)) => (n + 1, l + a.distance(b)),
                    _ => (n, l),
                }
            })
        },
    );
    let (cables, length) = world.run_system(batched).expect("the lines");
    let (cables_too, length_too) = world.run_system(looked_up).expect("the lines");
    assert_eq!(cables, cables_too, "the same cables");
    assert!(
        (length - length_too).abs() <= 1e-4 * length_too,
        "the same lines: {length} against {length_too} m"
    );
    let batched_lines_ms = median_ms(|| {
        std::hint::black_box(world.run_system(batched).expect("the lines"));
    });
    let looked_up_lines_ms = median_ms(|| {
        std::hint::black_box(world.run_system(looked_up).expect("the lines"));
    });
    let meshes = world.resource::<Assets<Mesh>>();
    let (vertices, triangles) = meshes.iter().fold((0, 0), |(v, t), (_, mesh)| {
        (
            v + mesh.count_vertices(),
            t + mesh.indices().map_or(0, |i| i.len() / 3),
        )
    });
    Crowd {
        vertices,
        triangles,
        prepare_ms,
        cables,
        batched_lines_ms,
        looked_up_lines_ms,
    }
}
