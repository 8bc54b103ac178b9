//! Obstacles for the kites in the game's world: put [`Obstacle`] on any
//! entity with a `Transform` (a tree, a pole, a building, the terrain) and
//! every kite collides with it. The engine reads where it is before each
//! tick; a moving obstacle's velocity (from its motion over the tick) enters
//! the contact. Contacts come out as [`ObstacleContact`] messages.

use crate::convert::to_core;
use crate::registry::{Change, Kind, track};
use airtens_physics::contact::obstacle::{Placement, Shape};
use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;

/// An obstacle's shape, in the entity's frame (scale is not applied: give
/// the sizes here): the engine's [`Shape`], itself. Build one from Bevy's
/// types with [`ObstacleShapes`] (`ObstacleShape::cuboid(Vec3::splat(0.5))`).
pub use airtens_physics::contact::obstacle::Shape as ObstacleShape;

/// Obstacle shapes from Bevy's types: sizes as `Vec3` or `DVec3`, `f32` or
/// `f64` (in the prelude, so `ObstacleShape::cylinder(0.1, 2.0)` works).
pub trait ObstacleShapes {
    /// A box of `half_extents`, m.
    fn cuboid(half_extents: impl Into<DVec3>) -> Self;
    /// A ball of `radius`, m.
    fn sphere(radius: impl Into<f64>) -> Self;
    /// A cylinder along the local Y axis, `radius` and `half_length`, m.
    fn cylinder(radius: impl Into<f64>, half_length: impl Into<f64>) -> Self;
    /// A capsule along the local Y axis, `radius` and `half_length`, m.
    fn capsule(radius: impl Into<f64>, half_length: impl Into<f64>) -> Self;
    /// Everything below the plane through the origin with upward `normal`.
    fn half_space(normal: impl Into<DVec3>) -> Self;
}

impl ObstacleShapes for Shape {
    fn cuboid(half_extents: impl Into<DVec3>) -> Self {
        Shape::Cuboid {
            half_extents: to_core(half_extents.into()),
        }
    }

    fn sphere(radius: impl Into<f64>) -> Self {
        Shape::Sphere {
            radius: radius.into(),
        }
    }

    fn cylinder(radius: impl Into<f64>, half_length: impl Into<f64>) -> Self {
        Shape::Cylinder {
            radius: radius.into(),
            half_length: half_length.into(),
        }
    }

    fn capsule(radius: impl Into<f64>, half_length: impl Into<f64>) -> Self {
        Shape::Capsule {
            radius: radius.into(),
            half_length: half_length.into(),
        }
    }

    fn half_space(normal: impl Into<DVec3>) -> Self {
        Shape::HalfSpace {
            normal: to_core(normal.into()),
        }
    }
}

/// Makes the entity an obstacle for every kite: its shape, placed by the
/// entity's `Transform` (its `GlobalTransform` when it has a parent), and
/// its surface. A shape with a size that is not positive and finite is
/// refused with a [`crate::SimulationError`] naming the entity and field;
/// the rest simulates on.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(Transform, ObstacleMotion)]
#[component(
    on_add = track(Kind::Obstacle, Change::Added),
    on_insert = track(Kind::Obstacle, Change::Inserted),
    on_remove = track(Kind::Obstacle, Change::Removed)
)]
pub struct Obstacle {
    /// Its shape.
    #[reflect(remote = crate::reflect_remote::ShapeReflect)]
    pub shape: ObstacleShape,
    /// Fraction of the approach speed returned, in `[0, 1]`.
    pub restitution: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
}

impl Obstacle {
    /// An obstacle of `shape` with a bark-like surface (restitution 0.2,
    /// friction 0.6).
    pub fn new(shape: ObstacleShape) -> Self {
        Obstacle {
            shape,
            restitution: 0.2,
            friction: 0.6,
        }
    }
}

/// Where an obstacle was at the last tick and how fast it moved (written
/// before each tick from its transform).
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct ObstacleMotion {
    /// Position, m.
    pub position: DVec3,
    /// Orientation.
    pub rotation: DQuat,
    /// Velocity over the last tick, m/s.
    pub velocity: DVec3,
    /// Angular velocity over the last tick, rad/s.
    pub angular_velocity: DVec3,
    /// Set once it has a position.
    pub ready: bool,
}

impl ObstacleMotion {
    /// The core's placement.
    pub fn placement(&self) -> Placement {
        let q = self.rotation;
        Placement::from_quaternion(
            to_core(self.position),
            [q.w, q.x, q.y, q.z],
            to_core(self.velocity),
            to_core(self.angular_velocity),
        )
    }
}

/// A particle touched an obstacle during a fixed tick: the strongest
/// contact per particle and obstacle.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ObstacleContact {
    /// The particle (for a rod segment, its node nearer the contact).
    pub particle: Entity,
    /// The obstacle's entity.
    pub obstacle: Entity,
    /// Where, m.
    pub point: DVec3,
    /// The obstacle's outward normal there.
    pub normal: DVec3,
    /// Normal impulse, N s.
    pub impulse: f64,
    /// The peak contact force (the impulse over the step), N.
    pub peak_force: f64,
}

/// Reads every obstacle's transform before a tick: where it is, and its
/// velocity from where it was.
#[allow(clippy::type_complexity)]
pub(crate) fn track_obstacles(
    time: Res<Time>,
    mut obstacles: Query<(
        &Transform,
        Option<&GlobalTransform>,
        Has<ChildOf>,
        &mut ObstacleMotion,
    )>,
    changed: Query<
        Entity,
        (
            With<ObstacleMotion>,
            Or<(Changed<Transform>, Changed<GlobalTransform>)>,
        ),
    >,
    mut moving: Local<Vec<Entity>>,
) {
    let dt = time.delta_secs_f64();
    // Only obstacles whose transform changed, or that moved at the last tick
    // (and may have stopped): a still obstacle costs nothing per tick.
    let mut candidates: Vec<Entity> = changed.iter().collect();
    candidates.append(&mut moving);
    candidates.sort_unstable();
    candidates.dedup();
    for e in candidates {
        let Ok((local, global, child, mut motion)) = obstacles.get_mut(e) else {
            continue;
        };
        let (_, rotation, translation) = crate::placement::world_pose(local, global, child);
        let (position, rotation) = (translation.as_dvec3(), rotation.as_dquat());
        if !(position.is_finite() && rotation.is_finite()) {
            continue;
        }
        let mut next = *motion;
        if motion.ready && dt > 0.0 {
            next.velocity = (position - motion.position) / dt;
            let (axis, angle) = (rotation * motion.rotation.inverse()).to_axis_angle();
            let angle = if angle > std::f64::consts::PI {
                angle - std::f64::consts::TAU
            } else {
                angle
            };
            next.angular_velocity = axis * (angle / dt);
        } else {
            next.velocity = DVec3::ZERO;
            next.angular_velocity = DVec3::ZERO;
        }
        next.position = position;
        next.rotation = rotation;
        next.ready = true;
        if next.velocity != DVec3::ZERO || next.angular_velocity != DVec3::ZERO {
            moving.push(e);
        }
        motion.set_if_neq(next);
    }
}
