//! A tether as a chain of point masses: it hangs in a catenary, the wind
//! drags it by the cylinder law, it drapes over an obstacle instead of
//! passing through it, and a kite flies on it in the implicit step. Bad
//! lines are named.

use airtens_physics::Vector3;
use airtens_physics::analysis::TrimOptions;
use airtens_physics::contact::obstacle::{Placement, Shape};
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::forces::line::LineDrag;
use airtens_physics::forces::spring::SpringParams;
use airtens_physics::sim::{Obstacle, Particle, Point, Settings, Simulation, Tether, TetherId};
use airtens_physics::structure::motor::MotorLimits;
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

/// 20 m of line over a 16 m span, 10 g/m, in 40 segments, started taut
/// along the catenary of a line 0.1% longer, and what the continuous
/// catenary says it settles to: `L = 2a sinh(s / 2a)`, its sag
/// `a (cosh(s / 2a) - 1)` and, an arc length `s` from the lowest point, its
/// tension `w sqrt(a^2 + s^2)` (`w` the weight per metre; the chain's last
/// segment, a quarter metre from the end, carries the tension there).
fn hanging_line(dt: f64) -> (Simulation, TetherId, f64, f64) {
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
    let segments = 40;
    let s = length / 2.0 - length / (2.0 * segments as f64);
    let end_tension = density * g * (a * a + s * s).sqrt();

    let mut sim = Simulation::new(Settings {
        dt,
        ground: false,
        ..Default::default()
    });
    let end = Vector3::new(span, 0.0, 0.0);
    // EA = 40 kN: it stretches by 0.003% under its own weight.
    let start = parameter(length * 1.001);
    let id = line(&mut sim, end, length, segments, density, 2e3, |f| {
        let s = (f - 0.5) * length * 1.001;
        let x = start * (s / start).asinh();
        let y = start * ((x / start).cosh() - (span / (2.0 * start)).cosh());
        Vector3::new(span / 2.0 + x, y, 0.0)
    });
    (sim, id, sag, end_tension)
}

/// The line's sag below its ends and its end tension, checked against the
/// catenary's within `tolerance` (a fraction).
fn check_catenary(sim: &Simulation, id: TetherId, sag: f64, end_tension: f64, tolerance: f64) {
    let lowest = sim
        .particles()
        .map(|(_, p)| p.position.y)
        .fold(f64::INFINITY, f64::min);
    let tension = sim.tether(id).unwrap().tension;
    eprintln!(
        "sag {} against {sag}, tension {tension} against {end_tension}",
        -lowest
    );
    assert!(
        ((-lowest) - sag).abs() < tolerance * sag,
        "sag {} against {sag}",
        -lowest
    );
    assert!(
        (tension - end_tension).abs() < tolerance * end_tension,
        "tension {tension} against {end_tension}"
    );
    // The anchor holds the same tension, mirrored.
    let pull = sim.tether(id).unwrap().pull;
    assert!((pull.norm() - end_tension).abs() < tolerance * end_tension);
    assert!(pull.x > 0.0 && pull.y < 0.0, "{pull:?}");
}

#[test]
fn a_hanging_line_is_a_catenary() {
    let (mut sim, id, sag, end_tension) = hanging_line(1e-3);
    sim.trim(&TrimOptions::default())
        .expect("the line hangs still");
    // A chain of 40 lumped masses: within a quarter of a percent of the
    // continuum.
    check_catenary(&sim, id, sag, end_tension, 0.0025);
    assert!((sim.tether(id).unwrap().length - 20.0).abs() < 2e-3);
}

#[test]
fn a_line_swinging_at_a_kites_step_settles_into_the_catenary() {
    // Released from the longer line's shape, it swings down, and at the
    // 16 ms step a kite flies at (each point 5 g, its segments 80 kN/m:
    // the explicit step would have to be more than 40 times shorter) the
    // chain's implicit step brings it to rest in the catenary.
    let (mut sim, id, sag, end_tension) = hanging_line(0.016);
    for _ in 0..64 * 60 {
        let events = sim.advance(1);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
    }
    let fastest = sim
        .particles()
        .map(|(_, p)| p.velocity.norm())
        .fold(0.0, f64::max);
    assert!(fastest < 1e-3, "still moving at {fastest} m/s");
    eprintln!("fastest point {fastest} m/s");
    check_catenary(&sim, id, sag, end_tension, 0.0025);
}

/// A line of 10 m across a 10 m/s wind (no weight), taut along Z at about
/// 1 kN, stepped at `dt`; and the whole line's cylinder drag
/// `1/2 rho C_d d L v^2`.
fn line_across_the_wind(dt: f64) -> (Simulation, TetherId, f64) {
    let drag = LineDrag {
        diameter: 0.002,
        drag_coefficient: 1.2,
    };
    let (length, speed, rho) = (10.0, 10.0, 1.225);
    let mut sim = Simulation::new(Settings {
        dt,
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
    let end = Vector3::new(0.0, 0.0, length);
    let id = line(&mut sim, end, length - 0.01, 20, 0.003, 1e5, |f| end * f);
    sim.tether_mut(id).unwrap().drag = drag;
    let total = 0.5 * rho * drag.drag_coefficient * drag.diameter * length * speed * speed;
    (sim, id, total)
}

/// By symmetry the anchor holds half the drag, downwind; each inner point
/// is pushed downwind by its two half segments, a little.
fn check_drag(sim: &Simulation, id: TetherId, total: f64, tolerance: f64) {
    let pull = sim.tether(id).unwrap().pull;
    assert!(
        (pull.x - total / 2.0).abs() < tolerance * total,
        "{} against {}",
        pull.x,
        total / 2.0
    );
    assert!(pull.z > 900.0, "{pull:?}");
    let bowed = sim
        .particles()
        .map(|(_, p)| p.position.x)
        .fold(0.0, f64::max);
    assert!(bowed > 0.0 && bowed < 0.01, "{bowed}");
}

#[test]
fn a_line_across_the_wind_feels_the_cylinder_drag_shared_by_its_ends() {
    let (mut sim, id, total) = line_across_the_wind(1e-3);
    sim.trim(&TrimOptions::default())
        .expect("the line finds its balance");
    check_drag(&sim, id, total, 1e-3);
}

#[test]
fn a_line_in_the_wind_at_a_kites_step_bows_to_the_same_balance() {
    // At 16 ms (each point 1.5 g, its segments 2 MN/m), from straight.
    let (mut sim, id, total) = line_across_the_wind(0.016);
    for _ in 0..64 * 10 {
        let events = sim.advance(1);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
    }
    check_drag(&sim, id, total, 1e-3);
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
        // One step per 64 Hz tick.
        let dt = 1.0 / 64.0;
        let mut sim = Simulation::new(Settings {
            dt,
            ..Default::default()
        });
        sim.set_wind(WindState::new(WindSpec::default(), 1).with_ramp_up(design.launch.wind_ramp));
        let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
        let kite = sim.add_kite(&design.build(&pose, Vector3::zeros()).unwrap());
        for _ in 0..64 * 30 {
            let events = sim.advance(1);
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
fn a_line_through_a_rod_node_or_twice_through_a_point_is_refused_by_name() {
    use airtens_physics::sim::{ErrorKind, Rod};
    use airtens_physics::structure::rod::RodSpec;
    let mut sim = Simulation::new(Settings::default());
    let nodes: Vec<_> = (0..3)
        .map(|i| sim.add_particle(Particle::new(0.1, Vector3::new(i as f64, 5.0, 0.0))))
        .collect();
    sim.add_rod(Rod::new(
        nodes.clone(),
        RodSpec::new(3, 0.3, 2.0, 1000.0, 1.0, 10.0),
    ));
    let point = sim.add_particle(Particle::new(0.01, Vector3::new(0.0, 2.0, 0.0)));
    let tether = |via: Vec<Point>, label: &str| {
        let mut t = Tether::new(
            Vector3::zeros(),
            Point::Particle(nodes[0]),
            SpringParams {
                rest_length: 5.0,
                stiffness: 100.0,
                damping: 1.0,
            },
            MotorLimits {
                max_speed: 0.0,
                min_length: 5.0,
                max_length: 5.0,
            },
        )
        .through(via);
        t.label = label.to_owned();
        t
    };
    let on_rod = sim.add_tether(tether(vec![Point::Particle(nodes[1])], "'on the rod'"));
    let twice = sim.add_tether(tether(
        vec![Point::Particle(point), Point::Particle(point)],
        "'twice'",
    ));
    let errors = sim.advance(1).errors.clone();
    let message = |id: TetherId| {
        errors
            .iter()
            .find(|e| e.element == airtens_physics::sim::ElementId::Tether(id))
            .map(|e| (e.kind, e.message.clone()))
            .expect("an error for the tether")
    };
    let (kind, m) = message(on_rod);
    assert_eq!(kind, ErrorKind::InvalidTether);
    assert!(
        m.contains("'on the rod'") && m.contains("point 1") && m.contains("rod"),
        "{m}"
    );
    let (kind, m) = message(twice);
    assert_eq!(kind, ErrorKind::InvalidTether);
    assert!(
        m.contains("'twice'") && m.contains("point 2") && m.contains("twice"),
        "{m}"
    );
}
