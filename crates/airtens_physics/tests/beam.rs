//! Rods given as tubes of a material, against beam theory: a rod simply
//! supported at its ends deflects `P L^3 / (48 E I)` under a small central
//! load (within 1% at N = 21, closer as N grows), and a rod compressed by a
//! string between its ends buckles at the Euler load `pi^2 E I / L^2`.

use airtens_physics::Vector3;
use airtens_physics::analysis::trim::TrimOptions;
use airtens_physics::sim::{Settings, Simulation};
use airtens_physics::structure::blueprint::{CableEntry, PointRef, RestLength, StructureBuilder};
use airtens_physics::structure::material::{Material, Tube};
use airtens_physics::structure::motor::MotorLimits;
use airtens_physics::structure::rod::{RodPlacement, RodSpec};

/// 1 m of 10 mm carbon tube with a 1 mm wall: E I = 34.8 N m^2.
const LENGTH: f64 = 1.0;

fn tube() -> Tube {
    Tube {
        material: Material::CarbonFibre,
        outer_diameter: 0.010,
        wall: 0.001,
    }
}

fn spec(nodes: usize) -> RodSpec {
    let p = tube().rod_parameters(LENGTH);
    RodSpec::new(nodes, p.mass, LENGTH, p.stiffness, 1.0, p.bending)
}

fn still_air(dt: f64) -> Simulation {
    Simulation::new(Settings {
        dt,
        ground: false,
        gravity: Vector3::zeros(),
        air_density: 0.0,
        ..Default::default()
    })
}

/// The centre's deflection of a rod of `nodes` nodes on two pins under
/// `load` N at its middle node, solved for the static balance.
fn simply_supported_deflection(nodes: usize, load: f64) -> f64 {
    let mut sim = still_air(1e-4);
    let straight = RodPlacement {
        centre: Vector3::zeros(),
        axis: Vector3::x(),
        bow: Vector3::y(),
        chord: None,
    };
    let beam = StructureBuilder::new("beam")
        .rod("beam", spec(nodes), straight)
        .build()
        .expect("a straight rod");
    let ids = sim.add_blueprint(&beam);
    let nodes = &ids.rod_nodes[0];
    for end in [nodes[0], nodes[nodes.len() - 1]] {
        sim.particle_mut(end).unwrap().frozen = true;
    }
    let middle = nodes[nodes.len() / 2];
    sim.particle_mut(middle).unwrap().external_force = Vector3::new(0.0, -load, 0.0);
    sim.trim(&TrimOptions {
        tolerance: 1e-8,
        ..Default::default()
    })
    .expect("the beam comes to rest");
    -sim.particle(middle).unwrap().position.y
}

#[test]
fn a_simply_supported_tube_deflects_as_beam_theory_says() {
    let ei = tube().flexural_rigidity();
    // Small: a deflection of L / 10 000, so the rod's stretch does not stiffen it.
    let load = 1e-4 * 48.0 * ei / LENGTH.powi(3);
    let beam_theory = load * LENGTH.powi(3) / (48.0 * ei);
    let error = |nodes: usize| simply_supported_deflection(nodes, load) / beam_theory - 1.0;
    let errors: Vec<(usize, f64)> = [11, 21, 41].iter().map(|&n| (n, error(n))).collect();
    let at = |n: usize| errors.iter().find(|(m, _)| *m == n).unwrap().1;
    assert!(at(21).abs() < 0.01, "N = 21: {errors:?}");
    assert!(
        at(41).abs() < at(21).abs() && at(21).abs() < at(11).abs(),
        "converges as N grows: {errors:?}"
    );
}

#[test]
fn a_tube_bowed_by_a_string_buckles_at_the_euler_load() {
    let nodes = 21;
    let euler = tube().euler_load(LENGTH);
    let mut sim = still_air(1e-4);
    // Built all but straight (a bow of 2 mm), so the buckle has a side.
    let nearly_straight = RodPlacement {
        centre: Vector3::zeros(),
        axis: Vector3::x(),
        bow: Vector3::y(),
        chord: Some(LENGTH * (1.0 - 1e-5)),
    };
    let string_stiffness = 2e4;
    let shortening = 0.1;
    let rod = StructureBuilder::new("bow")
        .rod("spar", spec(nodes), nearly_straight)
        .cable(CableEntry {
            name: "string".into(),
            a: PointRef::on_rod("spar", 0.0),
            b: PointRef::on_rod("spar", 1.0),
            rest: RestLength::OfBuiltLength(1.0),
            stiffness: string_stiffness,
            damping: 5.0,
            // Shortened slowly: 5 cm/s, so the load grows at 1 kN/s at most.
            actuator: Some(MotorLimits {
                max_speed: 0.05,
                min_length: LENGTH - shortening,
                max_length: LENGTH,
            }),
        })
        .build()
        .expect("a rod with a string");
    let ids = sim.add_blueprint(&rod);
    let string = ids.cables[0];
    sim.cable_mut(string)
        .unwrap()
        .motor
        .as_mut()
        .unwrap()
        .target_length = LENGTH - shortening;
    let spar = ids.rod_nodes[0].clone();
    let bow = |sim: &Simulation| {
        let at = |i: usize| sim.particle(spar[i]).unwrap().position;
        let (a, b, m) = (at(0), at(nodes - 1), at(nodes / 2));
        let chord = (b - a).normalize();
        let off = (m - a) - chord * (m - a).dot(&chord);
        off.norm() / (b - a).norm()
    };
    // Below the load the rod stays straight; past it, it bows while the
    // string's tension stays at the Euler load.
    let (mut straight_at, mut bowed) = (0.0f64, Vec::new());
    for _ in 0..2500 {
        sim.advance(10);
        let tension = sim.cable(string).unwrap().tension;
        let bow = bow(&sim);
        if bow < 0.004 {
            straight_at = straight_at.max(tension);
        } else if bow > 0.01 && bow < 0.05 {
            bowed.push(tension);
        }
    }
    assert!(
        bowed.len() > 10,
        "bowed samples: {} (straight up to {straight_at:.1} N)",
        bowed.len()
    );
    bowed.sort_by(f64::total_cmp);
    let buckling = bowed[bowed.len() / 2];
    assert!(
        (buckling / euler - 1.0).abs() < 0.05,
        "buckled under {buckling:.1} N against the Euler load {euler:.1} N"
    );
    assert!(
        straight_at > 0.8 * euler,
        "stayed straight only up to {straight_at:.1} N (Euler {euler:.1} N)"
    );
}
