//! A kite festival: 1,000 reference kites (N = 10 nodes a rod) over a field
//! in IEC turbulence, drawn batched (one mesh for every rod, one for every
//! sail), and a camera to fly among them. The panel shows the frame time,
//! what the physics costs a tick and how fast it runs against real time.
//!
//! W A S D fly (forward, left, back, right), Q E down and up, Shift faster;
//! hold the right mouse button and move the mouse to look around (or I J K
//! L). Left/Right steer every kite, Up/Down reel, Space pause, `[` `]` speed.
//! `--kites N` flies another crowd; `--screenshot PATH --frames N` saves a
//! picture and exits.
//!
//! ```text
//! cargo run --example festival
//! ```

mod support;

use airtens::plugin::PhysicsTimings;
use airtens::prelude::*;
use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens_render::{AirtensRenderPlugin, DrawStyle, PanelWind};
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};

/// Kites across the wind in a row (1,000 kites make 20 rows).
const ROW: usize = 50;
/// Anchors across the wind, m (the reference kite spans 5 m).
const ACROSS: f32 = 15.0;
/// Rows along the wind, m (the kite flies about 17 m downwind of its
/// anchor on its 30 m line).
const ALONG: f32 = 45.0;
/// Nodes a rod.
const NODES: usize = 10;

/// The camera the keys and the mouse fly.
#[derive(Component)]
struct FlyCamera {
    /// Heading, rad (0: downwind, +x).
    yaw: f32,
    /// Up or down, rad.
    pitch: f32,
}

/// The wall clock against the simulated one, for the panel's real-time
/// factor (both a second ago), and the timings of the last tick that
/// stepped (a paused tick steps nothing).
#[derive(Resource, Default)]
struct RealTime {
    since: Option<(f64, f64)>,
    factor: f64,
    stepped: PhysicsTimings,
}

fn main() {
    let mut options = support::Options::from_args();
    let kites = options.kites.unwrap_or(1000);
    // The festival's wind is turbulent unless told otherwise.
    options.wind.get_or_insert(PanelWind::Turbulence);
    let design = support::reference_design().with_nodes(NODES);
    let mut app = App::new();
    use KeyCode::*;
    app.add_plugins(support::window_plugins("airtens: festival"))
        .add_plugins((
            AirtensPlugins,
            AirtensRenderPlugin::default(),
            EguiPlugin::default(),
            FrameTimeDiagnosticsPlugin::default(),
        ))
        // W A S D fly the camera here: only the arrows steer.
        .insert_resource(KeyBindings {
            steer_left: vec![ArrowLeft],
            steer_right: vec![ArrowRight],
            ..default()
        })
        .insert_resource(support::wind(&design, false))
        .init_resource::<RealTime>()
        .add_systems(
            Startup,
            move |mut commands: Commands,
                  meshes: ResMut<Assets<Mesh>>,
                  materials: ResMut<Assets<StandardMaterial>>| {
                setup(&mut commands, meshes, materials, &design, kites)
            },
        )
        .add_systems(Update, fly_camera)
        .add_systems(EguiPrimaryContextPass, draw_panel);
    support::apply_options(&mut app, &options);
    app.run();
}

/// Where kite `i` is anchored: rows of [`ROW`] across the wind, centred on
/// z = 0, one behind the other downwind.
fn anchor(i: usize) -> Vec3 {
    let across = (i % ROW) as f32 - (ROW - 1) as f32 / 2.0;
    Vec3::new(ALONG * (i / ROW) as f32, 0.0, ACROSS * across)
}

fn setup(
    commands: &mut Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    design: &airtens::physics::design::KiteDesign,
    kites: usize,
) {
    support::spawn_sky(commands);
    let rows = kites.div_ceil(ROW).max(1) as f32;
    let (length, width) = (ALONG * rows + 200.0, ACROSS * ROW as f32 + 200.0);
    commands.spawn((
        Name::new("field"),
        Mesh3d(meshes.add(Plane3d::default().mesh().size(length, width))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.32, 0.55, 0.25),
            perceptual_roughness: 1.0,
            ..default()
        })),
        Transform::from_xyz(ALONG * rows / 2.0, -0.01, 0.0),
    ));
    for i in 0..kites {
        let kite = spawn_kite_design(commands, design, anchor(i).as_dvec3(), DVec3::X)
            .unwrap_or_else(|e| {
                eprintln!("{e}");
                std::process::exit(1)
            });
        commands.entity(kite).insert(KeyboardSteered);
    }
    // Upwind of the first row, a little above it, looking downwind and up
    // at the crowd against the sky.
    let (yaw, pitch) = (0.0, 0.28);
    commands.spawn((
        Name::new("camera"),
        Camera3d::default(),
        Transform::from_xyz(-45.0, 8.0, 0.0).with_rotation(look(yaw, pitch)),
        FlyCamera { yaw, pitch },
    ));
}

/// The rotation of a camera heading `yaw` (0 along +x) and looking `pitch`
/// up.
fn look(yaw: f32, pitch: f32) -> Quat {
    // A camera looks along its -z: turn -z onto +x, then yaw and pitch.
    Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2 - yaw) * Quat::from_rotation_x(pitch)
}

/// W A S D Q E move the camera along its heading (Shift five times
/// faster); the right mouse button held, or I J K L, turn it.
fn fly_camera(
    time: Res<Time<Real>>,
    keys: Res<ButtonInput<KeyCode>>,
    buttons: Res<ButtonInput<MouseButton>>,
    mouse: Res<AccumulatedMouseMotion>,
    mut cameras: Query<(&mut Transform, &mut FlyCamera)>,
) {
    use KeyCode::*;
    let dt = time.delta_secs();
    let axis = |minus: KeyCode, plus: KeyCode| {
        f32::from(u8::from(keys.pressed(plus))) - f32::from(u8::from(keys.pressed(minus)))
    };
    for (mut transform, mut camera) in &mut cameras {
        let mut turn = Vec2::new(axis(KeyJ, KeyL), axis(KeyK, KeyI)) * 1.2 * dt;
        if buttons.pressed(MouseButton::Right) {
            turn += Vec2::new(mouse.delta.x, -mouse.delta.y) * 0.004;
        }
        camera.yaw += turn.x;
        camera.pitch = (camera.pitch + turn.y).clamp(-1.5, 1.5);
        transform.rotation = look(camera.yaw, camera.pitch);
        let heading = Vec3::new(camera.yaw.cos(), 0.0, camera.yaw.sin());
        let right = Vec3::new(-camera.yaw.sin(), 0.0, camera.yaw.cos());
        let speed = if keys.pressed(ShiftLeft) { 100.0 } else { 20.0 };
        let step =
            heading * axis(KeyS, KeyW) + right * axis(KeyA, KeyD) + Vec3::Y * axis(KeyQ, KeyE);
        transform.translation += step * speed * dt;
        transform.translation.y = transform.translation.y.max(0.5);
    }
}

/// The panel: the crowd, the frame time, the physics' cost and speed.
#[allow(clippy::too_many_arguments)]
fn draw_panel(
    mut contexts: EguiContexts,
    diagnostics: Res<DiagnosticsStore>,
    timings: Res<PhysicsTimings>,
    clock: Res<SimulationClock>,
    settings: Res<PhysicsSettings>,
    style: Res<DrawStyle>,
    time: Res<Time<Real>>,
    mut real: ResMut<RealTime>,
    kites: Query<(), With<Kite>>,
) -> Result {
    let Ok(ctx) = contexts.ctx_mut() else {
        return Ok(());
    };
    let now = time.elapsed_secs_f64();
    match real.since {
        Some((wall, simulated)) if now - wall >= 1.0 => {
            real.factor = (clock.time - simulated) / (now - wall);
            real.since = Some((now, clock.time));
        }
        None => real.since = Some((now, clock.time)),
        _ => {}
    }
    if timings.substeps > 0 {
        real.stepped = timings.clone();
    }
    let smoothed = |path: &bevy::diagnostic::DiagnosticPath| {
        diagnostics
            .get(path)
            .and_then(|d| d.smoothed())
            .unwrap_or(f64::NAN)
    };
    let frame_ms = smoothed(&FrameTimeDiagnosticsPlugin::FRAME_TIME);
    let fps = smoothed(&FrameTimeDiagnosticsPlugin::FPS);
    egui::Window::new("festival")
        .anchor(egui::Align2::LEFT_TOP, [8.0, 8.0])
        .resizable(false)
        .show(ctx, |ui| {
            ui.label(format!("{} kites, drawn {:?}", kites.iter().len(), *style));
            ui.label(format!("frame {frame_ms:.1} ms ({fps:.0} fps)"));
            ui.label(format!(
                "physics {:.1} ms a tick, {} islands",
                real.stepped.plugin_seconds * 1e3,
                real.stepped.islands
            ));
            ui.label(format!("step {}", clock.step_words()));
            let speed = if settings.paused {
                "paused".to_string()
            } else {
                format!("{:.2}x real time", real.factor)
            };
            ui.label(format!("{speed}   t = {:.1} s", clock.time));
            ui.separator();
            ui.label("W A S D Q E fly, Shift faster");
            ui.label("right mouse or I J K L look");
            ui.label("Left/Right steer every kite, Space pause");
        });
    Ok(())
}
