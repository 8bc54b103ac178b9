//! avian3d interop (feature `avian`): avian's colliders are obstacles for
//! kites with no component of ours, and a tether anchored on an avian rigid
//! body pulls it. Our solver keeps the kites; avian keeps its bodies.
//!
//! - Every entity with an avian `Collider` (not a `Sensor`) gets an
//!   [`Obstacle`] of the collider's shape (ball, cuboid, capsule and
//!   cylinder along Y, half-space; its scale applied), with the collider's
//!   `Restitution` and `Friction` when it has them, and an [`AvianObstacle`]
//!   marker; it is placed by its `Transform` before each of our ticks like
//!   any obstacle, and a moving body's motion enters the contact. A shape
//!   we do not have (meshes, convex hulls, compounds, height fields) is
//!   named once in the log and left out.
//! - A [`GroundAnchor`] that [`AnchorFollows`] an avian `RigidBody` pulls
//!   it: after our tick its [`AnchorPull`] is applied to the body at the
//!   anchor point through avian's `Forces` for avian's next step.
//!
//! Add [`AirtensAvianPlugin`] after avian's `PhysicsPlugins` and ours.

use crate::obstacle::{Obstacle, ObstacleShape, ObstacleShapes};
use crate::tether::{AnchorFollows, AnchorPull, GroundAnchor};
use avian3d::parry::shape::TypedShape;
use avian3d::prelude::{Collider, Forces, Friction, Restitution, RigidBody, Sensor};
use avian3d::prelude::{PhysicsSystems as AvianSystems, WriteRigidBodyForces};
use bevy::math::DVec3;
use bevy::prelude::*;

/// avian3d interop: colliders become obstacles, anchors on rigid bodies pull
/// them (see the [module docs](self)).
pub struct AirtensAvianPlugin;

/// Marks an [`Obstacle`] mirrored from an avian `Collider` (kept in step with
/// it; remove the collider and the obstacle goes too).
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct AvianObstacle;

impl Plugin for AirtensAvianPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<AvianObstacle>()
            .add_systems(FixedFirst, mirror_colliders)
            .add_systems(FixedPostUpdate, pull_bodies.in_set(AvianSystems::First))
            .add_observer(forget_collider);
    }
}

/// The obstacle shape of an avian collider, or why there is none.
pub fn obstacle_shape(collider: &Collider) -> Result<ObstacleShape, String> {
    let v = |x: f32| x as f64;
    let shape = collider.shape_scaled();
    Ok(match shape.as_typed_shape() {
        TypedShape::Ball(b) => ObstacleShape::Sphere {
            radius: v(b.radius),
        },
        TypedShape::Cuboid(c) => ObstacleShape::cuboid(DVec3::new(
            v(c.half_extents.x),
            v(c.half_extents.y),
            v(c.half_extents.z),
        )),
        TypedShape::Cylinder(c) => ObstacleShape::Cylinder {
            radius: v(c.radius),
            half_length: v(c.half_height),
        },
        TypedShape::Capsule(c) => {
            let (a, b) = (c.segment.a, c.segment.b);
            let centred = (a + b).length() < 1e-6 * (a - b).length().max(1e-6);
            let along_y = a.x.abs() < 1e-6 && a.z.abs() < 1e-6;
            if !(centred && along_y) {
                return Err("a capsule that is not centred on the Y axis".into());
            }
            ObstacleShape::Capsule {
                radius: v(c.radius),
                half_length: v(a.y.abs()),
            }
        }
        TypedShape::HalfSpace(h) => {
            ObstacleShape::half_space(DVec3::new(v(h.normal.x), v(h.normal.y), v(h.normal.z)))
        }
        _ => return Err(format!("a {:?}", shape.shape_type())),
    })
}

/// Gives every new or changed collider its obstacle.
#[allow(clippy::type_complexity)]
fn mirror_colliders(
    mut commands: Commands,
    colliders: Query<
        (
            Entity,
            &Collider,
            Option<&Restitution>,
            Option<&Friction>,
            Option<&Name>,
            Has<Obstacle>,
            Has<AvianObstacle>,
        ),
        (Without<Sensor>, Changed<Collider>),
    >,
) {
    for (entity, collider, restitution, friction, name, has_obstacle, ours) in &colliders {
        if has_obstacle && !ours {
            // An obstacle of the user's own: theirs wins.
            continue;
        }
        match obstacle_shape(collider) {
            Ok(shape) => {
                let mut obstacle = Obstacle::new(shape);
                if let Some(r) = restitution {
                    obstacle.restitution = r.coefficient as f64;
                }
                if let Some(f) = friction {
                    obstacle.friction = f.dynamic_coefficient as f64;
                }
                commands.entity(entity).insert((obstacle, AvianObstacle));
            }
            Err(why) => {
                let who = name.map_or_else(|| format!("{entity}"), |n| format!("'{n}'"));
                warn!("the avian collider of {who} is {why}: kites do not touch it");
                if ours {
                    commands
                        .entity(entity)
                        .remove::<(Obstacle, AvianObstacle)>();
                }
            }
        }
    }
}

/// A collider removed: its mirrored obstacle goes with it.
fn forget_collider(
    event: On<Remove, Collider>,
    mirrored: Query<(), With<AvianObstacle>>,
    mut commands: Commands,
) {
    if mirrored.contains(event.entity)
        && let Ok(mut entity) = commands.get_entity(event.entity)
    {
        entity.remove::<(Obstacle, AvianObstacle)>();
    }
}

/// Applies each anchor's pull to the rigid body it follows, at the anchor.
fn pull_bodies(
    anchors: Query<(&AnchorFollows, &GroundAnchor, &AnchorPull)>,
    mut bodies: Query<Forces, With<RigidBody>>,
) {
    for (follows, anchor, pull) in &anchors {
        let Ok(mut forces) = bodies.get_mut(follows.target) else {
            continue;
        };
        if pull.force.is_finite() && pull.force != DVec3::ZERO {
            forces.apply_force_at_point(pull.force.as_vec3(), anchor.position.as_vec3());
        }
    }
}
