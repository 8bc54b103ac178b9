//! Islands that hold their kites from advance to advance: one step an
//! advance (the plugin's chosen step), with the world changed between
//! advances as a game changes it, flies bit for bit as the shared arrays do.
//! Each test flies two simulations side by side, one on two threads and one
//! on the calling thread, and makes the same changes to both.

use airtens_physics::Vector3;
use airtens_physics::contact::obstacle::{Placement, Shape};
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{
    BlueprintIds, KiteId, Obstacle, Parallel, ScopedThreads, Serial, Settings, Simulation,
};
use airtens_physics::wind::{WindSpec, WindState};

/// A kite of the reference design at N = 20, anchored `z` m across the wind
/// and named after it.
fn add_kite(sim: &mut Simulation, z: f64) -> (KiteId, BlueprintIds) {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .unwrap()
    .with_nodes(20);
    let anchor = Vector3::new(0.0, 0.0, z);
    let pose = KitePose::launch(&design, anchor, Vector3::x());
    let mut kite = design.build(&pose, anchor).unwrap();
    kite.blueprint.name = format!("kite at {z} m");
    sim.add_kite_with_ids(&kite)
}

/// Eight kites 20 m apart across the wind, stepped at 1/64 s: enough work
/// for two islands of four at one step an advance.
fn eight_kites() -> (Simulation, Vec<(KiteId, BlueprintIds)>) {
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        ..Settings::default()
    });
    sim.set_wind(WindState::new(WindSpec::default(), 7));
    let kites = (0..8)
        .map(|k| add_kite(&mut sim, 20.0 * k as f64))
        .collect();
    (sim, kites)
}

/// A kite's first rod's middle node.
fn middle_node(ids: &BlueprintIds) -> airtens_physics::sim::ParticleId {
    let nodes = &ids.rod_nodes[0];
    nodes[nodes.len() / 2]
}

/// Advances both by one step, checks they agree bit for bit (state and
/// errors), and returns the islands the parallel one used.
fn step_both(parallel: &mut Simulation, shared: &mut Simulation, pool: &dyn Parallel) -> usize {
    let errors = |events: &airtens_physics::sim::Events| {
        events
            .errors
            .iter()
            .map(|e| e.message.clone())
            .collect::<Vec<_>>()
    };
    let (in_islands, contacts) = {
        let e = parallel.advance_in(1, pool);
        (errors(e), (e.rod_contacts.len(), e.obstacle_contacts.len()))
    };
    shared.advance_in(1, &Serial);
    let (e, time) = (shared.events(), shared.time());
    assert_eq!(in_islands, errors(e), "errors at {time} s");
    assert_eq!(
        contacts,
        (e.rod_contacts.len(), e.obstacle_contacts.len()),
        "contacts at {time} s"
    );
    assert_eq!(shared.islands_used(), 0);
    assert_eq!(
        parallel.state_hash(),
        shared.state_hash(),
        "the states part at {time} s"
    );
    parallel.islands_used()
}

#[test]
fn held_islands_take_every_change_between_advances_as_the_shared_arrays_do() {
    let pool = ScopedThreads(2);
    let (mut parallel, kites_p) = eight_kites();
    let (mut shared, kites_s) = eight_kites();
    let mut split = 0;
    let advances = 240;
    let mut added = None;
    for n in 0..advances {
        for (sim, kites) in [(&mut parallel, &kites_p), (&mut shared, &kites_s)] {
            match n {
                // A particle handed out (its row is in an island).
                30 => sim.particle_mut(middle_node(&kites[4].1)).unwrap().velocity += Vector3::y(),
                // A kite's input and a cable's parameters (read every advance).
                50 => sim.kite_mut(kites[1].0).unwrap().input = -1.0,
                70 => {
                    sim.cable_mut(kites[2].1.cables[0])
                        .unwrap()
                        .spring
                        .rest_length *= 0.98
                }
                // An obstacle where a kite's rod is (the islands' copies).
                90 => {
                    let at = sim.particle(middle_node(&kites[5].1)).unwrap().position;
                    let shape = Shape::Sphere { radius: 0.3 };
                    sim.add_obstacle(Obstacle::new(shape, Placement::at(at)));
                }
                // A setting, then kites added and removed (laid out again).
                110 => sim.settings_mut().gravity *= 1.01,
                130 => {
                    added = Some(add_kite(sim, 160.0).0);
                }
                170 => {
                    sim.remove_kite(kites[0].0).unwrap();
                }
                _ => {}
            }
        }
        if step_both(&mut parallel, &mut shared, &pool) >= 2 {
            split += 1;
        }
    }
    assert!(added.is_some());
    assert!(
        split > advances * 9 / 10,
        "only {split} of {advances} advances used islands"
    );
}

#[test]
fn held_islands_that_come_near_are_released_and_their_kites_touch() {
    let pool = ScopedThreads(2);
    let (mut parallel, kites_p) = eight_kites();
    let (mut shared, kites_s) = eight_kites();
    for _ in 0..60 {
        assert_eq!(step_both(&mut parallel, &mut shared, &pool), 2);
    }
    // The first kite of the second island is moved onto the last of the
    // first, 0.2 m above it, falling onto it.
    for (sim, kites) in [(&mut parallel, &kites_p), (&mut shared, &kites_s)] {
        let (from, onto) = (&kites[4].1, &kites[3].1);
        let shift = sim.particle(middle_node(onto)).unwrap().position
            - sim.particle(middle_node(from)).unwrap().position
            + 0.2 * Vector3::y();
        let particles: Vec<_> = from
            .rod_nodes
            .iter()
            .flatten()
            .chain(&from.particles)
            .collect();
        for &id in particles {
            let p = sim.particle_mut(id).unwrap();
            p.position += shift;
            p.velocity = -Vector3::y();
        }
    }
    let mut touched = false;
    for _ in 0..30 {
        step_both(&mut parallel, &mut shared, &pool);
        touched |= !shared.events().rod_contacts.is_empty();
    }
    assert!(touched, "the moved kite never touched the other");
}

#[test]
fn a_kite_given_a_non_finite_state_in_a_held_island_is_named_as_in_the_shared_arrays() {
    let pool = ScopedThreads(2);
    let (mut parallel, kites_p) = eight_kites();
    let (mut shared, kites_s) = eight_kites();
    for _ in 0..20 {
        step_both(&mut parallel, &mut shared, &pool);
    }
    for (sim, kites) in [(&mut parallel, &kites_p), (&mut shared, &kites_s)] {
        sim.particle_mut(middle_node(&kites[4].1))
            .unwrap()
            .velocity
            .x = f64::NAN;
    }
    step_both(&mut parallel, &mut shared, &pool);
    let errors = &parallel.events().errors;
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].message.contains("kite at 80 m")
            && errors[0].message.contains("was given a non-finite state"),
        "{}",
        errors[0].message
    );
    for _ in 0..20 {
        step_both(&mut parallel, &mut shared, &pool);
    }
}
