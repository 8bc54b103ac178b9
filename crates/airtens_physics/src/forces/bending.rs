//! Bending of a rod at one of its inner nodes: a triple of neighbouring
//! nodes `(A, P, B)` with `P` in the middle.
//!
//! Two laws are offered:
//! - [`report_torsion`]: the report's torsion spring (Appendix A.0.1, restated in
//!   NOTES.md). The moment `-k phi` acts about the normal of the plane of the
//!   triple, `phi = theta - pi`, and there is no damping. It has no force (and no
//!   defined direction) when the triple is collinear.
//! - [`curvature_bending`]: a discrete-curvature law with damping. Its energy is
//!   `k / (2 l^2) |A - 2P + B|^2` with `l` the rest segment length, and its
//!   damping force is `g / l^2` times the rate of `A - 2P + B`. For small bends it
//!   gives the same restoring force as the report's law (the sagitta of a triple
//!   bent by a small angle `psi` is `l psi / 2`), it is linear in the positions and
//!   velocities, it is smooth at the straight rest shape, and momentum is
//!   conserved exactly. Under a rigid rotation of a bent triple the damping acts
//!   on a term of order `|A - 2P + B| * omega`, which is small for a kite's rods.
//!
//! Both return the three forces `[F_A, F_P, F_B]`, which always sum to zero.

use crate::Vector3;

/// How the bending stiffness of one triple is derived from the rod's `K`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum TorsionScaling {
    /// `k = K (N - 1)`: the rod's bending stiffness `EI = k l = K L` is the same
    /// at every N (the default; NOTES.md shows why this matters).
    #[default]
    Uniform,
    /// `k = K (N - 2)`: the report's rule. `EI = K L (N - 2) / (N - 1)` has a
    /// first-order error in N.
    Report,
}

impl TorsionScaling {
    /// The stiffness of one torsion spring of a rod of `nodes` nodes.
    pub fn per_triple(self, rod_k: f64, nodes: usize) -> f64 {
        match self {
            TorsionScaling::Uniform => rod_k * (nodes as f64 - 1.0),
            TorsionScaling::Report => rod_k * (nodes as f64 - 2.0),
        }
    }
}

/// Which bending law a rod uses.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BendingLaw {
    /// The report's undamped torsion spring ([`report_torsion`]).
    ReportTorsion,
    /// The damped discrete-curvature law ([`curvature_bending`]). `damping` is the
    /// rod's bending damping `G` in newton metre seconds per radian; one triple gets
    /// `g = G (N - 1)`, scaled like the stiffness.
    Curvature {
        /// Rod bending damping `G`, N m s / rad.
        damping: f64,
    },
}

impl Default for BendingLaw {
    fn default() -> Self {
        BendingLaw::Curvature { damping: 0.0 }
    }
}

/// The report's torsion spring for the triple `(A, P, B)` with stiffness `k`
/// (N m / rad). Returns `[F_A, F_P, F_B]`.
///
/// `theta = acos(rAP . rBP)`, `phi = theta - pi`, `M_A = -k phi normalize(rBP x rAP)`,
/// `M_B = -M_A`, `F_A = M_A x rAP_hat / |rAP|`, `F_B = M_B x rBP_hat / |rBP|`,
/// `F_P = -(F_A + F_B)`. No force when the cross product vanishes (collinear or
/// folded back) or an arm has zero length.
pub fn report_torsion(a: &Vector3, p: &Vector3, b: &Vector3, k: f64) -> [Vector3; 3] {
    let zero = [Vector3::zeros(); 3];
    let r_ap = a - p;
    let r_bp = b - p;
    let (l_a, l_b) = (r_ap.norm(), r_bp.norm());
    if l_a <= f64::MIN_POSITIVE || l_b <= f64::MIN_POSITIVE {
        return zero;
    }
    let (u_a, u_b) = (r_ap / l_a, r_bp / l_b);
    let cross = u_b.cross(&u_a);
    let sin = cross.norm();
    // Below this the plane of the triple is lost in rounding: treat as collinear.
    if sin <= 1e-12 {
        return zero;
    }
    // atan2 keeps full precision near the straight angle, where acos does not.
    let theta = sin.atan2(u_a.dot(&u_b));
    let phi = theta - std::f64::consts::PI;
    let m_a = (cross / sin) * (-k * phi);
    let f_a = m_a.cross(&u_a) / l_a;
    let f_b = (-m_a).cross(&u_b) / l_b;
    [f_a, -(f_a + f_b), f_b]
}

/// The damped discrete-curvature law for the triple `(A, P, B)` with positions
/// `x`, velocities `v`, torsion stiffness `k` (N m / rad), damping `g`
/// (N m s / rad) and rest segment length `rest` (m). Returns `[F_A, F_P, F_B]`.
pub fn curvature_bending(
    x: [&Vector3; 3],
    v: [&Vector3; 3],
    k: f64,
    g: f64,
    rest: f64,
) -> [Vector3; 3] {
    let inv_l2 = 1.0 / (rest * rest);
    let bend = x[0] - 2.0 * x[1] + x[2];
    let bend_rate = v[0] - 2.0 * v[1] + v[2];
    let f_end = -(bend * (k * inv_l2) + bend_rate * (g * inv_l2));
    [f_end, -2.0 * f_end, f_end]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sum(f: &[Vector3; 3]) -> Vector3 {
        f[0] + f[1] + f[2]
    }

    /// A triple whose middle node sits `sag` below the line through its ends.
    fn bent(sag: f64) -> (Vector3, Vector3, Vector3) {
        (
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, -sag, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
        )
    }

    #[test]
    fn report_torsion_pushes_a_bent_triple_straight() {
        let (a, p, b) = bent(0.1);
        let f = report_torsion(&a, &p, &b, 10.0);
        assert!(f[1].y > 0.0, "middle node pushed up: {:?}", f[1]);
        assert!(f[0].y < 0.0 && f[2].y < 0.0, "ends pushed down");
        assert!(sum(&f).norm() < 1e-12, "Newton's third law");
    }

    #[test]
    fn report_torsion_magnitude_by_hand() {
        // Arms of length sqrt(1 + 0.01); the turning angle is 2 atan(0.1).
        let (a, p, b) = bent(0.1);
        let k = 10.0;
        let f = report_torsion(&a, &p, &b, k);
        let phi = 2.0 * 0.1f64.atan();
        let arm = (1.0f64 + 0.01).sqrt();
        // |F_A| = k |phi| / |rAP|, perpendicular to rAP.
        assert!((f[0].norm() - k * phi / arm).abs() < 1e-12);
        assert!(f[0].dot(&(a - p)).abs() < 1e-12);
        // Moment of F_A about P equals k phi.
        assert!(((a - p).cross(&f[0]).norm() - k * phi).abs() < 1e-12);
    }

    #[test]
    fn report_torsion_zero_at_rest_and_finite_when_degenerate() {
        let z = Vector3::zeros();
        let straight = report_torsion(
            &Vector3::new(-1.0, 0.0, 0.0),
            &z,
            &Vector3::new(1.0, 0.0, 0.0),
            5.0,
        );
        assert!(straight.iter().all(|f| f.norm() == 0.0));
        // Folded back: A and B on the same side of P.
        let folded = report_torsion(
            &Vector3::new(1.0, 0.0, 0.0),
            &z,
            &Vector3::new(2.0, 0.0, 0.0),
            5.0,
        );
        assert!(folded.iter().all(|f| f.iter().all(|c| c.is_finite())));
        // Coincident nodes.
        let coincident = report_torsion(&z, &z, &Vector3::new(1.0, 0.0, 0.0), 5.0);
        assert!(coincident.iter().all(|f| f.norm() == 0.0));
        // Nearly straight: tiny but finite and restoring.
        let (a, p, b) = bent(1e-9);
        let f = report_torsion(&a, &p, &b, 5.0);
        assert!(f[1].y > 0.0 && f[1].y.is_finite());
    }

    #[test]
    fn curvature_law_matches_report_for_small_bends() {
        // Rest arm length 1: the report's law and the curvature law agree to
        // first order in the sag.
        let (a, p, b) = bent(1e-3);
        let k = 7.0;
        let r = report_torsion(&a, &p, &b, k);
        let z = Vector3::zeros();
        let c = curvature_bending([&a, &p, &b], [&z, &z, &z], k, 0.0, 1.0);
        for i in 0..3 {
            // Relative difference of the order of the sag.
            assert!(
                (r[i] - c[i]).norm() < 2e-3 * r[i].norm(),
                "{i}: {:?} vs {:?}",
                r[i],
                c[i]
            );
        }
    }

    #[test]
    fn curvature_law_conserves_momentum_and_damps() {
        let (a, p, b) = bent(0.2);
        let va = Vector3::new(0.0, 0.3, 0.1);
        let vp = Vector3::new(0.0, -0.5, 0.0);
        let vb = Vector3::new(0.2, 0.1, 0.0);
        let f = curvature_bending([&a, &p, &b], [&va, &vp, &vb], 3.0, 0.7, 1.0);
        assert!(sum(&f).norm() < 1e-12);
        // Damping alone dissipates: power is -g/l^2 |bend rate|^2 <= 0.
        let z = Vector3::zeros();
        let straight = [Vector3::new(-1.0, 0.0, 0.0), z, Vector3::new(1.0, 0.0, 0.0)];
        let fd = curvature_bending(
            [&straight[0], &straight[1], &straight[2]],
            [&va, &vp, &vb],
            0.0,
            0.7,
            1.0,
        );
        let power = fd[0].dot(&va) + fd[1].dot(&vp) + fd[2].dot(&vb);
        let rate = va - 2.0 * vp + vb;
        assert!((power + 0.7 * rate.norm_squared()).abs() < 1e-12);
        // At the straight rest shape and at rest: no force at all.
        let rest = curvature_bending(
            [&straight[0], &straight[1], &straight[2]],
            [&z, &z, &z],
            3.0,
            0.7,
            1.0,
        );
        assert!(rest.iter().all(|f| f.norm() == 0.0));
    }

    #[test]
    fn torsion_scaling_rules() {
        assert_eq!(TorsionScaling::Uniform.per_triple(2.0, 10), 18.0);
        assert_eq!(TorsionScaling::Report.per_triple(2.0, 10), 16.0);
    }
}
