//! The keyboard controls, driven by injected key presses in a headless app
//! (`MinimalPlugins`, no window): steering follows the held key and the
//! kite's steering angle changes sign with it; pause, step, speed and the
//! app-level keys do what they say.

use airtens::physics::design::KiteDesign;
use airtens::physics::wind::WindSpec;
use airtens::prelude::*;
use bevy::input::ButtonInput;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use std::time::Duration;

const DT: f64 = 2e-4;
const SUBSTEPS: u32 = 16;

fn app_with_kite() -> (App, Entity) {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads");
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AirtensPlugin::default(), KiteKeyboardPlugin))
        .insert_resource(Time::<Fixed>::from_duration(Duration::from_secs_f64(
            DT * f64::from(SUBSTEPS),
        )))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
        .insert_resource(Wind::new(WindSpec::default(), 1).with_ramp_up(design.launch.wind_ramp));
    app.world_mut().resource_mut::<PhysicsSettings>().substeps = SUBSTEPS;
    app.update();
    let world = app.world_mut();
    let mut queue = bevy::ecs::world::CommandQueue::default();
    let kite = {
        let mut commands = Commands::new(&mut queue, world);
        let kite = spawn_kite_design(
            &mut commands,
            &design,
            airtens::physics::Vec3::zeros(),
            airtens::physics::Vec3::x(),
        )
        .expect("the reference design builds");
        commands.entity(kite).insert(KeyboardSteered);
        kite
    };
    queue.apply(world);
    (app, kite)
}

fn keys(app: &mut App) -> Mut<'_, ButtonInput<KeyCode>> {
    app.world_mut().resource_mut::<ButtonInput<KeyCode>>()
}

/// One frame: the key state as set, then `just_*` cleared as Bevy's input
/// plugin would at the start of the next frame.
fn frame(app: &mut App) {
    app.update();
    keys(app).clear();
}

fn fly(app: &mut App, seconds: f64) {
    let ticks = (seconds / (DT * f64::from(SUBSTEPS))).round() as usize;
    for _ in 0..ticks {
        frame(app);
    }
}

fn steering(app: &App, kite: Entity) -> (f64, f64) {
    let input = app.world().get::<KiteSteering>(kite).unwrap().input;
    let angle = app
        .world()
        .resource::<KiteTelemetry>()
        .get(kite)
        .expect("a telemetry sample")
        .steering_angle;
    (input, angle)
}

#[test]
fn held_keys_steer_the_kite_right_then_left() {
    let (mut app, kite) = app_with_kite();
    fly(&mut app, 10.0);
    let (input, level) = steering(&app, kite);
    assert_eq!(input, 0.0);

    keys(&mut app).press(KeyCode::ArrowRight);
    fly(&mut app, 40.0);
    let (input, right) = steering(&app, kite);
    assert_eq!(input, 1.0);
    assert!(
        right > level + 5.0,
        "right key: {level:.2} -> {right:.2} deg"
    );

    // Releasing the key neutralises the input; holding D's mirror (A) steers left.
    keys(&mut app).release(KeyCode::ArrowRight);
    frame(&mut app);
    assert_eq!(steering(&app, kite).0, 0.0);
    keys(&mut app).press(KeyCode::KeyA);
    fly(&mut app, 60.0);
    let (input, left) = steering(&app, kite);
    assert_eq!(input, -1.0);
    assert!(left < -5.0, "left key: angle {left:.2} deg");
}

#[test]
fn pause_step_speed_and_app_keys() {
    let (mut app, _) = app_with_kite();
    frame(&mut app);
    let time = |app: &App| app.world().resource::<SimulationClock>().time;

    keys(&mut app).press(KeyCode::Space);
    frame(&mut app);
    keys(&mut app).release(KeyCode::Space);
    assert!(app.world().resource::<PhysicsSettings>().paused);
    let paused_at = time(&app);
    frame(&mut app);
    frame(&mut app);
    assert_eq!(time(&app), paused_at, "paused: no steps");

    keys(&mut app).press(KeyCode::Period);
    frame(&mut app);
    keys(&mut app).release(KeyCode::Period);
    frame(&mut app);
    let stepped = time(&app) - paused_at;
    assert!(
        stepped > 0.0 && stepped <= DT * f64::from(SUBSTEPS) + 1e-12,
        "one tick: {stepped}"
    );

    for (key, presses, expected) in [
        (KeyCode::BracketRight, 5, 10.0),
        (KeyCode::BracketLeft, 1, 5.0),
        (KeyCode::BracketLeft, 9, 0.1),
    ] {
        for _ in 0..presses {
            keys(&mut app).press(key);
            frame(&mut app);
            keys(&mut app).release(key);
            frame(&mut app);
        }
        assert_eq!(
            app.world().resource::<PhysicsSettings>().time_scale,
            expected
        );
    }

    // Messages live two frames: read them after each key's frame.
    let mut cursor = app
        .world()
        .resource::<Messages<ControlAction>>()
        .get_cursor();
    let mut sent = Vec::new();
    for key in [KeyCode::KeyR, KeyCode::Digit3, KeyCode::KeyN, KeyCode::KeyC] {
        keys(&mut app).press(key);
        frame(&mut app);
        keys(&mut app).release(key);
        sent.extend(
            cursor
                .read(app.world().resource::<Messages<ControlAction>>())
                .copied(),
        );
    }
    assert_eq!(
        sent,
        [
            ControlAction::Reset,
            ControlAction::Size(2),
            ControlAction::ToggleNoise,
            ControlAction::ToggleCamera
        ]
    );
}
