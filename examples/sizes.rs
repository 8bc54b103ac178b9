//! The report's four kite sizes side by side in the same noisy wind (5 to 7
//! m/s), the report's Figure 3 live. The keyboard steers all four; R
//! restarts them, N toggles the noise.
//!
//! ```text
//! cargo run --example sizes
//! ```

mod support;

use airtens::physics::design::KiteDesign;
use airtens::prelude::*;
use bevy::prelude::*;
use bevy_airtens_render::{AirtensRenderPlugin, CameraMode, KiteCamera, KiteCameraPlugin};

/// Metres between neighbouring anchors, across the wind.
const SPACING: f32 = 16.0;

#[derive(Resource)]
struct Sizes {
    design: KiteDesign,
    kites: Vec<Entity>,
}

fn main() {
    let options = support::Options::from_args();
    let design = support::reference_design();
    let mut app = App::new();
    app.add_plugins(support::window_plugins("airtens: sizes"))
        .add_plugins((
            AirtensPlugins,
            AirtensRenderPlugin::default(),
            KiteCameraPlugin,
            support::ExampleKeysPlugin::default(),
        ))
        .insert_resource(support::wind(&design, true))
        .insert_resource(Sizes {
            design,
            kites: vec![],
        })
        .add_systems(Startup, setup)
        .add_systems(Update, carry_out_actions);
    support::apply_options(&mut app, &options);
    app.run();
}

fn spawn_all(commands: &mut Commands, sizes: &mut Sizes) {
    for (i, &size) in support::SIZES.iter().enumerate() {
        let anchor = Vec3::new(0.0, 0.0, (i as f32 - 1.5) * SPACING);
        let kite = support::spawn_kite_at(commands, &sizes.design, size, anchor);
        commands
            .entity(kite)
            .insert((KeyboardSteered, Name::new(format!("kite {size} m"))));
        sizes.kites.push(kite);
    }
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut sizes: ResMut<Sizes>,
) {
    support::spawn_scenery(&mut commands, &mut meshes, &mut materials);
    spawn_all(&mut commands, &mut sizes);
    // Look at the row from upwind, behind and above the anchors.
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(-32.0, 9.0, 0.0).looking_at(Vec3::new(14.0, 14.0, 0.0), Vec3::Y),
    ));
    // C switches to a camera that follows the largest kite.
    commands.spawn((
        Camera3d::default(),
        Camera {
            is_active: false,
            order: 1,
            ..default()
        },
        KiteCamera {
            target: sizes.kites.last().copied(),
            mode: CameraMode::Orbit,
            ..default()
        },
    ));
}

fn carry_out_actions(
    mut commands: Commands,
    mut actions: MessageReader<support::ExampleAction>,
    mut sizes: ResMut<Sizes>,
    mut wind: ResMut<Wind>,
    mut cameras: Query<&mut Camera>,
) {
    for action in actions.read() {
        match action {
            support::ExampleAction::Reset => {
                for kite in sizes.kites.drain(..) {
                    commands.entity(kite).despawn();
                }
                let seed = wind.seed();
                wind.reseed(seed);
                spawn_all(&mut commands, &mut sizes);
            }
            support::ExampleAction::ToggleNoise => {
                wind.toggle_uniform_noise(support::NOISE_HALF_RANGE);
            }
            support::ExampleAction::ToggleCamera => {
                for mut camera in &mut cameras {
                    camera.is_active = !camera.is_active;
                }
            }
            support::ExampleAction::Size(_)
            | support::ExampleAction::ToggleDebug
            | support::ExampleAction::ToggleWindField
            | support::ExampleAction::ToggleMode
            | support::ExampleAction::TogglePumping => {}
        }
    }
}
