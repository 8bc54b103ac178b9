//! The engine on its own (no Bevy): the scenarios pinned in the workspace's
//! `tests/pinned_physics.rs` give the same state hashes here, bit for bit;
//! islands on threads change nothing; a user force law acts in every substep
//! and keeps the islands; bad references and non-finite states are errors.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::forces::spring::SpringParams;
use airtens_physics::sim::{
    ElementId, ErrorKind, FlightState, ForceContext, Integrator, Particle, Point, Rod,
    ScopedThreads, Settings, Simulation,
};
use airtens_physics::structure::presets::{BenchVariant, bench_kite};
use airtens_physics::wind::{WindModel, WindSpec, WindState};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}

/// `count` reference kites at `nodes`, anchored 20 m apart across the wind,
/// all at full right input, with steps of `dt`.
fn kites(count: usize, nodes: usize, dt: f64) -> Simulation {
    let design = reference().with_nodes(nodes);
    let mut sim = Simulation::new(Settings {
        dt,
        ..Default::default()
    });
    sim.set_wind(WindState::new(WindSpec::default(), 0).with_ramp_up(design.launch.wind_ramp));
    for i in 0..count {
        let anchor = Vector3::new(0.0, 0.0, 20.0 * i as f64);
        let pose = KitePose::launch(&design, anchor, Vector3::x());
        let kite = sim.add_kite(&design.build(&pose, anchor).expect("builds"));
        sim.kite_mut(kite).unwrap().input = 1.0;
    }
    sim
}

#[test]
fn reference_kite_matches_the_pinned_hash() {
    let design = reference();
    let dt = 1.0 / 64.0 / 16.0;
    let mut sim = Simulation::new(Settings {
        dt,
        ..Default::default()
    });
    sim.set_wind(WindState::new(WindSpec::default(), 1).with_ramp_up(design.launch.wind_ramp));
    let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
    let kite = sim.add_kite(&design.build(&pose, Vector3::zeros()).unwrap());
    sim.kite_mut(kite).unwrap().input = 1.0;
    for _ in 0..640 {
        assert!(sim.advance(16).errors.is_empty());
    }
    assert!((sim.time() - 10.0).abs() < 1e-9);
    assert_eq!(sim.state_hash(), 17272856844058678699);
}

#[test]
fn six_kites_in_islands_match_the_pinned_hash_on_any_thread_count() {
    let mut hashes = Vec::new();
    for threads in [1, 2, 3] {
        let mut sim = kites(6, 10, 4e-3);
        let pool = ScopedThreads(threads);
        let mut split = 0;
        for _ in 0..150 {
            sim.advance_in(16, &pool);
            split += usize::from(sim.islands_used() >= 2);
        }
        if threads > 1 {
            assert!(split > 100, "{threads} threads: {split} ticks split");
        } else {
            assert_eq!(split, 0);
        }
        hashes.push(sim.state_hash());
    }
    assert_eq!(hashes, [12063234528087053082; 3]);
}

#[test]
fn the_spec_bench_kite_matches_the_pinned_hashes() {
    for (nodes, integrator, dt, ticks, hash) in [
        (
            20,
            Integrator::ImplicitRods,
            1e-3,
            125,
            7529536838285865243u64,
        ),
        (
            10,
            Integrator::SymplecticEuler,
            1e-4,
            250,
            7005655462899376658,
        ),
    ] {
        let mut sim = Simulation::new(Settings {
            dt,
            integrator,
            ground: false,
            ..Default::default()
        });
        sim.set_wind(WindState::new(
            WindSpec {
                model: WindModel::UniformSpeed { min: 5.0, max: 7.0 },
                ..Default::default()
            },
            12345,
        ));
        sim.add_blueprint(&bench_kite(nodes, BenchVariant::Spec));
        for _ in 0..ticks {
            sim.advance(16);
        }
        assert_eq!(sim.state_hash(), hash, "{integrator:?}");
    }
}

#[test]
fn the_bench_turn_is_unchanged_to_the_last_bit() {
    // The bench's turn as the lab flew it through the plugin before the
    // engine moved: 234 app updates of a 256 ms tick, whose fixed loop runs
    // only when Bevy's virtual time (clamped to 250 ms per update) has
    // gathered a whole tick: 227 ticks when the last sample was taken.
    let mut sim = kites(1, 20, 16e-3);
    let (id, _) = sim.kites().next().unwrap();
    let (tick_ns, clamp_ns) = (256_000_000u64, 250_000_000u64);
    let (mut gathered, mut last) = (0, None);
    for update in 0..234 {
        gathered += clamp_ns;
        while gathered >= tick_ns {
            gathered -= tick_ns;
            sim.advance(16);
        }
        if update % 8 == 0 {
            last = sim.kite(id).and_then(|k| k.sample()).cloned().or(last);
        }
    }
    let s = last.unwrap();
    assert!((s.time - 227.0 * 0.256).abs() < 1e-9, "{}", s.time);
    assert_eq!(
        (s.steering_angle.to_bits(), s.tether_tension.to_bits()),
        (4625955977129041043, 4642524388227748911),
        "{} deg {} N",
        s.steering_angle,
        s.tether_tension
    );
}

#[test]
fn a_force_law_acts_in_every_substep_and_islands_still_split() {
    // Linear drag on every particle: applied per substep it compounds.
    let calls = Arc::new(AtomicUsize::new(0));
    let counted = calls.clone();
    let mut sim = kites(6, 10, 4e-3);
    let ball = sim.add_particle(
        Particle::new(2.0, Vector3::new(0.0, 50.0, 300.0))
            .with_velocity(Vector3::new(3.0, 0.0, 0.0)),
    );
    sim.settings_mut().gravity = Vector3::zeros();
    let c = 0.4;
    sim.add_force_law(move |ctx: &mut ForceContext| {
        counted.fetch_add(1, Ordering::SeqCst);
        for i in 0..ctx.len() {
            let f = -c * ctx.velocity(i);
            ctx.add_force(i, f);
        }
    });
    let pool = ScopedThreads(2);
    let ticks = 20;
    let mut islands = 0;
    for _ in 0..ticks {
        sim.advance_in(16, &pool);
        islands += sim.islands_used();
    }
    assert!(islands >= 2 * ticks, "islands used: {islands}");
    // The ball's velocity fell by (1 - c dt / m) in each of the 320 substeps.
    let expected = 3.0 * (1.0 - c * 4e-3 / 2.0f64).powi(16 * ticks as i32);
    let v = sim.particle(ball).unwrap().velocity.x;
    assert!((v - expected).abs() < 1e-12, "{v} vs {expected}");
    assert!((v - 3.0 * (1.0 - c * 16.0 * 4e-3 / 2.0f64).powi(ticks as i32)).abs() > 1e-4);
    // Called once per substep and island.
    assert_eq!(calls.load(Ordering::SeqCst), islands * 16);
}

#[test]
fn a_force_law_that_writes_nan_freezes_its_structure_only() {
    let mut sim = kites(2, 10, 4e-3);
    let target = sim.particles().next().unwrap().0;
    sim.add_force_law(move |ctx: &mut ForceContext| {
        for i in 0..ctx.len() {
            if ctx.id(i) == target && ctx.time() > 0.5 {
                ctx.add_force(i, Vector3::new(f64::NAN, 0.0, 0.0));
            }
        }
    });
    let mut errors = Vec::new();
    for _ in 0..20 {
        errors.extend(sim.advance(16).errors.iter().cloned());
    }
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::BecameNonFinite);
    assert!(
        errors[0].message.contains("structure 'reference'"),
        "{}",
        errors[0].message
    );
    assert!(sim.particle(target).unwrap().frozen);
    let others = sim.particles().filter(|(_, p)| !p.frozen).count();
    assert_eq!(others, sim.particles().count() / 2);
    // The frozen kite says so; the other flies on.
    let states: Vec<_> = sim
        .kites()
        .map(|(_, k)| k.sample().unwrap().state)
        .collect();
    assert_eq!(
        states.iter().filter(|s| s.frozen()).count(),
        1,
        "{states:?}"
    );
    assert!(states.contains(&FlightState::Flying), "{states:?}");
    assert!(
        sim.particles()
            .all(|(_, p)| p.position.iter().all(|c| c.is_finite()))
    );
}

#[test]
fn bad_references_are_errors_naming_the_element() {
    let mut sim = Simulation::new(Settings::default());
    let a = sim.add_particle(Particle::new(1.0, Vector3::new(0.0, 1.0, 0.0)));
    let b = sim.add_particle(Particle::new(1.0, Vector3::new(1.0, 1.0, 0.0)));
    let gone = sim.add_particle(Particle::new(1.0, Vector3::new(2.0, 1.0, 0.0)));
    sim.remove_particle(gone);
    let spring = SpringParams {
        rest_length: 1.0,
        stiffness: 10.0,
        damping: 0.0,
    };
    let short = sim.add_rod(Rod::new(
        vec![a, b],
        airtens_physics::structure::rod::RodSpec::new(2, 1.0, 1.0, 1.0, 0.0, 0.0),
    ));
    let dangling = sim.add_cable(airtens_physics::sim::Cable::new(
        Point::Particle(a),
        Point::Particle(gone),
        spring,
    ));
    let to_short = sim.add_cable(airtens_physics::sim::Cable::new(
        Point::Particle(a),
        Point::OnRod {
            rod: short,
            fraction: 0.5,
        },
        spring,
    ));
    let looped = sim.add_cable(airtens_physics::sim::Cable::new(
        Point::Particle(b),
        Point::Particle(b),
        spring,
    ));
    let errors = sim.advance(1).errors.clone();
    let kinds: Vec<(ErrorKind, ElementId)> = errors.iter().map(|e| (e.kind, e.element)).collect();
    assert_eq!(
        kinds,
        [
            (ErrorKind::InvalidRod, ElementId::Rod(short)),
            (ErrorKind::MissingReference, ElementId::Cable(dangling)),
            (ErrorKind::MissingReference, ElementId::Cable(to_short)),
            (ErrorKind::RepeatedPoint, ElementId::Cable(looped)),
        ],
        "{errors:#?}"
    );
    assert!(
        errors[0].message.contains("has 2 nodes"),
        "{}",
        errors[0].message
    );
    // The rest still simulates: the two particles fall.
    sim.advance(10);
    assert!(sim.particle(a).unwrap().velocity.y < 0.0);
    assert!(
        sim.advance(1).errors.is_empty(),
        "reported once, at the change"
    );
}

#[test]
fn a_non_finite_input_freezes_only_its_structure() {
    let mut sim = kites(2, 10, 4e-3);
    sim.advance(16);
    let (victim, _) = sim.particles().nth(3).unwrap();
    sim.particle_mut(victim).unwrap().velocity.x = f64::INFINITY;
    let errors = sim.advance(16).errors.clone();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].kind, ErrorKind::GivenNonFinite);
    assert_eq!(errors[0].element, ElementId::Particle(victim));
    let frozen = sim.particles().filter(|(_, p)| p.frozen).count();
    assert_eq!(frozen, sim.particles().count() / 2);
}

#[test]
fn removing_a_kite_removes_its_parts_and_the_rest_flies_on() {
    let mut sim = kites(2, 10, 4e-3);
    let ids: Vec<_> = sim.kites().map(|(id, _)| id).collect();
    sim.advance(16);
    let per_kite = sim.particles().count() / 2;
    sim.remove_kite(ids[0]).unwrap();
    assert_eq!(sim.particles().count(), per_kite);
    assert_eq!(sim.tethers().count(), 1);
    for _ in 0..10 {
        assert!(sim.advance(16).errors.is_empty());
    }
    assert_eq!(sim.simulated_particles(), per_kite);
    assert!(sim.kite(ids[1]).unwrap().sample().unwrap().tether_tension > 0.0);
}

#[test]
fn a_moving_anchor_damps_relative_speed_and_feels_the_pull() {
    use airtens_physics::sim::Tether;
    use airtens_physics::structure::motor::MotorLimits;
    let (k, c, rest) = (200.0, 30.0, 5.0);
    let walk = Vector3::new(1.5, 0.0, 0.0);
    let run = |anchor_velocity: Vector3| {
        let mut sim = Simulation::new(Settings {
            dt: 1e-3,
            gravity: Vector3::zeros(),
            ground: false,
            ..Default::default()
        });
        // Stretched by 0.5 m and moving with the anchor's walk.
        let p =
            sim.add_particle(Particle::new(1.0, Vector3::new(5.5, 0.0, 0.0)).with_velocity(walk));
        let mut t = Tether::new(
            Vector3::zeros(),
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
        );
        t.anchor_velocity = anchor_velocity;
        let id = sim.add_tether(t);
        sim.advance(1);
        sim.tether(id).unwrap().clone()
    };
    // Walking with the particle: no relative speed, no damping; the pull on
    // the anchor is the spring's alone, toward the particle.
    let with = run(walk);
    assert!(
        (with.pull - Vector3::new(k * 0.5, 0.0, 0.0)).norm() < 1e-9,
        "{:?}",
        with.pull
    );
    assert!((with.tension - k * 0.5).abs() < 1e-9);
    // A still anchor sees the particle receding at 1.5 m/s: damping adds c v.
    let still = run(Vector3::zeros());
    assert!(
        (still.pull.x - (k * 0.5 + c * 1.5)).abs() < 1e-9,
        "{:?}",
        still.pull
    );
}

/// The reference kite at N = 10 with its parts moving at `velocity`, in no
/// wind, above the ground, nothing else in the world.
fn thrown_kite(velocity: Vector3, height: f64) -> (Simulation, airtens_physics::sim::KiteId) {
    let design = reference();
    let anchor = Vector3::new(0.0, height, 0.0);
    let mut pose = KitePose::launch(&design, anchor, Vector3::x());
    pose.origin = anchor;
    let kite = design.build(&pose, anchor).unwrap();
    let mut sim = Simulation::new(Settings {
        dt: 1e-3,
        ..Default::default()
    });
    sim.set_wind(WindState::new(
        WindSpec {
            speed: 0.0,
            ..Default::default()
        },
        1,
    ));
    let id = sim.add_kite(&kite);
    let tether = sim.kite(id).unwrap().parts().tether;
    sim.remove_tether(tether);
    let ids: Vec<_> = sim.particles().map(|(p, _)| p).collect();
    for p in ids {
        sim.particle_mut(p).unwrap().velocity = velocity;
    }
    (sim, id)
}

#[test]
fn a_kite_thrown_at_20_metres_per_second_does_not_pass_through_a_thin_pole() {
    // At 4 ms the kite moves 8 cm a step, more than the 5 cm pole and the
    // nodes' 2 cm radius together; at the 16 ms a kite flies at, 32 cm. (In
    // a vacuum: thrown at 20 m/s through still air the sail is a brake, and
    // its stable step at that airspeed is well under 16 ms.)
    for dt in [4e-3, 16e-3] {
        thrown_at_a_pole(dt);
    }
}

/// The reference kite thrown at 20 m/s at a 5 cm pole in steps of `dt`.
fn thrown_at_a_pole(dt: f64) {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    let (mut sim, id) = thrown_kite(Vector3::new(20.0, 0.0, 0.0), 25.0);
    sim.settings_mut().gravity = Vector3::zeros();
    sim.settings_mut().air_density = 0.0;
    sim.settings_mut().dt = dt;
    let spar = sim.kite(id).unwrap().parts().spar;
    let spar_nodes: Vec<_> = sim.rod(spar).unwrap().nodes().to_vec();
    let centre = spar_nodes.iter().fold(Vector3::zeros(), |s, p| {
        s + sim.particle(*p).unwrap().position
    }) / spar_nodes.len() as f64;
    // Upright, 3 m ahead of the spar, between two of its nodes.
    let pole_x = centre.x + 3.0;
    let pole = sim.add_obstacle(Obstacle::new(
        Shape::Cylinder {
            radius: 0.025,
            half_length: 30.0,
        },
        Placement::at(Vector3::new(pole_x, 25.0, centre.z + 0.5)),
    ));
    let mut touched = false;
    for _ in 0..(0.3 / dt).round() as usize {
        let events = sim.advance(1);
        touched |= events.obstacle_contacts.iter().any(|c| c.obstacle == pole);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
    }
    assert!(touched, "at {dt} s the kite never met the pole");
    // Where the spar crosses the pole's line across the path, it is still
    // short of the pole (it may swing around it, not pass through it).
    let pole_z = centre.z + 0.5;
    let xs: Vec<Vector3> = spar_nodes
        .iter()
        .map(|p| sim.particle(*p).unwrap().position)
        .collect();
    assert!(xs.iter().all(|x| x.iter().all(|v| v.is_finite())));
    let crossing = xs
        .windows(2)
        .find(|w| (w[0].z - pole_z) * (w[1].z - pole_z) <= 0.0)
        .map(|w| w[0].x + (w[1].x - w[0].x) * (pole_z - w[0].z) / (w[1].z - w[0].z))
        .expect("the spar spans the pole's line");
    assert!(
        crossing < pole_x,
        "at {dt} s the spar passed through the pole: {crossing} > {pole_x}"
    );
}

#[test]
fn a_kite_dropped_onto_a_box_rests_on_it() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    let (mut sim, id) = thrown_kite(Vector3::zeros(), 4.0);
    // A 10 x 2 x 10 m box whose top is at y = 2 under the kite.
    let crate_ = sim.add_obstacle(Obstacle::new(
        Shape::Cuboid {
            half_extents: Vector3::new(5.0, 1.0, 5.0),
        },
        Placement::at(Vector3::new(0.0, 1.0, 0.0)),
    ));
    let parts = sim.kite(id).unwrap().parts().particles.clone();
    let mut last = Vec::new();
    for step in 0..12_000 {
        let events = sim.advance(1);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
        if step == 11_999 {
            last = events.obstacle_contacts.clone();
        }
    }
    assert!(
        last.iter().any(|c| c.obstacle == crate_),
        "resting on the box"
    );
    // Held off the ground by the box: caught, not crashed.
    let state = sim.kite(id).unwrap().sample().unwrap().state;
    assert!(state.caught(), "{state:?}");
    for p in &parts {
        let p = sim.particle(*p).unwrap();
        assert!(p.position.y > 1.9, "sank into the box: {:?}", p.position);
        assert!(
            p.velocity.norm() < 0.05,
            "still moving after 12 s: {:?}",
            p.velocity
        );
    }
}

#[test]
fn a_bad_obstacle_is_named_and_left_out_and_the_rest_simulates() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    let (mut sim, _) = thrown_kite(Vector3::zeros(), 10.0);
    let mut bad = Obstacle::new(
        Shape::HeightField {
            heights: vec![0.0, f64::NAN, 0.0, 0.0],
            rows: 2,
            columns: 2,
            spacing: 1.0,
        },
        Placement::default(),
    );
    bad.label = "hill".into();
    let hill = sim.add_obstacle(bad);
    let errors = sim.advance(10).errors.clone();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidObstacle);
    assert_eq!(errors[0].element, ElementId::Obstacle(hill));
    assert!(errors[0].message.contains("hill") && errors[0].message.contains("heights"));
    // Once, not every advance; the kite falls on.
    let again = sim.advance(10).errors.clone();
    assert!(again.is_empty(), "{again:?}");
    assert!(
        sim.particles()
            .all(|(_, p)| p.position.iter().all(|v| v.is_finite()))
    );
    // Fixed, it comes back.
    sim.obstacle_mut(hill).unwrap().shape = Shape::Sphere { radius: 1.0 };
    assert!(sim.advance(1).errors.is_empty());
    assert!(sim.advance(1).errors.is_empty());
}

#[test]
fn a_kite_launched_inside_an_obstacle_is_pushed_out_and_stays_finite() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    let (mut sim, id) = thrown_kite(Vector3::zeros(), 10.0);
    let parts: Vec<_> = sim.particles().map(|(p, _)| p).collect();
    let spar = sim.kite(id).unwrap().parts().spar;
    let tip = sim.rod(spar).unwrap().nodes()[0];
    // A ball of 0.6 m around the right wing tip: the tip and its
    // neighbour start inside.
    let centre = sim.particle(tip).unwrap().position;
    let radius = 0.6;
    let ball = sim.add_obstacle(Obstacle::new(
        Shape::Sphere { radius },
        Placement::at(centre),
    ));
    let inside = |sim: &Simulation| {
        parts
            .iter()
            .filter(|p| (sim.particle(**p).unwrap().position - centre).norm() < radius)
            .count()
    };
    assert!(inside(&sim) > 0, "the test needs a kite that starts inside");
    for _ in 0..200 {
        let events = sim.advance(1);
        assert!(events.errors.is_empty(), "{:?}", events.errors);
    }
    assert_eq!(inside(&sim), 0, "still inside the ball");
    let tip_at = sim.particle(tip).unwrap().position;
    assert!((tip_at - centre).norm() >= radius, "{tip_at:?}");
    assert!(sim.obstacle(ball).is_some());
    for p in &parts {
        let p = sim.particle(*p).unwrap();
        assert!(
            p.position
                .iter()
                .chain(p.velocity.iter())
                .all(|v| v.is_finite())
        );
    }
}

#[test]
fn a_particle_sliding_on_a_box_keeps_its_speed() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    // A 5 mm ball sliding at 5 m/s on a frictionless 20 m box, 4 ms steps:
    // it moves 4 radii a step, and gravity presses it in a little every
    // step. The overlap is resolved where the step left it; going back to
    // where its path first touched would take most of each step's slide.
    let mut sim = Simulation::new(Settings {
        dt: 4e-3,
        air_density: 0.0,
        ..Default::default()
    });
    let (radius, speed) = (0.005, 5.0);
    let mut ball = Particle::new(0.1, Vector3::new(-5.0, 1.0 + radius, 0.0)).with_radius(radius);
    ball.velocity = Vector3::new(speed, 0.0, 0.0);
    let ball = sim.add_particle(ball);
    let mut table = Obstacle::new(
        Shape::Cuboid {
            half_extents: Vector3::new(10.0, 0.5, 1.0),
        },
        Placement::at(Vector3::new(0.0, 0.5, 0.0)),
    );
    table.material.friction = 0.0;
    sim.add_obstacle(table);
    let steps = 250;
    let mut touching = 0;
    for _ in 0..steps {
        let events = sim.advance(1);
        touching += usize::from(!events.obstacle_contacts.is_empty());
    }
    let p = sim.particle(ball).unwrap();
    let slid = p.position.x + 5.0;
    assert!(touching > steps / 2, "on the box in {touching} steps");
    assert!(
        (slid - speed * 1.0).abs() < 0.02,
        "slid {slid:.3} m in 1 s at {speed} m/s"
    );
    assert!(
        (p.position.y - (1.0 + radius)).abs() < 1e-3,
        "{:?}",
        p.position
    );
}

#[test]
fn a_ball_that_would_land_just_past_a_thin_pole_is_stopped_on_its_near_side() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    // A 2 cm ball at 20 m/s at a 5 cm pole: at 4 ms steps (8 cm a step),
    // from 5 cm before its axis the step ends 3 cm past it, overlapping the
    // far face (resolved where it ended it would come out on the far side);
    // at 16 ms (32 cm) it ends clear of the far side.
    for dt in [4e-3, 16e-3] {
        let mut sim = Simulation::new(Settings {
            dt,
            ground: false,
            gravity: Vector3::zeros(),
            air_density: 0.0,
            ..Default::default()
        });
        let mut ball = Particle::new(0.01, Vector3::new(-0.05, 1.0, 0.0)).with_radius(0.02);
        ball.velocity = Vector3::new(20.0, 0.0, 0.0);
        let ball = sim.add_particle(ball);
        let pole = sim.add_obstacle(Obstacle::new(
            Shape::Cylinder {
                radius: 0.025,
                half_length: 5.0,
            },
            Placement::at(Vector3::new(0.0, 1.0, 0.0)),
        ));
        let events = sim.advance(1);
        assert!(events.obstacle_contacts.iter().any(|c| c.obstacle == pole));
        let p = sim.particle(ball).unwrap();
        assert!(
            p.position.x < -0.04,
            "at {dt} s came out at {:?}",
            p.position
        );
        assert!(
            p.velocity.x < 1.0,
            "at {dt} s still moving on: {:?}",
            p.velocity
        );
    }
}

#[test]
fn a_new_step_carries_the_time_on_in_one_piece_and_in_islands() {
    // The time was the steps taken times the current step: halving the
    // step after a second of flight put the clock back to half a second.
    for threads in [1, 2] {
        let mut sim = kites(2, 10, 4e-3);
        let pool = ScopedThreads(threads);
        sim.advance_in(250, &pool);
        assert!((sim.time() - 1.0).abs() < 1e-12, "{}", sim.time());
        sim.settings_mut().dt = 2e-3;
        let mut split = false;
        for _ in 0..25 {
            assert!(sim.advance_in(10, &pool).errors.is_empty());
            split |= sim.islands_used() >= 2;
        }
        assert_eq!(sim.steps(), 500);
        assert!((sim.time() - 1.5).abs() < 1e-12, "{}", sim.time());
        assert_eq!(split, threads > 1, "{threads} threads");
        // And back: one step throughout after the first change.
        sim.settings_mut().dt = 4e-3;
        sim.advance_in(250, &pool);
        assert!((sim.time() - 2.5).abs() < 1e-12, "{}", sim.time());
    }
}

#[test]
fn a_rod_whose_pole_stands_between_two_far_apart_nodes_is_still_stopped() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    // Ten nodes 1 m apart along x, thrown at 20 m/s across a 5 cm pole that
    // stands between nodes 7 and 8 (the contacts' broad phase groups the
    // particles eight by eight: neither group's box holds that segment's
    // middle). One 16 ms step carries the rod 32 cm, past the pole.
    let mut sim = Simulation::new(Settings {
        dt: 16e-3,
        ground: false,
        gravity: Vector3::zeros(),
        air_density: 0.0,
        integrator: Integrator::ImplicitRods,
        ..Default::default()
    });
    let nodes: Vec<_> = (0..10)
        .map(|i| {
            let mut p = Particle::new(0.05, Vector3::new(i as f64, 1.0, -0.1));
            p.velocity = Vector3::new(0.0, 0.0, 20.0);
            sim.add_particle(p)
        })
        .collect();
    sim.add_rod(Rod::new(
        nodes.clone(),
        airtens_physics::structure::rod::RodSpec::new(10, 0.5, 9.0, 2e4, 2.0, 50.0),
    ));
    let pole = sim.add_obstacle(Obstacle::new(
        Shape::Cylinder {
            radius: 0.025,
            half_length: 5.0,
        },
        Placement::at(Vector3::new(7.5, 1.0, 0.0)),
    ));
    let events = sim.advance(1);
    assert!(
        events.obstacle_contacts.iter().any(|c| c.obstacle == pole),
        "the rod touched the pole"
    );
    for k in [7, 8] {
        let z = sim.particle(nodes[k]).unwrap().position.z;
        assert!(z < 0.0, "node {k} went past the pole: z = {z}");
    }
}

/// Only the particles handed out by `particle_mut` are taken in again: one
/// handed out and changed moves from its new state, and handing out every
/// particle without changing any gives the same trajectory, bit for bit, as
/// handing out none.
#[test]
fn an_advance_takes_in_exactly_the_particles_handed_out() {
    let run = |touch_all: bool, kick: bool| {
        let mut sim = kites(2, 10, 4e-3);
        sim.advance(50);
        let ids: Vec<_> = sim.particles().map(|(id, _)| id).collect();
        for _ in 0..20 {
            if touch_all {
                for &id in &ids {
                    sim.particle_mut(id).unwrap();
                }
            }
            sim.advance(5);
        }
        if kick {
            sim.particle_mut(ids[3]).unwrap().velocity.y += 1.0;
        }
        sim.advance(50);
        (sim.state_hash(), sim.particle(ids[3]).unwrap().position)
    };
    let (untouched, x) = run(false, false);
    assert_eq!(run(true, false).0, untouched);
    let (kicked, y) = run(false, true);
    assert_ne!(kicked, untouched);
    assert!((y - x).norm() > 1e-3, "the kick was taken in: {x} {y}");
}

/// Adding or removing an obstacle lays out only the obstacles: kites far
/// from it fly on bit for bit as if it had never been there.
#[test]
fn an_obstacle_far_away_changes_no_bit_of_the_flight() {
    use airtens_physics::contact::obstacle::{Placement, Shape};
    use airtens_physics::sim::Obstacle;
    let run = |with_pole: bool| {
        let mut sim = kites(2, 10, 4e-3);
        sim.advance(101);
        if with_pole {
            let pole = Shape::Cylinder {
                radius: 0.1,
                half_length: 2.0,
            };
            let at = Placement::from_quaternion(
                Vector3::new(-50.0, 2.0, 0.0),
                [1.0, 0.0, 0.0, 0.0],
                Vector3::zeros(),
                Vector3::zeros(),
            );
            let id = sim.add_obstacle(Obstacle::new(pole, at));
            sim.advance(53);
            assert!(sim.remove_obstacle(id).is_some());
        } else {
            sim.advance(53);
        }
        sim.advance(50);
        sim.state_hash()
    };
    assert_eq!(run(true), run(false));
}
