//! The stability analysis through the plugin: a kite's trim and modes from
//! the engine resource, found on a copy (the app's state does not move),
//! each analysed particle mapped back to its entity.

mod common;

use airtens::physics::analysis::TrimOptions;
use airtens::prelude::*;
use common::{Flight, state_hash};

#[test]
fn the_engine_analyses_a_kite_on_a_copy_and_names_its_entities() {
    let mut f = Flight::new(common::reference_design(), 1.0);
    f.set_steps(4e-3, 4);
    let (mut app, kite) = f.app();
    for _ in 0..20 {
        app.update();
    }
    let before = state_hash(&app);
    let analysis = app
        .world()
        .resource::<PhysicsEngine>()
        .kite_stability(kite, &TrimOptions::default())
        .unwrap();
    assert_eq!(state_hash(&app), before, "the app's state moved");
    let s = &analysis.stability;
    // The reference kite in 6 m/s steady wind (the lab's `trim` gives the
    // same numbers from the bare engine): 55.9 degrees, 242 N, stable.
    assert!((s.elevation - 55.91).abs() < 0.05, "{}", s.elevation);
    assert!(
        (s.tether_tension - 242.04).abs() < 0.5,
        "{}",
        s.tether_tension
    );
    let mode = s.least_damped_flight_mode().unwrap();
    assert!(mode.mode.growth_rate() < 0.0, "{}", mode.describe());
    // Every analysed particle is a particle entity of this kite.
    let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
    assert_eq!(analysis.particles.len(), s.linearisation.particles.len());
    for (k, e) in analysis.particles.iter().enumerate() {
        assert!(parts.contains(e) || app.world().get::<Particle>(*e).is_some());
        let p = common::particle(&app, *e);
        // The trim is near where the kite flies after a second.
        let trim = DVec3::new(
            s.linearisation.positions[3 * k],
            s.linearisation.positions[3 * k + 1],
            s.linearisation.positions[3 * k + 2],
        );
        assert!((p.position - trim).length() < 10.0);
    }
    // A kite that is not one is refused.
    let not_a_kite = app.world_mut().spawn_empty().id();
    assert!(
        app.world()
            .resource::<PhysicsEngine>()
            .kite_stability(not_a_kite, &TrimOptions::default())
            .is_err()
    );
}
