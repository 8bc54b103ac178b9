//! The plugin chooses the physics step from the engine's stable step: one
//! step per 64 Hz tick for the reference kite, more for a kite whose foils
//! damp harder, 1 ms steps in the report's per-step noise; a given substep
//! count or step is kept, and the time scale changes the steps per tick,
//! not the step.

mod common;

use airtens::physics::structure::presets::{BenchVariant, bench_kite};
use airtens::physics::wind::WindModel;
use airtens::prelude::*;
use bevy::prelude::*;

const TICK: f64 = 1.0 / 64.0;

/// A headless app at Bevy's 64 Hz with the plugin's default step, the
/// reference kite flying in `wind`, after `seconds`.
fn reference_kite(wind: Wind, seconds: f64) -> App {
    let mut app = airtens_harness::stepped_app(TICK, StepMode::default());
    app.insert_resource(wind);
    app.world_mut()
        .spawn_kite_design(&common::reference_design(), DVec3::ZERO, DVec3::X)
        .unwrap();
    common::run(&mut app, (seconds / TICK) as usize);
    app
}

fn clock(app: &App) -> SimulationClock {
    app.world().resource::<SimulationClock>().clone()
}

#[test]
fn the_reference_kite_takes_one_step_per_tick() {
    let design = common::reference_design();
    let app = reference_kite(Wind::steady(6.0).with_ramp_up(design.launch.wind_ramp), 5.0);
    let c = clock(&app);
    assert_eq!(c.steps_per_tick, 1.0, "{}", c.step_words());
    assert_eq!(c.step_limit, StepLimit::Tick);
    assert!((c.dt - TICK).abs() < 1e-12);
    // Its foils set the stable step, a margin above the tick.
    assert!(
        c.stable_dt > 1.2 * TICK && c.stable_dt < 0.1,
        "{}",
        c.stable_dt
    );
    assert!(c.stable_foil.is_some());
    assert_eq!(c.steps, 5 * 64);
}

#[test]
fn in_the_reports_noise_the_steps_are_a_millisecond_at_most() {
    let design = common::reference_design();
    let wind = Wind::steady(6.0)
        .with_model(WindModel::UniformSpeed { min: 5.0, max: 7.0 })
        .with_ramp_up(design.launch.wind_ramp);
    let app = reference_kite(wind, 1.0);
    let c = clock(&app);
    assert_eq!(c.steps_per_tick, 16.0, "{}", c.step_words());
    assert_eq!(c.step_limit, StepLimit::ReportNoise);
    assert!(c.dt <= 1e-3);
}

#[test]
fn a_kite_whose_foils_damp_harder_takes_more_steps_each_within_the_stable_step() {
    // The bench kite: light rods, its foils' force shared by their corners
    // alone; it tumbles in gusty noise-free wind.
    let mut app = airtens_harness::stepped_app(TICK, StepMode::default());
    app.insert_resource(Wind::steady(6.0));
    app.world_mut().resource_mut::<PhysicsSettings>().ground = false;
    app.world_mut()
        .spawn_blueprint(&bench_kite(20, BenchVariant::Spec));
    let mut most = 0.0f64;
    let mut stable = clock(&app).stable_dt;
    for _ in 0..128 {
        app.update();
        let c = clock(&app);
        // Each tick's step stays within the stable step the engine gave
        // after the tick before.
        assert!(
            c.dt <= stable * (1.0 + 1e-12),
            "{} after {stable}",
            c.step_words()
        );
        most = most.max(c.steps_per_tick);
        stable = c.stable_dt;
    }
    assert!(most >= 2.0, "the bench kite took {most} steps per tick");
    assert!(common::healthy(&mut app));
}

#[test]
fn a_given_substep_count_or_step_is_kept_and_the_time_scale_keeps_the_step() {
    let design = common::reference_design();
    let wind = || Wind::steady(6.0).with_ramp_up(design.launch.wind_ramp);
    let mut app = reference_kite(wind(), 0.0);
    app.world_mut().resource_mut::<PhysicsSettings>().step = StepMode::Substeps(3);
    common::run(&mut app, 10);
    let c = clock(&app);
    assert_eq!((c.steps_per_tick, c.step_limit), (3.0, StepLimit::Given));
    assert!((c.dt - TICK / 3.0).abs() < 1e-15);
    // A step that does not divide the tick: 6 ms is 2.604 steps a tick, the
    // remainder carried on (64 ticks, one second: 166 or 167 steps).
    app.world_mut().resource_mut::<PhysicsSettings>().step = StepMode::Fixed(0.006);
    let before = clock(&app).steps;
    common::run(&mut app, 64);
    let c = clock(&app);
    assert_eq!(c.dt, 0.006);
    assert!(
        (166..=167).contains(&(c.steps - before)),
        "{}",
        c.steps - before
    );
    // Back to the chosen step at twice the speed: two steps of the same
    // length a tick.
    {
        let mut settings = app.world_mut().resource_mut::<PhysicsSettings>();
        settings.step = StepMode::default();
        settings.time_scale = 2.0;
    }
    let before = clock(&app).steps;
    common::run(&mut app, 10);
    let c = clock(&app);
    assert!((c.dt - TICK).abs() < 1e-12, "{}", c.step_words());
    assert_eq!(c.steps - before, 20);
}
