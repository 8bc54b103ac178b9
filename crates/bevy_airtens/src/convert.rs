//! Conversions between Bevy's `DVec3` (the plugin's API) and the core's
//! `Vector3`, at the engine's boundary.

use airtens_physics::Vector3;
use bevy::math::DVec3;

/// `DVec3` to the core's vector.
#[inline]
pub(crate) fn to_core(v: DVec3) -> Vector3 {
    Vector3::new(v.x, v.y, v.z)
}

/// The core's vector to `DVec3`.
#[inline]
pub(crate) fn to_bevy(v: &Vector3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use crate::prelude::*;
    use bevy::math::Vec3;

    /// A game's `Vec3` and `f32` go straight into the builders and inputs.
    #[test]
    fn builders_take_vec3_and_f32() {
        let p = Particle::new(0.5_f32, Vec3::new(1.0, 2.0, 3.0))
            .with_velocity(Vec3::X)
            .with_radius(0.25_f32);
        assert_eq!(
            (p.mass, p.position, p.velocity, p.radius),
            (0.5, DVec3::new(1.0, 2.0, 3.0), DVec3::X, 0.25)
        );
        assert_eq!(GroundAnchor::at(Vec3::Y).position, DVec3::Y);
        assert_eq!(
            ObstacleShape::cuboid(Vec3::splat(0.5)),
            ObstacleShape::Cuboid {
                half_extents: airtens_physics::Vector3::repeat(0.5)
            }
        );
        assert_eq!(
            ObstacleShape::cylinder(0.1_f32, 2.0),
            ObstacleShape::Cylinder {
                radius: f64::from(0.1_f32),
                half_length: 2.0
            }
        );
        let wind = Wind::steady(6.5_f32)
            .with_direction(Vec3::Z)
            .with_ramp_up(2.0_f32);
        assert_eq!(
            (wind.speed, wind.direction, wind.ramp_up),
            (6.5, DVec3::Z, 2.0)
        );
        let mut steering = KiteSteering::new(-0.5_f32);
        assert_eq!(steering.input, -0.5);
        steering.set(0.75_f32);
        assert_eq!(steering.input, 0.75);
    }
}
