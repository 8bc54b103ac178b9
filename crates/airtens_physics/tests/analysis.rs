//! Trim and linear stability: against closed forms (a mass on a tether is a
//! spring-mass along the line and a pendulum across it), against the full
//! step (the linearisation is the step's derivative), against a long flight
//! (the trim is where the flight settles), and bad input.

use airtens_physics::Vector3;
use airtens_physics::analysis::{TrimError, TrimOptions};
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::forces::spring::SpringParams;
use airtens_physics::sim::{Integrator, KiteId, Particle, Point, Settings, Simulation, Tether};
use airtens_physics::structure::motor::MotorLimits;
use airtens_physics::wind::{WindSpec, WindState};
use nalgebra::Complex;

fn reference_kite(speed: f64, settings: Settings) -> (Simulation, KiteId) {
    kite("reference", speed, settings)
}

/// The design `assets/kites/{name}.kite.ron` launched in steady wind.
fn kite(name: &str, speed: f64, settings: Settings) -> (Simulation, KiteId) {
    let design = KiteDesign::load(format!(
        "{}/../../assets/kites/{name}.kite.ron",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let anchor = Vector3::zeros();
    let kite = design
        .build(&KitePose::launch(&design, anchor, Vector3::x()), anchor)
        .unwrap();
    let mut sim = Simulation::new(settings);
    sim.set_wind(WindState::new(
        WindSpec {
            speed,
            ..Default::default()
        },
        1,
    ));
    let id = sim.add_kite(&kite);
    (sim, id)
}

#[test]
fn a_mass_on_a_tether_is_a_spring_mass_along_it_and_a_pendulum_across_it() {
    let (m, k, c, rest) = (2.0, 400.0, 3.0, 5.0);
    let g = 9.81;
    let mut sim = Simulation::new(Settings {
        gravity: Vector3::new(0.0, -g, 0.0),
        ..Default::default()
    });
    let anchor = Vector3::new(0.0, 20.0, 0.0);
    // Started off the vertical and stretched wrongly: the trim must find the
    // plumb line.
    let p = sim.add_particle(Particle::new(m, Vector3::new(1.0, 14.0, 0.5)));
    sim.add_tether(Tether::new(
        anchor,
        Point::Particle(p),
        SpringParams {
            rest_length: rest,
            stiffness: k,
            damping: c,
        },
        MotorLimits {
            max_speed: 0.0,
            min_length: rest,
            max_length: rest,
        },
    ));
    let trim = sim.trim(&TrimOptions::default()).unwrap();
    let length = rest + m * g / k;
    let at = sim.particle(p).unwrap().position;
    assert!(
        (at - Vector3::new(0.0, 20.0 - length, 0.0)).norm() < 1e-9,
        "{at:?}"
    );
    assert!((trim.tethers[0].1 - m * g).abs() < 1e-7);

    let modes = sim.linearise().unwrap().modes().unwrap();
    assert_eq!(modes.len(), 3, "one pair per direction: {modes:?}");
    // Along the line: m s^2 + c s + k = 0.
    let axial = Complex::new(-c / (2.0 * m), (k / m - (c / (2.0 * m)).powi(2)).sqrt());
    // Across it, twice: s^2 = -g / L.
    let swing = Complex::new(0.0, (g / length).sqrt());
    let near = |target: Complex<f64>| {
        modes
            .iter()
            .filter(|mode| (mode.eigenvalue - target).norm() < 1e-5 * target.norm())
            .count()
    };
    assert_eq!(near(axial), 1, "{modes:?}");
    assert_eq!(near(swing), 2, "{modes:?}");
    // Their shapes: the axial mode moves along Y only.
    let axial_mode = modes
        .iter()
        .find(|mode| (mode.eigenvalue - axial).norm() < 1e-5 * axial.norm())
        .unwrap();
    assert!(axial_mode.shape[1].norm() > 0.999 / m.sqrt());
    assert!((axial_mode.damping_ratio() - c / (2.0 * (k * m).sqrt())).abs() < 1e-9);
    assert!((axial_mode.frequency() - axial.im / std::f64::consts::TAU).abs() < 1e-9);
}

#[test]
fn the_linearisation_is_the_derivative_of_the_full_step() {
    let (mut sim, _) = reference_kite(6.0, Settings::default());
    sim.trim(&TrimOptions::default()).unwrap();
    // Off the trim a little, moving, so that damping and aero damping enter.
    let ids: Vec<_> = sim.particles().map(|(id, _)| id).collect();
    for (k, id) in ids.iter().enumerate() {
        let p = sim.particle_mut(*id).unwrap();
        let phase = k as f64 * 0.7;
        p.position += Vector3::new(phase.sin(), phase.cos(), (2.0 * phase).sin()) * 1e-3;
        p.velocity = Vector3::new(phase.cos(), (3.0 * phase).sin(), phase.sin()) * 0.05;
    }
    let lin = sim.linearise().unwrap();
    let n = lin.dofs();
    // One explicit step of dt: v' = v + dt f(x, v) / m, so the velocity rows
    // of the step's Jacobian are dt M^-1 K and I + dt M^-1 D exactly.
    let dt = 1e-7;
    sim.settings_mut().integrator = Integrator::SymplecticEuler;
    sim.settings_mut().dt = dt;
    sim.settings_mut().ground = false;
    let base: Vec<(Vector3, Vector3)> = ids
        .iter()
        .map(|id| {
            let p = sim.particle(*id).unwrap();
            (p.position, p.velocity)
        })
        .collect();
    let h = 1e-6;
    let mut step_from = |coord: usize, delta: f64| -> Vec<f64> {
        for (id, (x, v)) in ids.iter().zip(&base) {
            let p = sim.particle_mut(*id).unwrap();
            p.position = *x;
            p.velocity = *v;
        }
        let (which, k) = (coord / n, coord % n);
        let p = sim.particle_mut(lin.particles[k / 3]).unwrap();
        if which == 0 {
            p.position[k % 3] += delta;
        } else {
            p.velocity[k % 3] += delta;
        }
        // The wind ramp, noise and motors are at rest: steady wind.
        sim.advance(1);
        lin.particles
            .iter()
            .flat_map(|id| {
                let v = sim.particle(*id).unwrap().velocity;
                [v.x, v.y, v.z]
            })
            .collect()
    };
    let mut worst: f64 = 0.0;
    let scale = lin.stiffness.amax().max(1.0);
    for coord in (0..2 * n).step_by(5) {
        let plus = step_from(coord, h);
        let minus = step_from(coord, -h);
        for i in 0..n {
            // (dv'_i / dy) m_i / dt, less the identity's m_i / dt.
            let identity = if coord == n + i {
                lin.masses[i] / dt
            } else {
                0.0
            };
            let from_step = (plus[i] - minus[i]) / (2.0 * h) / dt * lin.masses[i] - identity;
            let from_lin = if coord < n {
                lin.stiffness[(i, coord)]
            } else {
                lin.damping[(i, coord - n)]
            };
            worst = worst.max((from_step - from_lin).abs() / scale);
        }
    }
    eprintln!("largest difference {worst:e} of the stiffness scale {scale:e}");
    assert!(
        worst < 1e-8,
        "largest difference {worst:e} of the stiffness scale {scale:e}"
    );
}

/// Trims the design `name` in steady 6 m/s and flies it for 200 s: every
/// particle within 1 mm of its trim and the tension within 0.1%. Returns
/// the trim's Newton steps.
fn trim_is_where_the_flight_settles(name: &str) -> usize {
    let (mut flown, id) = kite(
        name,
        6.0,
        Settings {
            dt: 4e-3,
            ..Default::default()
        },
    );
    let (mut trimmed, tid) = kite(name, 6.0, Settings::default());
    let trim = trimmed.trim(&TrimOptions::default()).unwrap();
    flown.advance(50_000); // 200 s
    let mut worst: f64 = 0.0;
    for ((_, a), (_, b)) in flown.particles().zip(trimmed.particles()) {
        worst = worst.max((a.position - b.position).norm());
    }
    assert!(worst < 1e-3, "{name}: positions differ by up to {worst} m");
    let tension = |s: &Simulation, k| s.kite(k).unwrap().sample().unwrap().tether_tension;
    let (tf, tt) = (tension(&flown, id), tension(&trimmed, tid));
    assert!(
        (tf - tt).abs() < 1e-3 * tt,
        "{name}: tension {tf} N flown, {tt} N trimmed"
    );
    trim.iterations
}

#[test]
fn the_trim_is_where_a_long_flight_settles() {
    trim_is_where_the_flight_settles("reference");
}

#[test]
fn the_carbon_kite_trims_where_its_flight_settles() {
    // Its tubes are 50 to 130 times stiffer along their axis than the
    // reference's rods: the force residual refused every Newton step and
    // 200 steps left 17.6 N unbalanced, until the natural test.
    let steps = trim_is_where_the_flight_settles("carbon");
    assert!(steps < 100, "{steps} Newton steps");
}

#[test]
fn every_mode_is_an_eigenpair_of_the_state_matrix() {
    let (mut sim, id) = reference_kite(6.0, Settings::default());
    let stability = sim.kite_stability(id, &TrimOptions::default()).unwrap();
    let lin = &stability.linearisation;
    let a = lin.state_matrix();
    let n = lin.dofs();
    assert_eq!(
        stability
            .modes
            .iter()
            .map(|m| if m.mode.is_oscillatory() { 2 } else { 1 })
            .sum::<usize>(),
        2 * n
    );
    let scale = a.amax();
    for m in &stability.modes {
        let lambda = m.mode.eigenvalue;
        // The state vector is (shape, lambda shape).
        let v: Vec<Complex<f64>> = m
            .mode
            .shape
            .iter()
            .copied()
            .chain(m.mode.shape.iter().map(|s| s * lambda))
            .collect();
        let norm = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        let mut residual = 0.0;
        for i in 0..2 * n {
            let mut av = Complex::new(0.0, 0.0);
            for j in 0..2 * n {
                av += v[j] * a[(i, j)];
            }
            residual += (av - v[i] * lambda).norm_sqr();
        }
        assert!(
            residual.sqrt() < 1e-8 * scale * norm,
            "{}: residual {:e}",
            m.describe(),
            residual.sqrt() / norm
        );
    }
    // At 6 m/s the reference kite flies steadily: every mode decays.
    assert!(
        stability.is_stable(),
        "{}",
        stability.least_damped().unwrap().describe()
    );
}

#[test]
fn too_little_wind_and_a_solve_that_stops_are_named() {
    let (mut sim, _) = reference_kite(0.5, Settings::default());
    let before: Vec<Vector3> = sim.particles().map(|(_, p)| p.position).collect();
    let e = sim.trim(&TrimOptions::default()).unwrap_err();
    assert!(matches!(e, TrimError::TooLittleWind { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("too little wind") && text.contains("weight"),
        "{text}"
    );
    let (mut sim2, _) = reference_kite(6.0, Settings::default());
    let e = sim2
        .trim(&TrimOptions {
            max_iterations: 2,
            ..Default::default()
        })
        .unwrap_err();
    assert!(
        matches!(e, TrimError::NotConverged { iterations: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("iteration limit"), "{e}");
    // Nothing moved, and nothing is NaN.
    let after: Vec<Vector3> = sim.particles().map(|(_, p)| p.position).collect();
    assert_eq!(before, after);
    assert!(
        sim2.particles()
            .all(|(_, p)| p.position.iter().all(|v| v.is_finite()))
    );
}

/// The power kite (issue 26) trims with a lift-to-drag ratio of at least 4
/// and every mode decaying, from 6 to 12 m/s; with its rear sails as flat
/// plates like the front ones (no tail) the ratio is higher but a lateral
/// swing grows.
#[test]
fn the_power_kite_trims_at_a_lift_to_drag_ratio_over_4_and_is_stable() {
    for speed in [6.0, 8.0, 12.0] {
        let (mut sim, id) = kite("power", speed, Settings::default());
        let s = sim.kite_stability(id, &TrimOptions::default()).unwrap();
        let aero = sim.kite_aero_in_mean_wind(id).unwrap();
        assert!(aero.lift_to_drag() >= 4.0, "{speed} m/s: {aero:?}");
        assert!(s.is_stable(), "{speed} m/s: {:?}", s.least_damped());
        // The trim's apparent wind is the mean wind: the kite is at rest.
        let sample = sim.kite(id).unwrap().sample().unwrap();
        assert!((sample.apparent_wind - Vector3::x() * speed).norm() < 1e-9);
    }
    let (mut sim, id) = kite("power", 6.0, Settings::default());
    let foils = sim.kite(id).unwrap().parts().foils.clone();
    for f in foils {
        sim.foil_mut(f).unwrap().model = airtens_physics::forces::foil::FoilModel::FlatPlate;
    }
    let s = sim.kite_stability(id, &TrimOptions::default()).unwrap();
    let aero = sim.kite_aero_in_mean_wind(id).unwrap();
    assert!(aero.lift_to_drag() > 4.45, "{aero:?}");
    let worst = s.least_damped_flight_mode().unwrap();
    assert!(
        worst.mode.growth_rate() > 0.0
            && worst.kind == airtens_physics::analysis::ModeKind::LateralSwing,
        "{}",
        worst.describe()
    );
}
