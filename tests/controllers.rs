//! Controllers as components, headless: a steering-angle hold brings the
//! all-round kite to the angle it is asked for and keeps it there, moves
//! when the target moves, and a controller of one's own in
//! `ControlSystems` steers the same way.

use airtens::prelude::*;
use bevy::prelude::*;

const DT: f64 = 4e-3;
const SUBSTEPS: u32 = 4;

fn allround() -> (App, Entity) {
    let design = airtens::physics::design::KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/allround.kite.ron"
    ))
    .expect("allround loads");
    let mut app = airtens_harness::headless_app(DT * f64::from(SUBSTEPS), SUBSTEPS);
    app.insert_resource(
        Wind::steady(6.0)
            .with_seed(1)
            .with_ramp_up(design.launch.wind_ramp),
    );
    let kite = app
        .world_mut()
        .spawn_kite_design(&design, DVec3::ZERO, DVec3::X)
        .expect("builds");
    (app, kite)
}

fn fly(app: &mut App, seconds: f64) -> Vec<KiteSample> {
    let ticks = (seconds / (DT * f64::from(SUBSTEPS))).round() as usize;
    (0..ticks)
        .map(|_| {
            app.update();
            app.world()
                .resource::<KiteTelemetry>()
                .samples
                .first()
                .cloned()
                .expect("a sample")
        })
        .collect()
}

#[test]
fn an_angle_hold_reaches_its_target_and_follows_it() {
    let (mut app, kite) = allround();
    // Full input moves this kite 20 degrees, after about 2 s and then with
    // a time constant of about 2 s.
    app.world_mut()
        .entity_mut(kite)
        .insert(SteeringAngleHold::tuned(8.0, 20.0, 2.0, 2.0));
    let samples = fly(&mut app, 40.0);
    let last = samples.last().unwrap();
    assert_eq!(last.state, FlightState::Flying);
    assert!(
        (last.steering_angle - 8.0).abs() < 0.5,
        "held {:.2} deg for 8",
        last.steering_angle
    );
    assert!(samples.iter().all(|s| s.steering_input.abs() <= 1.0));
    // The target moves to the other side.
    app.world_mut()
        .get_mut::<SteeringAngleHold>(kite)
        .unwrap()
        .0
        .target = -5.0;
    let samples = fly(&mut app, 40.0);
    let last = samples.last().unwrap();
    assert!(
        (last.steering_angle + 5.0).abs() < 0.5,
        "held {:.2} deg for -5",
        last.steering_angle
    );
}

/// A controller of one's own: proportional only, toward 6 degrees.
fn toward_six(mut kites: Query<(&KiteSample, &mut KiteSteering)>) {
    for (sample, mut steering) in &mut kites {
        if sample.time > 0.0 {
            steering.input = (GAIN * (6.0 - sample.steering_angle)).clamp(-1.0, 1.0);
        }
    }
}

/// Its gain, input per degree.
const GAIN: f64 = 0.03;

#[test]
fn a_controller_of_ones_own_runs_in_control_systems() {
    let (mut app, _) = allround();
    app.add_systems(FixedUpdate, toward_six.in_set(ControlSystems));
    let samples = fly(&mut app, 40.0);
    let last = samples.last().unwrap();
    // Proportional control leaves the textbook steady error: with full input
    // worth 20 degrees, the angle settles where 20 GAIN (6 - a) = a.
    let expected = 20.0 * GAIN * 6.0 / (1.0 + 20.0 * GAIN);
    assert!(
        (last.steering_angle - expected).abs() < 0.3 * expected,
        "settled at {:.2} deg, proportional control predicts {expected:.2}",
        last.steering_angle
    );
}

#[test]
fn the_hold_works_in_simulated_time_whatever_the_speed() {
    let (mut app, kite) = allround();
    app.world_mut().resource_mut::<PhysicsSettings>().time_scale = 4.0;
    app.world_mut()
        .entity_mut(kite)
        .insert(SteeringAngleHold::tuned(8.0, 20.0, 2.0, 2.0));
    // A quarter of the ticks: 40 simulated seconds at four times the speed.
    let samples = fly(&mut app, 10.0);
    let last = samples.last().unwrap();
    assert!(last.time > 39.0, "{}", last.time);
    assert!(
        (last.steering_angle - 8.0).abs() < 0.5,
        "held {:.2} deg for 8 at 4x",
        last.steering_angle
    );
}

#[test]
fn a_figure_eight_pilot_flies_loops_across_the_window() {
    // A 40-degree eight high in the window: the all-round kite, flown by
    // course, swings past both ends (15 degrees, three quarters of the half
    // width) again and again, and the pilot's target stays on the path.
    let (mut app, kite) = allround();
    fly(&mut app, 15.0);
    let path = FigureEight::default();
    assert_eq!(
        (path.width, path.height, path.centre.elevation),
        (40.0, 6.0, 64.0)
    );
    app.world_mut()
        .entity_mut(kite)
        .insert(FigureEightPilot::turning(path));
    let samples = fly(&mut app, 60.0);
    let (mut ends, mut last_end) = (0, None);
    for s in &samples {
        assert_eq!(s.state, FlightState::Flying, "at {:.1} s", s.time);
        assert!(s.steering_input.abs() <= 1.0);
        let end = (s.steering_angle.abs() > 15.0).then_some(s.steering_angle > 0.0);
        if end.is_some() && end != last_end {
            ends += 1;
            last_end = end;
        }
    }
    assert!(ends >= 6, "reached an end {ends} times in 60 s");
    let pilot = app.world().get::<FigureEightPilot>(kite).unwrap();
    assert!(pilot.0.loops() > 2.0, "{} loops", pilot.0.loops());
    assert!(path.distance(&pilot.0.target()) < 0.1);
    // Taking the pilot off leaves the input where it was, for the flier.
    let input = app.world().get::<KiteSteering>(kite).unwrap().input;
    app.world_mut()
        .entity_mut(kite)
        .remove::<FigureEightPilot>();
    fly(&mut app, 0.1);
    assert_eq!(app.world().get::<KiteSteering>(kite).unwrap().input, input);
}

/// `KiteSteering::depower` reaches the engine: the power kite's depower
/// cable is let out by its stroke, the sample says so, and the kite pulls
/// less than its twin at depower 0.
#[test]
fn the_depower_input_lets_the_bridle_out_and_the_kite_pulls_less() {
    let design = airtens::physics::design::KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/power.kite.ron"
    ))
    .expect("power loads");
    let tension_after = |depower: f64| {
        let mut app = airtens_harness::headless_app(1.0 / 64.0, 1);
        app.insert_resource(Wind::steady(6.0).with_seed(1));
        let kite = app
            .world_mut()
            .spawn_kite_design(&design, DVec3::ZERO, DVec3::X)
            .expect("builds");
        app.world_mut()
            .get_mut::<KiteSteering>(kite)
            .unwrap()
            .depower = depower;
        for _ in 0..30 * 64 {
            app.update();
        }
        let k = app.world().get::<Kite>(kite).unwrap().clone();
        assert_eq!(k.depower.len(), 1);
        let leg = k.depower[0];
        let rest = app.world().get::<Cable>(leg.cable).unwrap().rest_length;
        let expected = leg.rest_length + leg.gain * depower * k.depower_stroke;
        assert!((rest - expected).abs() < 1e-9, "{rest} against {expected}");
        let s = app.world().get::<KiteSample>(kite).unwrap();
        assert_eq!(s.depower_input, depower);
        assert_eq!(s.state, FlightState::Flying);
        s.tether_tension
    };
    let (powered, depowered) = (tension_after(0.0), tension_after(1.0));
    assert!(
        depowered < 0.6 * powered,
        "{depowered} N against {powered} N"
    );
}
