//! The engine's stable step: a foil's explicit aerodynamic damping against
//! its mass, the explicit integrator's spring bound, what sets it, and when
//! it is taken again; the ground's limit on a particle diving toward it.

use airtens_physics::Vector3;
use airtens_physics::forces::foil::foil_aero_with;
use airtens_physics::forces::spring::SpringParams;
use airtens_physics::sim::{
    ESTIMATE_EVERY, Foil, FoilId, GROUND_REACH, GROUND_TRAVEL, Integrator, Particle, Point, Serial,
    Settings, Simulation, StableLimit, StepRule,
};
use airtens_physics::wind::{WindSpec, WindState};

/// One foil of three corners of 1, 2 and 3 tonnes (so heavy that the air
/// hardly moves them), tilted 20 degrees to a wind of `speed` along +X, no
/// gravity, no ground.
fn foil_in_the_wind(speed: f64, integrator: Integrator) -> (Simulation, FoilId, [Vector3; 3]) {
    let mut sim = Simulation::new(Settings {
        dt: 1e-3,
        integrator,
        gravity: Vector3::zeros(),
        ground: false,
        ..Default::default()
    });
    sim.set_wind(WindState::new(
        WindSpec {
            speed,
            ..Default::default()
        },
        0,
    ));
    let tilt = 20f64.to_radians();
    // A triangle in a plane through Z whose normal is 20 degrees off +X.
    let across = Vector3::new(-tilt.cos(), tilt.sin(), 0.0);
    let x = [
        Vector3::new(0.0, 10.0, -1.0),
        Vector3::new(0.0, 10.0, 1.0),
        Vector3::new(0.0, 10.0, 0.0) + across * 1.5,
    ];
    let corners: Vec<Point> = [1e3, 2e3, 3e3]
        .into_iter()
        .zip(x)
        .map(|(m, x)| Point::Particle(sim.add_particle(Particle::new(m, x))))
        .collect();
    let foil = sim.add_foil(Foil::new([corners[0], corners[1], corners[2]]));
    (sim, foil, x)
}

/// The largest eigenvalue of the symmetric part of `-dF/dv` of the foil at
/// rest in `wind`, by central differences with a step of its own (1e-5 m/s),
/// less the part along the normal when `drop_normal`.
fn largest_damping(x: &[Vector3; 3], wind: &Vector3, drop_normal: bool) -> f64 {
    let still = [Vector3::zeros(); 3];
    let force = |dv: Vector3| {
        foil_aero_with(x, &still.map(|v| v + dv), wind, 1.225, Default::default())
            .expect("the foil meets the wind")
    };
    let h = 1e-5;
    let mut j = nalgebra::Matrix3::zeros();
    for k in 0..3 {
        let mut e = Vector3::zeros();
        e[k] = h;
        j.set_column(k, &(-(force(e).force - force(-e).force) / (2.0 * h)));
    }
    let mut sym = (j + j.transpose()) * 0.5;
    if drop_normal {
        let n = force(Vector3::zeros()).frame.normal;
        sym -= n * n.transpose() * n.dot(&(sym * n));
    }
    sym.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

#[test]
fn a_foils_stable_step_is_its_mass_over_its_explicit_damping() {
    for (integrator, drop_normal) in [
        (Integrator::ImplicitRods, true),
        (Integrator::SymplecticEuler, false),
    ] {
        let (mut sim, foil, x) = foil_in_the_wind(6.0, integrator);
        // No air on it before its first step.
        assert_eq!(sim.stable_step().limit, StableLimit::Nothing);
        sim.advance(1);
        let stable = sim.stable_step();
        assert_eq!(stable.limit, StableLimit::Foil(foil));
        let lambda = largest_damping(&x, &Vector3::new(6.0, 0.0, 0.0), drop_normal);
        let expected = 2.0 * 6e3 / lambda;
        assert!(
            (stable.step - expected).abs() < 1e-4 * expected,
            "{integrator:?}: {} against {expected}",
            stable.step
        );
    }
}

#[test]
fn the_foils_stable_step_halves_when_the_wind_doubles() {
    // The force goes with the square of the airspeed at a given angle of
    // attack, its damping with the airspeed: the step with its inverse.
    let step = |speed: f64| {
        let (mut sim, _, _) = foil_in_the_wind(speed, Integrator::ImplicitRods);
        sim.advance(1);
        sim.stable_dt()
    };
    let (slow, fast) = (step(4.0), step(8.0));
    assert!((slow / fast - 2.0).abs() < 2e-4, "{slow} / {fast}");
    // The explicit step also has the damping along the normal, the largest.
    let (mut explicit, _, _) = foil_in_the_wind(4.0, Integrator::SymplecticEuler);
    explicit.advance(1);
    assert!(
        explicit.stable_dt() < 0.5 * slow,
        "{} {slow}",
        explicit.stable_dt()
    );
}

#[test]
fn the_explicit_step_is_bound_by_its_springs_and_the_implicit_one_is_not() {
    // Two particles on a 1000 N/m spring (as a cable, no foil): the
    // explicit bound is the Gershgorin bound of the spring on the lighter.
    let build = |integrator| {
        let mut sim = Simulation::new(Settings {
            integrator,
            gravity: Vector3::zeros(),
            ground: false,
            ..Default::default()
        });
        let a = sim.add_particle(Particle::new(0.1, Vector3::zeros()));
        let b = sim.add_particle(Particle::new(0.3, Vector3::new(1.0, 0.0, 0.0)));
        let spring = SpringParams {
            rest_length: 0.9,
            stiffness: 1000.0,
            damping: 2.0,
        };
        sim.add_cable(airtens_physics::sim::Cable::new(
            Point::Particle(a),
            Point::Particle(b),
            spring,
        ));
        sim.advance(1);
        sim
    };
    let explicit = build(Integrator::SymplecticEuler);
    // By hand: on the 0.1 kg particle the spring's row sum is twice its
    // stiffness and damping, so omega^2 = 2 * 1000 / 0.1 and gamma =
    // 2 * 2 / 0.1; the largest dt with omega^2 dt^2 + 2 gamma dt < 4.
    let (omega2, gamma): (f64, f64) = (2.0 * 1000.0 / 0.1, 2.0 * 2.0 / 0.1);
    let expected = (-gamma + (gamma * gamma + 4.0 * omega2).sqrt()) / omega2;
    assert_eq!(explicit.stable_step().limit, StableLimit::Springs);
    assert!(
        (explicit.stable_dt() - expected).abs() < 1e-15,
        "{}",
        explicit.stable_dt()
    );
    let implicit = build(Integrator::ImplicitRods);
    assert_eq!(implicit.stable_step().limit, StableLimit::Nothing);
    assert_eq!(implicit.stable_dt(), f64::INFINITY);
}

#[test]
fn the_estimate_is_taken_again_every_quarter_second_and_after_a_change() {
    let (mut sim, _, _) = foil_in_the_wind(6.0, Integrator::ImplicitRods);
    sim.advance(1);
    let first = sim.stable_dt();
    // The wind rises: the estimate waits for its quarter second.
    sim.wind_mut().spec.speed = 12.0;
    let steps = (ESTIMATE_EVERY / 1e-3).round() as u64;
    sim.advance(steps - 2);
    assert_eq!(sim.stable_dt(), first);
    sim.advance(2);
    assert!(
        (sim.stable_dt() - 0.5 * first).abs() < 1e-3 * first,
        "{} {first}",
        sim.stable_dt()
    );
    // Back to 6 m/s and a new structure (a lone particle, laid out on its
    // own): its estimate joins at the next advance, the others' stands...
    sim.wind_mut().spec.speed = 6.0;
    let at_twelve = sim.stable_dt();
    sim.add_particle(Particle::new(1.0, Vector3::new(50.0, 50.0, 0.0)));
    sim.advance(1);
    assert_eq!(sim.stable_dt(), at_twelve);
    // ... until its quarter second.
    sim.advance(steps);
    assert!(
        (sim.stable_dt() - first).abs() < 1e-2 * first,
        "{} {first}",
        sim.stable_dt()
    );
    // A structure laid out whole (an element added to the foil's) is
    // estimated whole at once.
    sim.wind_mut().spec.speed = 12.0;
    let at_six = sim.stable_dt();
    sim.advance(1);
    assert_eq!(sim.stable_dt(), at_six);
    let corner = sim.particles().map(|(id, _)| id).next().unwrap();
    let end = sim.add_particle(Particle::new(0.01, Vector3::new(0.0, -1.0, 0.0)));
    sim.add_cable(airtens_physics::sim::Cable::new(
        Point::Particle(corner),
        Point::Particle(end),
        airtens_physics::forces::spring::SpringParams {
            rest_length: 2.0,
            stiffness: 10.0,
            damping: 0.0,
        },
    ));
    sim.advance(1);
    assert!(
        (sim.stable_dt() - 0.5 * at_six).abs() < 2e-2 * at_six,
        "{} {at_six}",
        sim.stable_dt()
    );
    sim.wind_mut().spec.speed = 6.0;
    sim.advance(steps);
    // A foil held still limits nothing.
    let corners: Vec<_> = sim.particles().map(|(id, _)| id).take(3).collect();
    for id in corners {
        sim.particle_mut(id).unwrap().frozen = true;
    }
    sim.advance(steps);
    assert_eq!(sim.stable_step().limit, StableLimit::Nothing);
}

/// A free 1 kg ball of 5 cm radius at `height`, moving at `velocity`, in
/// still air with no gravity, over the ground or not; the estimate after
/// one step.
fn ball(height: f64, velocity: Vector3, ground: bool) -> (Simulation, f64) {
    let mut sim = Simulation::new(Settings {
        dt: 1e-4,
        gravity: Vector3::zeros(),
        ground,
        ..Default::default()
    });
    let mut p = Particle::new(1.0, Vector3::new(0.0, height, 0.0));
    p.radius = 0.05;
    p.velocity = velocity;
    sim.add_particle(p);
    sim.advance(1);
    let step = sim.stable_dt();
    (sim, step)
}

#[test]
fn a_particle_diving_at_the_ground_limits_the_step_to_a_short_travel() {
    // 30 m/s down from 5 m: it would reach the ground within the reach, so
    // the step is the 5 cm of travel at its speed (its velocity did not
    // change in a 0.1 ms step without gravity).
    let (sim, step) = ball(5.0, Vector3::new(8.0, -30.0, 0.0), true);
    assert!((step - GROUND_TRAVEL / 30.0).abs() < 1e-12, "{step}");
    let id = sim.particles().next().unwrap().0;
    assert_eq!(sim.stable_step().limit, StableLimit::GroundApproach(id));
    // Beyond the reach at its speed, climbing, sliding along the ground,
    // or with no ground: nothing limits a free ball.
    let beyond = 0.05 + 30.0 * GROUND_REACH + 1.0;
    for (height, velocity, ground) in [
        (beyond, Vector3::new(0.0, -30.0, 0.0), true),
        (5.0, Vector3::new(0.0, 30.0, 0.0), true),
        (0.05, Vector3::new(12.0, 0.0, 0.0), true),
        (5.0, Vector3::new(0.0, -30.0, 0.0), false),
    ] {
        let (sim, step) = ball(height, velocity, ground);
        assert!(step.is_infinite(), "{height} {velocity:?} {ground}: {step}");
        assert_eq!(sim.stable_step().limit, StableLimit::Nothing);
    }
    // The chosen step follows it: a 64 Hz tick taken in steps of at most
    // 5 cm of the dive, so 10 of them for 30 m/s.
    let (mut sim, _) = ball(5.0, Vector3::new(0.0, -30.0, 0.0), true);
    let tick = 1.0 / 64.0;
    let choice = sim.advance_by(tick, &StepRule::default(), &Serial);
    assert_eq!(choice.substeps, (tick * 30.0 / GROUND_TRAVEL).ceil() as u32);
}
