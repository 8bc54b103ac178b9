//! Contact between a rod node (a sphere) and a segment of another rod (a
//! capsule: the segment between two nodes, with the nodes' radius).
//!
//! The report modelled rod nodes as rigid spheres. Node against node of
//! another rod is the case where the closest point of the segment is one of
//! its ends. A contact is resolved like the ground: the overlap is removed,
//! shared by inverse mass, the approach velocity is reversed times the
//! restitution (not below `rest_speed`), and Coulomb friction removes relative
//! tangential velocity up to `mu` times the normal velocity change. The
//! segment's point moves its two nodes by the interpolation weights, so
//! linear momentum is conserved exactly.

use crate::Vector3;
use crate::contact::ground::GroundMaterial;

/// A sphere touching a capsule segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentContact {
    /// Where along the segment the closest point is, in `[0, 1]`.
    pub t: f64,
    /// Unit normal from the segment toward the sphere.
    pub normal: Vector3,
    /// Overlap, m.
    pub depth: f64,
}

/// Whether a sphere at `p` of radius `rp` overlaps the capsule `a`-`b` of
/// radius `rs`, and how.
pub fn sphere_segment(
    p: &Vector3,
    rp: f64,
    a: &Vector3,
    b: &Vector3,
    rs: f64,
) -> Option<SegmentContact> {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = a + ab * t;
    let d = p - c;
    let dist = d.norm();
    let reach = rp + rs;
    // A NaN (a segment gone non-finite) is no contact.
    if dist.is_nan() || dist >= reach || dist < 1e-12 {
        return None;
    }
    Some(SegmentContact {
        t,
        normal: d / dist,
        depth: reach - dist,
    })
}

/// The state of the three particles in a sphere-segment contact: the sphere
/// `p` and the segment's ends `a`, `b`. Inverse masses may be 0 (pinned).
pub struct ContactBodies<'a> {
    /// Positions of the sphere and the two segment ends.
    pub x: [&'a mut Vector3; 3],
    /// Their velocities.
    pub v: [&'a mut Vector3; 3],
    /// Their inverse masses.
    pub inv_mass: [f64; 3],
}

/// Resolves `contact` on `bodies`; returns the normal impulse per unit
/// (N s), 0 if they were already separating.
pub fn resolve_segment_contact(
    bodies: ContactBodies<'_>,
    contact: &SegmentContact,
    material: &GroundMaterial,
) -> f64 {
    let ContactBodies { x, v, inv_mass } = bodies;
    let [xp, xa, xb] = x;
    let [vp, va, vb] = v;
    let (t, n) = (contact.t, contact.normal);
    let (wa, wb) = (1.0 - t, t);
    let w_seg = wa * wa * inv_mass[1] + wb * wb * inv_mass[2];
    let w = inv_mass[0] + w_seg;
    if w <= 0.0 {
        return 0.0;
    }
    // Remove the overlap: the sphere and the segment point move apart in
    // proportion to their inverse masses.
    let push = contact.depth / w;
    *xp += n * (push * inv_mass[0]);
    *xa -= n * (push * wa * inv_mass[1]);
    *xb -= n * (push * wb * inv_mass[2]);
    // Velocity of the segment point and the relative velocity.
    let vc = *va * wa + *vb * wb;
    let rel = *vp - vc;
    let approach = -rel.dot(&n);
    if approach <= 0.0 {
        return 0.0;
    }
    let e = if approach > material.rest_speed {
        material.restitution
    } else {
        0.0
    };
    let jn = (1.0 + e) * approach / w;
    let tangential = rel + n * approach;
    let speed = tangential.norm();
    let jt = if speed > 0.0 {
        (material.friction * jn).min(speed / w)
    } else {
        0.0
    };
    let impulse = n * jn - tangential.try_normalize(1e-15).unwrap_or_default() * jt;
    *vp += impulse * inv_mass[0];
    *va -= impulse * (wa * inv_mass[1]);
    *vb -= impulse * (wb * inv_mass[2]);
    jn
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_gone_non_finite_or_huge_touches_nothing() {
        let p = Vector3::new(0.5, 0.15, 0.0);
        let nan = Vector3::repeat(f64::NAN);
        assert!(sphere_segment(&p, 0.1, &Vector3::zeros(), &nan, 0.1).is_none());
        // Ends so far apart that the projection overflows to NaN.
        let huge = Vector3::new(1e300, 1e300, 0.0);
        assert!(sphere_segment(&p, 0.1, &(-huge), &huge, 0.1).is_none());
    }

    #[test]
    fn finds_the_closest_point_and_overlap() {
        let (a, b) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0));
        let c = sphere_segment(&Vector3::new(0.5, 0.15, 0.0), 0.1, &a, &b, 0.1).unwrap();
        assert!((c.t - 0.25).abs() < 1e-12);
        assert!((c.normal - Vector3::y()).norm() < 1e-12);
        assert!((c.depth - 0.05).abs() < 1e-12);
        // Beyond an end: node against node.
        let c = sphere_segment(&Vector3::new(2.1, 0.1, 0.0), 0.1, &a, &b, 0.1).unwrap();
        assert_eq!(c.t, 1.0);
        assert!((c.depth - (0.2 - 0.02f64.sqrt())).abs() < 1e-12);
        assert!(sphere_segment(&Vector3::new(1.0, 0.21, 0.0), 0.1, &a, &b, 0.1).is_none());
    }

    #[test]
    fn an_impact_conserves_momentum_and_bounces_by_the_restitution() {
        let material = GroundMaterial {
            restitution: 0.5,
            friction: 0.0,
            rest_speed: 0.0,
        };
        let (mut xp, mut xa, mut xb) = (
            Vector3::new(0.5, 0.15, 0.0),
            Vector3::zeros(),
            Vector3::new(2.0, 0.0, 0.0),
        );
        let (mut vp, mut va, mut vb) = (
            Vector3::new(0.3, -2.0, 0.0),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        let m = [1.0, 2.0, 3.0];
        let momentum = |vp: &Vector3, va: &Vector3, vb: &Vector3| vp * m[0] + va * m[1] + vb * m[2];
        let before = momentum(&vp, &va, &vb);
        let c = sphere_segment(&xp, 0.1, &xa, &xb, 0.1).unwrap();
        let approach = -(vp - (va * 0.75 + vb * 0.25)).dot(&c.normal);
        let j = resolve_segment_contact(
            ContactBodies {
                x: [&mut xp, &mut xa, &mut xb],
                v: [&mut vp, &mut va, &mut vb],
                inv_mass: m.map(|m| 1.0 / m),
            },
            &c,
            &material,
        );
        assert!(j > 0.0);
        assert!((momentum(&vp, &va, &vb) - before).norm() < 1e-12);
        let separation = (vp - (va * 0.75 + vb * 0.25)).dot(&c.normal);
        assert!((separation - 0.5 * approach).abs() < 1e-12);
        // No overlap left (to first order: the segment tilts as its ends move).
        let after = sphere_segment(&xp, 0.1, &xa, &xb, 0.1);
        assert!(after.is_none_or(|c| c.depth < 1e-3 * 0.05), "{after:?}");
        // Tangential velocity untouched without friction.
        assert!((vp.x - 0.3).abs() < 1e-12);
    }

    #[test]
    fn friction_stops_sliding_but_never_reverses_it() {
        let material = GroundMaterial {
            restitution: 0.0,
            friction: 10.0,
            rest_speed: 0.0,
        };
        let (mut xp, mut xa, mut xb) = (
            Vector3::new(1.0, 0.19, 0.0),
            Vector3::zeros(),
            Vector3::new(2.0, 0.0, 0.0),
        );
        let (mut vp, mut va, mut vb) = (
            Vector3::new(0.5, -1.0, 0.0),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        let c = sphere_segment(&xp, 0.1, &xa, &xb, 0.1).unwrap();
        resolve_segment_contact(
            ContactBodies {
                x: [&mut xp, &mut xa, &mut xb],
                v: [&mut vp, &mut va, &mut vb],
                inv_mass: [1.0, 0.0, 0.0],
            },
            &c,
            &material,
        );
        assert!(vp.norm() < 1e-12, "{vp:?}");
        assert_eq!(xa, Vector3::zeros());
    }
}
