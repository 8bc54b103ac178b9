//! Ground impacts at a long step: a kite dropped with no air at all falls
//! onto the ground at 20 m/s in 15.6 ms steps, lands and lies still, its
//! rods unbroken (a node put back on the surface alone, above its sunken
//! neighbours, used to kink its rod and blow the kite apart).

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Settings, Simulation};

#[test]
fn a_kite_dropped_without_air_lands_at_a_long_step_and_lies_still() {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .unwrap();
    let anchor = Vector3::zeros();
    let pose = KitePose::launch(&design, anchor, Vector3::x());
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        air_density: 0.0,
        ..Settings::default()
    });
    sim.add_kite(&design.build(&pose, anchor).unwrap());
    let top = |sim: &Simulation| {
        sim.particles()
            .map(|(_, p)| p.position.y)
            .fold(f64::MIN, f64::max)
    };
    let start = top(&sim);
    let mut fastest: f64 = 0.0;
    for second in 1..=10 {
        let events = sim.advance(64);
        assert!(events.errors.is_empty(), "{second} s: {:?}", events.errors);
        for (id, p) in sim.particles() {
            assert!(
                p.position
                    .iter()
                    .chain(p.velocity.iter())
                    .all(|c| c.is_finite())
                    && !p.frozen,
                "{second} s: {id:?} {p:?}"
            );
            fastest = fastest.max(p.velocity.norm());
        }
        // Nothing climbs above where it was dropped from: the impacts
        // take energy out, none in.
        assert!(
            top(&sim) < start + 0.5,
            "{second} s: up to {} m from {start} m",
            top(&sim)
        );
    }
    // It fell some 25 m with nothing to slow it: about 22 m/s at the
    // ground, and never much more.
    assert!(fastest < 30.0, "{fastest} m/s");
    let speed = sim
        .particles()
        .map(|(_, p)| p.velocity.norm())
        .fold(0.0, f64::max);
    assert!(
        top(&sim) < 3.0 && speed < 1.0,
        "{} m up, {speed} m/s after 10 s",
        top(&sim)
    );
}
