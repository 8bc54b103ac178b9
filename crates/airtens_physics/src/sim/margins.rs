//! How close a kite's members are to failing: each rod's compression
//! against its buckling load and its largest bending moment against the
//! moment that breaks it, each cable's tension against its breaking
//! strength. A margin is `1 - load / limit`: 1 unloaded, 0 at the limit,
//! negative beyond it. Members without a stated limit have no margin.

use crate::Vector3;
use crate::structure::rod::RodSpec;

/// What a rod can take (a rod given as a tube has them from its section).
#[derive(Clone, Debug, PartialEq)]
pub struct RodLimits {
    /// The rod's name.
    pub name: String,
    /// The Euler load of the whole rod pinned at its ends, N; `None` for a
    /// rod built bowed, which its bowstring holds past that load on purpose
    /// (in its elastica), so that only its bending counts.
    pub buckling_load: Option<f64>,
    /// The bending moment that breaks it, N m.
    pub strength_moment: f64,
}

/// The limits of a kite's members, in the order of its rods and cables
/// (`None` where a member states none).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MemberLimits {
    /// Each rod's, in the kite's rod order.
    pub rods: Vec<Option<RodLimits>>,
    /// Each cable's breaking strength, N, in the kite's cable order.
    pub cables: Vec<Option<f64>>,
}

impl MemberLimits {
    /// Whether any member states a limit.
    pub fn any(&self) -> bool {
        self.rods.iter().any(Option::is_some) || self.cables.iter().any(Option::is_some)
    }
}

/// Which limit a margin is against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarginKind {
    /// A rod's axial compression against its buckling load.
    Buckling,
    /// A rod's largest bending moment against its strength.
    Bending,
    /// A cable's tension against its breaking strength.
    Breaking,
}

/// One member's load against its limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Margin {
    /// The member's name.
    pub member: String,
    /// Which limit.
    pub kind: MarginKind,
    /// The load, N or N m.
    pub load: f64,
    /// The limit, N or N m.
    pub limit: f64,
}

impl Margin {
    /// `1 - load / limit`.
    pub fn margin(&self) -> f64 {
        1.0 - self.load / self.limit
    }
}

/// The smallest margin of `margins` (`None` if there is none). A margin
/// that is not a number (a load gone non-finite) counts as the smallest: a
/// member whose load is unknown is the one to look at.
pub fn smallest(margins: &[Margin]) -> Option<&Margin> {
    let key = |m: &Margin| {
        let v = m.margin();
        if v.is_nan() { f64::NEG_INFINITY } else { v }
    };
    margins.iter().min_by(|a, b| key(a).total_cmp(&key(b)))
}

/// A rod's largest segment compression (N, 0 if none is compressed) and
/// largest bending moment (N m, the torsion spring's `k theta` at an
/// interior node) with its nodes at `x`.
pub fn rod_loads(spec: &RodSpec, x: &[Vector3]) -> (f64, f64) {
    let c = spec.constants();
    let compression = x
        .windows(2)
        .map(|w| c.segment_stiffness * (c.segment_length - (w[1] - w[0]).norm()))
        .fold(0.0, f64::max);
    let moment = x
        .windows(3)
        .map(|w| {
            let (a, b) = (w[1] - w[0], w[2] - w[1]);
            let cos = a.dot(&b) / (a.norm() * b.norm());
            c.torsion_stiffness * cos.clamp(-1.0, 1.0).acos()
        })
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max);
    (compression, moment)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bent_and_squeezed_rod_by_hand() {
        // Three nodes, 1 m apart at rest: C = 1000 N/m over L = 2 m, so each
        // segment is 2000 N/m; K = 10 N m/rad, so k = K (N - 1) = 20.
        let spec = RodSpec::new(3, 1.0, 2.0, 1000.0, 0.0, 10.0);
        // Squeezed to 0.9 m segments, bent by 0.2 rad at the middle.
        let angle: f64 = 0.2;
        let x = [
            Vector3::zeros(),
            Vector3::new(0.9, 0.0, 0.0),
            Vector3::new(0.9 + 0.9 * angle.cos(), 0.9 * angle.sin(), 0.0),
        ];
        let (compression, moment) = rod_loads(&spec, &x);
        assert!((compression - 200.0).abs() < 1e-9, "{compression}");
        assert!((moment - 20.0 * angle).abs() < 1e-9, "{moment}");
        // Stretched, nothing is compressed.
        let x = [Vector3::zeros(), Vector3::x() * 1.1, Vector3::x() * 2.2];
        assert_eq!(rod_loads(&spec, &x), (0.0, 0.0));
    }

    #[test]
    fn the_smallest_margin_is_the_member_nearest_its_limit() {
        let m = |member: &str, load, limit| Margin {
            member: member.into(),
            kind: MarginKind::Breaking,
            load,
            limit,
        };
        let margins = [m("a", 50.0, 100.0), m("b", 90.0, 100.0), m("c", 10.0, 20.0)];
        let s = smallest(&margins).unwrap();
        assert_eq!(s.member, "b");
        assert!((s.margin() - 0.1).abs() < 1e-12);
        assert!(smallest(&[]).is_none());
        assert!(m("over", 120.0, 100.0).margin() < 0.0);
        // A load gone non-finite is the one to look at.
        let with_nan = [
            m("a", 50.0, 100.0),
            m("d", f64::NAN, 100.0),
            m("b", 90.0, 100.0),
        ];
        assert_eq!(smallest(&with_nan).unwrap().member, "d");
    }
}
