//! Contact of a particle (a sphere of radius `r`) with the ground plane `y = 0`.
//!
//! Resolved after each integration step: a sphere below the plane is put back
//! on it, its downward velocity is reversed and scaled by the restitution, and
//! Coulomb friction removes tangential velocity up to `mu` times the normal
//! velocity change (an impulse model: a resting particle feels friction
//! `mu m g`, a sliding one slows at `mu g`). Below `rest_speed` an impact does
//! not bounce, so a resting particle comes to rest instead of jittering.

use crate::Vector3;

/// Restitution and friction of the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundMaterial {
    /// Fraction of the normal approach speed returned, in `[0, 1]`.
    pub restitution: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Approach speed below which an impact does not bounce, m/s.
    pub rest_speed: f64,
}

impl Default for GroundMaterial {
    fn default() -> Self {
        GroundMaterial {
            restitution: 0.2,
            friction: 0.6,
            rest_speed: 0.1,
        }
    }
}

/// What one ground contact did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundHit {
    /// How far below the surface the sphere was, m.
    pub depth: f64,
    /// Normal velocity change, m/s (times the mass: the normal impulse).
    pub normal_speed_change: f64,
}

/// Keeps a sphere of `radius` at `x` with velocity `v` above the ground.
/// Returns what happened if it touched.
pub fn resolve_ground(
    x: &mut Vector3,
    v: &mut Vector3,
    radius: f64,
    ground: &GroundMaterial,
) -> Option<GroundHit> {
    let depth = radius - x.y;
    if depth < 0.0 {
        return None;
    }
    x.y = radius;
    let approach = -v.y;
    let mut dvn = 0.0;
    if approach > 0.0 {
        let e = if approach > ground.rest_speed {
            ground.restitution
        } else {
            0.0
        };
        dvn = approach * (1.0 + e);
        v.y = e * approach;
    }
    let tangential = Vector3::new(v.x, 0.0, v.z);
    let speed = tangential.norm();
    if speed > 0.0 {
        let slowed = (speed - ground.friction * dvn).max(0.0);
        let t = tangential * (slowed / speed);
        v.x = t.x;
        v.z = t.z;
    }
    Some(GroundHit {
        depth,
        normal_speed_change: dvn,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn above_the_ground_nothing_happens() {
        let mut x = Vector3::new(0.0, 0.5, 0.0);
        let mut v = Vector3::new(1.0, -1.0, 0.0);
        assert!(resolve_ground(&mut x, &mut v, 0.1, &GroundMaterial::default()).is_none());
        assert_eq!(v, Vector3::new(1.0, -1.0, 0.0));
    }

    #[test]
    fn below_the_ground_is_pushed_out_and_bounces() {
        let g = GroundMaterial {
            restitution: 0.5,
            friction: 0.0,
            rest_speed: 0.1,
        };
        let mut x = Vector3::new(0.0, -0.05, 0.0);
        let mut v = Vector3::new(2.0, -4.0, 0.0);
        let hit = resolve_ground(&mut x, &mut v, 0.1, &g).unwrap();
        assert!((hit.depth - 0.15).abs() < 1e-15);
        assert_eq!(x.y, 0.1);
        assert_eq!(v, Vector3::new(2.0, 2.0, 0.0));
        assert_eq!(hit.normal_speed_change, 6.0);
    }

    #[test]
    fn slow_impacts_do_not_bounce() {
        let g = GroundMaterial::default();
        let mut x = Vector3::new(0.0, -0.001, 0.0);
        let mut v = Vector3::new(0.0, -0.05, 0.0);
        resolve_ground(&mut x, &mut v, 0.0, &g);
        assert_eq!(v.y, 0.0);
    }

    #[test]
    fn friction_slows_by_mu_times_normal_change_and_never_reverses() {
        let g = GroundMaterial {
            restitution: 0.0,
            friction: 0.5,
            rest_speed: 0.1,
        };
        let mut x = Vector3::new(0.0, 0.0, 0.0);
        let mut v = Vector3::new(3.0, -2.0, 4.0);
        resolve_ground(&mut x, &mut v, 0.0, &g);
        // |vt| = 5, reduced by 0.5 * 2 = 1, same direction.
        assert!((v - Vector3::new(2.4, 0.0, 3.2)).norm() < 1e-12);
        let mut v = Vector3::new(0.1, -10.0, 0.0);
        resolve_ground(&mut x, &mut v, 0.0, &g);
        assert_eq!(v, Vector3::zeros());
    }
}
