//! A rod bowed by a cable settles to rest at every N, and its sag converges
//! as N grows with the default bending scaling.

mod common;

use airtens::physics::Vector3;
use airtens::physics::forces::bending::{BendingLaw, TorsionScaling};
use airtens::prelude::*;
use common::*;

/// A 2 m rod bowed by a soft bowstring, loaded just past buckling so that its
/// sag depends on its bending stiffness.
fn bowed_rod(n: usize, scaling: TorsionScaling) -> Blueprint {
    let mut spec = RodSpec::new(n, 0.2, 2.0, 2000.0, 0.1, 5.0);
    spec.torsion_scaling = scaling;
    spec.bending_law = BendingLaw::Curvature { damping: 1e-3 };
    spec.end_damping = 2.0;
    StructureBuilder::new("bow")
        .rod(
            "rod",
            spec,
            RodPlacement {
                centre: Vector3::new(0.0, 5.0, 0.0),
                axis: Vector3::x(),
                bow: Vector3::y(),
                chord: Some(1.8),
            },
        )
        .cable(CableEntry {
            name: "string".into(),
            a: PointRef::on_rod("rod", 0.0),
            b: PointRef::on_rod("rod", 1.0),
            rest: RestLength::Metres(1.5),
            stiffness: 200.0,
            damping: 1.0,
            actuator: None,
        })
        .build()
        .unwrap()
}

/// Settles the rod and returns (kinetic energy, sag of the middle from the chord).
fn settle(n: usize, scaling: TorsionScaling) -> (f64, f64) {
    let blueprint = bowed_rod(n, scaling);
    let mut app = headless_app(50.0, 1);
    {
        let mut s = app.world_mut().resource_mut::<PhysicsSettings>();
        s.set_gravity(bevy::math::DVec3::ZERO);
        s.ground = false;
    }
    spawn(&mut app, &blueprint);
    run(&mut app, 1);
    // Choose substeps from the stability estimate, with a margin of 2.
    let stable = app
        .world()
        .resource::<airtens::plugin::SimulationClock>()
        .stable_dt;
    let substeps = ((0.02 / (0.5 * stable)).ceil() as u32).max(1);
    app.world_mut().resource_mut::<PhysicsSettings>().step = StepMode::Substeps(substeps);
    run(&mut app, 50 * 6);
    let mut nodes: Vec<(usize, Particle)> = named_particles(&mut app)
        .into_iter()
        .filter_map(|(name, p)| {
            name.strip_prefix("rod[")
                .map(|i| (i.trim_end_matches(']').parse().unwrap(), p))
        })
        .collect();
    nodes.sort_by_key(|(i, _)| *i);
    let kinetic: f64 = nodes
        .iter()
        .map(|(_, p)| 0.5 * p.mass * p.velocity.length_squared())
        .sum();
    let (a, b) = (nodes[0].1.position, nodes[n - 1].1.position);
    // Sag at the middle of the arc (interpolated for even N).
    let mid = if n % 2 == 1 {
        nodes[n / 2].1.position
    } else {
        (nodes[n / 2 - 1].1.position + nodes[n / 2].1.position) / 2.0
    };
    let axis = (b - a).normalize();
    let offset = mid - a;
    let sag = (offset - axis * offset.dot(axis)).length();
    eprintln!(
        "N = {n} ({scaling:?}): {substeps} substeps per 20 ms, kinetic {kinetic:.1e} J, sag {sag:.5} m"
    );
    assert!(
        nodes
            .iter()
            .all(|(_, p)| p.position.is_finite() && !p.frozen),
        "N = {n} blew up"
    );
    (kinetic, sag)
}

#[test]
fn bowed_rod_settles_at_every_n_and_its_sag_converges() {
    let mut sags = vec![];
    for n in [5, 10, 20, 40] {
        let (kinetic, sag) = settle(n, TorsionScaling::Uniform);
        assert!(
            kinetic < 1e-6,
            "N = {n}: kinetic energy {kinetic} J after 6 s"
        );
        assert!(sag > 0.2, "N = {n}: the rod should be bowed, sag {sag}");
        sags.push(sag);
    }
    let d10_20 = (sags[1] - sags[2]).abs();
    let d20_40 = (sags[2] - sags[3]).abs();
    assert!(
        d20_40 < 0.5 * d10_20,
        "sag should converge with N: {sags:?}"
    );
    assert!(d20_40 / sags[3] < 0.01, "N = 20 and 40 within 1%: {sags:?}");
    // The report's k = K (N - 2) converges too, but from further away.
    let (_, report10) = settle(10, TorsionScaling::Report);
    assert!(
        (report10 - sags[3]).abs() > (sags[1] - sags[3]).abs(),
        "report scaling at N = 10: {report10} vs {sags:?}"
    );
}
