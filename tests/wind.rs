//! The wind in space through the plugin: shear and frozen turbulence reach
//! each foil at its own place, deterministically; a wind the engine cannot
//! use is one error naming the wind, and the kite flies on without it.

mod common;

use airtens::prelude::*;
use airtens_physics::wind::iec::TurbulenceClass;
use airtens_physics::wind::{Intensity, Shear, TurbulenceGrid, TurbulenceSpec};
use bevy::prelude::*;
use common::{Flight, reference_design, state_hash};

/// A small field (128 x 16 x 16 cells of 2 m: 256 x 32 x 32 m), quick to
/// generate and wide enough for the 3.3 m kite.
fn small_turbulence(seed: u64) -> TurbulenceSpec {
    TurbulenceSpec {
        intensity: Intensity::Class(TurbulenceClass::A),
        height: 25.0,
        grid: TurbulenceGrid {
            cells: [128, 16, 16],
            spacing: [2.0; 3],
        },
        seed,
    }
}

fn flight(shear: Shear, turbulence: Option<TurbulenceSpec>) -> Flight {
    let mut f = Flight::new(reference_design().with_nodes(6), 3.0);
    f.set_steps(1e-3, 16);
    f.integrator = Integrator::ImplicitRods;
    f.shear = shear;
    f.turbulence = turbulence;
    f
}

/// Ticks `app` `ticks` times, collecting every simulation error.
fn tick_collecting_errors(app: &mut App, ticks: usize) -> Vec<SimulationError> {
    let mut errors = Vec::new();
    for _ in 0..ticks {
        app.update();
        errors.extend(
            app.world_mut()
                .resource_mut::<Messages<SimulationError>>()
                .drain(),
        );
    }
    errors
}

fn foil_winds(app: &mut App) -> Vec<DVec3> {
    let mut q = app.world_mut().query::<&Foil>();
    q.iter(app.world()).map(|f| f.state.wind).collect()
}

/// Above the kite's height everywhere: each foil feels less than the mean.
const POWER: Shear = Shear::PowerLaw {
    exponent: 0.2,
    reference_height: 100.0,
};

#[test]
fn shear_and_turbulence_reach_each_foil_at_its_own_place() {
    let ticks = 120;
    let (mut uniform, _) = flight(Shear::Uniform, None).app();
    let errors = tick_collecting_errors(&mut uniform, ticks);
    assert!(errors.is_empty(), "{errors:?}");
    let still = foil_winds(&mut uniform);
    assert!(still.windows(2).all(|w| w[0] == w[1]), "uniform: {still:?}");

    let (mut sheared, _) = flight(POWER, None).app();
    assert!(tick_collecting_errors(&mut sheared, ticks).is_empty());
    let winds = foil_winds(&mut sheared);
    // Under the power law the wind is weaker below 100 m, different at each
    // foil's height, and along the mean wind only.
    for w in &winds {
        assert!(
            w.x > 0.0 && w.x < still[0].x,
            "{w:?} against {:?}",
            still[0]
        );
        assert!(w.y == 0.0 && w.z == 0.0, "{w:?}");
    }
    assert!(winds.windows(2).any(|w| w[0] != w[1]), "{winds:?}");
    assert_ne!(state_hash(&sheared), state_hash(&uniform));

    let turbulent = |seed| {
        let (mut app, _) = flight(POWER, Some(small_turbulence(seed))).app();
        let errors = tick_collecting_errors(&mut app, ticks);
        assert!(errors.is_empty(), "{errors:?}");
        let winds = foil_winds(&mut app);
        (state_hash(&app), winds)
    };
    let (a, winds) = turbulent(5);
    // Turbulence blows across and up too, and differs from foil to foil.
    assert!(winds.iter().any(|w| w.z != 0.0 && w.y != 0.0), "{winds:?}");
    assert!(winds.windows(2).all(|w| w[0] != w[1]), "{winds:?}");
    assert_ne!(a, state_hash(&sheared));
    // The same seed flies the same, bit for bit; another seed otherwise.
    assert_eq!(turbulent(5).0, a);
    assert_ne!(turbulent(6).0, a);
}

#[test]
fn an_invalid_shear_is_one_error_and_the_kite_flies_in_uniform_wind() {
    let ticks = 60;
    let (mut reference, _) = flight(Shear::Uniform, None).app();
    tick_collecting_errors(&mut reference, ticks);
    for bad in [
        Shear::LogLaw {
            roughness: 0.0,
            reference_height: 10.0,
        },
        Shear::PowerLaw {
            exponent: f64::NAN,
            reference_height: 10.0,
        },
    ] {
        let (mut app, _) = flight(bad, None).app();
        let errors = tick_collecting_errors(&mut app, ticks);
        assert_eq!(errors.len(), 1, "once: {errors:?}");
        assert_eq!(errors[0].kind, ErrorKind::InvalidWind);
        assert!(
            errors[0].message.contains("uniform with height"),
            "{}",
            errors[0].message
        );
        assert_eq!(state_hash(&app), state_hash(&reference), "{bad:?}");
    }
}

#[test]
fn a_turbulence_grid_too_small_for_the_kite_is_one_error_and_is_left_off() {
    let ticks = 60;
    let (mut reference, _) = flight(Shear::Uniform, None).app();
    tick_collecting_errors(&mut reference, ticks);
    let mut tiny = small_turbulence(1);
    // 4 m across: less than twice the kite's span.
    tiny.grid.cells = [64, 4, 16];
    tiny.grid.spacing = [2.0, 1.0, 2.0];
    let (mut app, _) = flight(Shear::Uniform, Some(tiny)).app();
    let errors = tick_collecting_errors(&mut app, ticks);
    assert_eq!(errors.len(), 1, "once: {errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidWind);
    assert!(
        errors[0].message.contains("too small"),
        "{}",
        errors[0].message
    );
    assert_eq!(state_hash(&app), state_hash(&reference));
    // A grid that fits is taken up without another word.
    app.world_mut().resource_mut::<Wind>().turbulence = Some(small_turbulence(1));
    assert!(tick_collecting_errors(&mut app, 10).is_empty());
    assert!(
        app.world()
            .resource::<PhysicsEngine>()
            .simulation()
            .wind()
            .turbulence()
            .is_some()
    );
}

#[test]
fn a_negative_intensity_is_one_error_until_it_is_corrected() {
    let mut bad = small_turbulence(2);
    bad.intensity = Intensity::Given(-0.1);
    let (mut app, _) = flight(Shear::Uniform, Some(bad)).app();
    let errors = tick_collecting_errors(&mut app, 30);
    assert_eq!(errors.len(), 1, "once: {errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidWind);
    assert!(
        errors[0].message.contains("intensity"),
        "{}",
        errors[0].message
    );
    let turbulence = |app: &App| {
        app.world()
            .resource::<PhysicsEngine>()
            .simulation()
            .wind()
            .turbulence()
            .map(|(i, _)| *i)
    };
    assert_eq!(turbulence(&app), None);
    // Corrected, it is taken up at the next tick without another word.
    app.world_mut()
        .resource_mut::<Wind>()
        .turbulence
        .as_mut()
        .unwrap()
        .intensity = Intensity::Given(0.1);
    assert!(tick_collecting_errors(&mut app, 5).is_empty());
    assert_eq!(turbulence(&app), Some(Intensity::Given(0.1)));
}

#[test]
fn a_design_file_can_pick_the_flat_plate_for_its_sails() {
    let text = include_str!("../assets/kites/reference.kite.ron").replace(
        "    sail_mass: 0.4,",
        "    foil_model: FlatPlate,\n    sail_mass: 0.4,",
    );
    let design = KiteDesign::from_ron(&text, "flat.kite.ron").expect("loads");
    assert_eq!(design.foil_model, FoilModel::FlatPlate);
    let fly = |design: KiteDesign| {
        let mut f = flight(Shear::Uniform, None);
        f.design = design.with_nodes(6);
        let (mut app, _) = f.app();
        tick_collecting_errors(&mut app, 60);
        let mut q = app.world_mut().query::<&Foil>();
        let models: Vec<FoilModel> = q.iter(app.world()).map(|f| f.model).collect();
        (models, state_hash(&app))
    };
    let (models, flat) = fly(design);
    assert_eq!(models, [FoilModel::FlatPlate; 4]);
    let (models, report) = fly(reference_design());
    assert_eq!(models, [FoilModel::Report; 4]);
    assert_ne!(flat, report, "the sails' model changes the flight");
}
