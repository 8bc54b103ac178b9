//! The all-round kite (or `--design reference`) in 6 m/s wind, flown from the keyboard.
//!
//! Left/Right or A/D steer, Up/Down reel, Space pause, `.` step, `[` `]`
//! speed, R reset, 1-4 sizes, N noise, C camera, G debug layer, W wind field, M the
//! least-damped mode animated at the trim, P pumping cycles on a winch (on and off);
//! the panel has the same controls, the wind model, shear and foil model, the
//! pumping cycle's phase, reel speed, force, power and energy, and live plots.
//! `--pumping` flies the power kite's pumping cycles from the start (`--design`
//! another kite). `--screenshot PATH --frames N` saves a picture and exits.
//!
//! ```text
//! cargo run --example kite
//! ```

mod support;

use airtens::physics::design::KiteDesign;
use airtens::prelude::*;
use bevy::prelude::*;
use bevy_airtens_render::{
    AirtensRenderPlugin, KiteCamera, KiteCameraPlugin, KitePanel, KitePanelPlugin, ModeViewer,
    RenderSettings, toggle_debug_layer,
};
use support::ExampleAction;

/// The flight the example is flying.
#[derive(Resource)]
struct Flight {
    design: KiteDesign,
    size: f64,
    kite: Option<Entity>,
}

fn main() {
    let options = support::Options::from_args();
    let design = support::chosen_design(&options, "allround");
    let mut app = App::new();
    app.add_plugins(support::window_plugins("airtens: kite"))
        .add_plugins((
            AirtensPlugins,
            AirtensRenderPlugin::default(),
            KiteCameraPlugin,
            KitePanelPlugin,
            support::ExampleKeysPlugin::default(),
        ))
        .insert_resource(support::wind(&design, false))
        .insert_resource(KitePanel::new(
            support::SIZES.to_vec(),
            support::NOISE_HALF_RANGE,
        ))
        .insert_resource(Flight {
            size: design.size,
            design,
            kite: None,
        })
        .add_systems(Startup, setup)
        .add_systems(Update, (carry_out_actions, toggle_views, toggle_pumping));
    support::apply_options(&mut app, &options);
    app.run();
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut flight: ResMut<Flight>,
) {
    support::spawn_scenery(&mut commands, &mut meshes, &mut materials);
    support::spawn_follow_camera(&mut commands, None);
    let kite = support::spawn_kite_at(&mut commands, &flight.design, flight.size, Vec3::ZERO);
    commands.entity(kite).insert(KeyboardSteered);
    flight.kite = Some(kite);
}

/// Reset, size and noise keys (and the panel's buttons).
fn carry_out_actions(
    mut commands: Commands,
    mut actions: MessageReader<ExampleAction>,
    mut flight: ResMut<Flight>,
    mut wind: ResMut<Wind>,
    mut panel: ResMut<KitePanel>,
) {
    for action in actions.read() {
        match *action {
            ExampleAction::Reset => {}
            ExampleAction::Size(i) => match support::SIZES.get(i) {
                Some(&size) => flight.size = size,
                None => continue,
            },
            ExampleAction::ToggleNoise => {
                wind.toggle_uniform_noise(panel.noise_half_range);
                continue;
            }
            ExampleAction::ToggleDebug
            | ExampleAction::ToggleCamera
            | ExampleAction::ToggleWindField
            | ExampleAction::ToggleMode
            | ExampleAction::TogglePumping => continue,
        }
        if let Some(old) = flight.kite.take() {
            commands.entity(old).despawn();
        }
        let seed = wind.seed();
        wind.reseed(seed);
        panel.samples.clear();
        let kite = support::spawn_kite_at(&mut commands, &flight.design, flight.size, Vec3::ZERO);
        commands.entity(kite).insert(KeyboardSteered);
        flight.kite = Some(kite);
    }
}

/// Camera, debug layer, wind field and mode viewer keys.
fn toggle_views(
    mut actions: MessageReader<ExampleAction>,
    mut gizmos: ResMut<GizmoConfigStore>,
    mut cameras: Query<&mut KiteCamera>,
    mut render: ResMut<RenderSettings>,
    mut viewer: ResMut<ModeViewer>,
    flight: Res<Flight>,
) {
    for action in actions.read() {
        match *action {
            ExampleAction::ToggleDebug => toggle_debug_layer(&mut gizmos),
            ExampleAction::ToggleCamera => cameras.iter_mut().for_each(|mut c| c.toggle_mode()),
            ExampleAction::ToggleWindField => render.wind_field = !render.wind_field,
            ExampleAction::ToggleMode => viewer.toggle(flight.kite),
            ExampleAction::Reset | ExampleAction::Size(_) | ExampleAction::ToggleNoise => {}
            ExampleAction::TogglePumping => {}
        }
    }
}

/// The pumping key: pumping cycles on the shown kite, or back to manual.
fn toggle_pumping(
    mut commands: Commands,
    mut actions: MessageReader<ExampleAction>,
    panel: Res<KitePanel>,
    flight: Res<Flight>,
    kites: Query<(&Kite, Has<PumpingPilot>)>,
    tethers: Query<&Tether>,
) {
    for action in actions.read() {
        if *action != ExampleAction::TogglePumping {
            continue;
        }
        let Some(entity) = flight.kite else { continue };
        let Ok((kite, pumping)) = kites.get(entity) else {
            continue;
        };
        support::toggle_pumping(&mut commands, &panel, entity, kite, &tethers, pumping);
    }
}
