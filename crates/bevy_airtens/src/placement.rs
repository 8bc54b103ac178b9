//! World positions into local `Transform`s: the engine knows where a
//! particle, a rod, a foil or an anchor is in the world; its entity may sit
//! under a parent (a kite's root, which a game may move or turn), so its
//! `Transform` is that position in the parent's frame, and its
//! `GlobalTransform` is the world position under any parent.
//!
//! A parent's frame is its `Transform` when it has no parent of its own (this
//! frame's), else its `GlobalTransform` (as of the last propagation).

use bevy::ecs::query::QueryFilter;
use bevy::math::Affine3A;
use bevy::prelude::*;

/// The parents whose frames place their children (`F` keeps the query
/// apart from the children's).
pub type Parents<'w, 's, F> = Query<
    'w,
    's,
    (
        &'static Transform,
        Option<&'static GlobalTransform>,
        Has<ChildOf>,
    ),
    F,
>;

/// A part the plugin spawned from a blueprint or a kite design (its
/// particles, rods and foils). Its `Transform` follows the engine only when
/// something is attached to it (it has `Children`) or it has
/// [`SyncTransform`], and its [`crate::Particle`] state only with
/// [`crate::SyncParticle`]: a kite's hundreds of particles are drawn and
/// measured from the engine's state, and placing each of them every tick
/// cost more than the rest of the copy out. A particle, rod or foil you spawn
/// yourself always follows.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Component, Default)]
pub struct BlueprintPart;

/// Keeps a [`BlueprintPart`]'s `Transform` following the engine every tick
/// even with nothing attached to it (a camera that reads its
/// `GlobalTransform`, say). Insert it on the parts you read.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Component, Default)]
pub struct SyncTransform;

/// The parts whose `Transform`s the copy out places: all but the
/// [`BlueprintPart`]s that have neither children nor [`SyncTransform`].
pub type FollowsEngine = Or<(Without<BlueprintPart>, With<Children>, With<SyncTransform>)>;

/// Children whose `Transform`s the copy out places (`F` says which).
pub type Placed<'w, 's, F> = Query<'w, 's, (&'static mut Transform, Option<&'static ChildOf>), F>;

/// Where an entity is in the world (scale, rotation, translation): its
/// `Transform` when it has no parent (this frame's), else its
/// `GlobalTransform` (as of the last propagation).
pub fn world_pose(
    local: &Transform,
    global: Option<&GlobalTransform>,
    nested: bool,
) -> (Vec3, Quat, Vec3) {
    match (nested, global) {
        (true, Some(g)) => g.to_scale_rotation_translation(),
        _ => (local.scale, local.rotation, local.translation),
    }
}

/// The frame of an entity's parent, as the copy out needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParentFrame {
    /// No parent, or one at the world's origin, unturned and unscaled: local
    /// is world.
    World,
    /// A parent moved but not turned or scaled.
    Shift(Vec3),
    /// A parent turned or scaled: its inverse, and the rotation and scale a
    /// child needs to keep the world's axes and size.
    General {
        /// The parent's inverse.
        inverse: Affine3A,
        /// The rotation that turns a child back to the world's axes.
        rotation: Quat,
        /// The scale that gives a child the world's size.
        scale: Vec3,
    },
}

impl ParentFrame {
    /// The frame of a parent with this `Transform`, its `GlobalTransform`,
    /// and whether it has a parent itself.
    pub fn of(local: &Transform, global: Option<&GlobalTransform>, nested: bool) -> Self {
        let (scale, rotation, translation) = world_pose(local, global, nested);
        if scale == Vec3::ONE && rotation == Quat::IDENTITY {
            return if translation == Vec3::ZERO {
                ParentFrame::World
            } else {
                ParentFrame::Shift(translation)
            };
        }
        let inverse =
            Affine3A::from_scale_rotation_translation(scale, rotation, translation).inverse();
        ParentFrame::General {
            inverse,
            rotation: rotation.inverse(),
            scale: scale.recip(),
        }
    }

    /// Sets `local` so that its entity sits at `world` (and, if given,
    /// turned by `turn` in the world). A child of a turned parent is turned
    /// back to the world's axes when no `turn` is given.
    pub fn place(&self, world: Vec3, turn: Option<Quat>, local: &mut Transform) {
        match *self {
            ParentFrame::World => {
                local.translation = world;
                if let Some(q) = turn {
                    local.rotation = q;
                }
            }
            ParentFrame::Shift(by) => {
                local.translation = world - by;
                if let Some(q) = turn {
                    local.rotation = q;
                }
            }
            ParentFrame::General {
                inverse,
                rotation,
                scale,
            } => {
                local.translation = inverse.transform_point3(world);
                local.rotation = rotation * turn.unwrap_or(Quat::IDENTITY);
                local.scale = scale;
            }
        }
    }

    /// Where a point at `local` in this frame is in the world.
    pub fn to_world(self, local: Vec3) -> Vec3 {
        match self {
            ParentFrame::World => local,
            ParentFrame::Shift(by) => local + by,
            ParentFrame::General { inverse, .. } => inverse.inverse().transform_point3(local),
        }
    }
}

/// The parents' frames looked up during one copy out, the last one kept
/// (a structure's parts share their root and come one after the other).
#[derive(Default)]
pub struct FrameCache {
    last: Option<(Entity, ParentFrame)>,
}

impl FrameCache {
    /// The frame of `parent` (the world for none, or for a parent not in
    /// `parents`), looked up unless it was the last one asked for.
    pub fn frame<F: QueryFilter>(
        &mut self,
        parents: &Parents<F>,
        parent: Option<&ChildOf>,
    ) -> ParentFrame {
        let Some(parent) = parent.map(ChildOf::parent) else {
            return ParentFrame::World;
        };
        if let Some((e, frame)) = self.last
            && e == parent
        {
            return frame;
        }
        let frame = parents
            .get(parent)
            .map_or(ParentFrame::World, |(t, g, n)| ParentFrame::of(t, g, n));
        self.last = Some((parent, frame));
        frame
    }

    /// Sets `local` so that its entity, a child of `parent`, sits at `world`
    /// (see [`ParentFrame::place`]).
    pub fn place<F: QueryFilter>(
        &mut self,
        parents: &Parents<F>,
        parent: Option<&ChildOf>,
        world: Vec3,
        turn: Option<Quat>,
        local: &mut Transform,
    ) {
        self.frame(parents, parent).place(world, turn, local);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A child placed in a moved, turned and scaled parent's frame lands at
    /// the world position asked for, with the world's axes and size.
    #[test]
    fn a_child_lands_where_the_world_says_under_any_parent() {
        let parent = Transform::from_xyz(3.0, -1.0, 2.0)
            .with_rotation(Quat::from_euler(EulerRot::YXZ, 0.7, -0.3, 0.2))
            .with_scale(Vec3::new(2.0, 2.0, 2.0));
        let world = Vec3::new(10.0, 5.0, -4.0);
        for (frame, global) in [
            (ParentFrame::of(&parent, None, false), parent),
            (
                ParentFrame::of(&Transform::from_xyz(1.0, 2.0, 3.0), None, false),
                Transform::from_xyz(1.0, 2.0, 3.0),
            ),
            (ParentFrame::World, Transform::IDENTITY),
        ] {
            let mut child = Transform::IDENTITY;
            frame.place(world, None, &mut child);
            let placed = GlobalTransform::from(global) * GlobalTransform::from(child);
            assert!(placed.translation().distance(world) < 1e-4, "{placed:?}");
            let (s, r, _) = placed.to_scale_rotation_translation();
            assert!(s.distance(Vec3::ONE) < 1e-5 && r.angle_between(Quat::IDENTITY) < 1e-5);
            assert!(frame.to_world(child.translation).distance(world) < 1e-4);
        }
    }
}
