//! Every component and resource of the plugin is registered for reflection
//! (inspectors and scenes see them), found by walking the world's component
//! registry after a kite has flown; and the diagnostics plugin, when enabled,
//! reports the physics' timings.

mod common;

use airtens::prelude::*;
use bevy::diagnostic::DiagnosticsStore;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

#[test]
fn every_component_and_resource_is_registered_and_diagnostics_report() {
    let mut app = App::new();
    // Only explicit registrations count (see `unregistered_types`).
    app.insert_resource(AppTypeRegistry::default());
    app.add_plugins((
        MinimalPlugins,
        AirtensPlugins.build().enable::<AirtensDiagnosticsPlugin>(),
    ))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    app.update();
    let kite = app
        .world_mut()
        .spawn_kite_design(&common::reference_design(), DVec3::ZERO, DVec3::X)
        .unwrap();
    app.world_mut().entity_mut(kite).insert(KeyboardSteered);
    for _ in 0..10 {
        app.update();
    }
    let (seen, missing) = common::unregistered_types(&app);
    assert!(
        missing.is_empty(),
        "not registered for reflection: {missing:#?}"
    );
    // Kite, KiteSteering, KiteFlight, KiteSample, KeyboardSteered, Particle,
    // Rod, Cable, CableActuator, Foil, Tether, GroundAnchor, Structure and the
    // resources: the walk saw them by name.
    assert!(seen >= 20, "the walk saw only {seen} of our types");
    // The walk saw the kite's components and the plugin's resources.
    let registry = app.world().resource::<AppTypeRegistry>().read();
    for name in [
        "Kite",
        "Particle",
        "Rod",
        "Wind",
        "PhysicsEngine",
        "KeyBindings",
    ] {
        assert!(
            registry
                .iter()
                .any(|t| t.type_info().type_path_table().short_path() == name),
            "{name}"
        );
    }
    drop(registry);

    let store = app.world().resource::<DiagnosticsStore>();
    use airtens::plugin::{
        ISLANDS, PARTICLES, REAL_TIME_FACTOR, STABLE_STEP, STEP, STEP_TIME, SUBSTEPS,
    };
    let value = |path: &bevy::diagnostic::DiagnosticPath| {
        store.get(path).and_then(|d| d.value()).unwrap_or(-1.0)
    };
    // The default step: one per 64 Hz tick, within the stable step.
    assert_eq!(value(&SUBSTEPS), 1.0);
    assert!((value(&STEP) - 1e3 / 64.0).abs() < 1e-9, "{}", value(&STEP));
    assert!(
        value(&STABLE_STEP) > value(&STEP),
        "{}",
        value(&STABLE_STEP)
    );
    assert_eq!(value(&PARTICLES), 21.0);
    assert!(value(&STEP_TIME) > 0.0);
    assert!(value(&REAL_TIME_FACTOR) > 0.0);
    assert_eq!(value(&ISLANDS), 0.0);
}
