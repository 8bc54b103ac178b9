//! The reference kite flies, steers and converges in N; headless, through
//! the plugin (the lab's flight runner). Long runs belong to the lab; these
//! are the shortest flights that show each behaviour.

use airtens::physics::design::KiteDesign;
use airtens::physics::wind::{WindModel, WindSpec};
use airtens::prelude::*;
use airtens_lab::flight::{Flight, FlightRecord, turn};

fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}

fn flight(duration: f64) -> Flight {
    let mut f = Flight::new(reference(), duration);
    f.record_every = 25;
    f
}

fn after(r: &FlightRecord, t: f64) -> impl Iterator<Item = &KiteSample> {
    r.samples.iter().filter(move |s| s.time >= t)
}

fn mean_angle(r: &FlightRecord, from: f64, to: f64) -> f64 {
    let xs: Vec<f64> = r
        .samples
        .iter()
        .filter(|s| s.time >= from && s.time < to)
        .map(|s| s.steering_angle)
        .collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[test]
fn reference_kite_climbs_and_holds_in_steady_wind_and_recovers_from_a_sideways_launch() {
    let mut f = flight(120.0);
    f.yaw_kick = -10.0;
    let r = f.run();
    assert!(r.errors.is_empty(), "{:?}", r.errors);
    assert_eq!(r.crashed_at, None);
    let last = r.samples.last().unwrap();
    assert!(last.time >= 119.9);
    for s in after(&r, 5.0) {
        assert!(
            (30.0..=75.0).contains(&s.elevation),
            "elevation {:.1} deg at {:.1} s",
            s.elevation,
            s.time
        );
        assert_eq!(s.state, FlightState::Flying, "at {:.1} s", s.time);
    }
    // Bounded and decaying: the launch offset is worked off.
    let late: Vec<&KiteSample> = after(&r, 100.0).collect();
    let span = late.iter().map(|s| s.oscillation).fold(f64::MIN, f64::max)
        - late.iter().map(|s| s.oscillation).fold(f64::MAX, f64::min);
    assert!(
        span < 0.5,
        "oscillation span over the last 20 s: {span:.2} m"
    );
    assert!(
        last.steering_angle.abs() < 3.0,
        "{:.2}",
        last.steering_angle
    );
    // Cables well under the report's 300 N.
    let peak = after(&r, 5.0)
        .flat_map(|s| s.cable_tensions.iter().copied())
        .fold(0.0, f64::max);
    assert!(peak < 300.0, "peak cable tension {peak:.0} N");
}

#[test]
fn reference_kite_flies_in_the_reports_noise() {
    let mut f = flight(60.0);
    f.wind = WindSpec {
        model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
        ..Default::default()
    };
    f.seed = 3;
    let r = f.run();
    assert_eq!(r.crashed_at, None);
    for s in after(&r, 5.0) {
        assert!((30.0..=75.0).contains(&s.elevation), "{:.1}", s.elevation);
    }
}

#[test]
fn full_input_holds_a_steering_angle_and_release_brings_it_back() {
    let mut f = flight(120.0);
    f.steering = turn(0.0, 60.0, 1.0);
    let r = f.run();
    assert_eq!(r.crashed_at, None);
    let held = mean_angle(&r, 50.0, 60.0);
    assert!((10.0..=35.0).contains(&held), "held angle {held:.1} deg");
    // Holding: the angle changes little over the last 10 s of the turn.
    let early = mean_angle(&r, 50.0, 52.0);
    let late = mean_angle(&r, 58.0, 60.0);
    assert!((late - early).abs() < 2.0, "{early:.1} -> {late:.1}");
    let released = mean_angle(&r, 115.0, 120.0);
    assert!(released.abs() < 5.0, "after release {released:.1} deg");
}

#[test]
fn negative_input_steers_left() {
    let mut f = flight(30.0);
    f.steering = turn(0.0, 30.0, -1.0);
    let r = f.run();
    let angle = mean_angle(&r, 25.0, 30.0);
    assert!(angle < -5.0, "{angle:.1}");
    let mut right = flight(30.0);
    right.steering = turn(0.0, 30.0, 1.0);
    let mirrored = mean_angle(&right.run(), 25.0, 30.0);
    // The kite is symmetric: left and right turns mirror each other.
    assert!(
        (angle + mirrored).abs() < 0.05,
        "{angle:.3} vs {mirrored:.3}"
    );
}
