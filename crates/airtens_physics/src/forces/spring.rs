//! Linear spring-dampers and tension-only cables (report eq. A1).
//!
//! `F = -c (x - l) - d xdot`, where `x` is the distance between the two ends,
//! `l` the rest length and `xdot` the relative velocity projected on the line
//! between them. A cable is the same law, but it never pushes: it is slack
//! when shorter than its rest length, and its damping can reduce its tension
//! to zero but never make it negative.

use crate::Vector3;

/// What a two-point force element does this instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkForce {
    /// Force on the first end, newtons. The second end gets the negative.
    pub on_a: Vector3,
    /// Tension along the element, newtons (negative means it pushes).
    pub tension: f64,
    /// Current length, metres.
    pub length: f64,
}

impl LinkForce {
    const NONE: LinkForce = LinkForce {
        on_a: Vector3::new(0.0, 0.0, 0.0),
        tension: 0.0,
        length: 0.0,
    };
}

/// Stiffness, damping and rest length of a spring or cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringParams {
    /// Rest length `l`, metres.
    pub rest_length: f64,
    /// Stiffness `c`, newtons per metre.
    pub stiffness: f64,
    /// Damping `d` along the line, newton seconds per metre.
    pub damping: f64,
}

/// Unit vector from `a` to `b`, the distance and the stretch rate, or `None`
/// when the two points coincide (the direction is then undefined).
fn axis(xa: &Vector3, xb: &Vector3, va: &Vector3, vb: &Vector3) -> Option<(Vector3, f64, f64)> {
    let d = xb - xa;
    let length = d.norm();
    if length <= f64::MIN_POSITIVE || !length.is_finite() {
        return None;
    }
    let u = d / length;
    Some((u, length, (vb - va).dot(&u)))
}

/// A linear spring-damper between `a` and `b`: pushes and pulls.
pub fn spring_force(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    p: &SpringParams,
) -> LinkForce {
    let Some((u, length, rate)) = axis(xa, xb, va, vb) else {
        return LinkForce::NONE;
    };
    let tension = p.stiffness * (length - p.rest_length) + p.damping * rate;
    LinkForce {
        on_a: u * tension,
        tension,
        length,
    }
}

/// A tension-only cable between `a` and `b`: slack below its rest length,
/// and its damping never turns the tension into a push.
pub fn cable_force(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    p: &SpringParams,
) -> LinkForce {
    let Some((u, length, rate)) = axis(xa, xb, va, vb) else {
        return LinkForce::NONE;
    };
    let stretch = length - p.rest_length;
    let tension = if stretch > 0.0 {
        (p.stiffness * stretch + p.damping * rate).max(0.0)
    } else {
        0.0
    };
    LinkForce {
        on_a: u * tension,
        tension,
        length,
    }
}

/// A pure damper (zero stiffness) between `a` and `b`: the report's
/// end-to-end rod damper.
pub fn damper_force(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    damping: f64,
) -> LinkForce {
    let Some((u, length, rate)) = axis(xa, xb, va, vb) else {
        return LinkForce::NONE;
    };
    let tension = damping * rate;
    LinkForce {
        on_a: u * tension,
        tension,
        length,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: SpringParams = SpringParams {
        rest_length: 1.0,
        stiffness: 100.0,
        damping: 2.0,
    };
    const Z: Vector3 = Vector3::new(0.0, 0.0, 0.0);

    #[test]
    fn stretched_spring_pulls_ends_together() {
        // Length 1.5 along x: tension 100 * 0.5 = 50 N.
        let f = spring_force(&Z, &Vector3::new(1.5, 0.0, 0.0), &Z, &Z, &P);
        assert!((f.tension - 50.0).abs() < 1e-12);
        assert!((f.on_a - Vector3::new(50.0, 0.0, 0.0)).norm() < 1e-12);
        assert_eq!(f.length, 1.5);
    }

    #[test]
    fn compressed_spring_pushes_and_damping_adds() {
        // Length 0.8 along y, ends approaching at 1 m/s: -100*0.2 + 2*(-1) = -22 N.
        let f = spring_force(
            &Z,
            &Vector3::new(0.0, 0.8, 0.0),
            &Z,
            &Vector3::new(0.0, -1.0, 0.0),
            &P,
        );
        assert!((f.tension + 22.0).abs() < 1e-12);
        assert!((f.on_a - Vector3::new(0.0, -22.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn diagonal_spring_force_along_the_line() {
        // 3-4-5 triangle: length 5, rest 1 -> tension 400 N along (0.6, 0.8).
        let f = spring_force(&Z, &Vector3::new(3.0, 4.0, 0.0), &Z, &Z, &P);
        assert!((f.on_a - Vector3::new(240.0, 320.0, 0.0)).norm() < 1e-9);
    }

    #[test]
    fn cable_never_pushes() {
        // Slack: shorter than rest.
        let slack = cable_force(&Z, &Vector3::new(0.9, 0.0, 0.0), &Z, &Z, &P);
        assert_eq!(slack.tension, 0.0);
        assert_eq!(slack.on_a, Z);
        // Slack and closing fast: damping must not push either.
        let closing = cable_force(
            &Z,
            &Vector3::new(0.9, 0.0, 0.0),
            &Z,
            &Vector3::new(-5.0, 0.0, 0.0),
            &P,
        );
        assert_eq!(closing.tension, 0.0);
        // Taut by 1 cm but closing at 1 m/s: 100*0.01 - 2*1 < 0, clamped to zero.
        let damped = cable_force(
            &Z,
            &Vector3::new(1.01, 0.0, 0.0),
            &Z,
            &Vector3::new(-1.0, 0.0, 0.0),
            &P,
        );
        assert_eq!(damped.tension, 0.0);
        // Taut and opening: stiffness plus damping, 100*0.1 + 2*0.5 = 11 N.
        let taut = cable_force(
            &Z,
            &Vector3::new(1.1, 0.0, 0.0),
            &Z,
            &Vector3::new(0.5, 0.0, 0.0),
            &P,
        );
        assert!((taut.tension - 11.0).abs() < 1e-12);
        assert!((taut.on_a - Vector3::new(11.0, 0.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn coincident_ends_give_no_force_and_no_nan() {
        let f = spring_force(&Z, &Z, &Z, &Z, &P);
        assert_eq!(f.on_a, Z);
        let c = cable_force(&Z, &Z, &Z, &Z, &P);
        assert_eq!(c.on_a, Z);
    }

    #[test]
    fn damper_only_resists_relative_motion() {
        let still = damper_force(&Z, &Vector3::new(2.0, 0.0, 0.0), &Z, &Z, 20.0);
        assert_eq!(still.tension, 0.0);
        let opening = damper_force(
            &Z,
            &Vector3::new(2.0, 0.0, 0.0),
            &Z,
            &Vector3::new(0.5, 0.3, 0.0),
            20.0,
        );
        // Only the component along the line (0.5 m/s) counts: 10 N.
        assert!((opening.on_a - Vector3::new(10.0, 0.0, 0.0)).norm() < 1e-12);
    }
}
