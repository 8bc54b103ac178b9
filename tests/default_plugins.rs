//! The plugin runs beside Bevy's `DefaultPlugins` (here without a window or
//! renderer: the headless feature set plus `default_app`), not only
//! `MinimalPlugins`.

use airtens::physics::presets::{BenchVariant, bench_kite};
use airtens::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

#[test]
fn plugin_steps_a_kite_inside_default_plugins() {
    let mut app = App::new();
    app.add_plugins((DefaultPlugins, AirtensPlugin::default()))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
        .add_systems(Startup, |mut commands: Commands| {
            spawn_blueprint(&mut commands, &bench_kite(10, BenchVariant::Soft));
        });
    app.world_mut().resource_mut::<PhysicsSettings>().ground = false;
    // The first update only starts the clock.
    for _ in 0..65 {
        app.update();
    }
    let clock = app.world().resource::<SimulationClock>();
    assert!(
        (clock.time - 1.0).abs() < 1e-9,
        "one simulated second: {}",
        clock.time
    );
    // Transforms follow the physics, and Bevy's propagation gives the same in GlobalTransform.
    let mut q = app
        .world_mut()
        .query::<(&Particle, &Transform, &GlobalTransform)>();
    let mut count = 0;
    for (p, t, g) in q.iter(app.world()) {
        assert!((t.translation - p.position.as_vec3()).length() < 1e-4);
        assert!(
            (g.translation() - t.translation).length() < 1e-3,
            "root at the origin"
        );
        count += 1;
    }
    assert_eq!(count, 20);
}
