//! Shared by the examples, in the style of avian's `examples_common_3d`: the
//! reference kite and its flight settings, the sky-and-ground scene, the
//! example-level keys (restart, sizes, noise, camera, debug, wind field) and the
//! screenshot mode (`--screenshot PATH --frames N`), and the `park` example's
//! world (`park`). Each example uses part of it.
#![allow(dead_code)]

pub mod park;

use airtens::prelude::*;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy::window::WindowResolution;
use bevy_airtens_render::{InterpolatedPosition, KiteCamera};
use std::path::PathBuf;

/// The reference design, from the repository's assets.
pub const REFERENCE_DESIGN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/kites/reference.kite.ron"
);
/// The report's four kite sizes (spine length), m.
pub const SIZES: [f64; 4] = [2.9, 3.3, 3.9, 5.8];
/// Mean wind speed, m/s.
pub const WIND_SPEED: f64 = 6.0;
/// Half-width of the report's uniform wind noise, m/s (5 to 7 m/s).
pub const NOISE_HALF_RANGE: f64 = 1.0;
/// Seed of the wind noise.
pub const SEED: u64 = 1;

/// The all-round design (holds the middle from 3 to 12 m/s).
pub const ALLROUND_DESIGN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/kites/allround.kite.ron"
);

/// The power design (flies across the wind; its pumping cycles are the
/// lab's `power` study).
pub const POWER_DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/kites/power.kite.ron");

/// The design `--design` names (`allround`, `reference`, `power` or a
/// file), or `default` when it is not given (`power` with `--pumping`);
/// exits with the error if it does not load.
pub fn chosen_design(options: &Options, default: &str) -> KiteDesign {
    let fallback = if options.pumping { "power" } else { default };
    let name = options.design.as_deref().unwrap_or(fallback);
    let path = match name {
        "allround" => ALLROUND_DESIGN,
        "reference" => REFERENCE_DESIGN,
        "power" => POWER_DESIGN,
        file => file,
    };
    KiteDesign::load(path).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    })
}

/// The reference design, or exit with its error.
pub fn reference_design() -> KiteDesign {
    KiteDesign::load(REFERENCE_DESIGN).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    })
}

/// The wind of the examples: `WIND_SPEED` along +X, with the report's noise
/// if `noisy`, rising over the design's launch ramp.
pub fn wind(design: &KiteDesign, noisy: bool) -> Wind {
    let mut wind = Wind::steady(WIND_SPEED)
        .with_seed(SEED)
        .with_ramp_up(design.launch.wind_ramp);
    wind.set_uniform_noise(noisy.then_some(NOISE_HALF_RANGE));
    wind
}

/// Spawns `design` at `size` with its tether anchored at `anchor`, in the
/// wind along +X; returns the kite's root.
pub fn spawn_kite_at(
    commands: &mut Commands,
    design: &KiteDesign,
    size: f64,
    anchor: Vec3,
) -> Entity {
    let design = design.scaled_to(size);
    spawn_kite_design(commands, &design, anchor.as_dvec3(), DVec3::X).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    })
}

/// What the example-level keys ask for (the physics' own keys, steering,
/// reel, pause, step and speed, are the plugin's `KiteKeyboardPlugin`).
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExampleAction {
    /// Start the flight again (R, or the panel's restart button).
    Reset,
    /// Fly the size with this index in [`SIZES`] (1 to 4, or the panel).
    Size(usize),
    /// Wind noise on or off (N).
    ToggleNoise,
    /// Switch camera (C).
    ToggleCamera,
    /// Debug layer on or off (G).
    ToggleDebug,
    /// The wind field arrows on or off (W).
    ToggleWindField,
    /// The least-damped mode animated at the trim, or back to the flight (M).
    ToggleMode,
    /// Pumping cycles on a winch, or back to manual steering (P).
    TogglePumping,
}

/// The example-level keys as [`ExampleAction`]s (by default R, 1-4, N, C,
/// G, W, M), and the panel's buttons too when it is there.
pub struct ExampleKeysPlugin {
    /// Each key and what it asks for.
    pub keys: Vec<(KeyCode, ExampleAction)>,
}

impl Default for ExampleKeysPlugin {
    fn default() -> Self {
        use KeyCode::*;
        ExampleKeysPlugin {
            keys: vec![
                (KeyR, ExampleAction::Reset),
                (Digit1, ExampleAction::Size(0)),
                (Digit2, ExampleAction::Size(1)),
                (Digit3, ExampleAction::Size(2)),
                (Digit4, ExampleAction::Size(3)),
                (KeyN, ExampleAction::ToggleNoise),
                (KeyC, ExampleAction::ToggleCamera),
                (KeyG, ExampleAction::ToggleDebug),
                (KeyW, ExampleAction::ToggleWindField),
                (KeyM, ExampleAction::ToggleMode),
                (KeyP, ExampleAction::TogglePumping),
            ],
        }
    }
}

impl ExampleKeysPlugin {
    /// Only these keys (an example that uses the others for itself).
    pub fn only(keys: &[(KeyCode, ExampleAction)]) -> Self {
        ExampleKeysPlugin {
            keys: keys.to_vec(),
        }
    }
}

/// The keys the example binds, read every frame.
#[derive(Resource, Clone)]
struct ExampleKeys(Vec<(KeyCode, ExampleAction)>);

impl Plugin for ExampleKeysPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<ExampleAction>()
            .add_message::<bevy_airtens_render::PanelRequest>()
            .insert_resource(ExampleKeys(self.keys.clone()))
            .add_systems(Startup, name_keys_on_panel)
            .add_systems(Update, (read_example_keys, panel_requests));
    }
}

/// The panel (if the app has one) names the example's own keys.
fn name_keys_on_panel(
    keys: Res<ExampleKeys>,
    panel: Option<ResMut<bevy_airtens_render::KitePanel>>,
) {
    let Some(mut panel) = panel else {
        return;
    };
    let key_of = |action: ExampleAction| {
        keys.0
            .iter()
            .find(|(_, a)| *a == action)
            .map(|(k, _)| format!("{k:?}").trim_start_matches("Key").to_string())
    };
    panel.restart_key = key_of(ExampleAction::Reset);
    panel.noise_key = key_of(ExampleAction::ToggleNoise);
    panel.wind_field_key = key_of(ExampleAction::ToggleWindField);
    panel.mode_key = key_of(ExampleAction::ToggleMode);
}

fn read_example_keys(
    keys: Res<ButtonInput<KeyCode>>,
    bound: Res<ExampleKeys>,
    mut actions: MessageWriter<ExampleAction>,
) {
    for &(key, action) in &bound.0 {
        if keys.just_pressed(key) {
            actions.write(action);
        }
    }
}

fn panel_requests(
    mut requests: MessageReader<bevy_airtens_render::PanelRequest>,
    mut actions: MessageWriter<ExampleAction>,
) {
    for request in requests.read() {
        actions.write(match *request {
            bevy_airtens_render::PanelRequest::Restart => ExampleAction::Reset,
            bevy_airtens_render::PanelRequest::Size(i) => ExampleAction::Size(i),
        });
    }
}

/// `DefaultPlugins` with a 1280x720 window titled `title`.
pub fn window_plugins(title: &str) -> impl PluginGroup {
    DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: title.into(),
            resolution: WindowResolution::new(1280, 720),
            ..default()
        }),
        ..default()
    })
}

/// Sky, sun, and a green field.
pub fn spawn_scenery(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
) {
    spawn_sky(commands);
    commands.spawn((
        Name::new("field"),
        Mesh3d(meshes.add(Plane3d::default().mesh().size(600.0, 600.0))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.32, 0.55, 0.25),
            perceptual_roughness: 1.0,
            ..default()
        })),
        Transform::from_xyz(0.0, -0.01, 0.0),
    ));
}

/// Sky colour, ambient light and the sun.
pub fn spawn_sky(commands: &mut Commands) {
    commands.insert_resource(ClearColor(Color::srgb(0.55, 0.75, 0.95)));
    commands.insert_resource(GlobalAmbientLight {
        color: Color::WHITE,
        brightness: 400.0,
        ..default()
    });
    commands.spawn((
        Name::new("sun"),
        DirectionalLight {
            illuminance: 9_000.0,
            ..default()
        },
        Transform::from_xyz(-30.0, 60.0, 20.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

/// A camera that follows `target` (or the first kite).
pub fn spawn_follow_camera(commands: &mut Commands, target: Option<Entity>) -> Entity {
    commands
        .spawn((
            Name::new("camera"),
            Camera3d::default(),
            Transform::from_xyz(-20.0, 5.0, 10.0).looking_at(Vec3::new(20.0, 20.0, 0.0), Vec3::Y),
            KiteCamera {
                target,
                yaw: -1.1,
                pitch: 0.05,
                distance: 17.0,
                ..default()
            },
        ))
        .id()
}

/// Command-line options common to the windowed examples.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Save a screenshot here and exit.
    pub screenshot: Option<PathBuf>,
    /// Frames to render before the screenshot.
    pub frames: u32,
    /// Simulation speed at start.
    pub speed: f64,
    /// Steering input held from the start.
    pub steer: f64,
    /// The wind model at start, if not the example's own.
    pub wind: Option<bevy_airtens_render::PanelWind>,
    /// Power-law shear exponent at start (factor 1 at 25 m).
    pub shear: Option<f64>,
    /// Show the wind field arrows from the start.
    pub wind_field: bool,
    /// The design to fly: `allround`, `reference` or a `.kite.ron` file.
    pub design: Option<String>,
    /// Open the mode viewer at this frame.
    pub show_mode: Option<u32>,
    /// Hold this steering angle from the start, degrees (the panel's
    /// "hold angle").
    pub hold: Option<f64>,
    /// Fly the panel's figure-eight from the start (the panel's
    /// "figure-eight").
    pub figure_eight: bool,
    /// A given physics step, s, instead of the chosen one.
    pub dt: Option<f64>,
    /// Fly pumping cycles from the start (the panel's "pumping"; the power
    /// kite unless `--design` says otherwise).
    pub pumping: bool,
    /// Kites in the crowd (the festival).
    pub kites: Option<usize>,
}

impl Options {
    /// Reads `--screenshot PATH`, `--frames N`, `--speed X`, `--steer U`,
    /// `--wind steady|noise|gusts|turbulence`, `--shear EXPONENT`, `--wind-field`,
    /// `--design allround|reference|FILE`, `--show-mode FRAME`, `--hold DEGREES`,
    /// `--figure-eight`, `--dt SECONDS`, `--pumping`, `--kites N`.
    pub fn from_args() -> Options {
        let mut options = Options {
            frames: 60,
            speed: 1.0,
            ..default()
        };
        let mut args = std::env::args().skip(1);
        while let Some(arg) = args.next() {
            let mut value = || {
                args.next().unwrap_or_else(|| {
                    eprintln!("{arg} needs a value");
                    std::process::exit(2)
                })
            };
            match arg.as_str() {
                "--screenshot" => options.screenshot = Some(value().into()),
                "--frames" => options.frames = parse(&arg, &value()),
                "--speed" => options.speed = parse(&arg, &value()),
                "--steer" => options.steer = parse(&arg, &value()),
                "--wind" => {
                    use bevy_airtens_render::PanelWind;
                    options.wind = Some(match value().as_str() {
                        "steady" => PanelWind::Steady,
                        "noise" => PanelWind::ReportNoise,
                        "gusts" => PanelWind::Gusts,
                        "turbulence" => PanelWind::Turbulence,
                        other => {
                            eprintln!(
                                "--wind {other}: expected steady, noise, gusts or turbulence"
                            );
                            std::process::exit(2)
                        }
                    })
                }
                "--shear" => options.shear = Some(parse(&arg, &value())),
                "--wind-field" => options.wind_field = true,
                "--design" => options.design = Some(value()),
                "--show-mode" => options.show_mode = Some(parse(&arg, &value())),
                "--hold" => options.hold = Some(parse(&arg, &value())),
                "--figure-eight" => options.figure_eight = true,
                "--pumping" => options.pumping = true,
                "--kites" => options.kites = Some(parse(&arg, &value())),
                "--dt" => {
                    let dt: f64 = parse(&arg, &value());
                    if !(dt > 0.0 && dt.is_finite()) {
                        eprintln!("--dt {dt}: a step is a positive number of seconds");
                        std::process::exit(2)
                    }
                    options.dt = Some(dt)
                }
                other => {
                    eprintln!(
                        "unknown option {other}; options: --screenshot PATH --frames N --speed X \
                         --steer U --wind steady|noise|gusts|turbulence --shear EXPONENT --wind-field \
                         --design allround|reference|power|FILE --show-mode FRAME --hold DEGREES \
                         --figure-eight --dt SECONDS --pumping --kites N"
                    );
                    std::process::exit(2)
                }
            }
        }
        options
    }
}

fn parse<T: std::str::FromStr>(name: &str, text: &str) -> T {
    text.parse().unwrap_or_else(|_| {
        eprintln!("{name}: cannot read {text:?}");
        std::process::exit(2)
    })
}

/// Applies the start speed and steering, and the screenshot mode if asked.
pub fn apply_options(app: &mut App, options: &Options) {
    let mut settings = app.world_mut().resource_mut::<PhysicsSettings>();
    settings.time_scale = options.speed;
    // The step is chosen from the engine's stable step (one per 64 Hz tick
    // for the reference kite, 1 ms steps in the report's noise) unless given.
    if let Some(dt) = options.dt {
        settings.step = StepMode::Fixed(dt);
    }
    app.insert_resource(HeldSteering(options.steer));
    let panel = app
        .world()
        .get_resource::<bevy_airtens_render::KitePanel>()
        .cloned()
        .unwrap_or_default();
    let mut wind = app.world_mut().resource_mut::<Wind>();
    if let Some(model) = options.wind {
        model.apply(&mut wind, &panel);
    }
    if let Some(exponent) = options.shear {
        wind.shear = Shear::PowerLaw {
            exponent,
            reference_height: panel.shear_reference_height,
        };
    }
    if options.wind_field {
        app.world_mut()
            .resource_mut::<bevy_airtens_render::RenderSettings>()
            .wind_field = true;
    }
    app.add_systems(Update, hold_steering);
    if let Some(target) = options.hold {
        app.insert_resource(HoldAngle(target))
            .add_systems(Update, hold_angle);
    }
    if options.figure_eight {
        if options.hold.is_some() {
            eprintln!("--hold and --figure-eight both steer the kite: give one of them");
            std::process::exit(2);
        }
        app.add_systems(Update, fly_figure_eight);
    }
    if options.pumping {
        if options.hold.is_some() || options.figure_eight {
            eprintln!("--pumping steers the kite itself: leave out --hold and --figure-eight");
            std::process::exit(2);
        }
        app.add_systems(Update, fly_pumping_cycles);
    }
    if let Some(frame) = options.show_mode {
        app.insert_resource(ShowModeAt { frame, seen: 0 })
            .add_systems(Update, show_mode_at);
    }
    if let Some(path) = &options.screenshot {
        app.insert_resource(ScreenshotMode {
            path: path.clone(),
            frames: options.frames.max(3),
            frame: 0,
        })
        .add_systems(Update, screenshot_mode);
    }
}

#[derive(Resource)]
struct HeldSteering(f64);

#[derive(Resource)]
struct HoldAngle(f64);

/// Puts the panel's angle hold (with its tuning) on each new kite.
fn hold_angle(
    mut commands: Commands,
    target: Res<HoldAngle>,
    panel: Option<Res<bevy_airtens_render::KitePanel>>,
    kites: Query<Entity, Added<Kite>>,
) {
    let (authority, delay, lag) = panel.map_or((20.0, 2.0, 2.0), |p| p.hold_tuning);
    for kite in &kites {
        commands
            .entity(kite)
            .insert(SteeringAngleHold::tuned(target.0, authority, delay, lag));
    }
}

/// Puts the panel's figure-eight pilot on each new kite.
fn fly_figure_eight(
    mut commands: Commands,
    panel: Option<Res<bevy_airtens_render::KitePanel>>,
    kites: Query<Entity, Added<Kite>>,
) {
    let path = panel.map_or_else(FigureEight::default, |p| p.figure_eight);
    for kite in &kites {
        commands
            .entity(kite)
            .insert(FigureEightPilot::turning(path));
    }
}

/// Puts the panel's pumping pilot on each new kite, its plan moved to the
/// kite's line.
fn fly_pumping_cycles(
    mut commands: Commands,
    panel: Option<Res<bevy_airtens_render::KitePanel>>,
    kites: Query<(Entity, &Kite), Added<Kite>>,
    tethers: Query<&Tether>,
) {
    let panel = panel.map(|p| p.clone()).unwrap_or_default();
    for (entity, kite) in &kites {
        toggle_pumping(&mut commands, &panel, entity, kite, &tethers, false);
    }
}

/// Starts pumping cycles on `kite` (the panel's plan from its line as it
/// is, the panel's winch), or, if `pumping` (it flies them now), stops
/// them: the winch comes off and the depower goes back to 0.
pub fn toggle_pumping(
    commands: &mut Commands,
    panel: &bevy_airtens_render::KitePanel,
    entity: Entity,
    kite: &Kite,
    tethers: &Query<&Tether>,
    pumping: bool,
) {
    if pumping {
        bevy_airtens_render::stop_pumping(commands, entity, kite.tether);
        return;
    }
    let line = tethers.get(kite.tether).ok().map(|t| t.rest_length);
    match panel.pumping_pilot(line) {
        Ok(pilot) => {
            commands
                .entity(entity)
                .remove::<(SteeringAngleHold, FigureEightPilot)>()
                .insert(pilot);
        }
        Err(e) => eprintln!("pumping: {e}"),
    }
}

#[derive(Resource)]
struct ShowModeAt {
    frame: u32,
    seen: u32,
}

/// Opens the mode viewer once, at the frame `--show-mode` names.
fn show_mode_at(
    mut at: ResMut<ShowModeAt>,
    viewer: Option<ResMut<bevy_airtens_render::ModeViewer>>,
) {
    at.seen += 1;
    if at.seen == at.frame
        && let Some(mut viewer) = viewer
    {
        viewer.toggle(None);
    }
}

fn hold_steering(
    held: Res<HeldSteering>,
    mut kites: Query<&mut KiteSteering, Added<KiteSteering>>,
) {
    for mut steering in &mut kites {
        steering.input = held.0;
    }
}

#[derive(Resource)]
struct ScreenshotMode {
    path: PathBuf,
    frames: u32,
    frame: u32,
}

/// Something the screenshot check looks for: its name and where it is, in
/// the points file (`landmark NAME X Y`), when it is on screen.
#[derive(Component, Clone, Copy, Debug)]
pub struct Landmark(pub &'static str);

/// Renders `frames` frames (pausing the physics for the last few so the
/// picture holds still), then saves the window, writes beside it where the
/// kite's sails and tether and the [`Landmark`]s are on screen, and how
/// rods and sails were drawn (`PATH.points`), and exits.
#[allow(clippy::too_many_arguments)]
fn screenshot_mode(
    mut commands: Commands,
    mut mode: ResMut<ScreenshotMode>,
    mut settings: ResMut<PhysicsSettings>,
    cameras: Query<(&Camera, &GlobalTransform), With<Camera3d>>,
    landmarks: Query<(&Landmark, &GlobalTransform)>,
    windows: Query<&Window>,
    foils: Query<&Foil>,
    tethers: Query<&Tether>,
    anchors: Query<&GroundAnchor>,
    positions: Query<&InterpolatedPosition>,
    rods: Query<&Rod>,
    style: Res<bevy_airtens_render::DrawStyle>,
) {
    mode.frame += 1;
    if mode.frame == mode.frames - 2 {
        settings.paused = true;
    }
    if mode.frame != mode.frames {
        return;
    }
    let (Ok((camera, eye)), Ok(window)) = (cameras.single(), windows.single()) else {
        eprintln!("screenshot: no single 3-D camera or window");
        std::process::exit(1)
    };
    let scale = window.scale_factor();
    let project = |p: Vec3| camera.world_to_viewport(eye, p).ok().map(|v| v * scale);
    let mut lines = vec![
        format!(
            "size {} {}",
            window.physical_width(),
            window.physical_height()
        ),
        format!("style {:?}", *style),
    ];
    for foil in &foils {
        let corners = foil
            .corners
            .map(|c| bevy_airtens_render::drawn_point(&c, &positions, &rods));
        if let [Some(a), Some(b), Some(c)] = corners
            && let Some(p) = project((a + b + c) / 3.0)
        {
            lines.push(format!("foil {} {}", p.x, p.y));
        }
    }
    for tether in &tethers {
        let (Ok(anchor), Some(end)) = (
            anchors.get(tether.anchor),
            bevy_airtens_render::drawn_point(&tether.end, &positions, &rods),
        ) else {
            continue;
        };
        let start = anchor.position.as_vec3();
        if let (Some(p), Some(q)) = (
            project(start.lerp(end, 0.93)),
            project(start.lerp(end, 0.99)),
        ) {
            lines.push(format!("tether {} {} {} {}", p.x, p.y, q.x, q.y));
        }
    }
    for (landmark, at) in &landmarks {
        if let Some(p) = project(at.translation()) {
            lines.push(format!("landmark {} {} {}", landmark.0, p.x, p.y));
        }
    }
    let points = mode.path.with_extension("points");
    if let Err(e) = std::fs::write(&points, lines.join("\n") + "\n") {
        eprintln!("screenshot: cannot write {}: {e}", points.display());
        std::process::exit(1)
    }
    let path = mode.path.clone();
    commands
        .spawn(Screenshot::primary_window())
        .observe(save_to_disk(path))
        .observe(
            |_: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
                exit.write(AppExit::Success);
            },
        );
}
