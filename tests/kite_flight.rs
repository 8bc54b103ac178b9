//! The reference kite flies, steers and converges in N; headless, through
//! the plugin (the lab's flight runner). Long runs belong to the lab; these
//! are the shortest flights that show each behaviour.

mod common;

use airtens::physics::wind::{WindModel, WindSpec};
use airtens::prelude::*;
use common::{Flight, FlightRecord, turn};

/// The reference kite at the plugin's default step (chosen from the
/// engine's stable step: one step per 64 Hz tick), a sample every 78 ms.
fn flight(duration: f64) -> Flight {
    let mut f = Flight::new(common::reference_design(), duration);
    f.record_every = 5;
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

#[test]
fn steering_converges_as_the_rods_get_finer() {
    // The turn's first 10 s at N = 10, 20, 40, each at the plugin's default
    // (chosen) step. (The lab's `converge` command runs the long version.)
    let run = |n: usize| {
        let mut f = Flight::new(common::reference_design().with_nodes(n), 10.0);
        f.steering = turn(0.0, f64::INFINITY, 1.0);
        let r = f.run();
        let s = r.samples.last().unwrap().clone();
        (s.steering_angle, s.tether_tension)
    };
    let (a10, t10) = run(10);
    let (a20, t20) = run(20);
    let (a40, t40) = run(40);
    assert!(a40 > 1.0, "the kite is turning: {a40:.3}");
    assert!((a20 - a40).abs() < 0.1, "N=20 {a20:.4} vs N=40 {a40:.4}");
    assert!((a10 - a40).abs() < 0.5, "{a10:.4} {a20:.4} {a40:.4}");
    assert!(
        (t20 - t40).abs() < 0.005 * t40,
        "{t10:.2} {t20:.2} {t40:.2}"
    );
}

#[test]
fn a_kite_without_wind_falls_crashes_and_stays_above_the_ground() {
    // Launched low in still air, the sail parachutes down (about 1.3 m/s) and lies there.
    let mut f = flight(10.0);
    f.wind.speed = 0.0;
    f.design.launch.elevation_deg = 4.0;
    let (mut app, kite) = f.app();
    let mut crashes = 0;
    let mut cursor = app
        .world_mut()
        .resource_mut::<bevy::prelude::Messages<KiteCrashed>>()
        .get_cursor();
    let ticks = (10.0 / f.tick) as usize;
    for _ in 0..ticks {
        app.update();
        let messages = app
            .world()
            .resource::<bevy::prelude::Messages<KiteCrashed>>();
        crashes += cursor.read(messages).filter(|c| c.kite == kite).count();
        let parts = app.world().get::<Kite>(kite).unwrap().particles.clone();
        for e in parts {
            let p = common::particle(&app, e);
            assert!(
                p.position.y >= p.radius - 1e-9,
                "{:?} below ground",
                p.position
            );
        }
    }
    let sample = app
        .world()
        .resource::<KiteTelemetry>()
        .get(kite)
        .unwrap()
        .clone();
    assert_eq!(crashes, 1, "one crash message; last sample {sample:?}");
    let state = **app.world().get::<KiteFlight>(kite).unwrap();
    assert!(state.crashed(), "{state:?}");
    assert!(sample.state.crashed());
    assert!(sample.centre_of_mass.y < 1.0);
}

#[test]
fn the_same_seed_gives_the_same_flight_bit_for_bit() {
    let noisy = |seed: u64| {
        let mut f = flight(5.0);
        f.wind = WindSpec {
            model: WindModel::Gusts {
                speed_sigma: 0.6,
                direction_sigma: 0.1,
                time_scale: 2.0,
            },
            ..Default::default()
        };
        f.seed = seed;
        f.run()
            .samples
            .iter()
            .map(|s| s.centre_of_mass().to_array().map(f64::to_bits))
            .collect::<Vec<_>>()
    };
    let a = noisy(5);
    assert_eq!(a, noisy(5));
    assert_ne!(a, noisy(6));
}

#[test]
fn rods_shorten_by_less_than_one_percent_under_the_flying_loads() {
    let f = flight(20.0);
    let (mut app, kite) = f.app();
    let ticks = (20.0 / f.tick) as usize;
    let mut shortest: [f64; 2] = [f64::MAX; 2];
    for _ in 0..ticks {
        app.update();
        let k = app.world().get::<Kite>(kite).unwrap().clone();
        for (r, nodes) in [&k.spine_nodes, &k.spar_nodes].into_iter().enumerate() {
            let length: f64 = nodes
                .windows(2)
                .map(|w| {
                    let a = common::particle(&app, w[0]).position;
                    let b = common::particle(&app, w[1]).position;
                    (a - b).length()
                })
                .sum();
            shortest[r] = shortest[r].min(length);
        }
    }
    eprintln!(
        "shortest spine {:.4} m, spar {:.4} m",
        shortest[0], shortest[1]
    );
    // Spine 5.8 m, spar 5.0 m at rest.
    assert!(shortest[0] > 0.99 * 5.8, "spine {:.4} m", shortest[0]);
    assert!(shortest[1] > 0.99 * 5.0, "spar {:.4} m", shortest[1]);
}

#[test]
fn telemetry_follows_a_tether_tied_to_a_point_along_a_rod() {
    let mut f = flight(0.1);
    f.design.tether.end = airtens::physics::design::At::Rod("spine".into(), 0.5);
    let (mut app, kite) = f.app();
    app.update();
    let sample = app
        .world()
        .resource::<KiteTelemetry>()
        .get(kite)
        .unwrap()
        .clone();
    let nodes = app.world().get::<Kite>(kite).unwrap().spine_nodes.clone();
    // N = 10: fraction 0.5 is halfway between nodes 4 and 5.
    let p = |i: usize| common::particle(&app, nodes[i]).position;
    let expected = (p(4) + p(5)) * 0.5;
    assert!(
        (sample.tether() - expected).length() < 1e-12,
        "{:?} vs {expected:?}",
        sample.tether()
    );
    assert!((sample.tether().length() - 30.0).abs() < 0.1);
}

#[test]
fn the_carbon_kite_carries_its_members_margins() {
    let design = airtens::physics::design::KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/carbon.kite.ron"
    ))
    .expect("carbon.kite.ron loads");
    let mut f = Flight::new(design, 10.0);
    f.record_every = 5;
    let r = f.run();
    assert!(r.errors.is_empty(), "{:?}", r.errors);
    assert_eq!(r.crashed_at, None);
    let last = r.samples.last().unwrap();
    // Two tube rods, both built bowed (so bending only: a bowstring holds a
    // bowed rod past its Euler load on purpose), and eight cables.
    assert_eq!(last.margins.len(), 10, "{:?}", last.margins);
    for m in &last.margins {
        assert!(
            m.load.is_finite() && m.load >= 0.0 && m.limit > 0.0,
            "{m:?}"
        );
        assert!(m.margin() > 0.0 && m.margin() <= 1.0, "{m:?}");
    }
    let margin = |member: &str, kind: MarginKind| {
        last.margins
            .iter()
            .find(|m| m.member == member && m.kind == kind)
            .unwrap_or_else(|| panic!("{member} {kind:?}"))
    };
    // Both rods are built bowed: bent, within their strength.
    for rod in ["spine", "spar"] {
        let m = margin(rod, MarginKind::Bending);
        assert!(m.load > 1.0 && m.margin() > 0.0, "{m:?}");
    }
    // The flight's smallest margin is at most the last sample's.
    let smallest = r.smallest_margin.as_ref().expect("a smallest margin");
    let now = last.smallest_margin().unwrap();
    assert!(smallest.margin() <= now.margin());
}
