//! A tether as a chain of point masses: it hangs in a catenary, the wind
//! drags it by the cylinder law, it drapes over an obstacle instead of
//! passing through it, and a kite flies on it in the implicit step. Bad
//! lines are named.

use airtens_physics::Vector3;
use airtens_physics::analysis::TrimOptions;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::line::LineDrag;
use airtens_physics::motor::MotorLimits;
use airtens_physics::obstacle::{Placement, Shape};
use airtens_physics::sim::{Obstacle, Particle, Point, Settings, Simulation, Tether, TetherId};
use airtens_physics::spring::SpringParams;
use airtens_physics::wind::{WindSpec, WindState};

fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}

/// A line of `length` and `segments` from the origin to a pinned particle at
/// `end`, its inner points of `density` kg/m placed on `shape(f)` for
/// `f` in (0, 1).
fn line(
    sim: &mut Simulation,
    end: Vector3,
    length: f64,
    segments: usize,
    density: f64,
    stiffness: f64,
    shape: impl Fn(f64) -> Vector3,
) -> TetherId {
    let mut pinned = Particle::new(1.0, end);
    pinned.frozen = true;
    let end = sim.add_particle(pinned);
    let mass = density * length / segments as f64;
    let via = (1..segments)
        .map(|k| {
            let p = Particle::new(mass, shape(k as f64 / segments as f64)).with_radius(0.001);
            Point::Particle(sim.add_particle(p))
        })
        .collect();
    sim.add_tether(
        Tether::new(
            Vector3::zeros(),
            Point::Particle(end),
            SpringParams {
                rest_length: length,
                stiffness,
                damping: 5.0,
            },
            MotorLimits {
                max_speed: 0.0,
                min_length: length,
                max_length: length,
            },
        )
        .through(via),
    )
}

#[test]
fn a_hanging_line_is_a_catenary() {
    // 20 m of line over a 16 m span, 10 g/m: the continuous catenary has
    // L = 2a sinh(s / 2a), sag a (cosh(s / 2a) - 1) and tension at the ends
    // w a cosh(s / 2a) (w the weight per metre).
    let (span, length, density, g) = (16.0, 20.0, 0.01, 9.81);
    // The catenary's parameter for a length, by Newton.
    let parameter = |length: f64| {
        let mut a: f64 = 5.0;
        for _ in 0..100 {
            let x = span / (2.0 * a);
            let f = 2.0 * a * x.sinh() - length;
            let df = 2.0 * x.sinh() - 2.0 * x * x.cosh();
            a -= f / df;
        }
        a
    };
    let a = parameter(length);
    let sag = a * ((span / (2.0 * a)).cosh() - 1.0);
    // The tension an arc length `s` from the lowest point is w sqrt(a^2 +
    // s^2); a chain of 40 segments carries the last segment's, a quarter
    // metre from the end.
    let segments = 40;
    let s = length / 2.0 - length / (2.0 * segments as f64);
    let end_tension = density * g * (a * a + s * s).sqrt();

    let mut sim = Simulation::new(Settings {
        ground: false,
        ..Default::default()
    });
    let end = Vector3::new(span, 0.0, 0.0);
    // EA = 40 kN: it stretches by 0.003% under its own weight. Started
    // taut, evenly along the catenary of a line 0.1% longer.
    let start = parameter(length * 1.001);
    let id = line(&mut sim, end, length, segments, density, 2e3, |f| {
        let s = (f - 0.5) * length * 1.001;
        let x = start * (s / start).asinh();
        let y = start * ((x / start).cosh() - (span / (2.0 * start)).cosh());
        Vector3::new(span / 2.0 + x, y, 0.0)
    });
    sim.trim(&TrimOptions::default())
        .expect("the line hangs still");
    let lowest = sim
        .particles()
        .map(|(_, p)| p.position.y)
        .fold(f64::INFINITY, f64::min);
    let tension = sim.tether(id).unwrap().tension;
    // A chain of 40 lumped masses: within a quarter of a percent of the
    // continuum.
    assert!(
        ((-lowest) - sag).abs() < 0.0025 * sag,
        "sag {} against {sag}",
        -lowest
    );
    assert!(
        (tension - end_tension).abs() < 0.0025 * end_tension,
        "tension {tension} against {end_tension}"
    );
    // The anchor holds the same tension, mirrored.
    let pull = sim.tether(id).unwrap().pull;
    assert!((pull.norm() - end_tension).abs() < 0.0025 * end_tension);
    assert!(pull.x > 0.0 && pull.y < 0.0, "{pull:?}");
    assert!((sim.tether(id).unwrap().length - length).abs() < 2e-3);
}

#[test]
fn a_line_across_the_wind_feels_the_cylinder_drag_shared_by_its_ends() {
    let drag = LineDrag {
        diameter: 0.002,
        drag_coefficient: 1.2,
    };
    let (length, speed, rho) = (10.0, 10.0, 1.225);
    let mut sim = Simulation::new(Settings {
        ground: false,
        gravity: Vector3::zeros(),
        air_density: rho,
        ..Default::default()
    });
    sim.set_wind(WindState::new(
        WindSpec {
            speed,
            direction: Vector3::x(),
            ..Default::default()
        },
        0,
    ));
    // Taut along Z, across the wind; tension about 1 kN, so it barely bows.
    let end = Vector3::new(0.0, 0.0, length);
    let id = line(&mut sim, end, length - 0.01, 20, 0.003, 1e5, |f| end * f);
    sim.tether_mut(id).unwrap().drag = drag;
    sim.trim(&TrimOptions::default())
        .expect("the line finds its balance");
    let total = 0.5 * rho * drag.drag_coefficient * drag.diameter * length * speed * speed;
    let pull = sim.tether(id).unwrap().pull;
    // By symmetry the anchor holds half the drag, downwind.
    assert!(
        (pull.x - total / 2.0).abs() < 1e-3 * total,
        "{} against {}",
        pull.x,
        total / 2.0
    );
    assert!(pull.z > 900.0, "{pull:?}");
    // Each inner point is pushed downwind by its two half segments.
    let bowed = sim
        .particles()
        .map(|(_, p)| p.position.x)
        .fold(0.0, f64::max);
    assert!(bowed > 0.0 && bowed < 0.01, "{bowed}");
}

#[test]
fn a_falling_line_drapes_over_a_pole_instead_of_passing_through() {
    // A slack 12 m line between the origin and a pinned end 10 m away (no
    // ground), over a horizontal pole 5 cm thick 1 m below, between two of
    // its points: without the pole it would sag 2.7 m.
    let mut sim = Simulation::new(Settings {
        ground: false,
        ..Default::default()
    });
    let end = Vector3::new(10.0, 0.0, 0.0);
    let _ = line(&mut sim, end, 12.0, 12, 0.01, 3e3, |f| end * f);
    let centre = Vector3::new(5.4, -1.0, 0.0);
    let pole = Obstacle::new(
        Shape::Cylinder {
            radius: 0.025,
            half_length: 2.0,
        },
        // Its axis turned from Y to Z (a quarter turn about X).
        Placement::from_quaternion(
            centre,
            [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0, 0.0],
            Vector3::zeros(),
            Vector3::zeros(),
        ),
    );
    let pole = sim.add_obstacle(pole);
    let mut touched = false;
    for _ in 0..4000 {
        let events = sim.advance(1);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
        touched |= events.obstacle_contacts.iter().any(|c| c.obstacle == pole);
    }
    assert!(touched, "the line never touched the pole");
    // After 4 s the line hangs over the pole: the points beside it are
    // above its axis, none inside it, all finite, and the segment across it
    // passes above it.
    let points: Vec<Vector3> = sim.particles().map(|(_, p)| p.position).collect();
    for x in &points {
        assert!(x.iter().all(|c| c.is_finite()));
        let off_axis = ((x.x - centre.x).powi(2) + (x.y - centre.y).powi(2)).sqrt();
        assert!(off_axis > 0.02, "a point inside the pole: {x:?}");
        if (x.x - centre.x).abs() < 0.6 {
            assert!(x.y > centre.y, "a point under the pole: {x:?}");
        }
    }
    let lowest = points.iter().map(|x| x.y).fold(f64::INFINITY, f64::min);
    assert!(
        lowest > -2.6,
        "it sagged as if there were no pole: {lowest}"
    );
}

#[test]
fn a_kite_flies_on_a_sagging_line_of_thirty_segments() {
    let fly = |segments: usize| {
        let mut design = reference();
        design.tether.segments = segments;
        design.tether.line_density = 0.003;
        design.tether.diameter = 0.002;
        let dt = 1.0 / 64.0 / 16.0;
        let mut sim = Simulation::new(Settings {
            dt,
            ..Default::default()
        });
        sim.set_wind(WindState::new(WindSpec::default(), 1).with_ramp_up(design.launch.wind_ramp));
        let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
        let kite = sim.add_kite(&design.build(&pose, Vector3::zeros()).unwrap());
        for _ in 0..64 * 30 {
            let events = sim.advance(16);
            assert!(events.errors.is_empty(), "{:?}", events.errors);
        }
        let sample = sim.kite(kite).unwrap().sample().unwrap().clone();
        let tether = sim
            .tether(sim.kite(kite).unwrap().parts().tether)
            .unwrap()
            .clone();
        (sample, tether, sim)
    };
    let (straight, _, _) = fly(1);
    let (sample, tether, sim) = fly(30);
    assert!(!sample.state.crashed(), "{:?}", sample.state);
    assert_eq!(tether.segments(), 30);
    // The line's weight and drag lower the kite a little and cost tension
    // at the kite; the anchor holds less than the kite pulls, less the
    // line's weight.
    assert!(sample.elevation > 20.0, "{}", sample.elevation);
    assert!(
        sample.elevation < straight.elevation,
        "{} {}",
        sample.elevation,
        straight.elevation
    );
    assert!(
        (sample.tether_tension - straight.tether_tension).abs() < 0.2 * straight.tether_tension
    );
    // The middle of the line sags below the chord from anchor to kite.
    let middle = match tether.via()[14] {
        Point::Particle(p) => sim.particle(p).unwrap().position,
        _ => unreachable!(),
    };
    let chord = sample.tether;
    let height_on_chord = chord.y * (middle.x / chord.x);
    assert!(middle.y < height_on_chord - 0.02, "{middle:?} {chord:?}");
    eprintln!(
        "elevation {} vs {}, tension {} vs {}",
        sample.elevation, straight.elevation, sample.tether_tension, straight.tether_tension
    );
}

#[test]
fn bad_lines_are_named() {
    let mut design = reference();
    let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
    let build = |d: &KiteDesign| d.build(&pose, Vector3::zeros()).map(|_| ());
    design.tether.segments = 0;
    let err = build(&design).unwrap_err().to_string();
    assert!(err.contains("tether") && err.contains("segments"), "{err}");
    design.tether.segments = 10;
    let err = build(&design).unwrap_err().to_string();
    assert!(err.contains("line_density"), "{err}");
    design.tether.line_density = f64::NAN;
    let err = build(&design).unwrap_err().to_string();
    assert!(err.contains("line_density") && err.contains("NaN"), "{err}");
}

#[test]
fn a_segmented_line_at_a_long_step_is_warned_of_once() {
    use airtens_physics::sim::{MAX_LINE_STEP, Warning};
    let mut design = reference();
    design.tether.segments = 10;
    design.tether.line_density = 0.0025;
    let mut sim = Simulation::new(Settings {
        dt: 0.016,
        ..Default::default()
    });
    let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
    let kite = sim.add_kite(&design.build(&pose, Vector3::zeros()).unwrap());
    let tether = sim.kite(kite).unwrap().parts().tether;
    let warned = |sim: &mut Simulation| {
        sim.advance(1)
            .warnings
            .iter()
            .filter(|w| matches!(w, Warning::LineStepTooLong { tether: t, .. } if *t == tether))
            .count()
    };
    assert_eq!(warned(&mut sim), 1);
    assert_eq!(warned(&mut sim), 0, "once per step");
    sim.settings_mut().dt = MAX_LINE_STEP;
    assert_eq!(warned(&mut sim), 0, "at the limit it is fine");
}
