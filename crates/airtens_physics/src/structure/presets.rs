//! Ready-made structures.
//!
//! [`bench_kite`] is the fixed workload of `bench-kite.md`: two straight rods,
//! six cables, four foils and a tether, with the `spec` or `soft` constants.
//! It is a cost benchmark, not a flying design. Differences from the other
//! engines' version, all documented there as engine-specific: our foils use the
//! report's centre of pressure and rigid-body split (theirs split `F/3` onto each
//! anchor with a longest-edge aspect ratio), the wind comes from our seeded
//! generator, and the bench's ground at 50 m below the anchor is left out (turn
//! the plugin's ground off to match).

use crate::Vector3;
use crate::forces::bending::{BendingLaw, TorsionScaling};
use crate::forces::spring::SpringParams;
use crate::structure::blueprint::{
    Blueprint, CableEntry, FoilEntry, LineSpec, PointRef, RestLength, StructureBuilder, TetherEntry,
};
use crate::structure::motor::MotorLimits;
use crate::structure::rod::{RodPlacement, RodSpec};

/// The two constant sets of the bench kite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchVariant {
    /// The brief's constants: M = 0.5 kg, C = 2000 N/m, D = 5 N s/m, K = 50 N m/rad per rod.
    Spec,
    /// The timing variant, explicitly stable at 1 ms: M = 5, C = 1000, D = 0.25, K = 5.
    Soft,
}

/// The bench kite with `n` nodes per rod, in the project's Y-up frame (the
/// bench's Z-up point `(x, y, z)` is `(x, z, -y)` here).
pub fn bench_kite(n: usize, variant: BenchVariant) -> Blueprint {
    let (mass, c, d, k) = match variant {
        BenchVariant::Spec => (0.5, 2000.0, 5.0, 50.0),
        BenchVariant::Soft => (5.0, 1000.0, 0.25, 5.0),
    };
    let rod = |length: f64| {
        let mut spec = RodSpec::new(n, mass, length, c, d, k);
        spec.torsion_scaling = TorsionScaling::Report;
        spec.bending_law = BendingLaw::ReportTorsion;
        spec
    };
    let y_up = |v: Vector3| Vector3::new(v.x, v.z, -v.y);
    let (s, co) = (25f64.to_radians().sin(), 25f64.to_radians().cos());
    let e_s = Vector3::new(-co, 0.0, s);
    let e_p = Vector3::new(0.0, 1.0, 0.0);
    let e_n = e_s.cross(&e_p);
    let centre = Vector3::new(20.0, 0.0, 20.0);
    let (ls, lp) = (5.8, 5.0);
    let spine = RodPlacement {
        centre: y_up(centre - e_s * (ls / 6.0)),
        axis: y_up(-e_s),
        bow: y_up(e_n),
        chord: None,
    };
    let spar = RodPlacement {
        centre: y_up(centre - e_n * 0.1),
        axis: y_up(-e_p),
        bow: y_up(e_n),
        chord: None,
    };
    let cross = ((n as f64 - 1.0) / 3.0).round() / (n as f64 - 1.0);
    let (nose, tail) = (
        PointRef::on_rod("spine", 0.0),
        PointRef::on_rod("spine", 1.0),
    );
    let (left, right) = (PointRef::on_rod("spar", 0.0), PointRef::on_rod("spar", 1.0));
    let cross_point = PointRef::on_rod("spine", cross);
    let cable = |name: &str, a: &PointRef, b: &PointRef| CableEntry {
        name: name.into(),
        a: a.clone(),
        b: b.clone(),
        rest: RestLength::OfBuiltLength(0.97),
        stiffness: 500.0,
        damping: 2.0,
        actuator: None,
    };
    let foil = |name: &str, a: &PointRef, b: &PointRef| FoilEntry {
        name: name.into(),
        corners: [a.clone(), b.clone(), cross_point.clone()],
        split_masses: None,
        mass: 0.0,
        model: Default::default(),
    };
    StructureBuilder::new("bench kite")
        .rod("spine", rod(ls), spine)
        .rod("spar", rod(lp), spar)
        .cable(cable("nose-left", &nose, &left))
        .cable(cable("left-tail", &left, &tail))
        .cable(cable("tail-right", &tail, &right))
        .cable(cable("right-nose", &right, &nose))
        .cable(cable("nose-tail", &nose, &tail))
        .cable(cable("left-right", &left, &right))
        .foil(foil("front-left", &nose, &left))
        .foil(foil("front-right", &nose, &right))
        .foil(foil("rear-left", &tail, &left))
        .foil(foil("rear-right", &tail, &right))
        .tether(TetherEntry {
            name: "tether".into(),
            anchor: Vector3::zeros(),
            end: cross_point.clone(),
            spring: SpringParams {
                rest_length: 30.0,
                stiffness: 1000.0,
                damping: 2.0,
            },
            reel: MotorLimits {
                max_speed: 0.0,
                min_length: 30.0,
                max_length: 30.0,
            },
            line: LineSpec::STRAIGHT,
        })
        .build()
        .expect("the bench kite is a valid structure")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_kite_matches_the_brief() {
        for n in [10, 20, 40] {
            let bp = bench_kite(n, BenchVariant::Spec);
            assert_eq!(bp.rods.len(), 2);
            assert_eq!(bp.cables.len(), 6);
            assert_eq!(bp.foils.len(), 4);
            let (_, spine) = &bp.rods[0];
            let (_, spar) = &bp.rods[1];
            // Spine node i at C + e_s (Ls/3 - i Ls/(N-1)), mapped to Y-up.
            let e_s = Vector3::new(-25f64.to_radians().cos(), 25f64.to_radians().sin(), 0.0);
            let c = Vector3::new(20.0, 20.0, 0.0);
            for (i, x) in spine.iter().enumerate() {
                let expected = c + e_s * (5.8 / 3.0 - i as f64 * 5.8 / (n as f64 - 1.0));
                assert!((x - expected).norm() < 1e-9, "spine {i}");
            }
            // Spar 0.1 m to the lee, left end first (the bench's +y is our -z).
            assert!((spar[0].z + 2.5).abs() < 1e-9);
            let cross = ((n - 1) as f64 / 3.0).round() as usize;
            assert_eq!(bp.position(&bp.tethers[0].end), spine[cross]);
            // Cables at 0.97 of their built length.
            let (_, ends, params) = &bp.cables[0];
            let built = (bp.position(&ends[0]) - bp.position(&ends[1])).norm();
            assert!((params.rest_length - 0.97 * built).abs() < 1e-12);
        }
    }
}
