//! A player holds the kite's line in a park: rolling ground, trees and
//! poles. The kite and its line (a chain of 8 segments that sags and catches
//! on branches) collide with all of them; fly it into a tree and it snags,
//! then is caught (the panel says so).
//!
//! W A S D walk (toward the kite, away, left, right; the camera stays
//! behind you), Left/Right steer, Up/Down reel, Space pause, `.` step,
//! `[` `]` speed, R start again, N noise, F wind field, G debug layer.
//! `--screenshot PATH --frames N` saves a picture and exits.
//!
//! ```text
//! cargo run --example park
//! ```

mod support;

use airtens::physics::design::KiteDesign;
use airtens::prelude::*;
use bevy::asset::RenderAssetUsages;
use bevy::camera::PerspectiveProjection;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_airtens_render::{
    AirtensRenderPlugin, AirtensRenderSystems, InterpolatedPosition, KitePanel, KitePanelPlugin,
    RenderSettings, kite_centre, toggle_debug_layer,
};
use support::park::{self, Crown, Ground, ParkPlugin, Player, Pole, Terrain, Trunk};
use support::{ExampleAction, Landmark};

/// The park's flight: the design, the kite in the air and the player.
#[derive(Resource)]
struct ParkFlight {
    design: KiteDesign,
    kite: Option<Entity>,
    player: Entity,
}

/// The camera behind the player, looking past them at the kite.
#[derive(Component)]
struct ParkCamera;

fn main() {
    let options = support::Options::from_args();
    let design = park::park_design(support::chosen_design(&options, "allround"));
    let mut app = App::new();
    use KeyCode::*;
    app.add_plugins(support::window_plugins("airtens: park"))
        .add_plugins((
            AirtensPlugins,
            AirtensRenderPlugin::default(),
            KitePanelPlugin,
            support::ExampleKeysPlugin::only(&[
                (KeyR, ExampleAction::Reset),
                (KeyN, ExampleAction::ToggleNoise),
                (KeyF, ExampleAction::ToggleWindField),
                (KeyG, ExampleAction::ToggleDebug),
            ]),
            ParkPlugin,
        ))
        // A and D walk here: only the arrows steer.
        .insert_resource(KeyBindings {
            steer_left: vec![ArrowLeft],
            steer_right: vec![ArrowRight],
            ..default()
        })
        .insert_resource(support::wind(&design, false))
        .insert_resource(KitePanel::new(Vec::new(), support::NOISE_HALF_RANGE))
        .insert_resource(ParkFlight {
            design,
            kite: None,
            player: Entity::PLACEHOLDER,
        })
        .add_systems(Startup, (setup, dress_park).chain())
        .add_systems(Update, carry_out_actions)
        .add_systems(
            PostUpdate,
            follow_player
                .after(AirtensRenderSystems::Sync)
                .before(bevy::transform::TransformSystems::Propagate),
        );
    app.world_mut().resource_mut::<RenderSettings>().grid = false;
    support::apply_options(&mut app, &options);
    app.run();
}

fn setup(mut commands: Commands, terrain: Res<Terrain>, mut flight: ResMut<ParkFlight>) {
    support::spawn_sky(&mut commands);
    park::spawn_park(&mut commands, &terrain);
    let player = park::spawn_player(&mut commands, &terrain);
    let at = park::standing_at(&terrain, park::START.x, park::START.z);
    flight.kite = Some(park::spawn_held_kite(
        &mut commands,
        &flight.design,
        player,
        at,
    ));
    flight.player = player;
    commands.spawn((
        Name::new("camera"),
        Camera3d::default(),
        Projection::Perspective(PerspectiveProjection {
            fov: 70f32.to_radians(),
            ..default()
        }),
        Transform::from_xyz(-12.0, 4.0, 0.0).looking_at(Vec3::new(10.0, 10.0, 0.0), Vec3::Y),
        ParkCamera,
    ));
}

/// Meshes for the park's ground, trees, poles and player.
#[allow(clippy::type_complexity)]
fn dress_park(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    terrain: Res<Terrain>,
    parts: Query<(
        Entity,
        Has<Ground>,
        Option<&Trunk>,
        Option<&Crown>,
        Option<&Pole>,
        Has<Player>,
    )>,
) {
    let matte = |colour: Color| StandardMaterial {
        base_color: colour,
        perceptual_roughness: 1.0,
        ..default()
    };
    let grass = materials.add(matte(Color::WHITE));
    let bark = materials.add(matte(Color::srgb(0.36, 0.25, 0.16)));
    let leaves = materials.add(matte(Color::srgb(0.16, 0.36, 0.14)));
    let metal = materials.add(StandardMaterial {
        base_color: Color::srgb(0.75, 0.75, 0.78),
        metallic: 0.6,
        ..default()
    });
    let jacket = materials.add(matte(Color::srgb(0.95, 0.45, 0.1)));
    for (entity, ground, trunk, crown, pole, player) in &parts {
        let mut e = commands.entity(entity);
        if ground {
            e.insert((
                Mesh3d(meshes.add(terrain_mesh(&terrain))),
                MeshMaterial3d(grass.clone()),
            ));
        } else if let Some(&Trunk(i)) = trunk {
            let t = park::TREES[i];
            let mesh = Cylinder::new(t.trunk_radius as f32, (t.height + 1.0) as f32);
            e.insert((Mesh3d(meshes.add(mesh)), MeshMaterial3d(bark.clone())));
        } else if let Some(&Crown(i)) = crown {
            let mesh = Sphere::new(park::TREES[i].crown_radius as f32);
            e.insert((
                Mesh3d(meshes.add(mesh)),
                MeshMaterial3d(leaves.clone()),
                Landmark("tree"),
            ));
        } else if let Some(&Pole(i)) = pole {
            let mesh = Cylinder::new(park::POLE_RADIUS as f32, (park::POLES[i].2 + 1.0) as f32);
            e.insert((Mesh3d(meshes.add(mesh)), MeshMaterial3d(metal.clone())));
        } else if player {
            let mesh = Capsule3d::new(park::PLAYER_RADIUS, 2.0 * park::PLAYER_HALF_LENGTH);
            e.insert((
                Mesh3d(meshes.add(mesh)),
                MeshMaterial3d(jacket.clone()),
                Landmark("player"),
            ));
        }
    }
}

/// The height field as a mesh in the ground entity's frame, shaded darker in
/// the hollows.
fn terrain_mesh(terrain: &Terrain) -> Mesh {
    let (rows, columns) = (terrain.rows, terrain.columns);
    let (half_x, half_z) = terrain.half_size();
    let (low, high) = terrain
        .heights
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &h| (lo.min(h), hi.max(h)));
    let mut positions = Vec::with_capacity(rows * columns);
    let mut colours = Vec::with_capacity(rows * columns);
    for r in 0..rows {
        for c in 0..columns {
            let h = terrain.heights[r * columns + c];
            positions.push([
                (c as f64 * terrain.spacing - half_x) as f32,
                h as f32,
                (r as f64 * terrain.spacing - half_z) as f32,
            ]);
            let s = ((h - low) / (high - low).max(1e-9)) as f32;
            colours.push(
                Color::srgb(0.24 + 0.12 * s, 0.45 + 0.15 * s, 0.2 + 0.05 * s)
                    .to_linear()
                    .to_f32_array(),
            );
        }
    }
    let mut indices = Vec::with_capacity((rows - 1) * (columns - 1) * 6);
    for r in 0..rows - 1 {
        for c in 0..columns - 1 {
            let a = (r * columns + c) as u32;
            let (b, d) = (a + 1, a + columns as u32);
            // Counter-clockwise seen from above, so the faces look up.
            indices.extend_from_slice(&[a, d, b, b, d, d + 1]);
        }
    }
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colours)
    .with_inserted_indices(Indices::U32(indices))
    .with_computed_smooth_normals()
}

/// Start again, noise, wind field and debug keys (and the panel's restart).
#[allow(clippy::too_many_arguments)]
fn carry_out_actions(
    mut commands: Commands,
    mut actions: MessageReader<ExampleAction>,
    mut flight: ResMut<ParkFlight>,
    mut wind: ResMut<Wind>,
    mut panel: ResMut<KitePanel>,
    mut render: ResMut<RenderSettings>,
    mut gizmos: ResMut<GizmoConfigStore>,
    mut players: Query<(&mut Transform, &mut Player)>,
    terrain: Res<Terrain>,
) {
    for action in actions.read() {
        match *action {
            ExampleAction::Reset => {
                let player = flight.player;
                let Ok((mut transform, mut state)) = players.get_mut(player) else {
                    continue;
                };
                let seed = wind.seed();
                wind.reseed(seed);
                panel.samples.clear();
                let kite = park::restart(
                    &mut commands,
                    &flight.design,
                    flight.kite,
                    (player, &mut transform, &mut state),
                    &terrain,
                );
                flight.kite = Some(kite);
            }
            ExampleAction::ToggleNoise => wind.toggle_uniform_noise(panel.noise_half_range),
            ExampleAction::ToggleWindField => render.wind_field = !render.wind_field,
            ExampleAction::ToggleDebug => toggle_debug_layer(&mut gizmos),
            ExampleAction::Size(_)
            | ExampleAction::ToggleCamera
            | ExampleAction::ToggleMode
            | ExampleAction::TogglePumping => {}
        }
    }
}

/// Puts the camera behind the player (away from the kite) and looks past
/// them at the kite, so that both are in view.
fn follow_player(
    flight: Res<ParkFlight>,
    terrain: Res<Terrain>,
    players: Query<(&Transform, &Player), Without<ParkCamera>>,
    kites: Query<&Kite>,
    positions: Query<&InterpolatedPosition>,
    mut cameras: Query<&mut Transform, With<ParkCamera>>,
) {
    let Ok((player, state)) = players.get(flight.player) else {
        return;
    };
    let at = player.translation;
    let facing = state.facing.as_vec3();
    let kite = flight
        .kite
        .and_then(|k| kites.get(k).ok())
        .and_then(|k| kite_centre(k, &positions))
        .unwrap_or(at + facing * 20.0 + Vec3::Y * 20.0);
    let mut eye = at - facing * 13.0 + Vec3::Y * 2.5;
    let floor = terrain.height_at(f64::from(eye.x), f64::from(eye.z)) as f32 + 1.5;
    eye.y = eye.y.max(floor);
    // Halfway (in angle) between the player's feet and the kite.
    let feet = at - Vec3::Y * (park::PLAYER_RADIUS + park::PLAYER_HALF_LENGTH);
    let look = (feet - eye).normalize_or_zero() + (kite - eye).normalize_or_zero();
    if look.length() > 1e-3 {
        for mut camera in &mut cameras {
            *camera = Transform::from_translation(eye).looking_to(look, Vec3::Y);
        }
    }
}
