//! The physics pinned bit for bit: a hash of every particle's position and
//! velocity bits at the end of fixed scenarios, and the bench's steady turn.
//! The hashes were taken before the engine moved into the core; any change
//! to the trajectory (an operation reordered, a different rounding) changes
//! them.

mod common;

use airtens::physics::structure::presets::BenchVariant;
use airtens::prelude::*;
use bevy::prelude::*;
use common::{Flight, Workload, bench_app, many_kites_app, state_hash, turn};

#[test]
fn reference_kite_ten_seconds_of_full_right_input_at_the_old_default_step() {
    // The plugin's defaults before the step was chosen: Bevy's 64 Hz fixed
    // tick, 16 substeps (0.977 ms), implicit rods.
    let design = common::reference_design();
    let mut app = common::headless_app(64.0, 16);
    app.insert_resource(
        Wind::default()
            .with_seed(1)
            .with_ramp_up(design.launch.wind_ramp),
    );
    let kite = app
        .world_mut()
        .spawn_kite_design(&design, DVec3::ZERO, DVec3::X)
        .expect("the reference design builds");
    app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
    common::run(&mut app, 640);
    let time = app.world().resource::<SimulationClock>().time;
    assert!((time - 10.0).abs() < 1e-9, "{time}");
    assert_eq!(state_hash(&app), 17272856844058678699, "reference kite");
}

#[test]
fn six_kites_in_islands() {
    let mut app = many_kites_app(
        &common::reference_design(),
        10,
        6,
        Integrator::ImplicitRods,
        4e-3,
    );
    let mut split = 0;
    for _ in 0..150 {
        app.update();
        split += usize::from(app.world().resource::<SimulationClock>().islands >= 2);
    }
    assert!(split > 100, "{split} ticks used islands");
    assert_eq!(state_hash(&app), 12063234528087053082, "six kites");
}

#[test]
fn spec_bench_kite_two_seconds() {
    let mut app = bench_app(
        &Workload::Bench(BenchVariant::Spec),
        20,
        Integrator::ImplicitRods,
        1e-3,
    );
    common::run(&mut app, 125);
    let time = app.world().resource::<SimulationClock>().time;
    assert!((time - 2.0).abs() < 1e-9, "{time}");
    assert_eq!(state_hash(&app), 7529536838285865243, "spec bench kite");
}

#[test]
fn spec_bench_kite_explicit() {
    let mut app = bench_app(
        &Workload::Bench(BenchVariant::Spec),
        10,
        Integrator::SymplecticEuler,
        1e-4,
    );
    common::run(&mut app, 250);
    assert_eq!(
        state_hash(&app),
        7005655462899376658,
        "spec bench kite, explicit"
    );
}

#[test]
fn bench_turn_at_n20_and_16_ms() {
    // The bench's turn as the lab flew it before the engine moved: 234
    // updates of a 256 ms tick under Bevy's default 250 ms cap on a frame's
    // time, so that some updates ran no tick (the harness now raises the
    // cap); the last sample, at 58.1 s, was the steady figure.
    let mut f = Flight::new(common::reference_design().with_nodes(20), 60.0);
    f.set_steps(16e-3, 16);
    f.steering = turn(0.0, f64::INFINITY, 1.0);
    let (mut app, kite) = f.app();
    app.world_mut()
        .resource_mut::<Time<Virtual>>()
        .set_max_delta(std::time::Duration::from_millis(250));
    let mut last = None;
    for update in 0..234 {
        app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
        app.update();
        if update % 8 == 0 {
            last = app
                .world()
                .resource::<KiteTelemetry>()
                .get(kite)
                .cloned()
                .or(last);
        }
    }
    let s = last.expect("samples");
    assert!((s.time - 227.0 * 0.256).abs() < 1e-9, "{}", s.time);
    assert_eq!(
        (s.steering_angle.to_bits(), s.tether_tension.to_bits()),
        (4625955977129041043, 4642524388227748911),
        "{} deg, {} N",
        s.steering_angle,
        s.tether_tension
    );
}
