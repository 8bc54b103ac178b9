//! Many kites measured on several threads: the samples and the crashes one
//! thread gives, the crashes in the kites' order, whether slots were reused
//! or not.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{KiteId, Parallel, ScopedThreads, Serial, Settings, Simulation};

/// The reference design at N = 5.
fn design() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .unwrap()
    .with_nodes(5)
}

/// A kite of `design` launched from `anchor`.
fn add(sim: &mut Simulation, design: &KiteDesign, anchor: Vector3) -> KiteId {
    let pose = KitePose::launch(design, anchor, Vector3::x());
    sim.add_kite(&design.build(&pose, anchor).unwrap())
}

/// `count` reference kites at N = 5 in rows of 20, 20 m apart, with no air:
/// they fall onto the ground together and crash in the same advances.
fn falling_kites(count: usize) -> (Simulation, Vec<KiteId>) {
    let design = design();
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        air_density: 0.0,
        ..Settings::default()
    });
    let kites = (0..count)
        .map(|k| {
            let anchor = Vector3::new(20.0 * (k / 20) as f64, 0.0, 20.0 * (k % 20) as f64);
            add(&mut sim, &design, anchor)
        })
        .collect();
    (sim, kites)
}

/// Every kite's sample after 4 s, in the kites' order, and every crash.
fn fly(sim: &mut Simulation, kites: &[KiteId], pool: &dyn Parallel) -> (Vec<String>, Vec<KiteId>) {
    let mut crashes = Vec::new();
    for _ in 0..4 * 64 {
        let events = sim.advance_in(1, pool);
        crashes.extend(events.crashes.iter().map(|c| c.kite));
    }
    let samples = kites
        .iter()
        .map(|&k| format!("{:?}", sim.kite(k).and_then(|k| k.sample())))
        .collect();
    (samples, crashes)
}

#[test]
fn kites_measured_on_two_threads_give_one_threads_samples_and_crashes_in_order() {
    let pool = ScopedThreads(2);
    let (mut parallel, kites_p) = falling_kites(300);
    let (mut shared, kites_s) = falling_kites(300);
    // Slots reused out of order: the kites' order is no longer the slots'.
    for (sim, kites) in [(&mut parallel, &kites_p), (&mut shared, &kites_s)] {
        for &k in &kites[..40] {
            sim.remove_kite(k).unwrap();
        }
    }
    let (mut parallel_kites, mut shared_kites) = (kites_p[40..].to_vec(), kites_s[40..].to_vec());
    for (sim, kites) in [
        (&mut parallel, &mut parallel_kites),
        (&mut shared, &mut shared_kites),
    ] {
        let design = design();
        for k in 0..40 {
            let anchor = Vector3::new(-40.0 - 20.0 * k as f64, 0.0, -40.0);
            kites.push(add(sim, &design, anchor));
        }
    }
    let (samples_p, crashes_p) = fly(&mut parallel, &parallel_kites, &pool);
    let (samples_s, crashes_s) = fly(&mut shared, &shared_kites, &Serial);
    assert_eq!(samples_p, samples_s);
    assert!(crashes_s.len() >= 200, "{} crashes", crashes_s.len());
    assert_eq!(crashes_p, crashes_s);
    // (The test shows something only if the kites' order is not their
    // slots': the kites added last took the first slots.)
    assert_ne!(
        crashes_s.iter().map(|k| k.index()).collect::<Vec<_>>(),
        {
            let mut by_slot: Vec<u32> = crashes_s.iter().map(|k| k.index()).collect();
            by_slot.sort_unstable();
            by_slot
        },
        "the slots' order and the kites' order agree: the test shows nothing"
    );
}
