//! A rod's own forces on its nodes, the same for both integrators: the
//! segments' spring-dampers with the end-to-end damper, and the bending
//! triples by the rod's law.

use crate::Vector3;
use crate::forces::bending::{BendingLaw, curvature_bending, report_torsion};
use crate::forces::spring::{SpringParams, damper_force, spring_force};
use crate::structure::rod::RodConstants;

/// Adds the segment springs (and the end damper) of a rod with nodes `x`,
/// velocities `v` to `f`, node 0 first.
pub fn add_segment_forces(k: &RodConstants, x: &[Vector3], v: &[Vector3], f: &mut [Vector3]) {
    let params = SpringParams {
        rest_length: k.segment_length,
        stiffness: k.segment_stiffness,
        damping: k.segment_damping,
    };
    for i in 0..x.len().saturating_sub(1) {
        let s = spring_force(&x[i], &x[i + 1], &v[i], &v[i + 1], &params);
        f[i] += s.on_a;
        f[i + 1] -= s.on_a;
    }
    if k.end_damping > 0.0 && x.len() > 1 {
        let j = x.len() - 1;
        let s = damper_force(&x[0], &x[j], &v[0], &v[j], k.end_damping);
        f[0] += s.on_a;
        f[j] -= s.on_a;
    }
}

/// Adds the bending forces of every inner node's triple to `f`.
pub fn add_bending_forces(k: &RodConstants, x: &[Vector3], v: &[Vector3], f: &mut [Vector3]) {
    for p in 1..x.len().saturating_sub(1) {
        let b = match k.law {
            BendingLaw::ReportTorsion => {
                report_torsion(&x[p - 1], &x[p], &x[p + 1], k.torsion_stiffness)
            }
            BendingLaw::Curvature { .. } => curvature_bending(
                [&x[p - 1], &x[p], &x[p + 1]],
                [&v[p - 1], &v[p], &v[p + 1]],
                k.torsion_stiffness,
                k.torsion_damping,
                k.segment_length,
            ),
        };
        f[p - 1] += b[0];
        f[p] += b[1];
        f[p + 1] += b[2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::rod::RodSpec;

    #[test]
    fn internal_forces_cancel_and_vanish_at_rest() {
        let spec = RodSpec {
            end_damping: 3.0,
            ..RodSpec::new(6, 0.35, 2.0, 20_000.0, 2.0, 60.0)
        };
        let k = spec.constants();
        let rest: Vec<Vector3> = (0..6)
            .map(|i| Vector3::new(i as f64 * k.segment_length, 0.0, 0.0))
            .collect();
        let still = vec![Vector3::zeros(); 6];
        let mut f = vec![Vector3::zeros(); 6];
        add_segment_forces(&k, &rest, &still, &mut f);
        add_bending_forces(&k, &rest, &still, &mut f);
        assert!(f.iter().all(|f| f.norm() < 1e-9), "straight at rest: {f:?}");
        // Bent, stretched and moving: no net force (Newton's third law).
        let x: Vec<Vector3> = rest
            .iter()
            .enumerate()
            .map(|(i, p)| p * 1.01 + Vector3::new(0.0, 0.02 * (i as f64).sin(), 0.0))
            .collect();
        let v: Vec<Vector3> = (0..6)
            .map(|i| Vector3::new(0.0, i as f64 * 0.1, -0.3))
            .collect();
        f.fill(Vector3::zeros());
        add_segment_forces(&k, &x, &v, &mut f);
        add_bending_forces(&k, &x, &v, &mut f);
        let net: Vector3 = f.iter().sum();
        assert!(net.norm() < 1e-9 * f.iter().map(|f| f.norm()).sum::<f64>());
        assert!(f.iter().any(|f| f.norm() > 1.0));
    }
}
