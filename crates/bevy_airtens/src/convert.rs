//! Conversions between Bevy's `DVec3` (components) and nalgebra (the core).

use airtens_physics::Vec3;
use bevy::math::DVec3;

/// `DVec3` to the core's vector.
#[inline]
pub(crate) fn to_na(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// The core's vector to `DVec3`.
#[inline]
pub(crate) fn to_dvec(v: &Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}
