//! The engine follows kites added and removed without laying the world out
//! again: the new kite alone is laid out (only its particles are taken in),
//! the kites that stay fly on bit for bit as if nothing had changed, and
//! kites added one at a time equal a world built at once, bit for bit.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteBlueprint, KiteDesign, KitePose};
use airtens_physics::sim::{KiteId, Settings, Simulation};
use airtens_physics::wind::{WindSpec, WindState};

fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
    .with_nodes(8)
}

/// Kite `i`, anchored `20 i` m across the wind.
fn kite(design: &KiteDesign, i: usize) -> KiteBlueprint {
    let anchor = Vector3::new(0.0, 0.0, 20.0 * i as f64);
    let pose = KitePose::launch(design, anchor, Vector3::x());
    design.build(&pose, anchor).expect("builds")
}

/// An empty world at the plugin's 64 Hz step in 6 m/s, one thread.
fn world(whole: bool) -> Simulation {
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        islands: false,
        ..Default::default()
    });
    sim.set_wind(WindState::new(WindSpec::default(), 7));
    sim.lay_out_whole_on_change(whole);
    sim
}

/// Every particle of `kites`' structures: position and velocity bits.
fn bits(sim: &Simulation, kites: &[KiteId]) -> Vec<u64> {
    kites
        .iter()
        .flat_map(|&k| sim.kite(k).expect("a kite").parts().particles.clone())
        .flat_map(|p| {
            let p = sim.particle(p).expect("a particle");
            p.position
                .iter()
                .chain(p.velocity.iter())
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn kites_added_one_at_a_time_equal_a_world_built_at_once() {
    let design = reference();
    let mut at_once = world(false);
    let all: Vec<KiteId> = (0..4)
        .map(|i| at_once.add_kite(&kite(&design, i)))
        .collect();
    let mut one_by_one = world(false);
    let mut each = Vec::new();
    for i in 0..4 {
        each.push(one_by_one.add_kite(&kite(&design, i)));
        // Taken in (and laid out) before the next comes: from the second on,
        // only the new kite's particles.
        one_by_one.advance(0);
        let (taken, all) = (
            one_by_one.particles_taken_in(),
            one_by_one.simulated_particles(),
        );
        if i > 0 {
            assert!(
                taken > 0 && taken * i < all,
                "kite {i}: {taken} of {all} taken in"
            );
        }
    }
    for _ in 0..3 {
        at_once.advance(40);
        one_by_one.advance(40);
        assert_eq!(bits(&at_once, &all), bits(&one_by_one, &each));
    }
}

#[test]
fn kites_that_stay_fly_on_bit_for_bit_while_others_come_and_go() {
    let design = reference();
    // `churned` flies kites 0, 1 and 2; kite 3 comes and goes, then kite 1
    // goes from the middle of the arrays. `still` only ever had kites 0
    // and 2: they must fly the same in both, bit for bit.
    let mut churned = world(false);
    let mut still = world(false);
    let a: Vec<KiteId> = (0..3)
        .map(|i| churned.add_kite(&kite(&design, i)))
        .collect();
    let b: Vec<KiteId> = [0, 2].map(|i| still.add_kite(&kite(&design, i))).to_vec();
    let (a_stay, b_stay) = ([a[0], a[2]], [b[0], b[1]]);
    churned.advance(5);
    still.advance(5);
    let late = churned.add_kite(&kite(&design, 3));
    // Laid out on its own: a quarter of the particles taken in.
    churned.advance(0);
    let (taken, all) = (churned.particles_taken_in(), churned.simulated_particles());
    assert!(taken > 0 && taken * 4 <= all, "{taken} of {all} taken in");
    churned.advance(5);
    still.advance(5);
    assert!(churned.kite(late).unwrap().sample().is_some());
    assert_eq!(bits(&churned, &a_stay), bits(&still, &b_stay));
    churned.remove_kite(late);
    churned.advance(5);
    still.advance(5);
    assert_eq!(bits(&churned, &a_stay), bits(&still, &b_stay));
    churned.remove_kite(a[1]);
    for _ in 0..3 {
        churned.advance(16);
        still.advance(16);
        assert_eq!(bits(&churned, &a_stay), bits(&still, &b_stay));
    }
    assert_eq!(churned.simulated_particles(), still.simulated_particles());
    assert!(
        churned.events().errors.is_empty(),
        "{:?}",
        churned.events().errors
    );
}

#[test]
fn a_change_inside_a_structure_still_lays_everything_out() {
    let design = reference();
    let mut sim = world(false);
    let kites: Vec<KiteId> = (0..2).map(|i| sim.add_kite(&kite(&design, i))).collect();
    sim.advance(2);
    // A cable of kite 0 removed: the world is laid out whole (every
    // particle taken in), and flies on.
    let cable = sim.kite(kites[0]).unwrap().parts().cables[0];
    sim.remove_cable(cable);
    sim.advance(1);
    assert_eq!(sim.particles_taken_in(), sim.simulated_particles());
    sim.advance(32);
    assert!(
        bits(&sim, &kites)
            .iter()
            .all(|&b| f64::from_bits(b).is_finite())
    );
}
